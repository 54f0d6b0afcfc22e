// The pair-sum variance identity: no frequencies, no truncation (docs/theory.md, "pair sum").
// For a set X = {x_1..x_N} rotated by one uniform Cranley-Patterson shift,
//   Var(I_N) = (1/N^2) sum_j sum_k C_f(x_j - x_k),
// C_f the integrand's periodic autocovariance (Integrand::autocovariance). It is the spectral
// identity of variance.h summed in space instead of frequency (C_f = sum_{nu != 0} P_f
// cos(2 pi nu . delta), and sum_jk exp(2 pi i nu . (x_j - x_k)) = N P_S(nu)), so it holds for
// every set whatever its spectrum does at high frequencies.
//
// Cost: N (N - 1) / 2 autocovariance evaluations per set (C_f is even), in blocks of rows spread
// over threads; each block's sum is compensated (Neumaier) and the block sums are added in a
// fixed order, so the result is bit-identical on any thread count. The diagonal is N C_f(0).
// With several sets (realizations of a stochastic sampler) the value is their mean and the
// standard error their spread over sqrt(M).
//
// Integrands without a closed-form autocovariance (occluders, scene pixels) go through a grid
// table of C_f (variance/grid_autocovariance.h): no truncation on the sampling side, the
// integrand resolved to 1/G, with the resulting error estimate reported (resolutionError).
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "integrands/integrand.h"
#include "variance/grid_autocovariance.h"

namespace anisamp {

struct PairVariance {
  double variance = 0;       // mean over the sets
  double standardError = 0;  // over the sets (0 for one set)
  std::size_t sets = 0, points = 0, pairs = 0;
  std::vector<double> perSet;  // the value of each set
  // "closed form" or the grid table's description.
  std::string autocovariance = "closed form";
  // For a grid table: unresolvedEnergy / N, the error estimate of every per-set value
  // (grid_autocovariance.h says when it holds); 0 for a closed form.
  double resolutionError = 0;
  // Set when resolutionError is above 1 % of the variance: names the estimate and the remedy.
  std::string warning;
};

struct PairVarianceOptions {
  GridAutocovarianceOptions grid;  // used only when the integrand has no closed form
};

// exact - pairs over the same sets, with the standard error of the per-set differences: what
// the frequency set leaves out, which exact's remainder bound must cover (beyond noise).
struct VarianceDifference {
  double mean = 0, standardError = 0;
};
VarianceDifference exactMinusPairs(const std::vector<double>& exactPerSet, const PairVariance& pairs);

// Throws InputError when the dimensions of the points and the integrand differ, or when the
// integrand has no closed form and is beyond the grid table's 4D.
PairVariance pairVariance(const PointSet& sets, const Integrand& f, const PairVarianceOptions& options = {},
                          const std::function<void(double)>& progress = {});
// One set (n x d, row-major): (1/N^2) sum_jk C_f(x_j - x_k), closed form only (InputError
// otherwise).
double pairVarianceOfSet(const double* points, std::size_t n, int d, const Integrand& f);
// The same with C_f from a grid table.
double pairVarianceOfSet(const double* points, std::size_t n, int d, const GridAutocovariance& c);

}  // namespace anisamp
