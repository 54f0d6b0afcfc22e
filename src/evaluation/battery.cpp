#include "evaluation/battery.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/params.h"
#include "core/rng.h"
#include "core/torus.h"
#include "samplers/footprint_warp.h"
#include "samplers/randomization.h"
#include "scenes/pixel_integrand.h"

namespace anisamp {

namespace {

constexpr double kNoWarp = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// A stable stream per entrant: adding or reordering entrants leaves the others' trials alone.
uint64_t labelStream(const std::string& label) {
  uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a
  for (unsigned char c : label) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

}  // namespace

BatteryAlignment batteryAlignmentOf(const std::string& spec) {
  const ComponentSpec c = parseComponentSpec(spec, "integrand");
  if (c.name == "pixel") return BatteryAlignment::Card;
  if (c.name == "embed" && c.params.getString("axes", "") == "uv") return BatteryAlignment::None;
  return BatteryAlignment::Torus;
}

std::pair<double, double> batteryAlignmentOffset(std::size_t k, std::size_t K) {
  if (K <= 1) return {0.0, 0.0};
  constexpr double kPlastic = 1.32471795724474602596;  // x^3 = x + 1
  constexpr double kSpan = 0.125;                       // an eighth of the pixel
  const double a1 = 1.0 / kPlastic, a2 = 1.0 / (kPlastic * kPlastic);
  auto frac = [](double x) { return x - std::floor(x); };
  return {kSpan * frac(0.5 + a1 * double(k)), kSpan * frac(0.5 + a2 * double(k))};
}

std::string alignedPixelSpec(const std::string& spec, double dx, double dy) {
  const ComponentSpec c = parseComponentSpec(spec, "integrand");
  if (c.name != "pixel") throw InputError("evaluation battery: " + spec + " is not a pixel: integrand (no card to translate)");
  for (const char* key : {"tex.dx", "tex.dy", "mask.dx", "mask.dy"})
    if (c.params.has(key))
      throw InputError("evaluation battery: " + spec + " sets " + key + ", which the battery's alignments own");
  std::string out = spec + ",tex.dx=" + num(dx) + ",tex.dy=" + num(dy);
  if (c.params.has("mask")) out += ",mask.dx=" + num(dx) + ",mask.dy=" + num(dy);
  return out;
}

const std::vector<BatteryGroup>& batteryGroups(int d) {
  static const std::vector<BatteryGroup> groups4 = {
      {"wedge-periodic", "lightfields (periodic, torus) at slopes inside the wedge: edges and a smooth texture",
       "inside"},
      {"wedge-pixel",
       "pixel box x square lens, no wrapping, slopes inside the wedge: checkerboard, disk edge, smooth blob, oblique step",
       "inside"},
      {"wedge-pixel-disk", "the same pixels through a disk aperture (concentric map)", "inside"},
      {"occluder", "a front card's edge over a textured back plane (a double wedge): periodic and pixel",
       "spans it (the wedge's ends)"},
      {"outside-wedge", "slopes below the wedge and far above it, periodic and pixel", "outside"},
      {"in-focus", "pixels at s = 0: the texture depends on x, y alone", "no defocus (s = 0)"},
      {"xy-only", "periodic integrands of x, y alone", "no lens dependence"},
      {"uv-only", "periodic integrands of u, v alone (a lens-only term)", "no pixel dependence"}};
  static const std::vector<BatteryGroup> groups2 = {
      {"edges", "periodic indicators: disk, oblique step, rotated box", "2D: no wedge"},
      {"smooth", "periodic smooth: isotropic and anisotropic Gaussians", "2D: no wedge"},
      {"pixel", "non-periodic pixel textures (no wrapping): checkerboard, disk edge, smooth blob", "2D: no wedge"}};
  if (d != 2 && d != 4) throw InputError("the evaluation battery covers 2D and 4D (not " + std::to_string(d) + "D)");
  return d == 2 ? groups2 : groups4;
}

std::vector<BatteryIntegrand> defocusBattery(int d, double smin, double smax) {
  batteryGroups(d);  // checks d
  registerSceneIntegrands();  // the battery's pixel: integrands
  if (d == 2)
    return {{"edges", "disk:r=0.3", kNoWarp},
            {"edges", "step:theta=30,c=0.4", kNoWarp},
            {"edges", "box:w=0.3,h=0.2,angle=20", kNoWarp},
            {"smooth", "gauss:sigma=0.1", kNoWarp},
            {"smooth", "gauss:sx=0.05,sy=0.2,angle=30", kNoWarp},
            {"pixel", "pixel:d=2,tex=checker,tex.scale=5", kNoWarp},
            {"pixel", "pixel:d=2,tex=disk,tex.r=0.3", kNoWarp},
            {"pixel", "pixel:d=2,tex=gauss,tex.sigma=0.15", kNoWarp}};
  if (!(smin >= 0 && smax >= smin)) throw InputError("evaluation battery: the wedge's slopes must satisfy 0 <= smin <= smax");
  const double mid = 0.5 * (smin + smax), above = smax + 1.5, below = 0.25 * smin;
  auto lightfield = [](const std::string& tex, double s) { return "lightfield:d=4," + tex + ",s=" + num(s); };
  auto pixel = [](double s, const std::string& rest) { return "pixel:s=" + num(s) + "," + rest; };
  const std::string checker = "tex=checker,tex.scale=5", edge = "tex=disk,tex.r=0.3", blob = "tex=gauss,tex.sigma=0.15";
  std::vector<BatteryIntegrand> b = {
      {"wedge-periodic", lightfield("tex=disk,tex.r=0.3", mid), kNoWarp},
      {"wedge-periodic", lightfield("tex=disk,tex.r=0.3", smin), kNoWarp},
      {"wedge-periodic", lightfield("tex=disk,tex.r=0.3", smax), kNoWarp},
      {"wedge-periodic", lightfield("tex=step,tex.theta=30,tex.c=0.4", mid), kNoWarp},
      {"wedge-periodic", lightfield("tex=gauss,tex.sigma=0.1", mid), kNoWarp},
      {"wedge-pixel", pixel(mid, checker), mid},
      {"wedge-pixel", pixel(mid, edge), mid},
      {"wedge-pixel", pixel(mid, blob), mid},
      {"wedge-pixel", pixel(smin, "tex=step,tex.angle=30,tex.offset=0.6"), smin},
      {"wedge-pixel", pixel(smax, checker), smax},
      {"wedge-pixel-disk", pixel(mid, "lens=disk," + checker), mid},
      {"wedge-pixel-disk", pixel(mid, "lens=disk," + edge), mid},
      {"wedge-pixel-disk", pixel(mid, "lens=disk," + blob), mid},
      {"wedge-pixel-disk", pixel(smax, "lens=disk," + checker), smax},
      {"occluder", "occluder:d=4,mask=disk,mask.r=0.25,s1=" + num(smax) + ",s2=" + num(smin) + ",bg=step,bg.c=0.45",
       kNoWarp},
      {"occluder", pixel(smin, checker + ",mask=step,mask.angle=20,mask.offset=0.5,s1=" + num(smax)), smin},
      {"occluder", pixel(smin, "lens=disk," + blob + ",mask=disk,mask.r=0.3,s1=" + num(smax)), smin},
      {"outside-wedge", lightfield("tex=disk,tex.r=0.3", above), kNoWarp},
      {"outside-wedge", lightfield("tex=disk,tex.r=0.3", below), kNoWarp},
      {"outside-wedge", pixel(above, checker), above},
      {"outside-wedge", pixel(below, blob), below},
      {"in-focus", pixel(0, checker), kNoWarp},
      {"in-focus", pixel(0, edge), kNoWarp},
      {"in-focus", pixel(0, blob), kNoWarp},
      {"xy-only", "embed:axes=xy,g=gauss,g.sigma=0.1", kNoWarp},
      {"xy-only", "embed:axes=xy,g=disk,g.r=0.3", kNoWarp},
      {"uv-only", "embed:axes=uv,g=gauss,g.sigma=0.1", kNoWarp},
      {"uv-only", "embed:axes=uv,g=disk,g.r=0.3", kNoWarp}};
  // A slope of 0 is the identity warp: the warped row would repeat the unwarped one.
  for (auto& e : b)
    if (e.warpSlope == 0) e.warpSlope = kNoWarp;
  return b;
}

PointSet pmj02Tables(std::size_t n, int d, std::size_t sets, uint64_t seed) {
  auto pmj = makeSamplerFromSpec(d == 2 ? "pmj02" : "padded:pairs=pmj02");
  return generatePointSet(*pmj, n, d, std::max<std::size_t>(sets, 1), seed);
}

BatteryEntrant samplerEntrant(const std::string& label, const std::string& spec, std::size_t n, int d) {
  BatteryEntrant e;
  e.label = label;
  e.sampler = makeSamplerFromSpec(spec);
  e.sampler->validate(n, d);
  e.rotate = !e.sampler->randomizedDigitally();
  return e;
}

std::vector<BatteryEntrant> rendererBaselines(std::size_t n, int d, const PointSet& pmj02) {
  std::vector<BatteryEntrant> out;
  auto fresh = [&](const std::string& label, const std::string& spec) { out.push_back(samplerEntrant(label, spec, n, d)); };
  fresh("random", "random");
  if (d == 2) {
    fresh("mj", "mj");
  } else {
    fresh("padded (mj pairs)", "padded:pairs=mj");
    fresh("xuyv (mj)", "xuyv:xu=mj,yv=mj");
  }
  // PMJ02 costs about 1 s per 2D set of 49152 points: renderers ship a few precomputed tables and
  // rotate them per pixel (pbrt-v4's PMJ02BN sampler), and so does the battery.
  BatteryEntrant p;
  p.label = d == 2 ? "pmj02 (tables)" : "padded (pmj02 tables)";
  p.sets = &pmj02;
  p.shipped = true;
  out.push_back(p);
  fresh("sobol (owen)", "sobol:randomize=owen");
  out.back().shipped = true;
  return out;
}

BatteryResult runBattery(const std::vector<BatteryIntegrand>& integrands, const std::vector<BatteryEntrant>& entrants,
                         std::size_t n, int d, const BatteryOptions& o) {
  if (o.trials < 2) throw InputError("battery-trials: the evaluation battery needs at least 2 trials", "battery-trials");
  registerSceneIntegrands();
  BatteryResult result;
  result.points = n;
  result.integrands = integrands;
  const std::size_t K = std::max<std::size_t>(o.alignments, 1);
  if (K > 1 && o.trials < 2 * K)
    throw InputError("battery-trials: " + std::to_string(o.trials) + " trials cannot cover " + std::to_string(K) +
                         " alignments (each needs at least 2 trials)",
                     "battery-trials");
  // Per integrand: one integrand per alignment for a card (its translated spec), else one.
  std::vector<std::vector<std::unique_ptr<Integrand>>> fs(integrands.size());
  std::vector<BatteryAlignment> alignment;
  for (std::size_t i = 0; i < integrands.size(); ++i) {
    const BatteryIntegrand& b = integrands[i];
    fs[i].push_back(makeIntegrand(b.spec));
    if (fs[i].back()->dims() != d)
      throw InputError("evaluation battery: " + b.spec + " is " + std::to_string(fs[i].back()->dims()) +
                       "D, the points are " + std::to_string(d) + "D");
    result.descriptions.push_back(fs[i].back()->describe());
    alignment.push_back(K > 1 ? batteryAlignmentOf(b.spec) : BatteryAlignment::None);
    if (alignment.back() == BatteryAlignment::Card) {
      fs[i].clear();
      for (std::size_t k = 0; k < K; ++k) {
        const auto [dx, dy] = batteryAlignmentOffset(k, K);
        fs[i].push_back(makeIntegrand(alignedPixelSpec(b.spec, dx, dy)));
      }
    }
  }
  const bool anyTorus = std::find(alignment.begin(), alignment.end(), BatteryAlignment::Torus) != alignment.end();
  for (const auto& e : entrants)
    if (e.sets && (e.sets->points() != n || int(e.sets->dims()) != d))
      throw InputError("evaluation battery: " + e.label + " holds " + std::to_string(e.sets->points()) + " points in " +
                       std::to_string(e.sets->dims()) + "D, the battery runs " + std::to_string(n) + " in " +
                       std::to_string(d) + "D");
  const std::size_t F = fs.size(), T = o.trials;
  // The distinct warp slopes, and each integrand's index among them (-1: no warp).
  std::vector<double> slopes;
  std::vector<int> slopeIndex(F, -1);
  for (std::size_t i = 0; i < F; ++i) {
    const double w = integrands[i].warpSlope;
    if (std::isnan(w)) continue;
    auto it = std::find(slopes.begin(), slopes.end(), w);
    slopeIndex[i] = int(it - slopes.begin());
    if (it == slopes.end()) slopes.push_back(w);
  }
  for (std::size_t ei = 0; ei < entrants.size(); ++ei) {
    const BatteryEntrant& e = entrants[ei];
    const uint64_t seed = deriveSeed(o.seed, labelStream(e.stream.empty() ? e.label : e.stream));
    std::vector<double> estimates(F * T, 0.0);
    std::exception_ptr failure;
#pragma omp parallel
    {
      std::vector<double> pts(n * d), shifted(anyTorus ? n * d : 0);
      // One warped copy per distinct slope, made once per trial (several integrands share a slope).
      std::vector<std::vector<double>> warped(e.footprintWarp ? slopes.size() : 0, std::vector<double>(n * d));
#pragma omp for schedule(dynamic, 1)
      for (std::size_t t = 0; t < T; ++t) {
        try {
          const uint64_t s = deriveSeed(seed, t);
          const std::size_t k = t % K;  // the trial's alignment
          if (e.sets) {
            const double* src = e.sets->set((t / K) % e.sets->sets());
            std::copy(src, src + n * d, pts.begin());
            cranleyPattersonShift(pts.data(), n, d, s);
          } else {
            e.sampler->generate(n, d, s, pts.data());
            if (e.rotate) cranleyPattersonShift(pts.data(), n, d, deriveSeed(s, 0x5eed));
          }
          for (std::size_t k = 0; k < warped.size(); ++k) {
            std::copy(pts.begin(), pts.end(), warped[k].begin());
            applyFootprintWarp(warped[k].data(), n, d, slopes[k], slopes[k]);
          }
          if (anyTorus) {
            // The torus alignment: the same periodic integrand seen translated by (dx, dy).
            const auto [dx, dy] = batteryAlignmentOffset(k, K);
            std::copy(pts.begin(), pts.end(), shifted.begin());
            for (std::size_t p = 0; p < n; ++p) {
              shifted[p * d] = wrap01(shifted[p * d] + dx);
              shifted[p * d + 1] = wrap01(shifted[p * d + 1] + dy);
            }
          }
          for (std::size_t i = 0; i < F; ++i) {
            const Integrand& f = *fs[i][fs[i].size() == 1 ? 0 : k];
            if (!e.footprintWarp)
              estimates[i * T + t] =
                  monteCarloEstimate(f, (alignment[i] == BatteryAlignment::Torus ? shifted : pts).data(), n, d);
            else if (slopeIndex[i] >= 0)
              estimates[i * T + t] = monteCarloEstimate(f, warped[slopeIndex[i]].data(), n, d);
          }
        } catch (...) {
#pragma omp critical
          if (!failure) failure = std::current_exception();
        }
      }
    }
    if (failure) std::rethrow_exception(failure);
    BatteryRow row{e.label, e.baseline, e.footprintWarp, {}};
    for (std::size_t i = 0; i < F; ++i) {
      if (e.footprintWarp && std::isnan(integrands[i].warpSlope)) {
        row.empirical.push_back(EmpiricalVariance{});  // trials = 0: not applicable
        continue;
      }
      row.empirical.push_back(summarizeEstimates(std::vector<double>(estimates.begin() + i * T, estimates.begin() + (i + 1) * T),
                                                 alignment[i] == BatteryAlignment::None ? 1 : K));
    }
    result.rows.push_back(std::move(row));
    if (o.progress) o.progress(double(ei + 1) / double(entrants.size()));
  }
  // Verdicts: each judged row against the best baseline of its kind, per integrand and group.
  for (const auto& judged : result.rows) {
    if (judged.baseline) continue;
    BatteryResult::Judgement j;
    j.label = judged.label;
    for (std::size_t i = 0; i < F; ++i) {
      if (judged.empirical[i].trials == 0) continue;
      const BatteryRow* best = nullptr;
      for (const auto& r : result.rows)
        if (r.baseline && r.footprintWarp == judged.footprintWarp && r.empirical[i].trials > 0 &&
            (!best || r.empirical[i].variance < best->empirical[i].variance))
          best = &r;
      if (!best) continue;
      // Both exact (zero variance: a net integrating an aligned texture exactly) is a tie at 1.
      const VarianceRatio interval = varianceRatio(judged.empirical[i], best->empirical[i]);
      j.verdicts.push_back({result.descriptions[i], integrands[i].group, best->label,
                            compareByIntervals(judged.empirical[i], best->empirical[i]), interval.ratio, interval});
    }
    for (const auto& g : batteryGroups(d)) {
      BatteryGroupSummary s;
      s.group = g.name;
      double logSum = 0;
      int count = 0;
      bool zero = false, infinite = false;
      std::vector<std::pair<std::string, int>> bestCounts;  // in row order of first appearance
      for (const auto& v : j.verdicts)
        if (v.group == g.name) {
          (v.verdict == Verdict::Win ? s.wins : v.verdict == Verdict::Loss ? s.losses : s.ties)++;
          if (count == 0 || v.ratio < s.lowest.ratio) s.lowest = v;
          if (count == 0 || v.ratio > s.highest.ratio) s.highest = v;
          auto it = std::find_if(bestCounts.begin(), bestCounts.end(), [&](const auto& b) { return b.first == v.bestBaseline; });
          if (it == bestCounts.end()) bestCounts.push_back({v.bestBaseline, 1});
          else ++it->second;
          if (v.ratio == 0) zero = true;
          else if (std::isinf(v.ratio)) infinite = true;
          else logSum += std::log(v.ratio);
          ++count;
        }
      if (count == 0) continue;
      s.usualBestBaseline = std::max_element(bestCounts.begin(), bestCounts.end(), [](const auto& a, const auto& b) {
                              return a.second < b.second;
                            })->first;
      // A zero variance against a non-zero one is an infinite ratio either way: the mean is then
      // 0 or infinity, and NaN when both occur.
      s.geometricMeanRatio = zero && infinite ? std::numeric_limits<double>::quiet_NaN()
                             : zero           ? 0.0
                             : infinite       ? std::numeric_limits<double>::infinity()
                                              : std::exp(logSum / count);
      j.groups.push_back(s);
    }
    result.judgements.push_back(std::move(j));
  }
  return result;
}

}  // namespace anisamp
