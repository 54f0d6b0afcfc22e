// A variance run: methods and randomization planned for one integrand (variance_run.h).
#include "variance/variance_run.h"

#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "variance/digital_shift_variance.h"

namespace anisamp {

namespace {

struct Methods {
  bool exact = false, cones = false, empirical = false, pairs = false, pairsIfAvailable = false;
  bool digitalShift = false;  // "xor": never part of "all" (it is another randomization's variance)
  // xor and nothing else: the run's own randomization then measures nothing.
  bool onlyDigitalShift() const { return digitalShift && !exact && !cones && !pairs && !pairsIfAvailable && !empirical; }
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
    else if (item == "xor") m.digitalShift = true;
    else throw InputError("method: '" + item + "' is not one of exact, cones, pairs, empirical, xor, all", "method");
  }
  return m;
}

SpectrumOptions spectrumOptions(const VarianceRequest& r, const std::function<void(double)>& progress, double from,
                                double to) {
  SpectrumOptions o;
  o.method = parseSpectrumMethod(r.spectrumMethod);
  o.nufft.eps = r.eps;
  o.nufft.planning = FftPlanning::Estimate;
  if (progress) o.progress = [progress, from, to](double f) { progress(from + (to - from) * f); };
  return o;
}

void spectral(VarianceReport& rep, const Methods& m, const PointSet& sets, const Integrand& f,
              const VarianceRequest& r, const std::function<void(double)>& progress) {
  if (m.digitalShift) {
    rep.digitalShift = digitalShiftVariance(sets, dyadicAutocorrelation(f, r.digitalShiftLevels));
    rep.hasDigitalShift = true;
  }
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
  so.spectrum = spectrumOptions(r, progress, 0.0, m.empirical ? 0.5 : 1.0);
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

VarianceReport runVarianceOnSampler(const std::string& name, ParamSet params, std::size_t n, int dims,
                                    std::size_t sets, uint64_t seed, const VarianceRequest& r,
                                    const std::function<void(double)>& progress) {
  if (n == 0) throw InputError("variance: the number of points must be at least 1");
  const Methods m = parseMethods(r.methods);
  const bool digital = r.randomize == "xor" || r.randomize == "owen";
  const VarianceRandomization rnd =
      digital ? VarianceRandomization::None : parseVarianceRandomization(r.randomize);
  auto f = makeIntegrand(r.integrand);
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
    throw InputError("randomize base-cp: only the sheared sampler has a base set to randomize", "randomize");
  if (rnd == VarianceRandomization::BaseCranleyPatterson && params.getString("randomize", "cp") != "cp")
    throw InputError("randomize base-cp needs the sheared sampler's randomize=cp", "randomize");
  ParamSet forSampler = params;
  auto sampler = makeSampler(name, forSampler);
  const int d = dims ? dims : f->dims();
  VarianceReport rep;
  rep.source = "sampler " + name;
  rep.integrand = f->describe();
  rep.points = n;
  rep.dims = d;
  rep.integral = f->integral();
  rep.randomization = digital ? r.randomize + (sheared ? " (base, before the shear)" : " (digital, in the sampler)")
                              : toString(rnd);
  if (m.exact || m.cones || m.pairs || m.pairsIfAvailable || m.digitalShift) {
    rep.sets = sets;
    for (std::size_t k = 0; k < sets; ++k) rep.setSeeds.push_back(deriveSeed(seed, k));
    if (rnd == VarianceRandomization::BaseCranleyPatterson) {
      // Randomize-then-warp: the base set's spectrum against h = f o shear.
      const std::vector<double> slopes = params.getDoubles("shear", {0.0});
      const double s = slopes[0], t = slopes.size() > 1 ? slopes[1] : slopes[0];
      const std::string baseName = params.getString("base", "nrooks");
      auto base = makeSampler(baseName, params.extractPrefixed("base", "sampler " + baseName));
      PointSet baseSets = generatePointSet(*base, n, d, sets, seed);
      auto h = pullBackThroughShear(*f, s, t, parseShearWrap(params.getString("wrap", "torus"), "sampler sheared"));
      spectral(rep, m, baseSets, *h, r, progress);
      rep.identity = "exact: base-set spectrum against the pulled-back integrand f o shear";
    } else {
      PointSet ps = generatePointSet(*sampler, n, d, sets, seed);
      spectral(rep, m, ps, *f, r, progress);
      rep.identity = rnd == VarianceRandomization::CranleyPatterson
                         ? "exact: CP identity on the output set"
                         : digital ? "exact: CP identity on the scrambled sets (the CP-rotated "
                                     "variance of scrambled sets; trials are scrambled, not rotated)"
                                   : "exact states the CP-rotated variance; the trials are not rotated";
    }
  } else {
    rep.identity = "empirical only";
  }
  if (m.onlyDigitalShift()) {
    rep.randomization = kDigitalShiftOfEachSet;
    rep.identity = "xor: the digital-shift identity on each set as generated";
  }
  if (m.empirical) {
    rep.empirical = empiricalVariance(*sampler, n, d, *f, r.trials, empiricalTrialSeed(seed),
                                      rnd == VarianceRandomization::CranleyPatterson
                                          ? VarianceRandomization::CranleyPatterson
                                          : VarianceRandomization::None);
    rep.hasEmpirical = true;
  }
  if (progress) progress(1.0);
  return rep;
}

VarianceReport runVarianceOnSets(const PointSet& sets, const std::string& source, const VarianceRequest& r,
                                 const std::function<void(double)>& progress) {
  const Methods m = parseMethods(r.methods);
  const VarianceRandomization rnd = parseVarianceRandomization(r.randomize);
  if (rnd == VarianceRandomization::BaseCranleyPatterson)
    throw InputError("randomize base-cp needs the sheared sampler (fixed sets have no base set)", "randomize");
  auto f = makeIntegrand(r.integrand);
  VarianceReport rep;
  rep.source = source;
  rep.integrand = f->describe();
  rep.points = sets.points();
  rep.dims = int(sets.dims());
  rep.integral = f->integral();
  rep.randomization = toString(rnd);
  rep.sets = sets.sets();
  if (m.onlyDigitalShift()) rep.randomization = kDigitalShiftOfEachSet;
  rep.identity = m.onlyDigitalShift() ? "xor: the digital-shift identity on each set" : "exact: CP identity over the file's sets";
  if (m.exact || m.cones || m.pairs || m.pairsIfAvailable || m.digitalShift) spectral(rep, m, sets, *f, r, progress);
  if (m.empirical) {
    rep.empirical = empiricalVarianceOfSets(sets, *f, r.trials, kFileTrialSeed, rnd);
    rep.hasEmpirical = true;
  }
  return rep;
}

namespace {

VarianceReport digitalShiftReport(const PointSet& sets, const std::string& source, const DyadicProduct& f,
                                  const std::string& label) {
  VarianceReport rep;
  rep.source = source;
  rep.integrand = label;
  rep.points = sets.points();
  rep.dims = int(sets.dims());
  rep.sets = sets.sets();
  rep.integral = f.mean();
  rep.randomization = kDigitalShiftOfEachSet;
  rep.identity = "xor: the digital-shift identity on each set, the product's tables";
  rep.digitalShift = digitalShiftVariance(sets, f);
  rep.hasDigitalShift = true;
  return rep;
}

}  // namespace

VarianceReport runDigitalShiftOnSampler(const std::string& name, ParamSet params, std::size_t n, int d, std::size_t sets,
                                        uint64_t seed, const std::string& randomize, const DyadicProduct& f,
                                        const std::string& label, const std::function<void(double)>& progress) {
  if (n == 0) throw InputError("variance: the number of points must be at least 1");
  if (randomize == "xor" || randomize == "owen") params.set("randomize", randomize);
  auto sampler = makeSampler(name, params);
  const PointSet ps = generatePointSet(*sampler, n, d ? d : sampler->defaultDimension(), sets, seed);
  VarianceReport rep = digitalShiftReport(ps, "sampler " + name, f, label);
  for (std::size_t k = 0; k < sets; ++k) rep.setSeeds.push_back(deriveSeed(seed, k));
  if (progress) progress(1.0);
  return rep;
}

VarianceReport runDigitalShiftOnSets(const PointSet& sets, const std::string& source, const DyadicProduct& f,
                                     const std::string& label) {
  return digitalShiftReport(sets, source, f, label);
}

nlohmann::json toJson(const VarianceReport& r) {
  nlohmann::json j = {{"source", r.source}, {"integrand", r.integrand}, {"points", r.points},
                      {"dims", r.dims}, {"sets", r.sets}, {"randomization", r.randomization},
                      {"integral", r.integral}, {"identity", r.identity}};
  if (r.hasExact)
    j["exact"] = {{"variance", r.exact.variance}, {"standard_error", r.exact.standardError},
                  {"truncation_bound", r.exact.truncationBound}, {"radius", r.exact.radius},
                  {"radii", {{"axis", r.exact.radii.axis}, {"plane", r.exact.radii.plane}, {"generic", r.exact.radii.generic}}},
                  {"frequencies", r.exact.frequencies}, {"converged", r.exact.converged},
                  {"warning", r.exact.warning},
                  {"tail_energy", r.exact.tailEnergy}, {"spectrum_method", r.spectrumMethod}};
  if (r.hasPairs)
    j["pairs"] = {{"variance", r.pairs.variance}, {"standard_error", r.pairs.standardError},
                  {"pairs_per_set", r.pairs.pairs}, {"autocovariance", r.pairs.autocovariance},
                  {"resolution_error", r.pairs.resolutionError},
                  {"warning", r.pairs.warning}};
  else if (!r.pairsSkipped.empty())
    j["pairs"] = {{"skipped", r.pairsSkipped}};
  if (r.hasDifference)
    j["exact_minus_pairs"] = {{"mean", r.exactMinusPairs.mean}, {"standard_error", r.exactMinusPairs.standardError}};
  if (r.hasCones) {
    j["cones"] = {{"variance", r.cones.variance}, {"cones", r.cones.cones}, {"shell_width", r.shellWidth}};
    j["isotropic"] = {{"variance", r.isotropic.variance}, {"cones", 1}};
  }
  if (r.hasDigitalShift)
    j["xor"] = {{"variance", r.digitalShift.variance}, {"standard_error", r.digitalShift.standardError},
                {"resolution", r.digitalShift.resolution}, {"levels", r.digitalShift.levels},
                {"per_set", r.digitalShift.perSet}, {"warning", r.digitalShift.warning}};
  if (r.hasDigitalShift && !r.setSeeds.empty()) j["xor"]["set_seeds"] = r.setSeeds;
  if (r.hasEmpirical)
    j["empirical"] = {{"variance", r.empirical.variance}, {"ci95", {r.empirical.ciLow, r.empirical.ciHigh}},
                      {"trials", r.empirical.trials}, {"mean_estimate", r.empirical.mean}};
  return j;
}

}  // namespace anisamp
