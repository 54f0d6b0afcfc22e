// The pair sum's numeric path: the periodic autocovariance C_f of an integrand that has no
// closed form (occluders, scene pixels), tabulated on a G^d grid of lags and interpolated.
//
// Construction: f is averaged over each of the G^d cells of the torus with S^d midpoint samples
// (a_c), the circular autocorrelation of the averages is taken with one FFT pair,
//   A(n) = (1/G^d) sum_c a_c a_{c+n} - mean(a)^2   (lags n/G),
// and C_f(delta) is read by multilinear interpolation between the 2^d surrounding lags.
//
// The cells' averaging filter is divided out of |a^|^2, so the lags hold the autocovariance of
// f band-limited to the grid's Nyquist frequency G/2 (plus alias images), not of f blurred by a
// cell.
// What it computes: the pair sum of this table is (1/N) sum_nu P~(nu) P_S(nu), with P~ equal to
// f's power spectrum at low frequencies times the interpolation's filter prod sinc^2(pi nu_j/G),
// the power that filter removes moved to the images nu + l G, and departing from f's near and
// beyond G/4 (aliasing of the cell grid). Its accuracy, stated and reported:
//   unresolvedEnergy = the table's power where some |k_j| > G/4
//                    + the power the interpolation moves to images, sum_k T(k) (1 - prod sinc^2),
// divided by N, estimates the error of the variance when the set's spectrum is white
// (E[P_S] ~ 1) where that power goes, which holds for every stratified sampler of the toolkit at
// N < (G/4)^d except along the axes of Latin-hypercube sets. It is an estimate, not a bound
// (a lattice with a peak beyond G/4 can move the value more), and on the cases measured a
// conservative one: on the 2D occluder at N = 4096, jittered, an estimate of 5.2e-8 against an
// actual |pairs - exact| of 8.7e-9 (0.6 %; docs/variance.md, section 2). Measured against the closed forms in
// tests/test_variance_scale.cpp (GridAutocovariance.*).
//
// Defaults (grid 0): 2D G = 2048, S = 2 (1/G = 4.9e-4 of the pixel; 16.8M evaluations of f,
// 64 MiB per table); 1D G = 2^16, S = 4; 3D G = 128, S = 2; 4D G = 48, S = 2 (85M evaluations);
// 5D+ unsupported (too coarse to be useful). Thread-safe after construction.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "integrands/integrand.h"

namespace anisamp {

struct GridAutocovarianceOptions {
  int grid = 0;         // G lags per axis (0: the default for the dimension); even, >= 8
  int supersample = 0;  // S midpoint samples per cell and axis (0: the default)
};

class GridAutocovariance {
 public:
  // Evaluates f (G S)^d times (OpenMP). InputError for d > 4 or a bad grid.
  GridAutocovariance(const Integrand& f, const GridAutocovarianceOptions& options);
  // out[i] = C~(deltas[i d .. i d + d)), deltas taken mod 1 per axis.
  void evaluate(std::size_t count, const double* deltas, double* out) const;
  double atZero() const { return table_[0]; }
  // The power the table misplaces (see above): over N, the error estimate of a pair sum.
  double unresolvedEnergy() const { return unresolved_; }
  int grid() const { return grid_; }
  int supersample() const { return super_; }
  std::string describe() const;

 private:
  int dims_, grid_, super_;
  double unresolved_ = 0;
  std::vector<double> table_;  // G^d lags, C order (last axis fastest)
};

}  // namespace anisamp
