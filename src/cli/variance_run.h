// Shared by `variance` and `converge`: one variance computation, all methods, from a sampler or
// from point-set files, with the randomization named.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/progress.h"
#include "cli/sampler_flags.h"
#include "variance/pair_variance.h"
#include "variance/variance.h"

namespace anisamp {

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
};
void addVarianceRequestFlags(CLI::App& cmd, VarianceRequest& r);

struct VarianceReport {
  std::string source, integrand, randomization, identity, spectrumMethod;
  std::size_t points = 0, sets = 0;
  int dims = 0;
  double integral = 0, shellWidth = 1;
  bool hasExact = false, hasCones = false, hasEmpirical = false, hasPairs = false;
  SpectralVariance exact, cones, isotropic;
  PairVariance pairs;
  bool hasDifference = false;  // exact and pairs on the same sets
  VarianceDifference exactMinusPairs;
  std::string pairsSkipped;  // why `all` left the pair sum out
  EmpiricalVariance empirical;
};

// Generates -m sets (default 16) for the spectral methods and T fresh ones for empirical.
VarianceReport runVarianceOnSampler(const CLI::App& cmd, const SamplerFlags& flags, std::size_t n,
                                    const VarianceRequest& request, ProgressBar& bar);
VarianceReport runVarianceOnFiles(const std::vector<std::string>& files,
                                  const VarianceRequest& request, ProgressBar& bar);

nlohmann::json toJson(const VarianceReport& r);

}  // namespace anisamp
