#include "spectra/nufft.h"


#include <algorithm>
#include <chrono>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <type_traits>
#include <utility>

#include "core/error.h"
#include "core/torus.h"

namespace anisamp {

constexpr int kMaxKernelWidth = 24;

void validateNufftOptions(const NufftOptions& o) {
  if (!(o.eps >= 1e-12 && o.eps <= 1e-2)) {
    std::ostringstream os;
    os << "--eps " << o.eps << " is outside the accepted range [1e-12, 1e-2]";
    throw InputError(os.str());
  }
  if (o.upsampling == kNufftAutoUpsampling) return;  // chooseUpsampling honours the eps limit
  if (!(o.upsampling >= 1.25 && o.upsampling <= 2.0)) {
    std::ostringstream os;
    os << "--upsampling " << o.upsampling << " is outside [1.25, 2] (use 2, 1.25 or auto)";
    throw InputError(os.str());
  }
  if (o.upsampling < 2.0 && o.eps < kNufftTightestLowUpsampling) {
    std::ostringstream os;
    os << "--eps " << o.eps << " with --upsampling " << o.upsampling
       << ": below 1e-9 the narrow grid's deconvolution amplifies rounding past the tolerance; "
          "use --upsampling 2";
    throw InputError(os.str());
  }
}

double EsKernel::operator()(double z) const {
  const double s = 1.0 - z * z;
  return s >= 0.0 ? std::exp(beta * (std::sqrt(s) - 1.0)) : 0.0;
}

EsKernel esKernelFor(double eps, double sigma) {
  EsKernel k;
  if (sigma == 2.0) {
    k.width = int(std::ceil(std::log10(10.0 / eps)));
  } else {
    k.width = int(std::ceil(-std::log(eps) / (M_PI * std::sqrt(1.0 - 1.0 / sigma))));
  }
  k.width = std::clamp(k.width, 2, kMaxKernelWidth);
  double betaOverWidth = 2.30;
  if (sigma == 2.0) {
    if (k.width == 2) betaOverWidth = 2.20;
    if (k.width == 3) betaOverWidth = 2.26;
    if (k.width == 4) betaOverWidth = 2.38;
  } else {
    betaOverWidth = 0.97 * M_PI * (1.0 - 1.0 / (2.0 * sigma));
  }
  k.beta = betaOverWidth * k.width;
  return k;
}

namespace {

// The fine grid's side for M modes at upsampling sigma with a kernel of width w.
int fineSide(int modes, double sigma, int width) {
  return nextSmoothSize(std::max(int(std::ceil(sigma * modes)), 2 * width));
}

// Seconds per kernel tap spread or interpolated, and per c log2 c of an FFT of c cells (fitted
// to bench/nufft_upsampling_bench; only their ratio matters for the choice).
constexpr double kTapSeconds = 1.0e-9;
constexpr double kKernelValueSeconds = 8.0e-9;
constexpr double kFftSeconds = 1.0e-9;

double modelledSeconds(int dims, const std::vector<int>& modes, double eps, double sigma, std::size_t points) {
  const EsKernel k = esKernelFor(eps, sigma);
  double cells = 1, taps = 1;
  for (int j = 0; j < dims; ++j) {
    cells *= fineSide(modes[j], sigma, k.width);
    taps *= k.width;
  }
  const double n = double(points);
  return n * (taps * kTapSeconds + dims * k.width * kKernelValueSeconds) + cells * std::log2(cells) * kFftSeconds;
}

}  // namespace

double chooseUpsampling(int dims, const std::vector<int>& modes, const NufftOptions& options) {
  if (options.upsampling != kNufftAutoUpsampling) return options.upsampling;
  if (options.eps < kNufftTightestLowUpsampling) return 2.0;
  std::size_t points = options.pointsHint;
  if (points == 0) {
    points = 1;
    for (int m : modes) points *= std::size_t(m);
  }
  const double wide = modelledSeconds(dims, modes, options.eps, 2.0, points);
  const double narrow = modelledSeconds(dims, modes, options.eps, 1.25, points);
  return narrow < wide ? 1.25 : 2.0;
}

double parseNufftUpsampling(const std::string& text, const std::string& key) {
  if (text == "auto") return kNufftAutoUpsampling;
  if (text == "2" || text == "2.0") return 2.0;
  if (text == "1.25") return 1.25;
  throw InputError(key + " '" + text + "': expected 2, 1.25 or auto");
}

std::string nufftUpsamplingName(double upsampling) {
  if (upsampling == kNufftAutoUpsampling) return "auto";
  std::ostringstream os;
  os << upsampling;
  return os.str();
}

EsKernelPolynomial EsKernelPolynomial::fit(const EsKernel& kernel, double tolerance) {
  EsKernelPolynomial p;
  p.kernel = kernel;
  p.width = kernel.width;
  const double half = kernel.width / 2.0;
  auto exactTap = [&](int t, double f) { return kernel((f + t) / half - 1.0); };
  // Checked on a grid 8x finer than any degree used, ends included.
  constexpr int kChecks = 8 * (kMaxDegree + 1);
  for (int degree = std::max(4, kernel.width); degree <= kMaxDegree; ++degree) {
    // Chebyshev interpolation in s = 2f - 1 at degree + 1 nodes, then the monomial coefficients
    // of each tap's interpolant (Chebyshev-to-power by the three-term recurrence).
    const int m = degree + 1;
    std::vector<double> coef(std::size_t(m) * p.width, 0.0);
    std::vector<double> cheb(m), tPrev(m), tCur(m), tNext(m);
    for (int t = 0; t < p.width; ++t) {
      for (int k = 0; k < m; ++k) {
        double c = 0;
        for (int i = 0; i < m; ++i) {
          const double theta = M_PI * (i + 0.5) / m;
          c += exactTap(t, 0.5 * (std::cos(theta) + 1.0)) * std::cos(k * theta);
        }
        cheb[k] = c * (k == 0 ? 1.0 : 2.0) / m;
      }
      // power[j] += cheb[k] * (coefficient of s^j in T_k).
      std::vector<double> power(m, 0.0);
      std::fill(tPrev.begin(), tPrev.end(), 0.0);
      std::fill(tCur.begin(), tCur.end(), 0.0);
      tPrev[0] = 1.0;  // T_0
      if (m > 1) tCur[1] = 1.0;  // T_1
      for (int j = 0; j < m; ++j) power[j] += cheb[0] * tPrev[j];
      for (int k = 1; k < m; ++k) {
        for (int j = 0; j < m; ++j) power[j] += cheb[k] * tCur[j];
        for (int j = 0; j < m; ++j) tNext[j] = (j > 0 ? 2.0 * tCur[j - 1] : 0.0) - tPrev[j];
        tPrev.swap(tCur);
        tCur.swap(tNext);
      }
      for (int j = 0; j < m; ++j) coef[std::size_t(degree - j) * p.width + t] = power[j];
    }
    p.degree = degree;
    p.coefficients = coef;
    double worst = 0;
    double out[kMaxKernelWidth];
    for (int c = 0; c <= kChecks; ++c) {
      const double f = std::min(double(c) / kChecks, std::nextafter(1.0, 0.0));
      p.taps(f, out);
      for (int t = 0; t < p.width; ++t) worst = std::max(worst, std::abs(out[t] - exactTap(t, f)));
    }
    p.maxError = worst;
    if (worst <= tolerance) return p;
  }
  p.exact = true;
  p.maxError = 0;
  return p;
}

void EsKernelPolynomial::taps(double f, double* out) const {
  if (exact) {
    const double half = width / 2.0;
    for (int t = 0; t < width; ++t) out[t] = kernel((f + t) / half - 1.0);
    return;
  }
  const double s = 2.0 * f - 1.0;
  const double* c = coefficients.data();
  for (int t = 0; t < width; ++t) out[t] = c[t];
  for (int d = 1; d <= degree; ++d) {
    const double* row = c + std::size_t(d) * width;
    for (int t = 0; t < width; ++t) out[t] = out[t] * s + row[t];
  }
}

// Kernel widths up to this one are compiled in (2..8: sigma 2 up to eps 1e-7, sigma 1.25 up to
// about 1e-4, the optimizer's and most spectra's); a wider kernel runs the same code with the
// width read at run time (measured: compiling width 10 in made 3D spreading 1.3x slower).
constexpr int kMaxCompiledKernelWidth = 8;

// Calls f(std::integral_constant<int, w>()) for a compiled-in kernel width w, and
// f(std::integral_constant<int, 0>()) (the width read from the plan) for the others: the
// spreader and interpolator pick their width once per call here.
template <int K = 2, typename F>
void withKernelWidth(int w, F&& f) {
  if constexpr (K > kMaxCompiledKernelWidth) {
    f(std::integral_constant<int, 0>());
  } else {
    if (w == K) f(std::integral_constant<int, K>());
    else withKernelWidth<K + 1>(w, std::forward<F>(f));
  }
}

// Tap arrays of a width-KW function (KW = 0: any width).
template <int KW>
constexpr int kTaps = KW > 0 ? KW : kMaxKernelWidth;

// EsKernelPolynomial::taps with the width fixed at compile time (the same operations in the same
// order, so the same values); W = 0: the plan's width, by EsKernelPolynomial::taps itself.
template <int W>
void kernelTaps(const EsKernelPolynomial& p, double f, double* out) {
  if (W == 0 || p.exact) {
    p.taps(f, out);
    return;
  }
  const double s = 2.0 * f - 1.0;
  const double* c = p.coefficients.data();
  for (int t = 0; t < W; ++t) out[t] = c[t];
  for (int d = 1; d <= p.degree; ++d) {
    const double* row = c + std::size_t(d) * W;
    for (int t = 0; t < W; ++t) out[t] = out[t] * s + row[t];
  }
}

// p[0..n) += scale * k[0..n) for a contiguous run of grid cells, in GCC vector types of 4 and 2
// doubles (2 or 1 instructions each, by the ISA in use): left to itself the compiler keeps
// these short, odd-length loops scalar. Element for element the same products and sums, so the
// same results as the plain loop; complex grids take the plain loop.
typedef double Double4 __attribute__((vector_size(32)));
typedef double Double2 __attribute__((vector_size(16)));

template <int n>
inline void addScaledRun(double* p, double scale, const double* k) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    Double4 a, b;
    std::memcpy(&a, p + i, sizeof a);
    std::memcpy(&b, k + i, sizeof b);
    a += scale * b;
    std::memcpy(p + i, &a, sizeof a);
  }
  if (n - i >= 2) {
    Double2 a, b;
    std::memcpy(&a, p + i, sizeof a);
    std::memcpy(&b, k + i, sizeof b);
    a += scale * b;
    std::memcpy(p + i, &a, sizeof a);
    i += 2;
  }
  if (i < n) p[i] += scale * k[i];
}

template <int n>
inline void addScaledRun(Complex* p, Complex scale, const double* k) {
  for (int i = 0; i < n; ++i) p[i] += scale * k[i];
}

// Points whose weights the spreader gathers at once (through the sort permutation), and how many
// points ahead the interpolator prefetches the output it writes through it.
constexpr std::size_t kGatherChunk = 256;
constexpr std::size_t kPrefetchAhead = 16;

// Enough slabs to keep 2 x 8 threads busy in each parity pass.
constexpr int kNufftSlabs = 32;

// Points per parallel work item of the interpolator.
constexpr std::size_t kInterpolationChunk = 4096;

// The spreading and interpolation loops, compiled twice: for the baseline x86-64 ISA and, on
// CPUs that have it, for AVX2 (4 doubles per vector instead of 2), picked when a plan is made
// (nufftInstructionSet). Both are flattened (every callee inlined into them: no function
// compiled for AVX2 is shared with the baseline code, and both inline the same code) and the
// AVX2 one uses no FMA: the same operations in the same order, so the results are bit-identical
// on either path.
template <typename V>
using SpreadFunction = void (*)(const NufftPlan::Impl&, std::size_t, std::size_t, const V*, V*);
using InterpolateFunction = void (*)(const NufftPlan::Impl&, std::size_t, std::size_t, const Complex*, Complex*);
// The versions a plan uses, picked at construction (nufftInstructionSet).
struct NufftLoops {
  SpreadFunction<double> spreadReal;
  SpreadFunction<Complex> spreadComplex;
  InterpolateFunction interpolate;
};
NufftLoops nufftLoopsFor(const std::string& instructionSet);

struct NufftPlan::Impl {
  int D = 0, W = 0;
  NufftLoops loops;
  double halfWidth = 0;
  EsKernel kernel;
  EsKernelPolynomial polynomial;  // the kernel's taps by Horner's rule (nufft.h)
  std::vector<int> fine, modes, radius;
  std::vector<std::size_t> stride;                 // C-order strides of the fine grid
  std::vector<std::vector<double>> correction;      // per axis: 1 / (n_j phihat_j(nu))
  std::size_t count = 0;                            // points
  std::vector<double> sorted;                       // count x D, bin-sorted
  std::vector<uint32_t> original;                   // sorted position -> original index
  std::vector<std::size_t> slabStart;               // S + 1 boundaries into `sorted`
  FftBuffer<double> realGrid;
  FftBuffer<Complex> complexGrid, fftOut;
  // With NufftOptions::reuseFootprints: every sorted point's kernel weights and grid indices,
  // computed once by setPoints (count x D x W each), for plans that transform the same points
  // with many weight vectors.
  std::vector<double> kerCache;
  std::vector<int> idxCache;
  // setPoints' sort temporaries (about 43 MB for 1e6 points in 2D), kept between calls so that
  // repeated calls neither reallocate nor first-touch them: the optimizer calls setPoints for
  // every projection on every evaluation.
  std::vector<double> wrapped;
  std::vector<std::size_t> key, offsets;

  // The kernel width is a template parameter from here on (dispatched once per call by
  // withKernelWidth): every tap loop has a fixed trip count the compiler unrolls and vectorizes.
  template <int KW>
  void cachedFootprint(std::size_t i, int (*idx)[kTaps<KW>], double (*ker)[kTaps<KW>]) const {
    const int w = KW > 0 ? KW : W;
    if (kerCache.empty()) {
      footprint<KW>(&sorted[i * D], idx, ker);
      return;
    }
    const std::size_t base = i * std::size_t(D) * w;
    for (int j = 0; j < D; ++j)
      for (int t = 0; t < w; ++t) {
        ker[j][t] = kerCache[base + std::size_t(j) * w + t];
        idx[j][t] = idxCache[base + std::size_t(j) * w + t];
      }
  }

  // Kernel weights and wrapped grid indices of one point along each axis.
  template <int KW>
  void footprint(const double* x, int (*idx)[kTaps<KW>], double (*ker)[kTaps<KW>]) const {
    const int w = KW > 0 ? KW : W;
    for (int j = 0; j < D; ++j) {
      const double u = x[j] * fine[j];
      const int l0 = int(std::ceil(u - halfWidth));
      // The first tap sits f cells past u - w/2: f in [0, 1).
      kernelTaps<KW>(polynomial, std::clamp(double(l0) - (u - halfWidth), 0.0, std::nextafter(1.0, 0.0)), ker[j]);
      // u is in [0, fine): l0 >= -w/2 and l0 + w - 1 < fine + w/2, one wrap at most.
      for (int t = 0; t < w; ++t) {
        int l = l0 + t;
        if (l < 0) l += fine[j];
        else if (l >= fine[j]) l -= fine[j];
        idx[j][t] = l;
      }
    }
  }

  template <int KW, typename V>
  void spreadRange(std::size_t begin, std::size_t end, const V* weights, V* grid) const {
    const int w = KW > 0 ? KW : W;
    int idx[4][kTaps<KW>];
    double ker[4][kTaps<KW>];
    // The weights are read in sorted order through the permutation: a cache miss per point
    // that the long spreading loop cannot overlap (half the 2D spreading time for 1e6 random
    // points), so each chunk of points gathers its weights first in a tight loop that can.
    V chunk[kGatherChunk];
    for (std::size_t i = begin; i < end; ++i) {
      if (weights && (i - begin) % kGatherChunk == 0) {
        const std::size_t last = std::min(end, i + kGatherChunk);
        for (std::size_t k = i; k < last; ++k) chunk[k - i] = weights[original[k]];
      }
      cachedFootprint<KW>(i, idx, ker);
      const V v = weights ? chunk[(i - begin) % kGatherChunk] : V(1.0);
      // The innermost axis' taps are contiguous unless they wrap: then the inner loop is a
      // unit-stride run the compiler vectorizes (same operations, same order: bit-identical).
      const int first = idx[D - 1][0];
      const bool run = idx[D - 1][w - 1] == first + w - 1;
      if (D == 1) {
        for (int a = 0; a < w; ++a) grid[idx[0][a]] += v * ker[0][a];
      } else if (D == 2) {
        for (int a = 0; a < w; ++a) {
          V* row = grid + idx[0][a] * stride[0];
          const V va = v * ker[0][a];
          if (run) {
            V* p = row + first;
            if constexpr (KW > 0) addScaledRun<KW>(p, va, ker[1]);
            else for (int b = 0; b < w; ++b) p[b] += va * ker[1][b];
          } else {
            for (int b = 0; b < w; ++b) row[idx[1][b]] += va * ker[1][b];
          }
        }
      } else if (D == 3) {
        for (int a = 0; a < w; ++a)
          for (int b = 0; b < w; ++b) {
            V* row = grid + idx[0][a] * stride[0] + idx[1][b] * stride[1];
            const V vb = v * (ker[0][a] * ker[1][b]);
            if (run) {
              V* p = row + first;
              if constexpr (KW > 0) addScaledRun<KW>(p, vb, ker[2]);
              else for (int c = 0; c < w; ++c) p[c] += vb * ker[2][c];
            } else {
              for (int c = 0; c < w; ++c) row[idx[2][c]] += vb * ker[2][c];
            }
          }
      } else {
        for (int a = 0; a < w; ++a)
          for (int b = 0; b < w; ++b)
            for (int c = 0; c < w; ++c) {
              V* row = grid + idx[0][a] * stride[0] + idx[1][b] * stride[1] + idx[2][c] * stride[2];
              const V vc = v * (ker[0][a] * ker[1][b] * ker[2][c]);
              if (run) {
                V* p = row + first;
                if constexpr (KW > 0) addScaledRun<KW>(p, vc, ker[3]);
                else for (int e = 0; e < w; ++e) p[e] += vc * ker[3][e];
              } else {
                for (int e = 0; e < w; ++e) row[idx[3][e]] += vc * ker[3][e];
              }
            }
      }
    }
  }

  // The sorted points begin..end spread onto the grid, the kernel width dispatched once.
  template <typename V>
  void spreadPoints(std::size_t begin, std::size_t end, const V* weights, V* grid) const {
    withKernelWidth(W, [&](auto width) { spreadRange<decltype(width)::value>(begin, end, weights, grid); });
  }

  // Race-free parallel spreading: even slabs, then odd slabs (see nufft.h).
  template <typename V>
  void spread(const V* weights, V* grid) const {
    SpreadFunction<V> slab;
    if constexpr (std::is_same_v<V, double>) slab = loops.spreadReal;
    else slab = loops.spreadComplex;
    const int S = int(slabStart.size()) - 1;
    if (S == 1) {
      slab(*this, 0, count, weights, grid);
      return;
    }
    for (int parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
      for (int s = parity; s < S; s += 2) slab(*this, slabStart[s], slabStart[s + 1], weights, grid);
    }
  }

  template <int KW>
  Complex interpolate(const double* x, const Complex* grid) const {
    const int w = KW > 0 ? KW : W;
    // (D >= 1 always and footprint fills axes 0..D-1; initialized so the compiler, which sees
    // all four axes' loops once flattened, need not prove it)
    int idx[4][kTaps<KW>] = {};
    double ker[4][kTaps<KW>] = {};
    footprint<KW>(x, idx, ker);
    // As in spreading: a unit-stride inner run unless the innermost taps wrap.
    const int first = idx[D - 1][0];
    const bool run = idx[D - 1][w - 1] == first + w - 1;
    Complex sum = 0.0;
    if (D == 1) {
      for (int a = 0; a < w; ++a) sum += grid[idx[0][a]] * ker[0][a];
    } else if (D == 2) {
      for (int a = 0; a < w; ++a) {
        const Complex* row = grid + idx[0][a] * stride[0];
        Complex s = 0.0;
        if (run) {
          const Complex* p = row + first;
          for (int b = 0; b < w; ++b) s += p[b] * ker[1][b];
        } else {
          for (int b = 0; b < w; ++b) s += row[idx[1][b]] * ker[1][b];
        }
        sum += s * ker[0][a];
      }
    } else if (D == 3) {
      for (int a = 0; a < w; ++a)
        for (int b = 0; b < w; ++b) {
          const Complex* row = grid + idx[0][a] * stride[0] + idx[1][b] * stride[1];
          Complex s = 0.0;
          if (run) {
            const Complex* p = row + first;
            for (int c = 0; c < w; ++c) s += p[c] * ker[2][c];
          } else {
            for (int c = 0; c < w; ++c) s += row[idx[2][c]] * ker[2][c];
          }
          sum += s * (ker[0][a] * ker[1][b]);
        }
    } else {
      for (int a = 0; a < w; ++a)
        for (int b = 0; b < w; ++b)
          for (int c = 0; c < w; ++c) {
            const Complex* row =
                grid + idx[0][a] * stride[0] + idx[1][b] * stride[1] + idx[2][c] * stride[2];
            Complex s = 0.0;
            if (run) {
              const Complex* p = row + first;
              for (int e = 0; e < w; ++e) s += p[e] * ker[3][e];
            } else {
              for (int e = 0; e < w; ++e) s += row[idx[3][e]] * ker[3][e];
            }
            sum += s * (ker[0][a] * ker[1][b] * ker[2][c]);
          }
    }
    return sum;
  }

  // The sorted points begin..end interpolated, each written to its original position.
  void interpolatePoints(std::size_t begin, std::size_t end, const Complex* grid, Complex* out) const {
    withKernelWidth(W, [&](auto width) {
      constexpr int K = decltype(width)::value;
      for (std::size_t i = begin; i < end; ++i) {
        // As in spreading: the writes go through the permutation, so fetch their lines ahead.
        if (i + kPrefetchAhead < count) __builtin_prefetch(&out[original[i + kPrefetchAhead]], 1);
        out[original[i]] = interpolate<K>(&sorted[i * D], grid);
      }
    });
  }

  // Every sorted point's interpolated value, in parallel chunks of points.
  void interpolateAll(const Complex* grid, Complex* out) const {
    const InterpolateFunction range = loops.interpolate;
    const std::size_t chunks = (count + kInterpolationChunk - 1) / kInterpolationChunk;
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c)
      range(*this, c * kInterpolationChunk, std::min(count, (c + 1) * kInterpolationChunk), grid, out);
  }

  // The footprints setPoints keeps with NufftOptions::reuseFootprints.
  void cacheFootprints() {
    withKernelWidth(W, [&](auto width) {
      constexpr int K = decltype(width)::value;
      const int w = K > 0 ? K : W;
      const std::size_t per = std::size_t(D) * w;
      kerCache.resize(count * per);
      idxCache.resize(count * per);
      int idx[4][kTaps<K>];
      double ker[4][kTaps<K>];
      for (std::size_t i = 0; i < count; ++i) {
        footprint<K>(&sorted[i * D], idx, ker);
        for (int j = 0; j < D; ++j)
          for (int t = 0; t < w; ++t) {
            kerCache[i * per + std::size_t(j) * w + t] = ker[j][t];
            idxCache[i * per + std::size_t(j) * w + t] = idx[j][t];
          }
      }
    });
  }

  // Per axis j and frequency nu (index nu + R_j): the fine-grid offsets of nu and of -nu, with the
  // full grid's strides and with the half grid's (r2c output: the last axis keeps n/2 + 1).
  struct ModeOffsets {
    std::vector<std::vector<std::size_t>> at, mirror;
  };
  ModeOffsets fullOffsets, halfOffsets;

  void makeModeOffsets() {
    std::vector<std::size_t> halfStride(D, 1);
    for (int j = D - 2; j >= 0; --j)
      halfStride[j] = halfStride[j + 1] * std::size_t(j + 1 == D - 1 ? fine[j + 1] / 2 + 1 : fine[j + 1]);
    for (ModeOffsets* o : {&fullOffsets, &halfOffsets}) {
      const std::vector<std::size_t>& st = o == &fullOffsets ? stride : halfStride;
      o->at.assign(D, {});
      o->mirror.assign(D, {});
      for (int j = 0; j < D; ++j)
        for (int nu = -radius[j]; nu <= radius[j]; ++nu) {
          o->at[j].push_back(std::size_t(nu < 0 ? nu + fine[j] : nu) * st[j]);
          o->mirror[j].push_back(std::size_t(nu > 0 ? fine[j] - nu : -nu) * st[j]);
        }
    }
  }

  // Visits every mode m (first axis fastest) with its fine-grid index, its mirror's fine index
  // (for -nu), both in the full or the half (r2c) layout, its last axis' frequency and its
  // deconvolution factor (the product over axes, in axis order). The modes' first axis is the
  // grid's slowest, so walking m in order would touch a new grid cache line at every mode: the
  // walk goes in tiles of kModeTile x kModeTile over the first and last axes instead, in
  // parallel over tiles (each mode is visited once and computed alone: the order changes no
  // result).
  template <typename F>
  void forEachMode(const ModeOffsets& offsets, F&& f) const {
    auto visit = [&](const int* index, std::size_t m) {
      std::size_t fineIdx = 0, mirrorIdx = 0;
      double factor = 1.0;
      for (int j = 0; j < D; ++j) {
        fineIdx += offsets.at[j][index[j]];
        mirrorIdx += offsets.mirror[j][index[j]];
        factor *= correction[j][index[j]];
      }
      f(m, fineIdx, mirrorIdx, index[D - 1] - radius[D - 1], factor);
    };
    if (D == 1) {
#pragma omp parallel for schedule(static)
      for (int i = 0; i < modes[0]; ++i) visit(&i, std::size_t(i));
      return;
    }
    constexpr int kModeTile = 16;
    const int last = D - 1;
    std::size_t modeStride[4] = {1, 0, 0, 0}, middle = 1;
    for (int j = 1; j < D; ++j) modeStride[j] = modeStride[j - 1] * std::size_t(modes[j - 1]);
    for (int j = 1; j < last; ++j) middle *= std::size_t(modes[j]);
    const std::size_t tilesFirst = std::size_t((modes[0] + kModeTile - 1) / kModeTile);
    const std::size_t tilesLast = std::size_t((modes[last] + kModeTile - 1) / kModeTile);
    const std::size_t items = middle * tilesFirst * tilesLast;
#pragma omp parallel for schedule(static)
    for (std::size_t item = 0; item < items; ++item) {
      const int tileLast = int(item % tilesLast);
      std::size_t rest = item / tilesLast;
      const int tileFirst = int(rest % tilesFirst);
      rest /= tilesFirst;
      int index[4] = {0, 0, 0, 0};  // nu_j + R_j
      std::size_t mMiddle = 0;
      for (int j = 1; j < last; ++j) {
        index[j] = int(rest % modes[j]);
        rest /= modes[j];
        mMiddle += std::size_t(index[j]) * modeStride[j];
      }
      const int lastEnd = std::min(modes[last], (tileLast + 1) * kModeTile);
      const int firstEnd = std::min(modes[0], (tileFirst + 1) * kModeTile);
      for (index[last] = tileLast * kModeTile; index[last] < lastEnd; ++index[last])
        for (index[0] = tileFirst * kModeTile; index[0] < firstEnd; ++index[0])
          visit(index, std::size_t(index[0]) + mMiddle + std::size_t(index[last]) * modeStride[last]);
    }
  }
};

namespace {

bool cpuHasAvx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

template <typename V>
__attribute__((flatten)) void spreadBaseline(const NufftPlan::Impl& im, std::size_t begin, std::size_t end, const V* weights, V* grid) {
  im.spreadPoints(begin, end, weights, grid);
}
__attribute__((flatten)) void interpolateBaseline(const NufftPlan::Impl& im, std::size_t begin, std::size_t end, const Complex* grid, Complex* out) {
  im.interpolatePoints(begin, end, grid, out);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define ANISAMP_NUFFT_AVX2 1
template <typename V>
__attribute__((target("avx2"), flatten)) void spreadAvx2(const NufftPlan::Impl& im, std::size_t begin, std::size_t end,
                                                         const V* weights, V* grid) {
  im.spreadPoints(begin, end, weights, grid);
}
__attribute__((target("avx2"), flatten)) void interpolateAvx2(const NufftPlan::Impl& im, std::size_t begin, std::size_t end,
                                                              const Complex* grid, Complex* out) {
  im.interpolatePoints(begin, end, grid, out);
}
#endif

}  // namespace

NufftLoops nufftLoopsFor(const std::string& instructionSet) {
#ifdef ANISAMP_NUFFT_AVX2
  if (instructionSet == "avx2") return {&spreadAvx2<double>, &spreadAvx2<Complex>, &interpolateAvx2};
#endif
  (void)instructionSet;
  return {&spreadBaseline<double>, &spreadBaseline<Complex>, &interpolateBaseline};
}

std::string nufftInstructionSet() {
  const char* forced = std::getenv("ANISAMP_NUFFT_ISA");
  const std::string choice = forced ? forced : "";
  if (choice == "baseline") return "baseline";
  if (!choice.empty() && choice != "auto")
    throw InputError("ANISAMP_NUFFT_ISA '" + choice + "': expected baseline or auto");
#ifdef ANISAMP_NUFFT_AVX2
  if (cpuHasAvx2()) return "avx2";
#endif
  return "baseline";
}

NufftPlan::NufftPlan(int dims, std::vector<int> modes, const NufftOptions& options)
    : dims_(dims), modes_(std::move(modes)), options_(options), impl_(nullptr) {
  validateNufftOptions(options_);
  if (dims_ < 1 || dims_ > 4 || int(modes_.size()) != dims_)
    throw InputError("nufft: dimension " + std::to_string(dims_) + " is not supported (1..4)");
  options_.upsampling = chooseUpsampling(dims_, modes_, options_);
  kernel_ = esKernelFor(options_.eps, options_.upsampling);
  // Owned here until the plan is complete: a rejected option never leaks it.
  std::unique_ptr<Impl> owned(new Impl);
  Impl& im = *owned;
  im.D = dims_;
  im.W = kernel_.width;
  im.loops = nufftLoopsFor(nufftInstructionSet());
  im.halfWidth = kernel_.width / 2.0;
  im.kernel = kernel_;
  // kNufftKernelFitFraction of eps: the taps' error stays well inside the transform's (nufft.h).
  im.polynomial = EsKernelPolynomial::fit(kernel_, kNufftKernelFitFraction * options_.eps);
  im.modes = modes_;
  modeCount_ = 1;
  for (int j = 0; j < dims_; ++j) {
    if (modes_[j] < 1 || modes_[j] % 2 == 0)
      throw InputError("nufft: mode count " + std::to_string(modes_[j]) + " must be odd (2R+1)");
    im.radius.push_back(modes_[j] / 2);
    fine_.push_back(fineSide(modes_[j], options_.upsampling, kernel_.width));
    modeCount_ *= std::size_t(modes_[j]);
  }
  im.fine = fine_;
  // In 2D and up each line of the last axis is stored one cell longer (an odd length, the fine
  // sides being even): FFTW_ESTIMATE's complex plans thrash the cache at power-of-two strides
  // (fft.h). The padding cell is zeroed with the grid and never spread into or read.
  storage_ = dims_ >= 2 ? fine_.back() + 1 : fine_.back();
  im.stride.assign(dims_, 1);
  for (int j = dims_ - 2; j >= 0; --j)
    im.stride[j] = im.stride[j + 1] * std::size_t(j + 1 == dims_ - 1 ? storage_ : fine_[j + 1]);
  fineCount_ = im.stride[0] * std::size_t(fine_[0]);
  // Deconvolution factors: phihat(nu) = alpha int_{-1}^{1} phi(z) cos(2 pi nu alpha z) dz with
  // alpha = (w/2) / n the kernel's half-width on the torus.
  im.correction.resize(dims_);
  for (int j = 0; j < dims_; ++j) {
    const double alpha = im.halfWidth / fine_[j];
    im.correction[j].resize(modes_[j]);
    for (int nu = 0; nu <= im.radius[j]; ++nu) {
      auto integrand = [&](double z) { return kernel_(z) * std::cos(2.0 * M_PI * nu * alpha * z); };
      // Fixed 61-point Gauss-Kronrod rules on 8 pieces of [0, 1], the last pieces shorter
      // where sqrt(1 - z^2) bends: converged to ~1e-16 for every width and frequency used.
      static const double cuts[] = {0.0, 0.3, 0.55, 0.75, 0.88, 0.95, 0.985, 0.997, 1.0};
      double half = 0.0;
      for (int c = 0; c < 8; ++c)
        half += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
            integrand, cuts[c], cuts[c + 1], 0, 0.0);
      const double phihat = 2.0 * alpha * half;
      const double c = 1.0 / (fine_[j] * phihat);
      im.correction[j][im.radius[j] + nu] = c;
      im.correction[j][im.radius[j] - nu] = c;
    }
  }
  im.makeModeOffsets();
  std::vector<int> half = fine_;
  half.back() = fine_.back() / 2 + 1;
  halfCount_ = 1;
  for (int h : half) halfCount_ *= std::size_t(h);
  impl_ = owned.release();
}

NufftPlan::~NufftPlan() { delete impl_; }

void NufftPlan::setPoints(const double* points, std::size_t n) {
  Impl& im = *impl_;
  const int D = dims_;
  im.count = n;
  // Slabs along axis 0, at least w cells thick, an even number of them (see nufft.h). Their
  // count does not depend on the thread count: the sort order, and so the order in which each
  // cell accumulates, is the same on any number of threads (bit-identical results).
  int S = std::min(fine_[0] / im.W, kNufftSlabs);
  S -= S % 2;
  if (S < 2) S = 1;
  const int thickness = fine_[0] / S;
  // Sort key: slab, then 8-cell blocks in every axis (cache locality while spreading).
  std::vector<std::size_t> blocks(D);
  std::size_t blockCount = 1;
  for (int j = 0; j < D; ++j) {
    blocks[j] = std::size_t((fine_[j] + 7) / 8);
    blockCount *= blocks[j];
  }
  std::vector<double>& wrapped = im.wrapped;
  std::vector<std::size_t>& key = im.key;
  wrapped.resize(n * D);
  key.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t b = 0;
    for (int j = 0; j < D; ++j) {
      const double x = wrap01(points[k * D + j]);
      wrapped[k * D + j] = x;
      const std::size_t cell = std::min<std::size_t>(fine_[j] - 1, std::size_t(x * fine_[j]));
      b = b * blocks[j] + cell / 8;
    }
    const std::size_t cell0 = std::min<std::size_t>(fine_[0] - 1, std::size_t(wrapped[k * D] * fine_[0]));
    const std::size_t slab = std::min<std::size_t>(S - 1, cell0 / thickness);
    key[k] = slab * blockCount + b;
  }
  // Counting sort by key (stable: deterministic order within a bin).
  std::vector<std::size_t>& offsets = im.offsets;
  offsets.assign(std::size_t(S) * blockCount + 1, 0);
  for (std::size_t k = 0; k < n; ++k) offsets[key[k] + 1]++;
  for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  im.slabStart.resize(S + 1);
  for (int s = 0; s <= S; ++s) im.slabStart[s] = offsets[std::size_t(s) * blockCount];
  im.sorted.resize(n * D);
  im.original.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t pos = offsets[key[k]]++;
    im.original[pos] = uint32_t(k);
    for (int j = 0; j < D; ++j) im.sorted[pos * D + j] = wrapped[k * D + j];
  }
  im.kerCache.clear();
  im.idxCache.clear();
  if (options_.reuseFootprints) im.cacheFootprints();
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point& mark) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - mark).count();
  mark = now;
  return s;
}

}  // namespace

void NufftPlan::type1(const double* realWeights, Complex* out) {
  Impl& im = *impl_;
  auto mark = std::chrono::steady_clock::now();
  if (im.realGrid.size() != fineCount_) im.realGrid = FftBuffer<double>(fineCount_);
  im.realGrid.zero();
  im.spread(realWeights, im.realGrid.data());
  phases_.points = secondsSince(mark);
  if (im.fftOut.size() < halfCount_) im.fftOut = FftBuffer<Complex>(halfCount_);
  fftForwardRealToComplex(fine_, im.realGrid.data(), im.fftOut.data(), options_.planning, storage_);
  phases_.fft = secondsSince(mark);
  // r2c keeps the last axis' non-negative half; F(-nu) = conj(F(nu)) for real weights.
  const Complex* f = im.fftOut.data();
  im.forEachMode(im.halfOffsets, [&](std::size_t m, std::size_t idx, std::size_t mirror, int lastNu, double c) {
    out[m] = lastNu >= 0 ? f[idx] * c : std::conj(f[mirror]) * c;
  });
  phases_.modes = secondsSince(mark);
}

void NufftPlan::type1(const Complex* weights, Complex* out) {
  Impl& im = *impl_;
  auto mark = std::chrono::steady_clock::now();
  if (im.complexGrid.size() != fineCount_) im.complexGrid = FftBuffer<Complex>(fineCount_);
  im.complexGrid.zero();
  im.spread(weights, im.complexGrid.data());
  phases_.points = secondsSince(mark);
  if (im.fftOut.size() < fineCount_) im.fftOut = FftBuffer<Complex>(fineCount_);
  fftForwardComplex(fine_, im.complexGrid.data(), im.fftOut.data(), options_.planning, storage_);
  phases_.fft = secondsSince(mark);
  const Complex* f = im.fftOut.data();
  im.forEachMode(im.fullOffsets, [&](std::size_t m, std::size_t idx, std::size_t, int, double c) { out[m] = f[idx] * c; });
  phases_.modes = secondsSince(mark);
}

void NufftPlan::type2(const Complex* modes, Complex* out) {
  Impl& im = *impl_;
  auto mark = std::chrono::steady_clock::now();
  if (im.complexGrid.size() != fineCount_) im.complexGrid = FftBuffer<Complex>(fineCount_);
  im.complexGrid.zero();
  Complex* g = im.complexGrid.data();
  im.forEachMode(im.fullOffsets, [&](std::size_t m, std::size_t idx, std::size_t, int, double c) { g[idx] = modes[m] * c; });
  phases_.modes = secondsSince(mark);
  if (im.fftOut.size() < fineCount_) im.fftOut = FftBuffer<Complex>(fineCount_);
  fftBackwardComplex(fine_, im.complexGrid.data(), im.fftOut.data(), options_.planning, storage_);
  phases_.fft = secondsSince(mark);
  const Complex* grid = im.fftOut.data();
  im.interpolateAll(grid, out);
  phases_.points = secondsSince(mark);
}

}  // namespace anisamp
