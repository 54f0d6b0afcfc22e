// Power spectra of point sets, on integer frequencies of the torus (docs/theory.md):
//   P(nu) = |sum_k exp(-2 pi i nu . x_k)|^2 / N,
// white noise averages 1, P(0) = N, and several realizations give the expected spectrum as the
// mean of their periodograms.
//
// Where: a dense grid -R..R per axis over any subset of the axes (a 2D projection such as XU, or
// all axes of a set of dimension <= 4 while it fits in memory), or any list of integer frequency
// vectors. How: `direct` (exact, see direct.h), `nufft` (at a stated tolerance, see nufft.h), or
// `auto`, the cheaper of the two for the requested accuracy.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "spectra/nufft.h"

namespace anisamp {

enum class SpectrumMethod { Auto, Direct, Nufft };
std::string toString(SpectrumMethod m);
SpectrumMethod parseSpectrumMethod(const std::string& s);  // InputError naming the value

struct SpectrumOptions {
  SpectrumMethod method = SpectrumMethod::Auto;
  NufftOptions nufft;  // eps also decides `auto`
  // Largest dense grid, in bytes of working memory, before an InputError says it does not fit;
  // 0: what this process may use (core/memory_budget.h memoryLimitBytes).
  std::size_t memoryLimit = 0;
  std::function<void(double)> progress;  // fraction done, may be empty
};

struct DenseSpectrum {
  std::vector<int> axes;      // axes of the point set, in grid order (first axis fastest)
  int radius = 0;             // frequencies -R..R on every axis
  std::size_t sets = 0, points = 0;
  SpectrumMethod method = SpectrumMethod::Direct;  // the method actually used
  double eps = 0;             // nufft tolerance used (0 for direct)
  int kernelWidth = 0;        // nufft kernel width used (0 for direct)
  std::vector<double> power;  // (2R+1)^k values, mean periodogram over the sets

  int side() const { return 2 * radius + 1; }
  std::size_t index(const int* nu) const;  // nu[j] in -R..R
  double at(const std::vector<int>& nu) const { return power[index(nu.data())]; }
};

// Decodes grid index m of a dense k-axis grid -R..R (first axis fastest) into nu[0..k) and
// returns |nu|^2: the one place that knows the layout, for every loop over grid frequencies.
inline double gridFrequency(std::size_t m, int k, int radius, int* nu) {
  const std::size_t side = std::size_t(2 * radius + 1);
  double r2 = 0;
  for (int j = 0; j < k; ++j) {
    nu[j] = int(m % side) - radius;
    m /= side;
    r2 += double(nu[j]) * nu[j];
  }
  return r2;
}

// The same grid reordered for numpy's C order with axis 0 first (A[nu_0 + R][nu_1 + R]...):
// what .npy files hold, so that numpy indexes them by frequency in the axes' order.
std::vector<double> gridInNumpyOrder(const std::vector<double>& grid, int k, int radius);

// Parses --proj xy|uv|xu|yv|xyuv|...|all (axis letters x y u v t) or --axes i,j[,...] for a set
// of dimension d.
std::vector<int> parseProjection(const std::string& proj, int d);
// The inverse: axes as letters (x y u v t) for d <= 5 ("xu", "xyuv"), else as "0,2".
std::string projectionLabel(const std::vector<int>& axes, int d);
std::vector<int> parseAxes(const std::string& axes, int d);

// The method `auto` picks for n points, `modes` frequencies of dimension k, tolerance eps.
SpectrumMethod chooseMethod(std::size_t n, int k, std::size_t modes, double eps);

DenseSpectrum computeDenseSpectrum(const PointSet& points, const std::vector<int>& axes,
                                   int radius, const SpectrumOptions& options);

// Exact power at arbitrary frequencies (m x d, d = points.dims()), mean over the sets.
std::vector<double> computeSpectrumAt(const PointSet& points, const std::vector<int>& freqs);

// Fourier sums F on a dense grid for one set (n x k coordinates), by the chosen method
// (Auto resolved by chooseMethod). Used by the optimizer and the benchmarks.
void fourierSumsDense(const double* coords, std::size_t n, int k, int radius,
                      SpectrumMethod method, const NufftOptions& nufft, Complex* out);

}  // namespace anisamp
