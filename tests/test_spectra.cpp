// Spectrum engine: nufft against direct sums at every tolerance, adjointness, closed forms, and
// the numerically hard cases, each a named test.
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <complex>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/sampler.h"
#include "spectra/direct.h"
#include "spectra/fft.h"
#include "spectra/frequency_list.h"
#include "spectra/nufft.h"
#include "spectra/spectrum.h"
#include "test_util.h"

namespace anisamp {
namespace {

// Reference: one sincos per point and frequency, long double accumulation.
std::vector<Complex> bruteForceSums(const std::vector<double>& pts, int d, int radius) {
  const int side = 2 * radius + 1;
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= side;
  std::vector<Complex> out(total);
  const std::size_t n = pts.size() / d;
  std::vector<int> nu(d);
  for (std::size_t m = 0; m < total; ++m) {
    std::size_t rest = m;
    for (int j = 0; j < d; ++j) {
      nu[j] = int(rest % side) - radius;
      rest /= side;
    }
    long double sr = 0, si = 0;
    for (std::size_t p = 0; p < n; ++p) {
      long double ph = 0;
      for (int j = 0; j < d; ++j) ph += (long double)nu[j] * pts[p * d + j];
      ph -= std::floor(ph);
      sr += std::cos(-2.0L * M_PIl * ph);
      si += std::sin(-2.0L * M_PIl * ph);
    }
    out[m] = Complex(double(sr), double(si));
  }
  return out;
}

double relativeL2(const std::vector<Complex>& a, const std::vector<Complex>& ref) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += std::norm(a[i] - ref[i]);
    den += std::norm(ref[i]);
  }
  return std::sqrt(num / den);
}

std::vector<double> randomPoints(std::size_t n, int d, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> p(n * d);
  for (auto& v : p) v = rng.uniform();
  return p;
}

std::vector<double> clusteredPoints(std::size_t n, int d, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> p(n * d);
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < d; ++j) p[k * d + j] = 0.3 + 0.01 * rng.uniform();  // one tight cluster
  return p;
}

std::vector<double> latticePoints(int m, int d) {
  std::size_t n = 1;
  for (int j = 0; j < d; ++j) n *= m;
  std::vector<double> p(n * d);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t rest = k;
    for (int j = 0; j < d; ++j) {
      p[k * d + j] = double(rest % m) / m;
      rest /= m;
    }
  }
  return p;
}

std::vector<Complex> nufftSums(const std::vector<double>& pts, int d, int radius, double eps,
                               double sigma = 2.0) {
  NufftOptions o;
  o.eps = eps;
  o.upsampling = sigma;
  o.planning = FftPlanning::Estimate;
  NufftPlan plan(d, std::vector<int>(d, 2 * radius + 1), o);
  plan.setPoints(pts.data(), pts.size() / d);
  std::vector<Complex> out(plan.modeCount());
  plan.type1(static_cast<const double*>(nullptr), out.data());
  return out;
}

std::vector<Complex> directSums(const std::vector<double>& pts, int d, int radius) {
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= 2 * radius + 1;
  std::vector<Complex> out(total);
  directDenseSums(pts.data(), pts.size() / d, d, std::vector<int>(d, 2 * radius + 1), out.data());
  return out;
}

// Tolerance the issue states for nufft: relative l2 error within 10 eps.
constexpr double kNufftClearance = 10.0;
// Direct sums against the long-double brute force.
constexpr double kDirectTolerance = 1e-12;

TEST(DirectSums, MatchBruteForceInEveryDimension) {
  for (int d : {1, 2, 3, 4}) {
    const int radius = d == 1 ? 300 : (d == 2 ? 70 : (d == 3 ? 6 : 3));  // 2R+1 > kReseedInterval: re-seeds
    auto pts = randomPoints(300, d, 3 + d);
    double err = relativeL2(directSums(pts, d, radius), bruteForceSums(pts, d, radius));
    EXPECT_LT(err, kDirectTolerance) << "d=" << d;
  }
}

TEST(DirectSums, ListMatchesDenseGrid) {
  auto pts = randomPoints(200, 3, 9);
  auto dense = directSums(pts, 3, 4);
  std::vector<int> freqs = {0, 0, 0, 1, -2, 3, -4, 4, 4, 2, 0, -1};
  std::vector<Complex> list(4);
  directListSums(pts.data(), 200, 3, freqs, list.data());
  for (int i = 0; i < 4; ++i) {
    std::size_t m = 0, stride = 1;
    for (int j = 0; j < 3; ++j, stride *= 9) m += (freqs[i * 3 + j] + 4) * stride;
    EXPECT_LT(std::abs(list[i] - dense[m]), 1e-11) << i;
  }
}

TEST(Nufft, Type1MatchesDirectWithin10EpsForEveryToleranceAndDimension) {
  for (int d : {1, 2, 3, 4}) {
    const int radius = d == 1 ? 300 : (d == 2 ? 40 : (d == 3 ? 8 : 4));
    const std::size_t n = d == 4 ? 400 : 2000;
    const std::vector<std::pair<std::string, std::vector<double>>> sets = {
        {"random", randomPoints(n, d, 17)},
        {"clustered", clusteredPoints(n, d, 18)},
        {"lattice", latticePoints(d == 1 ? 1000 : (d == 2 ? 40 : (d == 3 ? 12 : 5)), d)}};
    for (const auto& [name, pts] : sets) {
      auto ref = directSums(pts, d, radius);
      for (double eps : {1e-2, 1e-3, 1e-6, 1e-9, 1e-12}) {
        for (double sigma : {2.0, 1.25}) {
          if (sigma < 2.0 && eps < kNufftTightestLowUpsampling) continue;  // rejected, see below
          double err = relativeL2(nufftSums(pts, d, radius, eps, sigma), ref);
          EXPECT_LT(err, kNufftClearance * eps)
              << name << " d=" << d << " eps=" << eps << " sigma=" << sigma << " err=" << err;
        }
      }
    }
  }
}

// upsampling = auto: the plan resolves it to one of the two tested sigmas, by a model whose
// choice only moves time; the auto plan must meet eps exactly as the chosen sigma does.
TEST(Nufft, AutoUpsamplingPicksATestedSigmaAndMeetsEps) {
  struct Case { int d; std::size_t n; int radius; double eps; };
  for (const Case& c : {Case{4, 3000, 6, 1e-3}, Case{2, 20000, 16, 1e-6}, Case{2, 500, 40, 1e-3},
                        Case{3, 2000, 8, 1e-9}, Case{2, 2000, 20, 1e-11}}) {
    auto pts = randomPoints(c.n, c.d, 900 + c.d);
    NufftOptions o;
    o.eps = c.eps;
    o.upsampling = kNufftAutoUpsampling;
    o.pointsHint = c.n;
    o.planning = FftPlanning::Estimate;
    NufftPlan plan(c.d, std::vector<int>(c.d, 2 * c.radius + 1), o);
    const double sigma = plan.upsampling();
    EXPECT_TRUE(sigma == 2.0 || sigma == 1.25) << "d=" << c.d << " sigma=" << sigma;
    if (c.eps < kNufftTightestLowUpsampling) {
      EXPECT_EQ(sigma, 2.0) << "eps " << c.eps << " needs sigma 2";
    }
    plan.setPoints(pts.data(), c.n);
    std::vector<Complex> F(plan.modeCount());
    plan.type1(static_cast<const double*>(nullptr), F.data());
    const double err = relativeL2(F, directSums(pts, c.d, c.radius));
    EXPECT_LT(err, kNufftClearance * c.eps) << "d=" << c.d << " eps=" << c.eps << " sigma=" << sigma << " err=" << err;
    // Bit for bit the plan with that sigma named: auto is a choice, not another transform.
    EXPECT_EQ(nufftSums(pts, c.d, c.radius, c.eps, sigma), F) << "d=" << c.d;
  }
}

// The model's two regimes (nufft.h): a 4D grid is sigma^4 times its modes, so the optimizer's
// joint term takes 1.25; a million points in 3D spend their time spreading (w^3 taps), so 2
// (measured 0.30 s against 0.56 s, docs/performance.md). The 2D million-point case is a near tie
// in time; the model's choice there (2) is checked as the model's, not as the faster one.
TEST(Nufft, AutoUpsamplingFollowsGridAgainstSpreadingCost) {
  NufftOptions o;
  o.eps = 1e-3;
  o.upsampling = kNufftAutoUpsampling;
  o.pointsHint = 16384;
  EXPECT_EQ(chooseUpsampling(4, std::vector<int>(4, 35), o), 1.25);
  o.eps = 1e-6;
  o.pointsHint = 1000000;
  EXPECT_EQ(chooseUpsampling(2, std::vector<int>(2, 1025), o), 2.0);
  EXPECT_EQ(chooseUpsampling(3, std::vector<int>(3, 65), o), 2.0);
  o.upsampling = 1.25;  // a named sigma is kept
  EXPECT_EQ(chooseUpsampling(3, std::vector<int>(3, 65), o), 1.25);
  EXPECT_EQ(parseNufftUpsampling("auto", "--upsampling"), kNufftAutoUpsampling);
  EXPECT_EQ(parseNufftUpsampling("1.25", "--upsampling"), 1.25);
  EXPECT_EQ(nufftUpsamplingName(kNufftAutoUpsampling), "auto");
  EXPECT_EQ(nufftUpsamplingName(1.25), "1.25");
  try {
    parseNufftUpsampling("1.5", "--upsampling");
    ADD_FAILURE() << "1.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--upsampling '1.5'"), std::string::npos) << e.what();
  }
}

// The spreader's kernel taps come from polynomials fitted at plan time (nufft.h): at every
// tolerance and both upsamplings they must match phi itself within the fit's tolerance
// (kNufftKernelFitFraction eps), checked here at random offsets independent of the fit's own grid.
TEST(Nufft, KernelPolynomialMatchesTheKernelWithinItsFitFractionOfEps) {
  Rng rng(5);
  for (double sigma : {2.0, 1.25})
    for (double eps : {1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-9, 1e-10, 1e-12}) {
      if (sigma < 2.0 && eps < kNufftTightestLowUpsampling) continue;
      const EsKernel k = esKernelFor(eps, sigma);
      const double tolerance = kNufftKernelFitFraction * eps;
      const EsKernelPolynomial p = EsKernelPolynomial::fit(k, tolerance);
      ASSERT_EQ(p.width, k.width);
      EXPECT_LE(p.maxError, tolerance) << "sigma " << sigma << " eps " << eps;
      double worst = 0, out[32];
      for (int c = 0; c < 2000; ++c) {
        const double f = c == 0 ? 0.0 : rng.uniform();
        p.taps(f, out);
        for (int t = 0; t < k.width; ++t) worst = std::max(worst, std::abs(out[t] - k((f + t) / (k.width / 2.0) - 1.0)));
      }
      EXPECT_LE(worst, tolerance) << "sigma " << sigma << " eps " << eps << " w " << k.width << " degree " << p.degree
                                  << (p.exact ? " (exact)" : "");
    }
}

TEST(Nufft, Type2IsTheAdjointOfType1) {
  for (int d : {1, 2, 3}) {
    const int radius = d == 1 ? 50 : (d == 2 ? 12 : 5);
    auto pts = randomPoints(500, d, 31);
    NufftOptions o;
    o.eps = 1e-12;
    o.planning = FftPlanning::Estimate;
    NufftPlan plan(d, std::vector<int>(d, 2 * radius + 1), o);
    plan.setPoints(pts.data(), 500);
    Rng rng(5);
    std::vector<Complex> c(500), f(plan.modeCount()), Ac(plan.modeCount()), Bf(500);
    for (auto& v : c) v = Complex(rng.uniform() - 0.5, rng.uniform() - 0.5);
    for (auto& v : f) v = Complex(rng.uniform() - 0.5, rng.uniform() - 0.5);
    plan.type1(c.data(), Ac.data());
    plan.type2(f.data(), Bf.data());
    // <A c, f> = <c, A^H f>, A^H = type 2.
    Complex lhs = 0, rhs = 0;
    for (std::size_t m = 0; m < f.size(); ++m) lhs += Ac[m] * std::conj(f[m]);
    for (std::size_t k = 0; k < c.size(); ++k) rhs += c[k] * std::conj(Bf[k]);
    EXPECT_LT(std::abs(lhs - rhs) / std::abs(lhs), 1e-12) << "d=" << d;
  }
}

TEST(Nufft, BitIdenticalOnAnyThreadCount) {
  // The slab partition and FFTW's result must not depend on the number of threads: optimizer
  // runs and spectra are deterministic by seed on any machine.
  for (int d : {2, 4}) {
    const int radius = d == 2 ? 40 : 6;
    auto pts = randomPoints(20000, d, 32);
    auto run = [&](int threads, std::vector<Complex>& F, std::vector<Complex>& back) {
      omp_set_num_threads(threads);
      NufftOptions o;
      o.eps = 1e-6;
      o.planning = FftPlanning::Estimate;
      NufftPlan plan(d, std::vector<int>(d, 2 * radius + 1), o);
      plan.setPoints(pts.data(), 20000);
      F.resize(plan.modeCount());
      back.resize(20000);
      plan.type1(static_cast<const double*>(nullptr), F.data());
      plan.type2(F.data(), back.data());
    };
    std::vector<Complex> F1, B1, F3, B3;
    run(1, F1, B1);
    run(3, F3, B3);
    omp_set_num_threads(2);
    ASSERT_EQ(F1.size(), F3.size());
    EXPECT_EQ(0, std::memcmp(F1.data(), F3.data(), F1.size() * sizeof(Complex))) << "type 1, d=" << d;
    EXPECT_EQ(0, std::memcmp(B1.data(), B3.data(), B1.size() * sizeof(Complex))) << "type 2, d=" << d;
  }
}

// The spreading and interpolation loops exist twice, for the baseline ISA and for AVX2
// (nufft.h, nufftInstructionSet); both must give the same bits, at compiled-in widths (4, 7) and
// at a width read at run time (10), in every dimension, with unit, real and complex weights and
// for type 2. Where this CPU lacks AVX2 both runs take the baseline loops.
TEST(Nufft, BaselineAndAvx2LoopsAreBitIdentical) {
  std::cout << "instruction set on this CPU: " << nufftInstructionSet() << "\n";
  for (int d = 1; d <= 4; ++d)
    for (double eps : {1e-3, 1e-6, 1e-9}) {
      const int radius = d == 1 ? 200 : d == 2 ? 30 : d == 3 ? 8 : 4;
      const std::size_t n = 3000;
      auto pts = randomPoints(n, d, 40 + d);
      Rng rng(9);
      std::vector<double> real(n);
      std::vector<Complex> complexWeights(n);
      for (auto& v : real) v = rng.uniform() - 0.5;
      for (auto& v : complexWeights) v = Complex(rng.uniform() - 0.5, rng.uniform() - 0.5);
      auto run = [&](const char* isa) {
        if (isa) setenv("ANISAMP_NUFFT_ISA", isa, 1);
        else unsetenv("ANISAMP_NUFFT_ISA");
        NufftOptions o;
        o.eps = eps;
        o.planning = FftPlanning::Estimate;
        NufftPlan plan(d, std::vector<int>(d, 2 * radius + 1), o);
        plan.setPoints(pts.data(), n);
        std::vector<Complex> out(3 * plan.modeCount() + n);
        plan.type1(static_cast<const double*>(nullptr), out.data());
        plan.type1(real.data(), out.data() + plan.modeCount());
        plan.type1(complexWeights.data(), out.data() + 2 * plan.modeCount());
        plan.type2(out.data() + 2 * plan.modeCount(), out.data() + 3 * plan.modeCount());
        unsetenv("ANISAMP_NUFFT_ISA");
        return out;
      };
      const auto native = run(nullptr), baseline = run("baseline");
      ASSERT_EQ(native.size(), baseline.size());
      EXPECT_EQ(0, std::memcmp(native.data(), baseline.data(), native.size() * sizeof(Complex)))
          << "d " << d << " eps " << eps;
    }
  setenv("ANISAMP_NUFFT_ISA", "sse9", 1);
  try {
    NufftPlan plan(2, {5, 5}, NufftOptions{});
    ADD_FAILURE() << "ANISAMP_NUFFT_ISA=sse9 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ANISAMP_NUFFT_ISA 'sse9'"), std::string::npos) << e.what();
  }
  unsetenv("ANISAMP_NUFFT_ISA");
}

// Type 2 against direct sums in every dimension at both upsamplings (the fine grid's padded
// lines included), for general modes and for Hermitian ones (whose sum is real: its imaginary
// part must stay at the transform's error) and anti-Hermitian ones (purely imaginary).
TEST(Nufft, Type2MatchesDirectSum) {
  constexpr std::size_t kPoints = 300;
  for (int d = 1; d <= 4; ++d)
    for (double sigma : {2.0, 1.25})
      for (const char* kind : {"general", "hermitian", "anti-hermitian"}) {
        const int radius = d == 1 ? 40 : (d == 2 ? 10 : (d == 3 ? 4 : 2)), side = 2 * radius + 1;
        auto pts = randomPoints(kPoints, d, 41 + d);
        NufftOptions o;
        o.eps = 1e-9;
        o.upsampling = sigma;
        o.planning = FftPlanning::Estimate;
        NufftPlan plan(d, std::vector<int>(d, side), o);
        plan.setPoints(pts.data(), kPoints);
        Rng rng(8 + d);
        const std::size_t modes = plan.modeCount();
        std::vector<Complex> f(modes), out(kPoints);
        for (auto& v : f) v = Complex(rng.uniform() - 0.5, rng.uniform() - 0.5);
        // Mode -nu is modes - 1 - m (every axis' index nu + R reflects to R - nu).
        if (std::string(kind) != "general")
          for (std::size_t m = 0; m < modes; ++m) {
            const Complex g = std::conj(f[modes - 1 - m]);
            if (m <= modes - 1 - m) {
              f[m] = std::string(kind) == "hermitian" ? 0.5 * (f[m] + g) : 0.5 * (f[m] - g);
              f[modes - 1 - m] = std::string(kind) == "hermitian" ? std::conj(f[m]) : -std::conj(f[m]);
            }
          }
        plan.type2(f.data(), out.data());
        double num = 0, den = 0, imagOfHermitian = 0;
        for (std::size_t k = 0; k < kPoints; ++k) {
          Complex ref = 0;
          for (std::size_t m = 0; m < modes; ++m) {
            int nu[4];
            std::size_t rest = m;
            for (int j = 0; j < d; ++j) {
              nu[j] = int(rest % side) - radius;
              rest /= side;
            }
            ref += f[m] * std::exp(Complex(0, 2 * M_PI * reducedPhase(nu, &pts[d * k], d)));
          }
          num += std::norm(out[k] - ref);
          den += std::norm(ref);
          if (std::string(kind) == "hermitian") imagOfHermitian = std::max(imagOfHermitian, std::abs(out[k].imag()));
        }
        const std::string where = "d " + std::to_string(d) + " sigma " + std::to_string(sigma) + " " + kind;
        EXPECT_LT(std::sqrt(num / den), kNufftClearance * 1e-9) << where;
        // A Hermitian input's sum is real: its imaginary part is only the transform's error.
        EXPECT_LT(imagOfHermitian, kNufftClearance * 1e-9 * std::sqrt(den / kPoints)) << where;
      }
}

// Padded last-axis lines (lastAxisStorage, used by every NUFFT plan of 2D and up) give the
// same transform as the unpadded layout, and the padding cells of the output are never
// written: checked against the unpadded transform on the sides where FFTW's plans differ most
// (a power of two and an odd product), every kind, 2D to 4D.
TEST(Fft, PaddedLinesGiveTheUnpaddedTransform) {
  const double kTolerance = 1e-12;  // relative to the largest output; FFTW's plans differ in rounding only
  for (const std::vector<int>& shape : std::vector<std::vector<int>>{{16, 32}, {6, 10, 12}, {4, 8, 6, 16}}) {
    const int n = shape.back(), storage = n + 1;
    std::size_t lines = 1;
    for (std::size_t j = 0; j + 1 < shape.size(); ++j) lines *= std::size_t(shape[j]);
    Rng rng(11);
    FftBuffer<Complex> in(lines * n), inPadded(lines * storage), out(lines * n), outPadded(lines * storage);
    FftBuffer<double> real(lines * n), realPadded(lines * storage);
    FftBuffer<Complex> half(lines * (n / 2 + 1)), halfPadded(lines * (n / 2 + 1));
    const Complex sentinel(-7.0, 3.0);
    for (std::size_t l = 0; l < lines; ++l) {
      for (int c = 0; c < n; ++c) {
        in[l * n + c] = inPadded[l * storage + c] = Complex(rng.uniform(), rng.uniform());
        real[l * n + c] = realPadded[l * storage + c] = rng.uniform();
      }
      inPadded[l * storage + n] = sentinel;
      realPadded[l * storage + n] = sentinel.real();
      outPadded[l * storage + n] = sentinel;
    }
    const std::string where = "shape " + std::to_string(shape.size()) + "D, last side " + std::to_string(n);
    for (int kind = 0; kind < 3; ++kind) {
      double largest = 0, worst = 0;
      if (kind == 2) {
        fftForwardRealToComplex(shape, real.data(), half.data(), FftPlanning::Estimate);
        fftForwardRealToComplex(shape, realPadded.data(), halfPadded.data(), FftPlanning::Estimate, storage);
        for (std::size_t i = 0; i < half.size(); ++i) {
          largest = std::max(largest, std::abs(half[i]));
          worst = std::max(worst, std::abs(half[i] - halfPadded[i]));
        }
      } else {
        FftBuffer<Complex> a(lines * n), b(lines * storage);
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = in[i];
        for (std::size_t i = 0; i < b.size(); ++i) b[i] = inPadded[i];
        if (kind == 0) {
          fftForwardComplex(shape, a.data(), out.data(), FftPlanning::Estimate);
          fftForwardComplex(shape, b.data(), outPadded.data(), FftPlanning::Estimate, storage);
        } else {
          fftBackwardComplex(shape, a.data(), out.data(), FftPlanning::Estimate);
          fftBackwardComplex(shape, b.data(), outPadded.data(), FftPlanning::Estimate, storage);
        }
        for (std::size_t l = 0; l < lines; ++l) {
          EXPECT_EQ(outPadded[l * storage + n], sentinel) << where << ": padding cell of line " << l << " written";
          for (int c = 0; c < n; ++c) {
            largest = std::max(largest, std::abs(out[l * n + c]));
            worst = std::max(worst, std::abs(out[l * n + c] - outPadded[l * storage + c]));
          }
        }
      }
      EXPECT_LT(worst, kTolerance * largest) << where << ", kind " << kind << " (0 forward, 1 backward, 2 r2c)";
    }
  }
}

PointSet toPointSet(const std::vector<double>& pts, int d, std::size_t sets = 1) {
  PointSet ps(sets, pts.size() / d / sets, d);
  ps.data() = pts;
  return ps;
}

TEST(SpectrumClosedForms, LatticeIsNOnMultiplesOfMAndZeroElsewhere) {
  const int m = 16;
  PointSet ps = toPointSet(latticePoints(m, 2), 2);
  for (SpectrumMethod method : {SpectrumMethod::Direct, SpectrumMethod::Nufft}) {
    SpectrumOptions o;
    o.method = method;
    o.nufft.eps = 1e-12;
    o.nufft.planning = FftPlanning::Estimate;
    DenseSpectrum s = computeDenseSpectrum(ps, {0, 1}, 40, o);
    for (int a = -40; a <= 40; ++a)
      for (int b = -40; b <= 40; ++b) {
        const bool onLattice = a % m == 0 && b % m == 0;
        EXPECT_NEAR(s.at({a, b}), onLattice ? double(m * m) : 0.0, 1e-9)
            << toString(method) << " nu=(" << a << "," << b << ")";
      }
  }
}

TEST(SpectrumClosedForms, NRooksAxisSpectrumIs1MinusSincSquared) {
  // E[P(k, 0)] = 1 - sinc^2(pi k / N); over M sets the periodogram mean has standard error
  // about 1/sqrt(M) (exponential fluctuations), so compare within 5 standard errors.
  const std::size_t n = 32, sets = 4000;
  auto sampler = makeSampler("nrooks");
  PointSet ps = generatePointSet(*sampler, n, 2, sets, 99);
  DenseSpectrum s = computeDenseSpectrum(ps, {0, 1}, 64, SpectrumOptions{});
  for (int k = 1; k <= 64; ++k) {
    if (k % int(n) == 0) continue;
    const double x = M_PI * k / n;
    const double expected = 1.0 - std::pow(std::sin(x) / x, 2);
    const double sigma = std::max(expected, 1e-3) / std::sqrt(double(sets));
    EXPECT_NEAR(s.at({k, 0}), expected, 5 * sigma + 1e-12) << "k=" << k;
  }
}

TEST(SpectrumClosedForms, WhiteNoiseAveragesOne) {
  auto sampler = makeSampler("random");
  PointSet ps = generatePointSet(*sampler, 256, 2, 200, 5);
  DenseSpectrum s = computeDenseSpectrum(ps, {0, 1}, 20, SpectrumOptions{});
  double sum = 0;
  for (std::size_t m = 0; m < s.power.size(); ++m)
    if (m != s.power.size() / 2) sum += s.power[m];
  const double mean = sum / double(s.power.size() - 1);
  // Mean of (41^2 - 1) x 200 unit exponentials: standard error 1/sqrt(336000).
  EXPECT_NEAR(mean, 1.0, 5.0 / std::sqrt(1680.0 * 200.0));
  EXPECT_NEAR(s.at({0, 0}), 256.0, 1e-9);
}

TEST(SpectrumHardCases, CoordinatesExactlyZeroAndWithin1e15OfOne) {
  std::vector<double> pts = {0.0, 0.0, std::nextafter(1.0, 0.0), 1.0 - 1e-15, 0.0, 1.0 - 1e-15,
                             1.0 - 1e-16, 0.5};
  auto ref = bruteForceSums(pts, 2, 30);
  EXPECT_LT(relativeL2(directSums(pts, 2, 30), ref), kDirectTolerance);
  EXPECT_LT(relativeL2(nufftSums(pts, 2, 30, 1e-12), ref), kNufftClearance * 1e-12);
}

TEST(SpectrumHardCases, FrequenciesUpTo4096With1e5Points) {
  // Phases nu x up to 4096 cycles: reduced mod 1 with exact products, so the error does not
  // grow with nu. Compare the list path (reducedPhase + sincos) to long-double brute force on
  // a few high frequencies, and the dense direct path at R = 4096 in 1D against the list.
  auto pts = randomPoints(100000, 1, 61);
  std::vector<int> freqs = {4096, 4095, -4093, 3001};
  std::vector<Complex> list(4);
  directListSums(pts.data(), pts.size(), 1, freqs, list.data());
  for (int i = 0; i < 4; ++i) {
    long double sr = 0, si = 0;
    for (double x : pts) {
      long double ph = (long double)freqs[i] * x;
      ph -= std::floor(ph);
      sr += std::cos(2.0L * M_PIl * ph);
      si -= std::sin(2.0L * M_PIl * ph);
    }
    EXPECT_LT(std::abs(list[i] - Complex(double(sr), double(si))), 1e-9) << freqs[i];
  }
  std::vector<Complex> dense(8193);
  directDenseSums(pts.data(), pts.size(), 1, {8193}, dense.data());
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(std::abs(dense[freqs[i] + 4096] - list[i]), 1e-8) << freqs[i];
  auto nufft = nufftSums(pts, 1, 4096, 1e-9);
  EXPECT_LT(relativeL2(nufft, dense), kNufftClearance * 1e-9);
}

TEST(SpectrumHardCases, OnePointHasUnitPowerEverywhere) {
  PointSet ps = toPointSet({0.123456789, 0.987654321}, 2);
  for (SpectrumMethod method : {SpectrumMethod::Direct, SpectrumMethod::Nufft}) {
    SpectrumOptions o;
    o.method = method;
    o.nufft.planning = FftPlanning::Estimate;
    DenseSpectrum s = computeDenseSpectrum(ps, {0, 1}, 25, o);
    for (double p : s.power) EXPECT_NEAR(p, 1.0, 1e-5) << toString(method);
  }
}

TEST(SpectrumHardCases, CoincidentPointsHavePowerNEverywhere) {
  std::vector<double> pts;
  for (int k = 0; k < 500; ++k) pts.insert(pts.end(), {0.7071, 0.3333});
  PointSet ps = toPointSet(pts, 2);
  for (SpectrumMethod method : {SpectrumMethod::Direct, SpectrumMethod::Nufft}) {
    SpectrumOptions o;
    o.method = method;
    o.nufft.planning = FftPlanning::Estimate;
    DenseSpectrum s = computeDenseSpectrum(ps, {0, 1}, 25, o);
    for (double p : s.power) EXPECT_NEAR(p / 500.0, 1.0, 1e-5) << toString(method);
  }
}

TEST(SpectrumHardCases, NufftAtItsTightestTolerance) {
  auto pts = randomPoints(5000, 2, 71);
  auto ref = directSums(pts, 2, 64);
  EXPECT_LT(relativeL2(nufftSums(pts, 2, 64, 1e-12, 2.0), ref), kNufftClearance * 1e-12);
  EXPECT_LT(relativeL2(nufftSums(pts, 2, 64, kNufftTightestLowUpsampling, 1.25), ref),
            kNufftClearance * kNufftTightestLowUpsampling);
  // Tighter than a narrow grid can deliver: refused with a message, never a silent miss.
  NufftOptions o;
  o.eps = 1e-12;
  o.upsampling = 1.25;
  EXPECT_THROW(validateNufftOptions(o), InputError);
  o.upsampling = 2.0;
  o.eps = 1e-13;
  EXPECT_THROW(validateNufftOptions(o), InputError);
}

TEST(SpectrumHardCases, FloatAndDoubleInputsAgree) {
  // Coordinates that came from float32 files are exact doubles: the spectrum of the rounded
  // set must match its own direct sum, and differ from the double set's by about the rounding.
  auto pts = randomPoints(3000, 2, 81);
  std::vector<double> rounded(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) rounded[i] = double(float(pts[i]));
  auto refRounded = directSums(rounded, 2, 32);
  EXPECT_LT(relativeL2(nufftSums(rounded, 2, 32, 1e-9), refRounded), kNufftClearance * 1e-9);
  const double drift = relativeL2(refRounded, directSums(pts, 2, 32));
  EXPECT_LT(drift, 1e-5);  // float rounding ~6e-8 times 2 pi |nu| <= 200 cycles
  EXPECT_GT(drift, 0.0);
}

TEST(SpectrumEngine, ProjectionsAndAutoAgree) {
  auto sampler = makeSampler("padded", ParamSet::parse("pairs=mj", "padded"));
  PointSet ps = generatePointSet(*sampler, 256, 4, 3, 7);
  SpectrumOptions direct;
  direct.method = SpectrumMethod::Direct;
  SpectrumOptions nufft;
  nufft.method = SpectrumMethod::Nufft;
  nufft.nufft.eps = 1e-10;
  nufft.nufft.planning = FftPlanning::Estimate;
  for (const char* proj : {"xy", "uv", "xu", "yv"}) {
    auto axes = parseProjection(proj, 4);
    DenseSpectrum a = computeDenseSpectrum(ps, axes, 30, direct);
    DenseSpectrum b = computeDenseSpectrum(ps, axes, 30, nufft);
    double worst = 0;
    for (std::size_t m = 0; m < a.power.size(); ++m)
      worst = std::max(worst, std::abs(a.power[m] - b.power[m]));
    EXPECT_LT(worst, 1e-6) << proj;
  }
  EXPECT_THROW(parseProjection("xt", 4), InputError);
  EXPECT_THROW(parseAxes("0,4", 4), InputError);
}

TEST(SpectrumEngine, DenseGridThatDoesNotFitIsAClearError) {
  PointSet ps = toPointSet({0.1, 0.2, 0.3, 0.4}, 4);
  SpectrumOptions o;
  o.memoryLimit = std::size_t(1) << 30;
  try {
    computeDenseSpectrum(ps, {0, 1, 2, 3}, 200, o);
    FAIL() << "a 401^4 grid was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anisamp

namespace anisamp {
namespace {

// Frequency lists: comments and blank lines skipped, vectors flattened in order; a wrong count or
// a value past 2^30 names the file and the line (spectra/frequency_list.h).
TEST(FrequencyList, ParsesVectorsAndNamesTheLineOfABadOne) {
  const std::vector<int> f = parseFrequencyList("# nu_x nu_y\n1 2\n\n  -3\t0\n", "list.txt", 2);
  EXPECT_EQ(f, (std::vector<int>{1, 2, -3, 0}));
  try {
    parseFrequencyList("1 2\n3\n", "list.txt", 2);
    ADD_FAILURE() << "a one-component line in a 2D list was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("list.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseFrequencyList("1 2000000000\n", "list.txt", 2), InputError);
  EXPECT_THROW(parseFrequencyList("# only a comment\n", "list.txt", 2), InputError);
  EXPECT_EQ(frequencyPowerCsv({1, 2}, {0.5}, 2), "nu0,nu1,power\n1,2,0.5\n");
}

}  // namespace
}  // namespace anisamp
