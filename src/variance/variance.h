// Variance of Monte Carlo integration of an integrand by a sampler, three ways
// (../shared/notes/theory.md, sections 2-3):
//
//   exact      Var = (1/N) sum_{nu != 0} P_f(nu) E[P_S(nu)], an identity for Cranley-Patterson
//              rotated sets. Evaluated as (1/N) [sigma_f^2 + sum_{0<|nu|<=K} P_f (E[P_S] - 1)]
//              with sigma_f^2 = int f^2 - (int f)^2 exact (Parseval): the truncation at radius K
//              then only drops P_f (E[P_S] - 1) beyond K, where every sampler tends to white
//              noise. Reported: the estimated truncation bound tail_f(K) D(K), with
//              tail_f(K) = sigma_f^2 - sum_{0<|nu|<=K} P_f exact and D(K) the P_f-weighted mean
//              of |E[P_S] - 1| on the outermost shell (an estimate: it assumes the deviation
//              does not grow beyond K), and the standard error from the finite number of
//              realizations behind E[P_S]. Samplers stratified along an axis (N-rooks, mj) keep
//              E[P_S] < 1 on that axis up to |nu| ~ N, so there K should reach ~N; the weighted
//              bound shows when it does not.
//   cones      the anisotropic form of Singh & Jarosz: frequencies binned by (cone, radial
//              shell); each bin adds count mean(P_S) mean(P_f) / N; beyond K, P_S = 1 as for
//              exact. One cone is the isotropic formula of Pilleboue et al.; as cones and shells
//              shrink it tends to exact. Cones: 2D, K sectors of the half circle centred on
//              c pi / K; 4D, a product grid in Hopf-like angles: the angle of (nu_x, nu_u) (after
//              folding nu ~ -nu) in K sectors of [0, pi), the angle of (nu_y, nu_v) in K sectors
//              of [0, 2 pi), and atan(|(nu_y,nu_v)| / |(nu_x,nu_u)|) in K bands of [0, pi/2]: K^3
//              cones that resolve the XU and YV shears; 3D: azimuth K x polar K; 1D: one.
//   empirical  the sample variance of the estimator (1/N) sum f(x_k) over T independent
//              randomized trials, with a 95% chi-square confidence interval; two-pass with
//              compensated sums, so variances down to 1e-16 of (int f)^2 are resolved.
//
// Randomization is named in every result: `cp` (a Cranley-Patterson shift of the set as the
// sampler makes it, after any warp), `base-cp` (the sampler's own shift of its base set before a
// warp: `sheared` with randomize=cp; exact then uses the pulled-back integrand h = f o shear
// against the base set's spectrum), or `none` (no randomization; exact still states the
// CP-rotated variance and says it does not match).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "spectra/spectrum.h"

namespace anisamp {

enum class VarianceRandomization { CranleyPatterson, BaseCranleyPatterson, None };
std::string toString(VarianceRandomization r);
VarianceRandomization parseVarianceRandomization(const std::string& s);

struct SpectralVariance {
  double variance = 0;          // the prediction
  double truncationBound = 0;   // estimated bound on the part beyond radius
  double standardError = 0;     // from the finite number of realizations
  int radius = 0;               // K
  double tailEnergy = 0;        // tail_f(K)
  std::size_t frequencies = 0;  // in the K-grid
  int cones = 0;                // cones used (cones method)
};

struct SpectralVarianceOptions {
  int radius = 0;  // K; 0 = automatic: max(32, 8 N^(1/d)) limited by maxRadius
  int maxRadius2D = 1024, maxRadius4D = 20;
  SpectrumOptions spectrum;  // how E[P_S] is computed
};

// Resolves the automatic radius for n points in d dimensions.
int chooseVarianceRadius(std::size_t n, int d, const SpectralVarianceOptions& o);

// P_f on the K-grid and the matching E[P_S] of a set of realizations.
struct SpectralInputs {
  int dims = 0, radius = 0;
  std::size_t points = 0, sets = 0;
  std::vector<double> integrandPower;   // P_f on the grid (first axis fastest)
  std::vector<double> samplingPower;    // mean over realizations of P_S on the grid
  std::vector<double> perSetCorrection; // per realization: sum_{0<|nu|<=K} P_f (P_S - 1)
  double sigma2 = 0;                    // sigma_f^2 = int f^2 - (int f)^2
  double tail = 0;                      // tail_f(K) = sigma_f^2 - sum_{0<|nu|<=K} P_f
  std::string method;                   // spectrum method used for P_S
};
SpectralInputs prepareSpectralInputs(const PointSet& sets, const Integrand& f, int radius,
                                     const SpectrumOptions& spectrum);
// The same for several integrands, sharing one transform per set.
std::vector<SpectralInputs> prepareSpectralInputs(const PointSet& sets,
                                                  const std::vector<const Integrand*>& integrands,
                                                  int radius, const SpectrumOptions& spectrum);

SpectralVariance exactVariance(const SpectralInputs& in);
SpectralVariance conesVariance(const SpectralInputs& in, int cones, double shellWidth = 1.0);

struct EmpiricalVariance {
  double variance = 0, ciLow = 0, ciHigh = 0;
  double mean = 0;      // mean estimate (unbiased: close to the integral)
  std::size_t trials = 0;
};
// T trials; trial t uses deriveSeed(seed, t) and, for `cp`, a fresh shift. Threads over trials;
// deterministic on any thread count.
EmpiricalVariance empiricalVariance(const Sampler& sampler, std::size_t n, int d,
                                    const Integrand& f, std::size_t trials, uint64_t seed,
                                    VarianceRandomization randomization);
// The same for fixed point sets (files): trial t uses set t mod M with a fresh CP shift.
EmpiricalVariance empiricalVarianceOfSets(const PointSet& sets, const Integrand& f,
                                          std::size_t trials, uint64_t seed,
                                          VarianceRandomization randomization);

// The integrand h = f o shear (x <- x - s u per pair), for randomize-then-warp: coefficients from
// a numeric table.
std::unique_ptr<Integrand> pullBackThroughShear(const Integrand& f, double s, double t);

// Least-squares slope of log(variance) against log(N) with its standard error.
struct SlopeFit {
  double slope = 0, intercept = 0, standardError = 0;
  std::size_t points = 0;
};
SlopeFit fitLogLogSlope(const std::vector<double>& n, const std::vector<double>& variance);

// Neumaier-compensated sum.
double compensatedSum(const std::vector<double>& v);

}  // namespace anisamp
