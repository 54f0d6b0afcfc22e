#include "cli/variance_run.h"

#include "cli/commands.h"
#include "core/rng.h"

#include <sstream>

#include "core/error.h"
#include "io/point_io.h"

namespace anisamp {

void addVarianceRequestFlags(CLI::App& cmd, VarianceRequest& r) {
  cmd.add_option("--integrand", r.integrand, "integrand spec NAME:KEY=V,... or a .json file");
  cmd.add_option("--method", r.methods,
                 "exact, cones, pairs, empirical or all (comma list allowed; all includes pairs "
                 "where the integrand has a closed-form autocovariance; pairs alone also takes the "
                 "others, through a grid table of the autocovariance)")
      ->capture_default_str();
  cmd.add_option("--cones", r.cones, "cones K of the anisotropic formula (4D: K^3 cones)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd.add_option("--shell-width", r.shellWidth, "radial shell width of the cones")->capture_default_str();
  cmd.add_option("--kmax", r.radius,
                 "one frequency radius K (the box -K..K) for exact/cones; 0: automatic frequency "
                 "set grown until the remainder bound is below 1% of the value")
      ->check(CLI::Range(0, 1 << 21))
      ->capture_default_str();
  cmd.add_option("--kmax-axis", r.caps.axis, "cap on the axis lines' radius (0: 2^21)")->capture_default_str();
  cmd.add_option("--kmax-plane", r.caps.plane, "cap on the coordinate planes' radius (0: 1024 in 2D, 512 beyond)")
      ->capture_default_str();
  cmd.add_option("--kmax-rest", r.caps.generic,
                 "cap on the radius of frequencies with 3+ non-zero entries (0: 64 in 3D, 20 in 4D, 8 in 5D)")
      ->capture_default_str();
  cmd.add_option("--remainder", r.remainder, "grow the frequency set until the remainder bound is below this fraction")
      ->check(finiteIn(1e-12, 1e6))
      ->capture_default_str();
  cmd.add_option("--time-budget", r.timeBudget, "seconds the frequency set may take to grow")
      ->check(finiteIn(0, 1e7))
      ->capture_default_str();
  cmd.add_option("--pairs-grid", r.pairsGrid,
                 "lags per axis of the autocovariance table for pairs on integrands without a closed form "
                 "(0: 2048 in 2D, 48 in 4D)")
      ->capture_default_str();
  cmd.add_option("--trials", r.trials, "empirical trials T")
      ->check(CLI::Range(std::size_t(2), std::size_t(1) << 26))
      ->capture_default_str();
  cmd.add_option("--randomize", r.randomize,
                 "cp (shift after any warp), base-cp (shift the base before the shear), xor or "
                 "owen (digital, given to the sampler: before any warp), none")
      ->capture_default_str();
  cmd.add_option("--spectrum-method", r.spectrumMethod, "how E[P_S] is computed: auto, direct, nufft")
      ->capture_default_str();
  cmd.add_option("--eps", r.eps, "nufft tolerance for E[P_S]")->capture_default_str();
}

namespace {

struct Methods {
  bool exact = false, cones = false, empirical = false, pairs = false, pairsIfAvailable = false;
};

Methods parseMethods(const std::string& text) {
  Methods m;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "all") m.exact = m.cones = m.empirical = m.pairsIfAvailable = true;
    else if (item == "exact") m.exact = true;
    else if (item == "pairs") m.pairs = true;
    else if (item == "cones") m.cones = true;
    else if (item == "empirical") m.empirical = true;
    else throw OptionError("--method: '" + item + "' is not one of exact, cones, pairs, empirical, all");
  }
  return m;
}

SpectrumOptions spectrumOptions(const VarianceRequest& r, ProgressBar& bar, double from, double to) {
  SpectrumOptions o;
  o.method = parseSpectrumMethod(r.spectrumMethod);
  o.nufft.eps = r.eps;
  o.nufft.planning = FftPlanning::Estimate;
  o.progress = [&bar, from, to](double f) { bar.update(from + (to - from) * f); };
  return o;
}

void spectral(VarianceReport& rep, const Methods& m, const PointSet& sets, const Integrand& f,
              const VarianceRequest& r, ProgressBar& bar) {
  if (m.pairs || (m.pairsIfAvailable && f.hasAutocovariance())) {
    PairVarianceOptions po;
    po.grid.grid = r.pairsGrid;
    rep.pairs = pairVariance(sets, f, po);
    rep.hasPairs = true;
  } else if (m.pairsIfAvailable) {
    rep.pairsSkipped = "no closed-form autocovariance for " + f.describe() +
                       " (--method pairs uses a grid table of it)";
  }
  if (!m.exact && !m.cones) return;
  SpectralVarianceOptions so;
  so.radius = r.radius;
  so.caps = r.caps;
  so.relativeRemainder = r.remainder;
  so.timeBudget = r.timeBudget;
  so.everyComponent = m.cones;
  so.spectrum = spectrumOptions(r, bar, 0.0, m.empirical ? 0.5 : 1.0);
  SpectralInputs in = convergedSpectralInputs(sets, f, so);
  rep.spectrumMethod = in.method;
  if (m.exact) {
    rep.exact = exactVariance(in, r.remainder);
    rep.hasExact = true;
    if (rep.hasPairs) {
      rep.exactMinusPairs = exactMinusPairs(exactVariancePerSet(in), rep.pairs);
      rep.hasDifference = true;
    }
  }
  if (m.cones) {
    rep.cones = conesVariance(in, r.cones, r.shellWidth);
    rep.isotropic = conesVariance(in, 1, r.shellWidth);
    rep.shellWidth = r.shellWidth;
    rep.hasCones = true;
  }
}

}  // namespace

VarianceReport runVarianceOnSampler(const CLI::App& cmd, const SamplerFlags& flagsIn, std::size_t n,
                                    const VarianceRequest& r, ProgressBar& bar) {
  if (n == 0) throw InputError("variance: -n (number of points) is required with --sampler");
  const Methods m = parseMethods(r.methods);
  const bool digital = r.randomize == "xor" || r.randomize == "owen";
  const VarianceRandomization rnd =
      digital ? VarianceRandomization::None : parseVarianceRandomization(r.randomize);
  auto f = makeIntegrand(r.integrand);
  const std::string name = samplerName(flagsIn);
  ParamSet params = samplerParams(cmd, flagsIn);
  const bool sheared = name == "sheared";
  if (digital) {
    // Digital scrambling belongs to the sequence, before any warp: the sampler's own key, or
    // its base's for sheared.
    params.set(sheared ? "base.randomize" : "randomize", r.randomize);
    if (sheared) params.set("randomize", "none");
  }
  // The sheared sampler randomizes its base itself; `cp` randomizes after the warp instead.
  if (sheared && !params.has("randomize"))
    params.set("randomize", rnd == VarianceRandomization::BaseCranleyPatterson ? "cp" : "none");
  if (rnd == VarianceRandomization::BaseCranleyPatterson && !sheared)
    throw OptionError("--randomize base-cp: only the sheared sampler has a base set to randomize");
  if (rnd == VarianceRandomization::BaseCranleyPatterson && params.getString("randomize", "cp") != "cp")
    throw OptionError("--randomize base-cp needs the sheared sampler's randomize=cp");
  ParamSet forSampler = params;
  auto sampler = makeSampler(name, forSampler);
  const int d = flagsIn.dims ? flagsIn.dims : f->dims();
  VarianceReport rep;
  rep.source = "sampler " + flagsIn.name;
  rep.integrand = f->describe();
  rep.points = n;
  rep.dims = d;
  rep.integral = f->integral();
  rep.randomization = digital ? r.randomize + (sheared ? " (base, before the shear)" : " (digital, in the sampler)")
                              : toString(rnd);
  const std::size_t sets = flagsIn.sets;
  if (m.exact || m.cones || m.pairs || m.pairsIfAvailable) {
    rep.sets = sets;
    if (rnd == VarianceRandomization::BaseCranleyPatterson) {
      // Randomize-then-warp: the base set's spectrum against h = f o shear.
      const std::vector<double> slopes = params.getDoubles("shear", {0.0});
      const double s = slopes[0], t = slopes.size() > 1 ? slopes[1] : slopes[0];
      const std::string baseName = params.getString("base", "nrooks");
      auto base = makeSampler(baseName, params.extractPrefixed("base", "sampler " + baseName));
      PointSet baseSets = generatePointSet(*base, n, d, sets, flagsIn.seed);
      auto h = pullBackThroughShear(*f, s, t, parseShearWrap(params.getString("wrap", "torus"), "sampler sheared"));
      spectral(rep, m, baseSets, *h, r, bar);
      rep.identity = "exact: base-set spectrum against the pulled-back integrand f o shear";
    } else {
      PointSet ps = generatePointSet(*sampler, n, d, sets, flagsIn.seed);
      spectral(rep, m, ps, *f, r, bar);
      rep.identity = rnd == VarianceRandomization::CranleyPatterson
                         ? "exact: CP identity on the output set"
                         : digital ? "exact: CP identity on the scrambled sets (the CP-rotated "
                                     "variance of scrambled sets; trials are scrambled, not rotated)"
                                   : "exact states the CP-rotated variance; the trials are not rotated";
    }
  } else {
    rep.identity = "empirical only";
  }
  if (m.empirical) {
    rep.empirical = empiricalVariance(*sampler, n, d, *f, r.trials, empiricalTrialSeed(flagsIn.seed),
                                      rnd == VarianceRandomization::CranleyPatterson
                                          ? VarianceRandomization::CranleyPatterson
                                          : VarianceRandomization::None);
    rep.hasEmpirical = true;
  }
  bar.update(1.0);
  return rep;
}

VarianceReport runVarianceOnFiles(const std::vector<std::string>& files, const VarianceRequest& r,
                                  ProgressBar& bar) {
  const Methods m = parseMethods(r.methods);
  const VarianceRandomization rnd = parseVarianceRandomization(r.randomize);
  if (rnd == VarianceRandomization::BaseCranleyPatterson)
    throw OptionError("--randomize base-cp needs --sampler sheared (files have no base set)");
  PointSet sets;
  for (const auto& path : files) sets.append(readPointSet(path), path);
  auto f = makeIntegrand(r.integrand);
  VarianceReport rep;
  rep.source = files.size() == 1 ? files[0] : std::to_string(files.size()) + " files";
  rep.integrand = f->describe();
  rep.points = sets.points();
  rep.dims = int(sets.dims());
  rep.integral = f->integral();
  rep.randomization = toString(rnd);
  rep.sets = sets.sets();
  rep.identity = "exact: CP identity over the file's sets";
  if (m.exact || m.cones || m.pairs || m.pairsIfAvailable) spectral(rep, m, sets, *f, r, bar);
  if (m.empirical) {
    rep.empirical = empiricalVarianceOfSets(sets, *f, r.trials, kFileTrialSeed, rnd);
    rep.hasEmpirical = true;
  }
  return rep;
}

}  // namespace anisamp
