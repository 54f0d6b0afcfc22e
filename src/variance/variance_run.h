// A variance run: one integrand, the methods asked for (exact identity, cone formula, pair sum,
// empirical trials), on realizations of a sampler or on fixed point sets, with the
// randomization planned here (what `anisamp variance` and `converge` run, and what a caller of
// the library gets the same way):
//   cp       a Cranley-Patterson shift of the sampler's output (after any warp): the identity's
//            own randomization;
//   base-cp  the sheared sampler's base set shifted before the shear (randomize-then-warp): the
//            identity then uses the base set's spectrum against the pulled-back integrand
//            f o shear (pullBackThroughShear);
//   xor, owen  digital scrambling given to the sampler (its `randomize` key, the base's for
//            sheared): before any warp, trials scrambled rather than rotated;
//   none     the sampler's output as it is.
// Method xor is each set's own variance under a random digital shift (digital_shift_variance.h),
// whatever the randomization above: the sets as generated are the fixed tables a renderer would
// XOR per pixel (e.g. --param randomize=owen, -m K: K fixed scrambles, one value each). A run of
// xor alone reports kDigitalShiftOfEachSet as its randomization, and so does converge's xor series.
// Errors name keys ("randomize", "method"), not flags. JSON: toJson, the form `variance --json`
// prints.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/point_set.h"
#include "variance/digital_shift_variance.h"
#include "variance/pair_variance.h"
#include "variance/variance.h"

namespace anisamp {

// The randomization the xor method measures, whatever the run's own.
inline constexpr const char* kDigitalShiftOfEachSet = "the sets as generated, each under a random digital shift";

struct VarianceRequest {
  std::string integrand;
  std::string methods = "all";  // exact, cones, pairs, empirical, all, or a comma list
  int cones = 16;
  double shellWidth = 1.0;
  int radius = 0;
  FrequencyRadii caps{0, 0, 0};  // 0: the library's caps
  double remainder = 0.01, timeBudget = 120;
  std::size_t trials = 1000;
  std::string randomize = "cp";  // cp, base-cp, xor, owen, none
  std::string spectrumMethod = "auto";
  double eps = 1e-6;
  int pairsGrid = 0;  // lags per axis of the pair sum's table for integrands without a closed form
  int digitalShiftLevels = 0;  // xor: levels per axis of the dyadic autocorrelation table (0: its default)
};

struct VarianceReport {
  std::string source, integrand, randomization, identity, spectrumMethod;
  std::size_t points = 0, sets = 0;
  int dims = 0;
  double integral = 0, shellWidth = 1;
  bool hasExact = false, hasCones = false, hasEmpirical = false, hasPairs = false, hasDigitalShift = false;
  DigitalShiftVariance digitalShift;
  // Sampler runs: each set's realization seed (set k of seed s has deriveSeed(s, k)), so that a
  // set the xor method picks can be named again, e.g. as owen-xor's scramble=SEED.
  std::vector<uint64_t> setSeeds;
  SpectralVariance exact, cones, isotropic;
  PairVariance pairs;
  bool hasDifference = false;  // exact and pairs on the same sets
  VarianceDifference exactMinusPairs;
  std::string pairsSkipped;  // why `all` left the pair sum out
  EmpiricalVariance empirical;
};

// The sampler `name` with its keys `params`: `sets` realizations (seed `seed`) for the spectral
// methods and `request.trials` fresh ones (empiricalTrialSeed(seed)) for empirical; d = 0: the
// integrand's dimension. `progress` (may be empty) gets the fraction done.
VarianceReport runVarianceOnSampler(const std::string& name, ParamSet params, std::size_t n, int d,
                                    std::size_t sets, uint64_t seed, const VarianceRequest& request,
                                    const std::function<void(double)>& progress);
// Fixed sets (files): their sets for E[P_S], trial t on set t mod M (kFileTrialSeed).
VarianceReport runVarianceOnSets(const PointSet& sets, const std::string& source, const VarianceRequest& request,
                                 const std::function<void(double)>& progress);

// The xor method on a product integrand, given as its tables (digital_shift_variance.h
// DyadicProduct; the CLI builds them from factor specs, evaluation/exact_panel.h) and named
// `label`: each set's variance under a random digital shift, no other method. The sampler's
// sets as generated (`randomize` xor or owen is given to the sampler as its key, as above; any
// other randomization is not the xor method's), or fixed sets.
VarianceReport runDigitalShiftOnSampler(const std::string& name, ParamSet params, std::size_t n, int d, std::size_t sets,
                                        uint64_t seed, const std::string& randomize, const DyadicProduct& f,
                                        const std::string& label, const std::function<void(double)>& progress);
VarianceReport runDigitalShiftOnSets(const PointSet& sets, const std::string& source, const DyadicProduct& f,
                                     const std::string& label);

nlohmann::json toJson(const VarianceReport& r);

}  // namespace anisamp
