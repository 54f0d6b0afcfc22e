// anisamp gains SAMPLER... -n N [-d D] [--pair-sum] [--max-level-sum S]
//               [--factor AXES=INTEGRAND... | --integrand PIXEL_SPEC] [--levels L] [--strip W] [--energies-cache DIR]
//               [--variance-only] [--breakdown] [--json] [-o FILE]
// Owen's gain coefficients of base-2 constructions (unrandomized: the command generates each with
// randomize=none), per projection and total level: where a net's stratification makes the
// Owen-scrambled variance vanish and how large the gains are above it; with --factor, the exact
// Owen-scrambled variance of the product of the factors (variance/owen_variance.h), and with
// --breakdown where it sits (per projection and level sum: what a design has to lower). Several
// samplers share one computation of the factors' energies (the costly part), so comparing
// generator matrices costs little more than one of them.
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "cli/sampler_flags.h"
#include "core/error.h"
#include "evaluation/exact_panel.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "samplers/sampler.h"
#include "spectra/spectrum.h"
#include "variance/owen_variance.h"

namespace anisamp {

namespace {

// One sampler's unrandomized set and its shared-digit histogram.
struct GainedSet {
  std::string spec;
  PointSet points;
  SharedDigitHistogram histogram;
};

GainedSet gainedSet(const CLI::App& cmd, SamplerFlags flags, const std::string& spec, bool pairs) {
  flags.name = spec;
  ParamSet params = samplerParams(cmd, flags);
  const std::string name = samplerName(flags);
  bool randomizable = false;
  for (const SamplerEntry& e : samplerRegistry())
    if (e.name == name)
      for (const ParamDecl& k : e.keys) randomizable = randomizable || k.key == "randomize";
  const auto given = params.entries().find("randomize");
  if (given != params.entries().end() && given->second != "none")
    throw OptionError("gains: the gains are the unrandomized set's (the formula is their Owen scrambling); "
                      "drop randomize=" + given->second + " from " + spec);
  if (randomizable) params.set("randomize", "none");
  else if (!pairs)
    throw OptionError("gains: " + name + " has no randomization to leave out, so it is not a digital net; "
                      "--pair-sum gives the gains of its set as generated");
  auto sampler = makeSampler(name, params);
  const int d = flags.dims ? flags.dims : sampler->defaultDimension();
  GainedSet g{spec, generatePointSet(*sampler, flags.n, d, 1, flags.seed), {}};
  g.histogram = pairs ? SharedDigitHistogram::ofPairs(g.points) : SharedDigitHistogram::ofDigitalNet(g.points);
  return g;
}

void writeGainTables(std::ostringstream& text, const GainedSet& g, const std::vector<GainProfile>& profiles,
                     int maxSum) {
  const int d = g.histogram.dims();
  text << "Owen gain coefficients of " << g.spec << " (unrandomized), N = " << g.points.points() << ", d = " << d
       << ". Gamma_k over the levels k on exactly each projection's axes with k_1+...+k_d = s: 1 for "
          "independent points, 0 where the projection's stratification cancels the Owen-scrambled variance.\n";
  for (const bool mean : {true, false}) {
    text << "\n" << (mean ? "Mean over those k (the variance factor for energy spread evenly over them):"
                            : "Largest over those k:")
         << "\n\n| projection | zero through s |";
    for (int s = 1; s <= maxSum; ++s) text << " s = " << s << " |";
    text << "\n|---|---|";
    for (int s = 1; s <= maxSum; ++s) text << "---|";
    text << "\n";
    for (const GainProfile& p : profiles) {
      text << "| " << projectionLabel(p.axes, d) << " | " << p.zeroThrough << " |";
      for (int s = 1; s <= maxSum; ++s) {
        if (s < int(p.axes.size())) text << " - |";
        else text << " " << std::setprecision(3) << (mean ? p.meanGain[s] : p.maxGain[s]) << " |";
      }
      text << "\n";
    }
  }
  text << "\n";
}

nlohmann::json partsJson(const OwenVarianceParts& parts) {
  nlohmann::json projections = nlohmann::json::array();
  for (unsigned mask = 1; mask < parts.part.size(); ++mask)
    projections.push_back({{"axes", projectionLabel(projectionAxes(mask, parts.dims), parts.dims)},
                           {"variance", parts.ofProjection(mask)}, {"by_level_sum", parts.part[mask]}});
  return {{"projections", projections}, {"above_levels", parts.aboveLevels}};
}

// N Var per projection and per level sum, each sampler's share of its own variance beside it;
// rows where every sampler has none are left out.
void writeBreakdown(std::ostringstream& text, const std::vector<GainedSet>& sets,
                    const std::vector<OwenVarianceParts>& parts) {
  const double n = double(sets[0].points.points());
  std::vector<double> totals;
  for (const OwenVarianceParts& p : parts) totals.push_back(p.total());
  const auto header = [&](const std::string& first) {
    text << "\n| " << first << " |";
    for (const GainedSet& g : sets) text << " " << g.spec << ": N Var (share) |";
    text << "\n|---|";
    for (std::size_t i = 0; i < sets.size(); ++i) text << "---|";
    text << "\n";
  };
  const auto row = [&](const std::string& label, const std::function<double(const OwenVarianceParts&)>& value) {
    bool any = false;
    for (const OwenVarianceParts& p : parts) any = any || value(p) > 0;
    if (!any) return;
    text << "| " << label << " |";
    for (std::size_t i = 0; i < parts.size(); ++i)
      text << " " << std::setprecision(4) << value(parts[i]) * n << " (" << std::setprecision(3)
           << 100 * value(parts[i]) / totals[i] << " %) |";
    text << "\n";
  };
  text << "\nWhere the variance is, by projection (the axes where k_j > 0):\n";
  header("projection");
  for (unsigned mask = 1; mask < parts[0].part.size(); ++mask)
    row(projectionLabel(projectionAxes(mask, parts[0].dims), parts[0].dims),
        [mask](const OwenVarianceParts& p) { return p.ofProjection(mask); });
  row("above the levels", [](const OwenVarianceParts& p) { return p.aboveLevels; });
  text << "\nBy level sum k_1+...+k_d, over all projections:\n";
  header("level sum");
  for (std::size_t s = 1; s < parts[0].part[0].size(); ++s)
    row(std::to_string(s), [s](const OwenVarianceParts& p) {
      double sum = 0;
      for (const auto& byLevel : p.part) sum += byLevel[s];
      return sum;
    });
}

}  // namespace

void addGainsCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> samplers;
    SamplerFlags sampler;
    bool pairs = false, json = false, varianceOnly = false, breakdown = false;
    int maxLevelSum = 0, levels = 0, strip = -1;
    std::string energiesCache;
    std::vector<std::string> factors;
    std::string integrand, out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "gains", "Owen's gain coefficients of base-2 nets per projection and level (exact Owen-scrambled variance)");
  cmd->add_option("samplers", a->samplers,
                  "base-2 digital constructions, e.g. sobol dofnet dofnet:matrices=5 (generated unrandomized); "
                  "several share the factors' energies")
      ->required();
  addSamplerFlags(*cmd, a->sampler, /*withRandomize=*/false);
  cmd->add_flag("--pair-sum", a->pairs, "the O(N^2) pair sum, for sets that are not digital nets (default: the net's XOR shortcut)");
  cmd->add_option("--max-level-sum", a->maxLevelSum, "largest total level k_1+...+k_d shown (default log2 N + 2)")
      ->check(CLI::Range(1, SharedDigitHistogram::kAllDigits));
  cmd->add_option("--factor", a->factors,
                  "AXES=INTEGRAND: a factor of a product integrand, a 1D or 2D integrand read on AXES (x, xu, ...); "
                  "factors covering every axis once give the exact Owen-scrambled variance (repeatable)");
  cmd->add_option("--integrand", a->integrand,
                  "a battery-style pixel: spec that is a product (lens=square, tex=checker or gauss; an occluder only with "
                  "mask=step at angle 0/90/180/270 and front at the texture's rest level): its exact "
                  "Owen-scrambled variance, from its XU and YV factors");
  cmd->add_option("--levels", a->levels,
                  "Haar levels per axis of the factors' energies (default: one past the sets' deepest shared digit); "
                  "past 13, a 2D factor's are its 13-level square and deep strips to L (--strip)")
      ->check(CLI::Range(1, 26));
  cmd->add_option("--strip", a->strip,
                  "past 13 levels: the deep strips' width in levels (default L - 11: exact for projections up to "
                  "(2,m,2)-nets; the variance refuses a set whose pairs reach past it)")
      ->check(CLI::Range(0, 13));
  cmd->add_option("--energies-cache", a->energiesCache,
                  "keep the factors' energies in DIR and reuse them (a 13-level 2D factor takes tens of seconds)");
  cmd->add_flag("--variance-only", a->varianceOnly, "with --factor: print the variances, not the gain tables");
  cmd->add_flag("--breakdown", a->breakdown,
                "with --factor or --integrand: the variance split by projection (the axes where k_j > 0) and by "
                "level sum k_1+...+k_d, per sampler");
  cmd->add_flag("--json", a->json,
                "write JSON instead of Markdown: one object per sampler (an array when several are given)");
  cmd->add_option("-o,--output", a->out, "write to FILE (atomically) instead of standard output");
  cmd->callback([cmd, a] {
    if (cmd->count("-n") == 0) throw OptionError("gains: -n (number of points) is required");
    if (a->sampler.sets != 1) throw OptionError("gains: -m: the gains are those of one set, the unrandomized one");
    if (a->varianceOnly && a->factors.empty() && a->integrand.empty())
      throw OptionError("gains: --variance-only needs --factor or --integrand");
    if (a->breakdown && a->factors.empty() && a->integrand.empty())
      throw OptionError("gains: --breakdown needs --factor or --integrand");
    if (!a->factors.empty() && !a->integrand.empty())
      throw OptionError("gains: give --factor or --integrand, not both");
    std::vector<GainedSet> sets;
    for (const std::string& spec : a->samplers) sets.push_back(gainedSet(*cmd, a->sampler, spec, a->pairs));
    const int d = sets[0].histogram.dims();
    for (const GainedSet& g : sets)
      if (g.histogram.dims() != d || g.points.points() != sets[0].points.points())
        throw OptionError("gains: " + g.spec + " makes " + g.points.describe() + ", " + sets[0].spec + " " +
                          sets[0].points.describe() + ": compare sets of one size and dimension (-d)");
    int m = 0;
    while ((std::size_t(1) << m) < sets[0].points.points()) ++m;
    const int maxSum = a->maxLevelSum ? a->maxLevelSum : std::min(m + 2, SharedDigitHistogram::kAllDigits);

    // The product integrand's factors, their energies computed once for every set.
    const bool withVariance = !a->factors.empty() || !a->integrand.empty();
    int levels = a->levels;
    std::vector<std::string> factorLabels;
    ProductEnergies energies;  // with a pixel's scale folded in
    double varianceOfF = 0;
    if (withVariance) {
      int deepest = 0;
      for (const GainedSet& g : sets)
        for (int j = 0; j < d; ++j) deepest = std::max(deepest, g.histogram.deepestSharedDigits(j));
      if (deepest >= SharedDigitHistogram::kAllDigits)
        throw InputError("gains: two points repeat a coordinate in all 32 digits; the variance needs distinct coordinates");
      if (levels == 0) levels = deepest + 1;
      if (a->strip >= 0 && levels <= kPlaneSquareLevels)
        throw OptionError("gains: --strip is for energies past " + std::to_string(kPlaneSquareLevels) + " levels (--levels)");
      const std::vector<std::string> specs = a->integrand.empty() ? a->factors : std::vector<std::string>{a->integrand};
      factorLabels = productIntegrandLabels(specs, d);  // bad specs fail before minutes of energies
      // A 2D factor at 13 levels is 67 million cells: tens of seconds per factor. Past 13, the
      // square and deep strips (exact_panel.h deepLevelsForNet, or --strip).
      ProgressBar progress("gains: factor energies", /*quiet=*/false);
      const auto report = [&](double f, const std::string& spec) { progress.update(f, spec); };
      energies = a->strip >= 0 ? cachedProductEnergies(specs, d, kPlaneSquareLevels, a->energiesCache, DeepLevels{levels, a->strip}, report)
                               : netProductEnergies(specs, d, levels, a->energiesCache, report);
      progress.finish();
      varianceOfF = energies.varianceOfF();
    }

    std::ostringstream text;
    nlohmann::json results = nlohmann::json::array();
    std::vector<double> variances;
    std::vector<OwenVarianceParts> parts;
    for (const GainedSet& g : sets) {
      // The gain tables only where they are written (--variance-only prints none).
      const std::vector<GainProfile> profiles =
          a->json || !a->varianceOnly ? gainProfiles(g.histogram, maxSum) : std::vector<GainProfile>();
      const double variance = withVariance ? owenScrambledVariance(g.histogram, energies) : 0;
      variances.push_back(variance);
      if (a->breakdown) parts.push_back(owenScrambledVarianceParts(g.histogram, energies));
      const double n = double(g.points.points());
      if (a->json) {
        nlohmann::json j = {{"sampler", g.spec}, {"points", g.points.points()}, {"dims", d},
                            {"method", a->pairs ? "pairs" : "digital net"}, {"max_level_sum", maxSum}};
        for (const GainProfile& p : profiles)
          j["projections"].push_back({{"axes", projectionLabel(p.axes, d)}, {"zero_through", p.zeroThrough},
                                      {"max_gain", p.maxGain}, {"mean_gain", p.meanGain}});
        if (withVariance)
          j["owen_scrambled_variance"] = {{"factors", factorLabels}, {"levels", levels}, {"variance", variance},
                                          {"n_variance", variance * n}, {"variance_of_f", varianceOfF},
                                          {"against_independent_points", variance * n / varianceOfF}};
        if (a->breakdown) j["owen_scrambled_variance"]["parts"] = partsJson(parts.back());
        results.push_back(j);
      } else if (!a->varianceOnly) {
        writeGainTables(text, g, profiles, maxSum);
      }
    }
    if (a->json) {
      text << (results.size() == 1 ? results[0] : results).dump(1) << "\n";
    } else if (withVariance) {
      const double n = double(sets[0].points.points());
      text << "Owen-scrambled variance, N = " << sets[0].points.points() << ", of the product of";
      for (const std::string& f : factorLabels) text << " [" << f << "]";
      text << " (energies to " << levels << " levels per axis; Var f = " << std::setprecision(6) << varianceOfF
           << "):\n\n| sampler | Var | N Var | against independent points | against " << sets[0].spec
           << " |\n|---|---|---|---|---|\n";
      for (std::size_t i = 0; i < sets.size(); ++i)
        text << "| " << sets[i].spec << " | " << variances[i] << " | " << variances[i] * n << " | "
             << variances[i] * n / varianceOfF << " | " << variances[i] / variances[0] << " |\n";
      if (a->breakdown) writeBreakdown(text, sets, parts);
    }
    if (a->out.empty()) std::cout << text.str();
    else writeFileAtomically(a->out, text.str());
  });
}

}  // namespace anisamp
