#include "evaluation/report.h"
#include "io/gnuplot.h"

#include <cmath>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/progress.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "spectra/profiles.h"
#include "targets/metrics.h"
#include "evaluation/battery.h"
#include "variance/variance.h"
#include "core/rng.h"

namespace anisamp {

namespace {

struct Baseline {
  std::string label, name, params;
  uint64_t stream;     // its realizations' seed stream: fixed, so that adding or removing a
                       // baseline leaves the others' realizations (and reports) as they were
  bool pmj02 = false;  // the PMJ02 tables, reused by the battery (they cost ~1 s per 2D set)
};

std::vector<Baseline> baselinesFor(int d) {
  // What a renderer would pick instead belongs here: Owen-scrambled Sobol' (pbrt-v4, Mitsuba 3,
  // Cycles) and PMJ02 (RenderMan; pbrt-v4 pads it to 4D with independent pairs).
  if (d == 2)
    return {{"random", "random", "", 0}, {"mj", "mj", "", 1}, {"cmj", "cmj", "", 2}, {"pmj02", "pmj02", "", 3, true},
            {"sobol (owen)", "sobol", "randomize=owen", 4}};
  // (Stream 2 was padded cmj pairs, dropped: mj pairs stand for it.)
  return {{"random", "random", "", 0},
          {"padded (mj pairs)", "padded", "pairs=mj", 1},
          {"xuyv (mj)", "xuyv", "xu=mj,yv=mj", 3},
          {"padded (pmj02 pairs)", "padded", "pairs=pmj02", 4, true},
          {"sobol (owen)", "sobol", "randomize=owen", 5}};
}

// Wedge slopes of the target's XU projection, if any.
bool wedgeSlopes(const RenderedTarget& r, double& smin, double& smax) {
  for (const auto& p : r.projections)
    if (p.spec.label == "xu")
      for (const auto& z : p.zones)
        if (z.wedge) {
          smin = z.slopeMin;
          smax = z.slopeMax;
          return true;
        }
  return false;
}

// The report's variance integrands when none are given, each with where it lies against the
// target's wedge (in words).
std::vector<std::pair<std::string, std::string>> defaultIntegrands(int d, const RenderedTarget* r) {
  if (d == 2) return {{"disk:r=0.3", "2D: no wedge"}, {"step:theta=30,c=0.4", "2D: no wedge"}, {"gauss:sigma=0.1", "2D: no wedge"}};
  double smin = 0.25, smax = 1.0;
  const bool hasWedge = r && wedgeSlopes(*r, smin, smax);
  if (!hasWedge) smin = smax = 0.5;
  std::ostringstream in, out, occ;
  in << "lightfield:d=4,tex=disk,tex.r=0.3,s=" << 0.5 * (smin + smax);
  out << "lightfield:d=4,tex=disk,tex.r=0.3,s=" << smax + 1.5;
  occ << "occluder:d=4,mask=disk,mask.r=0.25,s1=" << smax << ",s2=" << smin << ",bg=step,bg.c=0.45";
  if (!hasWedge) {
    const std::string why = r ? "the target has no wedge" : "no target given";
    return {{in.str(), why}, {out.str(), why}, {occ.str(), why}};
  }
  return {{in.str(), "inside the wedge (its middle slope)"},
          {out.str(), "outside the wedge (1.5 above its largest slope)"},
          {occ.str(), "spans the wedge (front and back at its ends)"}};
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string ciText(const EmpiricalVariance& e, double N) {
  return fmt(N * e.variance) + " [" + fmt(N * e.ciLow) + ", " + fmt(N * e.ciHigh) + "]";
}

std::string ratioText(const VarianceRatio& r) {
  return fmt(r.ratio) + " [" + fmt(r.low) + ", " + fmt(r.high) + "]";
}

// The battery's section of report.md, and its JSON.
nlohmann::json writeBattery(const PointSet& points, const PointSet& pmj02, const EvaluationOptions& o, double smin,
                            double smax, std::ostringstream& md, std::ostringstream& summary,
                            const std::function<void(double)>& progress) {
  const int d = int(points.dims());
  const std::size_t n = points.points();
  std::vector<BatteryEntrant> entrants;
  BatteryEntrant pattern;
  if (o.patternSampler.empty()) {
    pattern.label = o.label;
    pattern.sets = &points;
  } else {
    pattern = samplerEntrant(o.label, o.patternSampler, n, d);
  }
  pattern.stream = "pattern";
  pattern.baseline = false;
  entrants.push_back(pattern);
  for (const auto& spec : o.judgedSamplers) {
    entrants.push_back(samplerEntrant(spec, spec, n, d));
    entrants.back().baseline = false;
  }
  for (auto& b : rendererBaselines(n, d, pmj02)) entrants.push_back(b);
  if (d == 4) {
    // What a renderer with a per-pixel depth oracle does (scenes/oracle.h): warp onto the
    // pixel's footprint. The pattern warped, against the two shipped samplers warped.
    for (const auto& e : std::vector<BatteryEntrant>(entrants)) {
      if (e.baseline && !e.shipped) continue;
      BatteryEntrant w = e;
      w.label = e.label + " + warp";
      w.stream = (e.stream.empty() ? e.label : e.stream) + " + warp";
      w.footprintWarp = true;
      entrants.push_back(w);
    }
  }
  // Each alignment needs 2 trials of its own: a quick run with few trials sees fewer alignments
  // (the report says how many it used).
  const std::size_t alignments = std::max<std::size_t>(1, std::min(o.batteryAlignments, o.batteryTrials / 2));
  BatteryOptions bo;
  bo.trials = o.batteryTrials;
  bo.alignments = alignments;
  bo.seed = o.seed;
  bo.progress = progress;
  const BatteryResult r = runBattery(defocusBattery(d, smin, smax), entrants, n, d, bo);
  const double N = double(n);
  md << "## Evaluation battery at N = " << n << "\n\n"
     << "Is " << o.label << " better than what a renderer already uses? N x empirical variance [95% interval] over "
     << o.batteryTrials << " trials on each integrand "
     << (d == 4 ? "a defocus pixel holds (wedge slopes " + fmt(smin) + ".." + fmt(smax) + ")" : std::string("of the 2D battery"))
     << (alignments > 1
             ? ", each seen at " + std::to_string(alignments) +
                   " alignments of its texture to the pixel (translations under 1/8 of the pixel, as an image's pixels "
                   "meet a texture at every offset; lens-only integrands stay; variances pooled within alignments)"
             : std::string(", each as its spec reads (one alignment)"))
     << ". Randomization as renderers do it: a fixed table (" << (o.patternSampler.empty() ? o.label + ", and " : std::string())
     << (d == 4 ? "the padded PMJ02 tables, " : "the PMJ02 tables, ") << o.baselineSets
     << " of them) is Cranley-Patterson rotated per trial; "
     << (d == 4 ? "random, padded multi-jitter and xuyv" : "random and multi-jitter") << " are fresh "
     << "realizations, rotated; Owen-scrambled Sobol' is a fresh scramble per trial, not rotated"
     << (o.patternSampler.empty() ? std::string()
                                  : "; " + o.label + " is a fresh realization per trial" +
                                        (pattern.rotate ? ", rotated" : ", not rotated"))
     << ". "
     << (d == 4 ? "Rows marked + warp map each trial onto the pixel's sheared footprint at the integrand's depth "
                  "(what a renderer with a depth oracle does; pixel integrands only) and are judged against the "
                  "warped baselines. " : "")
     << "Verdicts by disjoint 95 % intervals against the best baseline of the same kind; ratio = variance of the "
        "judged row / the best baseline's.\n\n";
  nlohmann::json rowsJson = nlohmann::json::array();
  for (const auto& g : batteryGroups(d)) {
    md << "### " << g.name << "\n\n" << g.description << ".\n\n| integrand |";
    for (const auto& row : r.rows) md << " " << row.label << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < r.rows.size(); ++k) md << "---|";
    md << "\n";
    for (std::size_t i = 0; i < r.integrands.size(); ++i) {
      if (r.integrands[i].group != g.name) continue;
      md << "| `" << r.integrands[i].spec << "` |";
      for (const auto& row : r.rows) md << " " << (row.empirical[i].trials ? ciText(row.empirical[i], N) : "-") << " |";
      md << "\n";
    }
    md << "\n";
  }
  for (const auto& row : r.rows) {
    nlohmann::json results = nlohmann::json::array();
    for (std::size_t i = 0; i < r.integrands.size(); ++i) {
      const auto& e = row.empirical[i];
      if (!e.trials) continue;
      results.push_back({{"integrand", r.descriptions[i]}, {"spec", r.integrands[i].spec}, {"group", r.integrands[i].group},
                         {"empirical", e.variance}, {"ci95", {e.ciLow, e.ciHigh}}, {"n_times_empirical", N * e.variance},
                         {"mean", e.mean}});
    }
    rowsJson.push_back({{"label", row.label}, {"baseline", row.baseline}, {"footprint_warp", row.footprintWarp},
                        {"results", results}});
  }
  summary << "Evaluation battery (" << o.batteryTrials << " trials per integrand and row, "
          << alignments << (alignments == 1 ? " alignment" : " alignments") << (d == 4 ? ", wedge slopes " + fmt(smin) + ".." + fmt(smax) : "")
          << "): is " << o.label << " better than what renderers ship? Per group, wins / ties / losses against the best "
             "baseline (disjoint 95 % intervals), the geometric mean of the variance ratios (below 1: "
          << o.label << " is better), and the group's best and worst integrand with the ratio's 95 % interval (F "
             "distribution; a verdict needs disjoint intervals, about 99.7 %, so an interval that excludes 1 can "
             "still be a tie). Details: [the battery](#evaluation-battery-at-n--" << n << ").\n\n";
  for (const auto& j : r.judgements) {
    summary << "**" << j.label << "**\n\n| group | slopes | wins / ties / losses | ratio (geometric mean) | best integrand: ratio [95 %] | worst integrand: ratio [95 %] | best baseline (most often) |\n|---|---|---|---|---|---|---|\n";
    for (const auto& g : batteryGroups(d))
      for (const auto& s : j.groups)
        if (s.group == g.name)
          summary << "| " << g.name << " | " << g.wedge << " | " << s.wins << " / " << s.ties << " / " << s.losses << " | "
                  << fmt(s.geometricMeanRatio) << " | `" << s.lowest.integrand << "`: " << ratioText(s.lowest.interval)
                  << " | `" << s.highest.integrand << "`: " << ratioText(s.highest.interval) << " | " << s.usualBestBaseline
                  << " |\n";
    summary << "\n";
  }
  md << "### Battery verdicts\n\n| group |";
  for (const auto& j : r.judgements) md << " " << j.label << ": wins / ties / losses | ratio (geometric mean) |";
  md << "\n|---|";
  for (std::size_t k = 0; k < r.judgements.size(); ++k) md << "---|---|";
  md << "\n";
  nlohmann::json judgementsJson = nlohmann::json::array();
  for (const auto& g : batteryGroups(d)) {
    md << "| " << g.name << " |";
    for (const auto& j : r.judgements) {
      const BatteryGroupSummary* s = nullptr;
      for (const auto& x : j.groups)
        if (x.group == g.name) s = &x;
      if (s) md << " " << s->wins << " / " << s->ties << " / " << s->losses << " | " << fmt(s->geometricMeanRatio) << " |";
      else md << " - | - |";
    }
    md << "\n";
  }
  md << "\n";
  for (const auto& j : r.judgements) {
    nlohmann::json verdicts = nlohmann::json::array(), groups = nlohmann::json::array();
    for (const auto& v : j.verdicts)
      verdicts.push_back({{"integrand", v.integrand}, {"group", v.group}, {"best_baseline", v.bestBaseline},
                          {"verdict", toString(v.verdict)}, {"ratio", v.ratio},
                          {"ratio_ci95", {v.interval.low, v.interval.high}}});
    for (const auto& s : j.groups)
      groups.push_back({{"group", s.group}, {"wins", s.wins}, {"ties", s.ties}, {"losses", s.losses},
                        {"geometric_mean_ratio", s.geometricMeanRatio}, {"usual_best_baseline", s.usualBestBaseline},
                        {"lowest", {{"integrand", s.lowest.integrand}, {"ratio", s.lowest.ratio},
                                    {"ratio_ci95", {s.lowest.interval.low, s.lowest.interval.high}}}},
                        {"highest", {{"integrand", s.highest.integrand}, {"ratio", s.highest.ratio},
                                     {"ratio_ci95", {s.highest.interval.low, s.highest.interval.high}}}}});
    judgementsJson.push_back({{"label", j.label}, {"verdicts", verdicts}, {"groups", groups}});
  }
  nlohmann::json offsets = nlohmann::json::array();
  for (std::size_t k = 0; k < alignments; ++k) {
    const auto [dx, dy] = batteryAlignmentOffset(k, alignments);
    offsets.push_back({dx, dy});
  }
  return {{"points", n}, {"trials", o.batteryTrials}, {"alignments", alignments}, {"alignment_offsets", offsets}, {"slope_min", smin}, {"slope_max", smax}, {"rows", rowsJson},
          {"judgements", judgementsJson}};
}

}  // namespace

std::string writeEvaluationReport(const PointSet& points, const EvaluationOptions& o) {
  const int d = int(points.dims());
  if (d != 2 && d != 4) throw InputError("evaluate: reports cover 2D and 4D point sets (these are " + std::to_string(d) + "D)");
  StagedDirectory out(o.dir);  // the report's files appear together, or none
  ProgressBar bar("evaluate", o.quiet);
  nlohmann::json report = {{"label", o.label}, {"sets", points.sets()}, {"points", points.points()}, {"dims", d}};
  // The page: its title, a verdict that fits on a screen (summary), then the evidence (md).
  std::ostringstream head, summary, md;
  head << "# Evaluation of " << o.label << "\n\n" << points.describe() << ".\n\n";
  if (!o.provenance.empty()) head << o.provenance << "\n\n";
  // Target and projections.
  std::unique_ptr<Target> target;
  RenderedTarget rendered;
  if (!o.target.empty()) {
    target = std::make_unique<Target>(loadTarget(o.target));
    rendered = renderTarget(*target, points.points(), 0);
  }
  std::vector<std::pair<std::string, std::vector<int>>> projections;
  if (d == 2) projections = {{"xy", {0, 1}}};
  else projections = {{"xy", {0, 1}}, {"uv", {2, 3}}, {"xu", {0, 2}}, {"yv", {1, 3}}};
  const int radius = target && rendered.planeRadius() > 0 ? rendered.planeRadius()
                            : std::max(32, int(std::ceil(2.0 * std::sqrt(double(points.points())))));
  SpectrumOptions so;
  so.nufft.eps = 1e-6;
  so.nufft.planning = FftPlanning::Estimate;
  // Spectra.
  md << "## Spectra\n\nExpected power spectra (mean periodogram over the sets) on -" << radius << ".." << radius
     << "; PNG: figures with frequency axes and a colour bar of 10 log10 P (white noise = 0 dB, DC marked); EXR: the exact values.\n\n";
  std::vector<std::pair<std::string, const PointSet*>> sources = {{o.label, &points}};
  for (const auto& [label, ps] : o.extraSpectra) sources.push_back({label, &ps});
  md << "| projection |";
  for (const auto& src : sources) md << " " << src.first << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < sources.size(); ++i) md << "---|";
  md << "\n";
  nlohmann::json spectraJson = nlohmann::json::array();
  std::vector<std::string> radialFigures;
  for (const auto& [label, axes] : projections) {
    md << "| " << label << " |";
    std::vector<std::pair<std::string, std::vector<Shell>>> profiles;
    for (std::size_t si = 0; si < sources.size(); ++si) {
      DenseSpectrum spec = computeDenseSpectrum(*sources[si].second, axes, radius, so);
      profiles.push_back({sources[si].first, radialProfile(spec)});
      const std::string stem = (si == 0 ? std::string("spectrum") : "spectrum-" + std::to_string(si)) + "-" + label;
      GrayImage img = spectrumImage(spec);
      writeExr(out.path(stem + ".exr"), img);
      SpectrumFigure fig;
      fig.xAxis = label.substr(0, 1);
      fig.yAxis = label.substr(1, 1);
      fig.title = sources[si].first + ": " + label;
      plotSpectrumFigure(out.path(stem + ".png"), img, fig);
      writeFileAtomically(out.path(stem + "-radial.csv"), radialCsv(profiles.back().second));
      md << " ![" << sources[si].first << " " << label << "](" << stem << ".png) |";
      spectraJson.push_back({{"source", sources[si].first}, {"projection", label}, {"exr", stem + ".exr"},
                             {"png", stem + ".png"}, {"radial", stem + "-radial.csv"}});
    }
    md << "\n";
    plotRadialProfiles(out.path("radial-" + label + ".png"), label, profiles);
    radialFigures.push_back("radial-" + label + ".png");
  }
  md << "\nRadial mean power and anisotropy per projection:\n\n";
  for (const std::string& f : radialFigures) md << "![" << f << "](" << f << ")\n";
  report["spectra"] = spectraJson;
  report["radial_figures"] = radialFigures;
  bar.update(0.2);
  // Matching metrics.
  if (target) {
    MatchReport m = matchPointSet(*target, points, so);
    auto failures = checkAgainst(m, target->tolerances);
    md << "\n## Target " << target->name << "\n\n" << target->description << "\n\n"
       << "| projection | l2 | zero-region mean | zero-region max | zones (mean power, white noise = 1) |\n|---|---|---|---|---|\n";
    nlohmann::json mj = nlohmann::json::array();
    for (const auto& p : m.projections) {
      std::string zones;
      nlohmann::json zj = nlohmann::json::array();
      for (const auto& z : p.zones) {
        zones += z.name + ": " + fmt(z.meanPower) + "; ";
        zj.push_back({{"name", z.name}, {"mean_power", z.meanPower}});
      }
      md << "| " << p.label << " | " << fmt(p.l2) << " | " << fmt(p.zeroMean) << " | " << fmt(p.zeroMax) << " | " << zones << " |\n";
      mj.push_back({{"projection", p.label}, {"l2", p.l2}, {"zero_mean", p.zeroMean}, {"zero_max", p.zeroMax}, {"zones", zj}});
    }
    md << "\nTotal: l2 " << fmt(m.l2) << ", zero-region mean " << fmt(m.zeroMean) << "; "
       << (failures.empty() ? "passes" : "fails") << " the target's tolerances (`anisamp check`).\n";
    report["target"] = {{"name", target->name}, {"l2", m.l2}, {"zero_mean", m.zeroMean}, {"projections", mj},
                        {"passes", failures.empty()}};
    summary << "Target " << target->name << ": " << (failures.empty() ? "**passes**" : "**fails**")
            << " its tolerances (l2 " << fmt(m.l2) << ", zero-region mean " << fmt(m.zeroMean)
            << "; [per projection](#target-" << target->name << ")).\n\n";
  }
  // Variance against the baselines.
  std::vector<std::string> specs, roles;
  if (o.integrands.empty()) {
    for (const auto& [spec, role] : defaultIntegrands(d, target ? &rendered : nullptr)) {
      specs.push_back(spec);
      roles.push_back(role);
    }
  } else {
    specs = o.integrands;
    roles.assign(specs.size(), "given by --integrands");
  }
  std::vector<std::unique_ptr<Integrand>> integrands;
  std::vector<const Integrand*> ptrs;
  for (const auto& s : specs) {
    integrands.push_back(makeIntegrand(s));
    ptrs.push_back(integrands.back().get());
  }
  // The report's time budget: planes to at most 1024 (2D) / 384 (4D), the generic 4D part to 10,
  // grown within those caps; cones need every component.
  SpectralVarianceOptions vo;
  vo.caps.axis = d <= 2 ? 0 : 16384;
  vo.caps.plane = d <= 2 ? 1024 : 256;
  vo.caps.generic = 10;
  vo.caps.slab = 0;  // slabs cost most here and move these values by ~0.01 % (xuyv), 0.3 % (Sobol)
  vo.timeBudget = 20;
  vo.everyComponent = true;
  vo.spectrum = so;
  const FrequencyRadii radii0 = initialFrequencyRadii(points.points(), d, vo);
  struct Row {
    std::string label;
    std::vector<SpectralVariance> exact, cones;
    std::vector<EmpiricalVariance> empirical;
  };
  std::vector<Row> rows;
  auto evaluateSets = [&](const std::string& label, const PointSet& sets) {
    Row row{label, {}, {}, {}};
    auto inputs = convergedSpectralInputs(sets, ptrs, vo);
    for (std::size_t i = 0; i < ptrs.size(); ++i) {
      row.exact.push_back(exactVariance(inputs[i]));
      row.cones.push_back(conesVariance(inputs[i], 16));
      // Trials over the very sets behind exact: the two columns then estimate the same number and
      // check each other; exact's std. error says how far other realizations would move it.
      row.empirical.push_back(empiricalVarianceOfSets(sets, *ptrs[i], o.trials, o.seed,
                                                      VarianceRandomization::CranleyPatterson));
    }
    rows.push_back(std::move(row));
  };
  evaluateSets(o.label, points);
  const auto baselines = baselinesFor(d);
  PointSet pmj02Sets;  // kept for the battery's PMJ02 tables
  for (std::size_t b = 0; b < baselines.size(); ++b) {
    auto sampler = makeSampler(baselines[b].name, ParamSet::parse(baselines[b].params, baselines[b].name));
    PointSet sets = generatePointSet(*sampler, points.points(), d, o.baselineSets, deriveSeed(o.seed, baselines[b].stream));
    evaluateSets(baselines[b].label, sets);
    if (baselines[b].pmj02) pmj02Sets = std::move(sets);
    bar.update(0.3 + (o.batteryTrials ? 0.4 : 0.7) * double(b + 1) / double(baselines.size()));
  }
  md << "\n## Variance at N = " << points.points() << "\n\n"
     << "Predicted by the exact identity (frequency set from " << describe(radii0, d) << ", grown while the remainder "
     << "bound exceeds 1% of the value; CP-rotated sets; " << o.label << ": its " << points.sets()
     << " sets, baselines: " << o.baselineSets << " realizations each) and by the anisotropic cone formula (16 cones), "
     << "and measured over " << o.trials << " CP-rotated trials of the same sets (95% interval), so that exact and empirical "
     << "check each other; exact's standard error, over the realizations, says how far other realizations would move it. The remainder column bounds what the "
     << "frequency set leaves out; where it is above 1% of the value (marked *) the empirical column is the one to trust.\n\n";
  nlohmann::json vj = nlohmann::json::array();
  struct VerdictRow {
    std::string integrand, baseline, role;
    Verdict verdict;
    VarianceRatio ratio;
  };
  std::vector<VerdictRow> verdicts;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    md << "### " << ptrs[i]->describe() << "\n\nSlopes: " << roles[i] << ".\n\n| sampler | exact (+- std. error) | remainder bound | cones (16) | empirical [95% CI] | N x empirical | exact / best baseline |\n|---|---|---|---|---|---|---|\n";
    double best = INFINITY;
    std::size_t bestEmpirical = 1;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      best = std::min(best, rows[r].exact[i].variance);
      if (rows[r].empirical[i].variance < rows[bestEmpirical].empirical[i].variance) bestEmpirical = r;
    }
    const double N = double(points.points());
    for (const auto& row : rows) {
      const auto& e = row.empirical[i];
      // One table (one set) has no spread over sets: its exact variance is that table's, not an
      // estimate with an error of 0.
      const std::string spread =
          row.exact[i].standardError > 0 ? " +- " + fmt(row.exact[i].standardError) : std::string(" (this table)");
      md << "| " << row.label << " | " << fmt(row.exact[i].variance) << spread << " | "
         << fmt(row.exact[i].truncationBound) << (row.exact[i].converged ? "" : " *") << " | "
         << fmt(row.cones[i].variance) << " | "
         << fmt(e.variance) << " [" << fmt(e.ciLow) << ", " << fmt(e.ciHigh) << "] | " << fmt(N * e.variance) << " | "
         << fmt(row.exact[i].variance / best) << " |\n";
      vj.push_back({{"sampler", row.label}, {"integrand", ptrs[i]->describe()}, {"exact", row.exact[i].variance},
                    {"exact_standard_error", row.exact[i].standardError},
                    {"exact_remainder_bound", row.exact[i].truncationBound}, {"exact_converged", row.exact[i].converged},
                    {"cones16", row.cones[i].variance},
                    {"empirical", e.variance}, {"ci95", {e.ciLow, e.ciHigh}}, {"n_times_empirical", N * e.variance}});
    }
    const Verdict verdict = compareByIntervals(rows[0].empirical[i], rows[bestEmpirical].empirical[i]);
    verdicts.push_back({ptrs[i]->describe(), rows[bestEmpirical].label, roles[i], verdict,
                        varianceRatio(rows[0].empirical[i], rows[bestEmpirical].empirical[i])});
    md << "\nVerdict against the best baseline by empirical variance (" << rows[bestEmpirical].label << "): **"
       << toString(verdict) << "** (" << toString(Verdict::Win) << " / " << toString(Verdict::Loss)
       << ": the 95 % intervals are disjoint, below / above; otherwise a tie).\n\n";
  }
  const std::string verdictHeader = "| integrand | slopes | best baseline | " + o.label +
                                    " | variance ratio [95 %] |\n|---|---|---|---|---|\n";
  md << "### Verdicts\n\n" << verdictHeader;
  summary << "Variance at N = " << points.points() << " on " << verdicts.size() << " integrands (" << o.trials
          << " CP-rotated trials; ratio = " << o.label << "'s empirical variance / the best baseline's, 95 % interval "
             "from the F distribution):\n\n" << verdictHeader;
  nlohmann::json verdictJson = nlohmann::json::array();
  for (const auto& v : verdicts) {
    const std::string line = "| " + v.integrand + " | " + v.role + " | " + v.baseline + " | " + toString(v.verdict) +
                             " | " + ratioText(v.ratio) + " |\n";
    md << line;
    summary << line;
    verdictJson.push_back({{"integrand", v.integrand}, {"slopes", v.role}, {"best_baseline", v.baseline},
                           {"verdict", toString(v.verdict)}, {"ratio", v.ratio.ratio},
                           {"ratio_ci95", {v.ratio.low, v.ratio.high}}});
  }
  md << "\n";
  summary << "\n";
  report["verdicts"] = verdictJson;
  if (o.batteryTrials) {
    double smin = 0.25, smax = 1.0;
    if (target && !wedgeSlopes(rendered, smin, smax)) smin = smax = 0.5;
    report["battery"] =
        writeBattery(points, pmj02Sets, o, smin, smax, md, summary, [&](double f) { bar.update(0.7 + 0.3 * f); });
  }
  bar.finish();
  report["variance"] = vj;
  report["variance_frequency_set"] = describe(radii0, d);
  writeFileAtomically(out.path("report.json"), report.dump(1) + "\n");
  writeFileAtomically(out.path("report.md"), head.str() + "## Verdict\n\n" + summary.str() +
                                                "The evidence follows: spectra, target metrics, variance per integrand" +
                                                (o.batteryTrials ? std::string(", the battery") : std::string()) + ".\n\n" +
                                                md.str());
  out.commit();
  return out.finalPath("report.md");
}

}  // namespace anisamp
