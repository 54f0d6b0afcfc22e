// Non-uniform FFT of types 1 and 2 on the torus [0,1)^d, d = 1..4, written on FFTW (FINUFFT and
// NFFT3 are not packaged for Debian 12). Method of Barnett, Magland & af Klinteberg (2019):
//   1. spread each point onto an upsampled uniform grid (n_j = sigma M_j rounded up to a
//      2,3,5-smooth even size) with the "exponential of semicircle" kernel
//      phi(z) = exp(beta (sqrt(1 - z^2) - 1)), |z| <= 1, of width w grid cells;
//   2. FFT the grid (real-to-complex when the weights are real);
//   3. divide each kept mode by the kernel's Fourier transform (computed by adaptive
//      Gauss-Kronrod quadrature) and keep the M_j central modes.
// Type 2 is the exact adjoint sequence (deconvolve, inverse FFT, interpolate).
//
// Accuracy: the relative l2 error over all modes, ||F_nufft - F||_2 / ||F||_2, is about the
// requested eps (tested below 10 eps for eps in [1e-12, 1e-2] with sigma = 2, [1e-9, 1e-2]
// with sigma = 1.25). Width from eps as in FINUFFT:
// sigma = 2: w = ceil(log10(10/eps)), beta = 2.30 w (2.20, 2.26, 2.38 for w = 2, 3, 4);
// sigma = 1.25: w = ceil(ln(1/eps) / (pi sqrt(1 - 1/sigma))), beta = 0.97 pi (1 - 1/(2 sigma)) w.
//
// Threads: points are bin-sorted into slabs of the slowest grid axis, each at least w cells
// thick; even slabs are spread in parallel, then odd slabs, so no two threads touch the same
// cell and the result does not depend on the thread count. Interpolation (type 2) is parallel
// over points. A plan is not thread-safe; use one per thread. A plan keeps its grids between
// calls: reuse it (setPoints, then type1/type2) rather than making one per point set.
//
// Example:
//   NufftPlan plan(2, {2*R+1, 2*R+1}, NufftOptions{});
//   plan.setPoints(xy, n);             // n x 2, row-major
//   plan.type1(nullptr, F.data());     // F(nu) = sum_k exp(-2 pi i nu.x_k), first axis fastest
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "spectra/fft.h"

namespace anisamp {

// With upsampling below 2 the edge modes are divided by a kernel transform ~1e-4 of its peak
// (per axis), which lifts double rounding to ~1e-11 in 2D: such plans accept eps >= 1e-9 only.
constexpr double kNufftTightestLowUpsampling = 1e-9;

// NufftOptions::upsampling = kNufftAutoUpsampling: each plan picks sigma = 2 or 1.25 by
// chooseUpsampling's cost model.
constexpr double kNufftAutoUpsampling = 0.0;

struct NufftOptions {
  double eps = 1e-6;         // requested relative tolerance, 1e-12 .. 1e-2
  double upsampling = 2.0;   // sigma: 2 (default), 1.25 (smaller grid, wider kernel) or auto (0)
  // Points per transform that the plan should expect, for the auto cost model (0: as many as
  // modes). Only the choice of sigma depends on it, never a result's accuracy.
  std::size_t pointsHint = 0;
  FftPlanning planning = FftPlanning::Measure;
  // Keep every point's kernel weights from setPoints (n x dims x w doubles and ints) and reuse
  // them in each type-1 spread: for many transforms of the same points with different weights
  // (the variance engine's slabs). Results are bit-identical either way.
  bool reuseFootprints = false;
};

// Throws InputError naming the option when eps or upsampling is out of range.
void validateNufftOptions(const NufftOptions& o);

struct EsKernel {
  int width = 0;       // w, grid cells
  double beta = 0;     // shape parameter
  double operator()(double z) const;  // phi(z), 0 outside [-1, 1]
};
EsKernel esKernelFor(double eps, double upsampling);

// The kernel's w tap values for a point at fraction f in [0, 1) past its first tap's cell,
// phi((f + t) / (w/2) - 1) for t = 0..w-1, as w polynomials in s = 2f - 1 evaluated together by
// Horner's rule (no exp or sqrt per tap; the loop over taps vectorizes). fit() raises the degree
// until the largest error on a fine grid of f, over all taps, is below `tolerance`; maxError is
// that measured error. Where no degree up to kMaxDegree reaches it (tolerances near double
// rounding), `exact` is set and taps() evaluates phi itself.
struct EsKernelPolynomial {
  static constexpr int kMaxDegree = 24;
  int width = 0, degree = 0;
  bool exact = false;
  double maxError = 0;
  EsKernel kernel;
  std::vector<double> coefficients;  // (degree + 1) x width, highest degree first
  static EsKernelPolynomial fit(const EsKernel& kernel, double tolerance);
  void taps(double f, double* out) const;
};

// The taps' largest error, as a fraction of eps, that a plan's kernel polynomial is fitted to.
// A tap error e changes each transformed mode by about e relative to the kernel's sum, far less
// than the kernel's own truncation error (about eps): the measured rel_l2 against direct sums is
// the same to three digits at eps/20 and at eps/5 (bench/nufft_upsampling_bench), and eps/5
// needs degree 7 instead of 11 at width 7 (eps 1e-6).
constexpr double kNufftKernelFitFraction = 0.2;

// The instruction set a new plan's spreading and interpolation loops run with: "avx2" where the
// CPU has it (x86-64 builds for the baseline ISA carry both versions), else "baseline". The
// environment variable ANISAMP_NUFFT_ISA=baseline forces the baseline ("auto" or unset: the
// CPU's); anything else throws InputError naming it. The two are bit-identical (no FMA, the
// same operations in the same order); AVX2 is up to 1.2x faster (docs/performance.md).
std::string nufftInstructionSet();

// The sigma a plan of these modes uses: options.upsampling itself unless it is auto; auto picks
// whichever of 2 and 1.25 has the smaller modelled time per transform,
//   spread   pointsHint x w^d taps at kTapSeconds each, plus d w kernel values per point, and
//   FFT      c log2(c) x kFftSeconds for a fine grid of c cells,
// (constants fitted to bench/nufft_upsampling_bench on this project's 2-core machine; the
// choice only moves time, both sigmas meet eps). Below eps 1e-9 only sigma = 2 is accurate.
// In 4D, where the grid is sigma^4 times the modes, 1.25 is 2.5-4x faster per transform of the
// optimizer's joint term; with a million points in 3D (w^3 taps each) 2 stays faster.
double chooseUpsampling(int dims, const std::vector<int>& modes, const NufftOptions& options);

// "2", "1.25" or "auto" (kNufftAutoUpsampling); anything else throws InputError naming `key`.
double parseNufftUpsampling(const std::string& text, const std::string& key);
// The inverse, for settings files and reports: "2", "1.25" or "auto".
std::string nufftUpsamplingName(double upsampling);

// Where a plan's last transform spent its wall time (steady clock, seconds): `points` is
// zeroing the fine grid and spreading onto it (type 1) or interpolating from it (type 2), `fft`
// FFTW's execution, `modes` the loop over the kept modes (deconvolution; in type 2 also zeroing
// the grid it writes them into). For benchmarks: bench/nufft_upsampling_bench's per-phase table.
struct NufftPhaseSeconds {
  double points = 0, fft = 0, modes = 0;
};

class NufftPlan {
 public:
  // modes[j] = M_j = 2 R_j + 1 (odd), frequencies -R_j..R_j along axis j.
  NufftPlan(int dims, std::vector<int> modes, const NufftOptions& options);
  ~NufftPlan();
  NufftPlan(const NufftPlan&) = delete;
  NufftPlan& operator=(const NufftPlan&) = delete;

  // `points` is n x dims, row-major; coordinates are taken mod 1. Sorts and keeps a copy.
  void setPoints(const double* points, std::size_t n);

  // Type 1: out[m] = sum_k w_k exp(-2 pi i nu_m . x_k) for every mode; modes stored with the
  // first axis fastest: m = sum_j (nu_j + R_j) prod_{i<j} M_i. Null weights mean all ones.
  void type1(const double* realWeights, Complex* out);
  void type1(const Complex* weights, Complex* out);
  // Type 2: out[k] = sum_m f[m] exp(+2 pi i nu_m . x_k), the adjoint of type 1.
  void type2(const Complex* modes, Complex* out);

  std::size_t modeCount() const { return modeCount_; }
  const std::vector<int>& fineShape() const { return fine_; }
  const EsKernel& kernel() const { return kernel_; }
  double upsampling() const { return options_.upsampling; }  // sigma in use (auto resolved)
  const NufftPhaseSeconds& lastPhaseSeconds() const { return phases_; }

  struct Impl;

 private:
  int dims_;
  std::vector<int> modes_, fine_;
  std::size_t modeCount_ = 0, fineCount_ = 0, halfCount_ = 0;  // fineCount_: cells stored, padding included
  int storage_ = 0;  // cells per stored line of the last axis (fine_.back(), + 1 in 2D and up)
  NufftOptions options_;
  EsKernel kernel_;
  NufftPhaseSeconds phases_;
  Impl* impl_;
};

}  // namespace anisamp
