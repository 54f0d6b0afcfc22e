// Owen-scrambled variance without trials (variance/owen_variance.h): the digital-net shortcut
// against the pair sum, Owen's zero gains of nets against t-values counted box by box, Haar
// energies against closed forms at fine levels, stratified sampling's closed form, and the
// formula against the spread of scrambled realizations.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "evaluation/exact_panel.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "test_util.h"
#include "variance/digital_shift_variance.h"
#include "variance/owen_variance.h"

namespace anisamp {
namespace {

PointSet points(const std::string& spec, std::size_t n, int d, std::size_t sets = 1, uint64_t seed = 1) {
  return generatePointSet(*makeSamplerFromSpec(spec), n, d, sets, seed);
}

// Every k in {0..levels}^d, axis 0 slowest, as scaledGains orders them.
std::vector<int> levelsAt(std::size_t at, int d, int levels) {
  std::vector<int> k(d);
  for (int j = d - 1; j >= 0; --j) {
    k[j] = int(at % std::size_t(levels + 1));
    at /= std::size_t(levels + 1);
  }
  return k;
}

// The t-value of the projection on `axes` by counting points in every elementary box.
int countedTValue(const PointSet& ps, const std::vector<int>& axes, int m) {
  for (int t = 0; t <= m; ++t) {
    bool holds = true;
    std::function<void(std::size_t, int, std::vector<long>&)> shapes = [&](std::size_t at, int left, std::vector<long>& cells) {
      if (!holds) return;
      if (at + 1 == axes.size()) {
        cells[at] = 1L << left;
        for (int c : test::cellCounts(ps, 0, axes, cells)) holds = holds && c == (1 << t);
        return;
      }
      for (int k = 0; k <= left; ++k) {
        cells[at] = 1L << k;
        shapes(at + 1, left - k, cells);
      }
    };
    std::vector<long> cells(axes.size());
    shapes(0, m - t, cells);
    if (holds) return t;
  }
  return m;
}

TEST(OwenGains, DigitalNetShortcutEqualsThePairSum) {
  for (const char* spec : {"sobol:randomize=none", "dofnet:randomize=none"}) {
    const PointSet ps = points(spec, 256, 4);
    const SharedDigitHistogram net = SharedDigitHistogram::ofDigitalNet(ps);
    const SharedDigitHistogram pairs = SharedDigitHistogram::ofPairs(ps);
    const int levels = 10;
    const std::vector<int64_t> a = net.scaledGains(levels), b = pairs.scaledGains(levels);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t at = 0; at < a.size(); ++at) {
      ASSERT_EQ(a[at], b[at]) << spec << " at level vector index " << at;
      ASSERT_GE(a[at], 0) << spec << ": a gain is a variance ratio, never negative";
    }
    for (int j = 0; j < 4; ++j) EXPECT_EQ(net.deepestSharedDigits(j), pairs.deepestSharedDigits(j)) << spec;
    // One gain by the direct sum over the histogram agrees with the transform.
    const std::vector<int> k{2, 0, 3, 1};
    EXPECT_EQ(net.gain(k) * 256.0, double(a[((2 * 11 + 0) * 11 + 3) * 11 + 1])) << spec;
  }
}

TEST(OwenGains, NetProjectionsHaveZeroGainUpToMMinusT) {
  const int m = 10, levels = m + 1;
  for (const char* spec : {"sobol:randomize=none", "dofnet:randomize=none"}) {
    const PointSet ps = points(spec, std::size_t(1) << m, 4);
    const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(ps);
    const std::vector<int64_t> gains = h.scaledGains(levels);
    // Every projection: gains of levels on its axes only vanish when their sum is <= m - t.
    for (int mask = 1; mask < 16; ++mask) {
      std::vector<int> axes;
      for (int j = 0; j < 4; ++j)
        if (mask >> j & 1) axes.push_back(j);
      const int t = countedTValue(ps, axes, m);
      int nonzeroJustAbove = 0;
      for (std::size_t at = 0; at < gains.size(); ++at) {
        const std::vector<int> k = levelsAt(at, 4, levels);
        int sum = 0;
        bool inside = true;  // k is supported exactly on `axes`
        for (int j = 0; j < 4; ++j) {
          inside = inside && ((mask >> j & 1) ? k[j] >= 1 : k[j] == 0);
          sum += k[j];
        }
        if (!inside) continue;
        if (sum <= m - t) {
          EXPECT_EQ(gains[at], 0) << spec << " projection mask " << mask << " (t = " << t << ")";
        }
        if (sum == m - t + 1 && gains[at] != 0) ++nonzeroJustAbove;
      }
      // t is the smallest quality: one level above the zero region some gain is positive.
      if (m - t + 1 >= int(axes.size())) {
        EXPECT_GT(nonzeroJustAbove, 0) << spec << " projection mask " << mask;
      }
    }
  }
}

TEST(OwenGains, ASetThatIsNotADigitalNetIsAClearError) {
  EXPECT_THROW(SharedDigitHistogram::ofDigitalNet(points("jitter", 256, 2)), InputError);
  EXPECT_THROW(SharedDigitHistogram::ofDigitalNet(points("sobol:randomize=owen", 256, 2)), InputError);
  // The pair sum takes any set: one point has gain 1 at every level (it pairs only with itself).
  PointSet one(1, 1, 2);
  one.data() = {0.3, 0.7};
  const SharedDigitHistogram h = SharedDigitHistogram::ofPairs(one);
  EXPECT_EQ(h.gain({3, 5}), 1.0);
}

TEST(HaarEnergies, LinearFactorHasItsClosedFormDetailsAndResidualAtFineLevels) {
  // g(x) = x: detail k = 4^-k / 4, residual beyond L = 4^-L / 12, mean 1/2. The residual is
  // 3e-16 of ||g||^2 at L = 24: it must come out without cancellation.
  const double kRelative = 1e-9;
  for (int levels : {4, 16, 24}) {
    const HaarEnergies e = haarEnergies({[](double x) { return x; }, {}}, 0, levels);
    EXPECT_NEAR(e.mean, 0.5, 1e-15);
    for (int k = 1; k <= levels; ++k)
      EXPECT_NEAR(e[k], std::pow(4.0, -k) / 4, kRelative * std::pow(4.0, -k) / 4) << "level " << k << " of " << levels;
    EXPECT_NEAR(e.residual, std::pow(4.0, -levels) / 12, kRelative * std::pow(4.0, -levels) / 12) << "levels " << levels;
  }
  // A constant has no detail at all.
  const HaarEnergies c = haarEnergies({[](double) { return 2.5; }, {}}, 0, 12);
  EXPECT_EQ(c.residual, 0.0);
  for (int k = 1; k <= 12; ++k) EXPECT_EQ(c[k], 0.0);
  EXPECT_EQ(c[0], 2.5 * 2.5);
}

TEST(OwenVariance, StratifiedOneDimensionalNetHasTheStratifiedClosedForm) {
  // Owen-scrambled van der Corput points are one uniform point in each interval of length 1/N:
  // for a step at a, Var = p (1 - p) / N^2 with p the step's position inside its interval; for
  // x^2 the sum of the intervals' variances over N^2 (tiny: 1e-20 at N = 2^16).
  const double kRelative = 1e-9;
  for (int m : {4, 10, 16}) {
    const std::size_t n = std::size_t(1) << m;
    const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("sobol:randomize=none", n, 1));
    const double a = 0.3;
    const double p = a * double(n) - std::floor(a * double(n));
    const double step = owenScrambledVariance(h, {haarEnergies({[a](double x) { return x < a ? 1.0 : 0.0; }, {a}}, 0, m + 1)});
    EXPECT_NEAR(step, p * (1 - p) / double(n * n), kRelative * p * (1 - p) / double(n * n)) << "m " << m;
    // Var of x^2 over one interval: x = mid + w z, z uniform on [-1/2, 1/2], so x^2 - mid^2 =
    // r z + w^2 z^2 with r = 2 mid w, and Var = r^2 E z^2 + w^4 Var z^2 (E z^2 = 1/12,
    // E z^4 = 1/80; the cross term is odd).
    double reference = 0;
    const double w = 1.0 / double(n);
    for (std::size_t b = 0; b < n; ++b) {
      const double mid = (double(b) + 0.5) * w, r = 2 * mid * w, s2 = w * w;
      reference += r * r / 12 + s2 * s2 * (1.0 / 80 - 1.0 / 144);
    }
    reference /= double(n) * double(n);
    const double square = owenScrambledVariance(h, {haarEnergies({[](double x) { return x * x; }, {}}, 0, m + 1)});
    EXPECT_NEAR(square, reference, kRelative * reference) << "m " << m;
  }
}

// The second moment about the true mean of `trials` Owen-scrambled estimates of N points, and
// its standard error from the fourth moment.
struct Spread {
  double variance, standardError;
};
Spread scrambledSpread(const std::string& spec, std::size_t n, std::size_t trials, double mean,
                       const std::function<double(const double*)>& f) {
  const PointSet ps = points(spec + ":randomize=owen", n, 4, trials, 7);
  double m2 = 0, m4 = 0;
  for (std::size_t s = 0; s < trials; ++s) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += f(ps.set(s) + i * 4);
    const double d = sum / double(n) - mean;  // the estimator is unbiased
    m2 += d * d;
    m4 += d * d * d * d;
  }
  m2 /= double(trials);
  m4 /= double(trials);
  return {m2, std::sqrt((m4 - m2 * m2) / double(trials))};
}

double meanOf(const std::vector<HaarEnergies>& energies) {
  double mean = 1;
  for (const HaarEnergies& e : energies) mean *= e.mean;
  return mean;
}

TEST(OwenVariance, MatchesTheSpreadOfScrambledRealizationsIn4D) {
  // A product integrand with a step on two axes and smooth factors on the others; 4000
  // Owen-scrambled realizations of N = 256; the empirical variance of their means is compared
  // with the formula within kSigmas of its standard error (from the fourth moment).
  const double kSigmas = 4.0;
  const std::size_t n = 256, trials = 4000;
  const std::vector<AxisFactor> factors{
      {[](double x) { return x < 0.37 ? 1.5 : 0.5; }, {0.37}},
      {[](double y) { return std::exp(y); }, {}},
      {[](double u) { return u < 0.61 ? 1 + u : 0.0; }, {0.61}},
      {[](double v) { return std::cos(3 * v); }, {}}};
  for (const char* spec : {"sobol", "dofnet"}) {
    const SharedDigitHistogram h =
        SharedDigitHistogram::ofDigitalNet(points(std::string(spec) + ":randomize=none", n, 4));
    std::vector<HaarEnergies> energies;
    for (int j = 0; j < 4; ++j) energies.push_back(haarEnergies(factors[j], j, 9));
    const double exact = owenScrambledVariance(h, energies);
    const double mean = meanOf(energies);
    const Spread spread = scrambledSpread(spec, n, trials, mean, [&](const double* x) {
      double f = 1;
      for (int j = 0; j < 4; ++j) f *= factors[j].value(x[j]);
      return f;
    });
    EXPECT_NEAR(spread.variance, exact, kSigmas * spread.standardError)
        << spec << ": empirical " << spread.variance << ", formula " << exact;
    std::cout << spec << ": empirical " << spread.variance << " +- " << spread.standardError << ", formula " << exact << "\n";
    // Sanity of scale: a net beats independent points on this integrand.
    double varF = 1;
    for (const HaarEnergies& e : energies) varF *= e.projectedSquaredNorm() + e.residual;
    varF -= mean * mean;
    EXPECT_LT(exact, varF / double(n)) << spec;
  }
}

TEST(OwenVarianceParts, SumToTheVarianceAndSitWhereTheFactorsAndTheNetPutThem) {
  // The parts are a partition of the variance's terms: they sum to it (kSumTolerance, relative),
  // none is negative, a part lies only on projections whose axes carry a non-constant factor,
  // and dofnet's XU and YV, (0,m,2)-nets, have nothing at level sums <= m where Sobol's XU, not
  // a (0,m,2)-net, has some.
  const double kSumTolerance = 1e-12;
  const int m = 8, levels = 9;
  const std::vector<AxisFactor> factors{{[](double x) { return x < 0.37 ? 1.5 : 0.5; }, {0.37}},
                                        {[](double) { return 2.0; }, {}},
                                        {[](double u) { return std::exp(u); }, {}},
                                        {[](double v) { return std::cos(3 * v); }, {}}};
  std::vector<HaarEnergies> energies;
  for (int j = 0; j < 4; ++j) energies.push_back(haarEnergies(factors[std::size_t(j)], j, levels));
  const ProductEnergies product = productEnergies(energies, 4);
  std::map<std::string, OwenVarianceParts> bySampler;
  for (const char* spec : {"sobol", "dofnet"}) {
    const SharedDigitHistogram h =
        SharedDigitHistogram::ofDigitalNet(points(std::string(spec) + ":randomize=none", std::size_t(1) << m, 4));
    const double variance = owenScrambledVariance(h, product);
    const OwenVarianceParts parts = owenScrambledVarianceParts(h, product);
    ASSERT_EQ(parts.part.size(), 16u);
    EXPECT_NEAR(parts.total(), variance, kSumTolerance * variance) << spec;
    double byProjection = parts.aboveLevels;
    for (unsigned mask = 0; mask < 16; ++mask) {
      byProjection += parts.ofProjection(mask);
      for (double v : parts.part[mask]) EXPECT_GE(v, 0.0) << spec << " mask " << mask;
      // y's factor is constant: no term has k_y > 0.
      if (mask & 2u) {
        EXPECT_EQ(parts.ofProjection(mask), 0.0) << spec << " mask " << mask;
      }
    }
    EXPECT_EQ(parts.ofProjection(0), 0.0) << spec << ": the constant is no part of the variance";
    EXPECT_NEAR(byProjection, variance, kSumTolerance * variance) << spec;
    bySampler[spec] = parts;
  }
  const unsigned xu = 1u | 4u;
  double sobolLow = 0;
  for (int s = 2; s <= m; ++s) {
    EXPECT_EQ(bySampler["dofnet"].part[xu][std::size_t(s)], 0.0) << "dofnet's XU at level sum " << s;
    sobolLow += bySampler["sobol"].part[xu][std::size_t(s)];
  }
  EXPECT_GT(sobolLow, 0.0) << "Sobol's XU is not a (0,m,2)-net, so some XU term at level sum <= m has a gain";
  // The gains and energies must agree in extent.
  EXPECT_THROW(owenScrambledVarianceParts(std::vector<int64_t>(3, 1), 256, product), InputError);
}

TEST(OwenVariance, PlaneFactorOfASeparableFunctionIsItsTwoAxisFactors) {
  // g(x, u) = a(x) b(u) as one plane factor has the outer product of the axis factors' energies,
  // and the same variance: the 2D quadrature and Haar transform against the 1D ones.
  const double kRelative = 1e-9;
  const int levels = 11;
  const AxisFactor a{[](double x) { return std::exp(2 * x); }, {}}, b{[](double u) { return std::cos(4 * u) + 2; }, {}};
  const AxisFactor c{[](double y) { return y * y; }, {}}, e{[](double v) { return 1 / (1 + v); }, {}};
  const HaarEnergies plane = haarEnergies(PlaneFactor{[&](double x, double u) { return a.value(x) * b.value(u); }}, 0, 2, levels);
  const HaarEnergies ea = haarEnergies(a, 0, levels), eb = haarEnergies(b, 2, levels);
  double largest = 0;
  for (double v : plane.energy) largest = std::max(largest, v);
  for (int i = 0; i <= levels; ++i)
    for (int j = 0; j <= levels; ++j) {
      const double outer = ea[i] * eb[j];
      EXPECT_NEAR(plane.energy[std::size_t(i) * (levels + 1) + j], outer, kRelative * outer + 1e-15 * largest)
          << "levels (" << i << ", " << j << ")";
    }
  const double separableNorm = (ea.projectedSquaredNorm() + ea.residual) * (eb.projectedSquaredNorm() + eb.residual);
  EXPECT_NEAR(plane.projectedSquaredNorm() + plane.residual, separableNorm, kRelative * separableNorm);
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("dofnet:randomize=none", 1024, 4));
  const double asPlane = owenScrambledVariance(h, {plane, haarEnergies(c, 1, levels), haarEnergies(e, 3, levels)});
  const double asAxes = owenScrambledVariance(h, {ea, haarEnergies(c, 1, levels), eb, haarEnergies(e, 3, levels)});
  EXPECT_NEAR(asPlane, asAxes, kRelative * asAxes);
}

TEST(OwenVariance, MatchesScrambledRealizationsOnShearedDefocusFactors) {
  // The structure of a defocus pixel: a texture read at x + s (u - 1/2) times one at
  // y + t (v - 1/2), smooth (a Gaussian) and with an edge (a step, whose cut cells the 2D
  // quadrature integrates only approximately); N = 256, 4000 realizations, within kSigmas.
  const double kSigmas = 4.0;
  const std::size_t n = 256, trials = 4000;
  const double s = 0.6, t = -0.35;
  const auto gauss = [](double z) { return std::exp(-(z - 0.5) * (z - 0.5) / (2 * 0.12 * 0.12)); };
  const PlaneFactor smoothXU{[&](double x, double u) { return gauss(x + s * (u - 0.5)); }};
  const PlaneFactor edgeYV{[&](double y, double v) { return y + t * (v - 0.5) < 0.43 ? 1.0 : 0.2; }};
  for (const char* spec : {"sobol", "dofnet"}) {
    const SharedDigitHistogram h =
        SharedDigitHistogram::ofDigitalNet(points(std::string(spec) + ":randomize=none", n, 4));
    const std::vector<HaarEnergies> energies{haarEnergies(smoothXU, 0, 2, 9), haarEnergies(edgeYV, 1, 3, 9)};
    const double exact = owenScrambledVariance(h, energies);
    const Spread spread = scrambledSpread(spec, n, trials, meanOf(energies), [&](const double* x) {
      return smoothXU.value(x[0], x[2]) * edgeYV.value(x[1], x[3]);
    });
    EXPECT_NEAR(spread.variance, exact, kSigmas * spread.standardError)
        << spec << ": empirical " << spread.variance << ", formula " << exact;
    std::cout << spec << ": empirical " << spread.variance << " +- " << spread.standardError << ", formula " << exact << "\n";
  }
}

const char* const kSeparablePixels[] = {"pixel:s=0.625,tex=checker,tex.scale=5", "pixel:s=0.625,tex=gauss,tex.sigma=0.15",
                                        "pixel:s=2.875,tex=checker,tex.scale=5", "pixel:s=0,tex=gauss,tex.sigma=0.15",
                                        // occluders: a straight edge along each card axis, each side opaque
                                        "pixel:s=0.25,tex=gauss,tex.sigma=0.15,mask=step,mask.offset=0.45,s1=1",
                                        "pixel:s=0.25,tex=gauss,tex.sigma=0.15,mask=step,mask.angle=270,mask.offset=-0.6,s1=0.9",
                                        "pixel:s=-0.3,tex=checker,tex.scale=5,mask=step,mask.angle=90,s1=0.7,front.value=0.5",
                                        "pixel:s=0.1,tex=checker,tex.scale=3,tex.low=0.2,tex.high=1,mask=step,mask.angle=180,"
                                        "mask.offset=-0.5,s1=2,front.value=0.6",
                                        // translated on the card (the battery's alignments), texture and mask
                                        "pixel:s=0.625,tex=checker,tex.scale=5,tex.dx=0.07,tex.dy=-0.03",
                                        "pixel:s=0.25,tex=gauss,tex.sigma=0.15,tex.dx=0.1,tex.dy=0.05,mask=step,mask.offset=0.45,"
                                        "mask.dx=0.04,mask.dy=0.02,s1=1"};

TEST(SeparablePixel, FactorsReproduceTheIntegrandPointwise) {
  // offset + scale g(x,u) h(y,v) against the pixel integrand's own eval (the scene's rays).
  const double kTolerance = 1e-12;
  Rng rng(5);
  for (const char* spec : kSeparablePixels) {
    const auto f = makeIntegrand(spec);
    const SeparablePixel p = separablePixel(spec);
    double worst = 0;
    for (int i = 0; i < 4000; ++i) {
      double x[4];
      for (double& c : x) c = rng.uniform();
      worst = std::max(worst, std::abs(f->eval(x) - (p.offset + p.scale * p.xu.value(x[0], x[2]) * p.yv.value(x[1], x[3]))));
    }
    EXPECT_LT(worst, kTolerance) << spec;
  }
  EXPECT_THROW(separablePixel("pixel:s=0.625,lens=disk,tex=checker"), InputError);
  EXPECT_THROW(separablePixel("pixel:s=0.625,tex=disk,tex.r=0.3"), InputError);
  // Occluders that are not one product: a front card off the rest level (checker's is 0.5), an
  // edge that couples x and y, a mask that is not an edge, a textured front card.
  EXPECT_THROW(separablePixel("pixel:s=0.25,tex=checker,mask=step,s1=1"), InputError);
  EXPECT_THROW(separablePixel("pixel:s=0.25,tex=gauss,mask=step,mask.angle=20,s1=1"), InputError);
  EXPECT_THROW(separablePixel("pixel:s=0.25,tex=gauss,mask=disk,s1=1"), InputError);
  EXPECT_THROW(separablePixel("pixel:s=0.25,tex=gauss,mask=step,s1=1,front=checker"), InputError);
  EXPECT_THROW(separablePixel("lightfield:d=4,tex=gauss"), InputError);
}

TEST(SeparablePixel, ExactVarianceMatchesScrambledTrialsOfTheBatteryPixel) {
  // The battery's own pixels, N = 256, 4000 Owen-scrambled realizations, within kSigmas.
  const double kSigmas = 4.0;
  const std::size_t n = 256, trials = 4000;
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("dofnet:randomize=none", n, 4));
  for (const char* spec : {kSeparablePixels[0], kSeparablePixels[1], kSeparablePixels[4]}) {
    const SeparablePixel p = separablePixel(spec);
    const std::vector<HaarEnergies> energies{haarEnergies(p.xu, 0, 2, 9), haarEnergies(p.yv, 1, 3, 9)};
    const double exact = p.scale * p.scale * owenScrambledVariance(h, energies);
    const auto f = makeIntegrand(spec);
    const Spread spread = scrambledSpread("dofnet", n, trials, p.offset + p.scale * meanOf(energies),
                                          [&](const double* x) { return f->eval(x); });
    EXPECT_NEAR(spread.variance, exact, kSigmas * spread.standardError)
        << spec << ": empirical " << spread.variance << ", formula " << exact;
    std::cout << spec << ": empirical " << spread.variance << " +- " << spread.standardError << ", formula " << exact << "\n";
  }
}

TEST(OwenVariance, EnergiesThatStopBeforeTheNetsDeepestDigitsAreRefused) {
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("sobol:randomize=none", 1024, 2));
  const AxisFactor f{[](double x) { return x; }, {}};
  EXPECT_THROW(owenScrambledVariance(h, {haarEnergies(f, 0, 5), haarEnergies(f, 1, 5)}), InputError);
  EXPECT_NO_THROW(owenScrambledVariance(h, {haarEnergies(f, 0, 10), haarEnergies(f, 1, 10)}));
  // Axes that are not a partition of 0..d-1.
  EXPECT_THROW(owenScrambledVariance(h, {haarEnergies(f, 0, 10), haarEnergies(f, 0, 10)}), InputError);
  EXPECT_THROW(owenScrambledVariance(h, {haarEnergies(f, 0, 10)}), InputError);
}

TEST(GainsCli, DofnetsDesignedProjectionsAreNetsAndTheOthersLoseADigit) {
  // dofnet's contract (samplers/dofnet.cpp): XY, UV, XU, YV are (0,m,2)-nets, so their gains
  // vanish through s = m; XV and YU have t <= 1; every axis is a (0,m,1)-net.
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("gains dofnet -n 1024 --json -o " + dir + "/g.json"), 0);
  const auto j = nlohmann::json::parse(test::readFile(dir + "/g.json"));
  EXPECT_EQ(j["points"], 1024);
  std::map<std::string, int> zero;
  for (const auto& p : j["projections"]) {
    zero[p["axes"]] = p["zero_through"];
    for (std::size_t s = 0; s < p["max_gain"].size(); ++s) {
      EXPECT_LE(double(p["mean_gain"][s]), double(p["max_gain"][s])) << p["axes"] << " s = " << s;
      if (int(s) <= int(p["zero_through"])) {
        EXPECT_EQ(double(p["max_gain"][s]), 0.0) << p["axes"] << " s = " << s;
      }
    }
  }
  for (const char* axes : {"x", "y", "u", "v", "xy", "uv", "xu", "yv"}) EXPECT_EQ(zero[axes], 10) << axes;
  for (const char* axes : {"xv", "yu"}) EXPECT_GE(zero[axes], 9) << axes;
  EXPECT_EQ(j["projections"].size(), 15u);
  // The Markdown form names every projection in a row.
  std::string table;
  ASSERT_EQ(test::runAnisamp("gains sobol -n 256 -d 2", &table), 0);
  EXPECT_NE(table.find("| xy | 8 |"), std::string::npos) << table;
}

TEST(GainsCli, RandomizedOrNonNetInputIsAClearError) {
  std::string out;
  EXPECT_EQ(test::runAnisamp("gains sobol:randomize=owen -n 64", &out), 2);
  EXPECT_NE(out.find("randomize=owen"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains jitter -n 64 -d 2", &out), 2);
  EXPECT_NE(out.find("--pair-sum"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains jitter -n 64 -d 2 --pair-sum", &out), 0) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 6", &out), 2);
  EXPECT_NE(out.find("6 dimensions"), std::string::npos) << out;
}

TEST(GainsCli, FactorVarianceOfAStepConvergesToStratifiedSamplingsClosedForm) {
  // Owen-scrambled van der Corput is one uniform point per interval of 1/N: for [x < 0.3] the
  // variance is p (1 - p) / N^2, p = frac(0.3 N). A registry integrand carries no breakpoints,
  // so the interval holding the jump is resolved by the energies' levels: the error falls like
  // 2^(m - levels).
  const std::string dir = test::freshTempDir();
  const double n = 256, p = 0.3 * n - std::floor(0.3 * n), closedForm = p * (1 - p) / n;  // N Var
  double previousError = 1;
  for (int levels : {12, 16, 20}) {
    const std::string out = dir + "/g" + std::to_string(levels) + ".json";
    ASSERT_EQ(test::runAnisamp("gains sobol -n 256 -d 1 --factor x=step:d=1,c=0.3 --json --levels " +
                                   std::to_string(levels) + " -o " + out), 0);
    const auto j = nlohmann::json::parse(test::readFile(out))["owen_scrambled_variance"];
    EXPECT_EQ(j["levels"], levels);
    const double error = std::abs(double(j["n_variance"]) / closedForm - 1);
    const double kBound = 4 * std::ldexp(1.0, 8 - levels);  // a few cells of the finest level
    EXPECT_LT(error, kBound) << "levels " << levels;
    EXPECT_LT(error, previousError) << "levels " << levels;
    previousError = error;
  }
}

TEST(GainsCli, PastThirteenLevelsTheEnergiesGoDeepAndTheCacheGivesTheSameVariance) {
  // N = 16384 (m = 14) with --levels 20: the closed form of the step as above, within a few
  // cells of the finest level; a second call reads the energies' cache and gives the same
  // variance, bit for bit.
  const std::string dir = test::freshTempDir(), cache = dir + "/cache";
  const double n = 16384, p = 0.3 * n - std::floor(0.3 * n), closedForm = p * (1 - p) / n;  // N Var
  const double kBound = 4 * std::ldexp(1.0, 14 - 20);
  std::vector<double> variances;
  for (int call = 0; call < 2; ++call) {
    const std::string out = dir + "/g" + std::to_string(call) + ".json";
    ASSERT_EQ(test::runAnisamp("gains sobol -n 16384 -d 1 --factor x=step:d=1,c=0.3 --levels 20 --json --energies-cache " +
                               cache + " -o " + out), 0);
    const auto j = nlohmann::json::parse(test::readFile(out))["owen_scrambled_variance"];
    EXPECT_EQ(j["levels"], 20);
    EXPECT_LT(std::abs(double(j["n_variance"]) / closedForm - 1), kBound);
    variances.push_back(double(j["variance"]));
  }
  EXPECT_EQ(variances[0], variances[1]);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cache)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(GainsCli, SeveralSamplersShareTheEnergiesAndGiveEachOnesOwnVariance) {
  // One call with two samplers gives the variances two calls give, bit for bit.
  const std::string dir = test::freshTempDir();
  const std::string factors = " -n 256 --factor xy=gauss:d=2,sigma=0.1 --json";
  ASSERT_EQ(test::runAnisamp("gains sobol dofnet:xy=sobol" + factors + " -d 4 --factor uv=gauss:d=2,sigma=0.2 -o " +
                             dir + "/both.json"), 0);
  ASSERT_EQ(test::runAnisamp("gains sobol" + factors + " -d 4 --factor uv=gauss:d=2,sigma=0.2 -o " + dir + "/a.json"), 0);
  ASSERT_EQ(test::runAnisamp("gains dofnet:xy=sobol" + factors + " -d 4 --factor uv=gauss:d=2,sigma=0.2 -o " + dir + "/b.json"), 0);
  const auto both = nlohmann::json::parse(test::readFile(dir + "/both.json"));
  ASSERT_TRUE(both.is_array());
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0]["owen_scrambled_variance"]["variance"],
            nlohmann::json::parse(test::readFile(dir + "/a.json"))["owen_scrambled_variance"]["variance"]);
  EXPECT_EQ(both[1]["owen_scrambled_variance"]["variance"],
            nlohmann::json::parse(test::readFile(dir + "/b.json"))["owen_scrambled_variance"]["variance"]);
  // With xy=sobol the XY projection is Sobol's own; UV differs, so the variances do too.
  EXPECT_NE(both[0]["owen_scrambled_variance"]["variance"], both[1]["owen_scrambled_variance"]["variance"]);
  std::string table;
  ASSERT_EQ(test::runAnisamp("gains sobol dofnet -n 256 -d 4 --factor xu=gauss:d=2 --factor yv=gauss:d=2 --variance-only", &table), 0);
  EXPECT_NE(table.find("| sobol |"), std::string::npos) << table;
  EXPECT_EQ(table.find("zero through"), std::string::npos) << table;
}

TEST(GainsCli, BreakdownSplitsEachSamplersVarianceByProjectionAndLevelSum) {
  // --breakdown: per sampler, the projections' parts and the level sums' parts each add up to
  // the variance the same call reports (kSumTolerance, relative), in JSON; the Markdown has both
  // tables; without an integrand it is refused (exit 2).
  const double kSumTolerance = 1e-9;
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("gains sobol dofnet -n 256 -d 4 --integrand pixel:s=0.625,tex=gauss --breakdown --json -o " +
                             dir + "/parts.json"), 0);
  const auto all = nlohmann::json::parse(test::readFile(dir + "/parts.json"));
  ASSERT_EQ(all.size(), 2u);
  for (const auto& one : all) {
    const auto& v = one["owen_scrambled_variance"];
    const double variance = v["variance"].get<double>();
    double byProjection = v["parts"]["above_levels"].get<double>(), byLevel = byProjection;
    ASSERT_EQ(v["parts"]["projections"].size(), 15u);
    for (const auto& p : v["parts"]["projections"]) {
      byProjection += p["variance"].get<double>();
      for (const auto& x : p["by_level_sum"]) byLevel += x.get<double>();
    }
    EXPECT_NEAR(byProjection, variance, kSumTolerance * variance) << one["sampler"];
    EXPECT_NEAR(byLevel, variance, kSumTolerance * variance) << one["sampler"];
  }
  std::string table;
  ASSERT_EQ(test::runAnisamp("gains sobol dofnet -n 256 -d 4 --integrand pixel:s=0.625,tex=gauss --breakdown --variance-only",
                             &table), 0);
  EXPECT_NE(table.find("by projection"), std::string::npos) << table;
  EXPECT_NE(table.find("| xyuv |"), std::string::npos) << table;
  EXPECT_NE(table.find("By level sum"), std::string::npos) << table;
  std::string out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 4 --breakdown", &out), 2);
  EXPECT_NE(out.find("--breakdown needs --factor or --integrand"), std::string::npos) << out;
}

TEST(GainsCli, FactorsThatDoNotFitTheAxesAreAClearError) {
  std::string out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 4 --integrand pixel:s=0.5,lens=disk,tex=checker", &out), 2);
  EXPECT_NE(out.find("disk lens couples"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 4 --integrand pixel:s=0.5,tex=checker --factor xy=gauss:d=2", &out), 2);
  EXPECT_NE(out.find("not both"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol dofnet -n 64 -d 4 --integrand pixel:s=0.5,tex=checker --variance-only", &out), 0) << out;
  EXPECT_NE(out.find("| dofnet |"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor xy=step:d=1", &out), 2);
  EXPECT_NE(out.find("1-dimensional, read on 2 axes"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor x=step:d=1", &out), 2);
  EXPECT_NE(out.find("no factor reads axis 1"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor x=step:d=1 --factor x=gauss:d=1", &out), 2);
  EXPECT_NE(out.find("not a partition"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor xy", &out), 2);
  EXPECT_NE(out.find("AXES=INTEGRAND"), std::string::npos) << out;
  // Past 13 levels a 2D factor takes deep strips, 2^24 cells at most (20 levels, 9 wide: 2^29).
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor xy=gauss --levels 20", &out), 2);
  EXPECT_NE(out.find("more than 2^24"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor xy=gauss --strip 3", &out), 2);
  EXPECT_NE(out.find("--strip is for energies past 13 levels"), std::string::npos) << out;
  // 4^13 cells of doubles (0.5 GiB) against a 100 MB limit: refused before allocating.
  EXPECT_EQ(test::runAnisamp("gains sobol -n 64 -d 2 --factor xy=gauss --levels 13", &out, "ANISAMP_MEMORY_LIMIT_MB=100"), 2);
  EXPECT_NE(out.find("cell integrals (8192 x 8192"), std::string::npos) << out;
}

// ---- The variance under a random digital shift (variance/digital_shift_variance.h) ----

// Cell means of f on a 2^L grid per axis (1 or 2 axes), by a midpoint rule of `sub` points per
// cell and axis: independent of the identity's Gauss-Legendre cells.
std::vector<double> midpointCellMeans(const Integrand& f, int axes, int L, int sub) {
  const std::size_t side = std::size_t(1) << L, cells = axes == 2 ? side * side : side;
  std::vector<double> mean(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t a = axes == 2 ? c / side : c, b = axes == 2 ? c % side : 0;
    double sum = 0;
    for (int p = 0; p < sub; ++p)
      for (int q = 0; q < (axes == 2 ? sub : 1); ++q) {
        const double x[2] = {(double(a) + (p + 0.5) / sub) / double(side), (double(b) + (q + 0.5) / sub) / double(side)};
        sum += f.eval(x);
      }
    mean[c] = sum / (axes == 2 ? double(sub) * sub : double(sub));
  }
  return mean;
}

TEST(DigitalShiftVariance, EqualsTheMeanSquaredErrorOverEveryShiftOfTheCellAverages) {
  // The identity against brute force: at L levels the cell averages P_L f see only the top L
  // digits of a shift, so averaging the squared error over all 2^(L |axes|) shifts is the whole
  // expectation. The identity's value less its resolution term is P_L f's variance.
  for (int axes : {1, 2}) {
    // The midpoint cell means' own error, h^2 f'' / 24 at h = 1/65536 (1D) and 1/512 (2D).
    const double kRelative = axes == 2 ? 5e-5 : 1e-8;
    const int L = axes == 2 ? 4 : 6;
    auto f = makeIntegrand(axes == 2 ? "gauss:d=2,sigma=0.2,cx=0.3,cy=0.6" : "gauss:d=1,sigma=0.15,cx=0.37");
    const DyadicAutocorrelation c = dyadicAutocorrelation(*f, L);
    PointSet ps = points("random", 10, axes, 1, 3);
    const DigitalShiftVariance v = digitalShiftVariance(ps, c);
    const std::vector<double> g = midpointCellMeans(*f, axes, L, axes == 2 ? 32 : 1024);
    double mean = 0;
    for (double x : g) mean += x / double(g.size());
    std::vector<uint32_t> cell(10);
    for (std::size_t i = 0; i < 10; ++i) {
      const uint32_t a = uint32_t(ps.at(0, i, 0) * double(1u << L));
      cell[i] = axes == 2 ? (a << L) | uint32_t(ps.at(0, i, 1) * double(1u << L)) : a;
    }
    double brute = 0;
    for (uint32_t shift = 0; shift < g.size(); ++shift) {
      double estimate = 0;
      for (uint32_t ci : cell) estimate += g[ci ^ shift] / 10.0;
      brute += (estimate - mean) * (estimate - mean) / double(g.size());
    }
    const double identity = v.perSet[0] - v.resolution;
    EXPECT_NEAR(identity, brute, kRelative * brute) << axes << " axes: identity " << identity << ", every shift " << brute;
    EXPECT_NEAR(c.mean, mean, kRelative * mean) << axes << " axes";
    EXPECT_GT(v.resolution, 0.0);
  }
}

TEST(DigitalShiftVariance, AveragedOverOwenScramblesIsTheOwenScrambledVariance) {
  // A fixed Owen scramble then a digital shift is an Owen scramble again: the mean over
  // realizations of each one's digital-shift variance is the exact Owen-scrambled variance.
  const std::size_t n = 128, sets = 400;
  auto f = makeIntegrand("gauss:d=2,sigma=0.15,cx=0.5625,cy=0.5625");
  const DigitalShiftVariance v = digitalShiftVariance(points("sobol:randomize=owen", n, 2, sets, 7), dyadicAutocorrelation(*f));
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("sobol", n, 2));
  const double owen = owenScrambledVariance(h, {haarEnergies(*f, {0, 1}, 11)});
  const double allowed = 4 * v.standardError + 2 * v.resolution;
  EXPECT_NEAR(v.variance, owen, allowed) << "mean of " << sets << " scrambles " << v.variance << " (std. error "
                                         << v.standardError << "), Owen " << owen;
  // The scrambles differ: the spread a choice among them works with.
  const auto [lo, hi] = std::minmax_element(v.perSet.begin(), v.perSet.end());
  EXPECT_GT(*hi / *lo, 2.0) << "one scramble's variance ranges over " << *lo << " .. " << *hi;
}

TEST(DigitalShiftVariance, IsTheSameForASetAndEveryDigitalShiftOfIt) {
  // The identity depends on the set only through x_i XOR x_i': any set XORed by one word per
  // axis has the same value, and so every realization of owen-xor with one scramble.
  const double kRelative = 1e-12;
  auto f = makeIntegrand("embed:axes=uv,d=4,g=disk,g.r=0.3");
  const DyadicAutocorrelation c = dyadicAutocorrelation(*f, 9);
  EXPECT_EQ(c.axes, (std::vector<int>{2, 3})) << "an embed on UV reads u and v";
  PointSet ps = points("random", 200, 4, 1, 11);
  PointSet shifted = ps;
  Rng rng(5);
  for (int j = 0; j < 4; ++j) {
    const uint32_t word = rng.next32();
    for (std::size_t i = 0; i < 200; ++i) {
      const uint32_t digits = uint32_t(uint64_t(ps.at(0, i, j) * 4294967296.0)) ^ word;
      shifted.at(0, i, j) = double(digits) / 4294967296.0;
    }
  }
  const double a = digitalShiftVariance(ps, c).perSet[0], b = digitalShiftVariance(shifted, c).perSet[0];
  EXPECT_NEAR(a, b, kRelative * a);
  const DigitalShiftVariance table = digitalShiftVariance(points("dofnet:randomize=owen-xor,scramble=77", 256, 4, 5, 2), c);
  for (double x : table.perSet) EXPECT_NEAR(x, table.perSet[0], kRelative * table.perSet[0]);
  EXPECT_NEAR(table.standardError, 0.0, kRelative * table.perSet[0]);
}

TEST(DigitalShiftVariance, HardCasesOnePointAConstantAndWhatItCannotTabulate) {
  auto f = makeIntegrand("gauss:d=2,sigma=0.1");
  // One point: the estimate is f at a uniform point, its variance Var f (the resolution term is
  // then all of f - P_L f's energy, exactly).
  const double varF = f->integralOfSquare() - f->integral() * f->integral();
  const double one = digitalShiftVariance(points("random", 1, 2), dyadicAutocorrelation(*f, 8)).perSet[0];
  EXPECT_NEAR(one, varF, 1e-9 * varF) << "one point";
  // A constant has no variance; a tiny one is not lost against its mean.
  auto flat = makeIntegrand("cosine:k=1;0,a=1e-7,c=1000");
  const double tiny = digitalShiftVariance(points("sobol:randomize=owen", 64, 2, 3, 1), dyadicAutocorrelation(*flat, 8)).variance;
  EXPECT_GE(tiny, 0.0);
  EXPECT_LT(tiny, 1e-14) << "a ripple of 1e-7 on a mean of 1000, N = 64";
  // More than two axes of energy, too many points, an axis the points lack: clear errors.
  EXPECT_THROW(dyadicAutocorrelation(*makeIntegrand("lightfield:d=4,tex=gauss,s=0.5")), InputError);
  EXPECT_THROW(digitalShiftVariance(PointSet(1, kMaxDigitalShiftPoints + 1, 2), dyadicAutocorrelation(*f, 4)), InputError);
  EXPECT_THROW(digitalShiftVariance(points("random", 8, 2), dyadicAutocorrelation(*makeIntegrand("embed:axes=uv,d=4,g=disk"), 4)),
               InputError);
}

TEST(DigitalShiftVariance, OfAProductEqualsTheMeanSquaredErrorOverEveryShiftOf4DCellAverages) {
  // Two 2D factors on XU and YV: the product's cell averages on 2^L cells per axis see the top L
  // digits of a 4D shift, so the mean squared error over all 2^(4L) shifts is the whole
  // expectation; the identity builds it from the two factors' tables alone.
  // The midpoint cell means' own error, h^2 f'' / 24 at h = 1/512 with sigma = 0.08 (~3e-5).
  const double kRelative = 1e-4;
  const int L = 3;
  auto g1 = makeIntegrand("gauss:d=2,sigma=0.2,cx=0.3,cy=0.6");
  auto g2 = makeIntegrand("gauss:d=2,sx=0.08,sy=0.2,angle=30,cx=0.4,cy=0.55");  // smooth: no quadrature error at edges
  DyadicProduct product;
  product.factors.push_back(dyadicAutocorrelation(PlaneFactor{[&](double a, double b) {
                                                    const double x[2] = {a, b};
                                                    return g1->eval(x);
                                                  }},
                                                  0, 2, L));
  product.factors.push_back(dyadicAutocorrelation(PlaneFactor{[&](double a, double b) {
                                                    const double x[2] = {a, b};
                                                    return g2->eval(x);
                                                  }},
                                                  1, 3, L));
  product.scale2 = 2.5;
  const std::size_t n = 7;
  PointSet ps = points("random", n, 4, 1, 5);
  const DigitalShiftVariance v = digitalShiftVariance(ps, product);
  const std::vector<double> m1 = midpointCellMeans(*g1, 2, L, 64), m2 = midpointCellMeans(*g2, 2, L, 64);
  const uint32_t side = 1u << L;
  const auto cellOf = [&](std::size_t i, int a, int b) {
    return (uint32_t(ps.at(0, i, a) * side) << L) | uint32_t(ps.at(0, i, b) * side);
  };
  double mean = 0;
  for (double a : m1)
    for (double b : m2) mean += a * b / double(m1.size() * m2.size());
  double brute = 0;
  for (uint32_t s1 = 0; s1 < m1.size(); ++s1)
    for (uint32_t s2 = 0; s2 < m2.size(); ++s2) {
      double estimate = 0;
      for (std::size_t i = 0; i < n; ++i) estimate += m1[cellOf(i, 0, 2) ^ s1] * m2[cellOf(i, 1, 3) ^ s2] / double(n);
      brute += product.scale2 * (estimate - mean) * (estimate - mean) / double(m1.size() * m2.size());
    }
  const double identity = v.perSet[0] - v.resolution;
  EXPECT_NEAR(identity, brute, kRelative * brute) << "identity " << identity << ", every 4D shift " << brute;
  EXPECT_NEAR(product.mean(), mean, kRelative * mean);
  EXPECT_GT(v.resolution, 0.0);
}

TEST(DigitalShiftVariance, AProductWithAConstantFactorIsItsOtherFactorAndLosesNoTinyVariance) {
  // f = g(x, y) * 1000 on (u, v): 1000^2 times g's own variance, though the pair terms' products
  // are 1e12 large against a variance part of 1e-15 of them (the factor-by-factor sum keeps it).
  // The constant's table is zero to rounding (1e-16 of its square), which the product weighs by
  // 1e6; the difference of products would instead lose all of it (1e12 x 1e-16 = 1e-4 against 5e-8).
  const double kRelative = 1e-7;
  auto ripple = makeIntegrand("cosine:k=1;0,a=1e-4,c=1000");
  const std::vector<std::string> specs = {"xy=cosine:k=1;0,a=1e-4,c=1000", "uv=cosine:k=0;0,a=0,c=1000"};
  const DyadicProduct product = dyadicProduct(specs, 4, 8);
  const PointSet ps = points("sobol:randomize=owen", 64, 4, 3, 2);
  const DigitalShiftVariance v = digitalShiftVariance(ps, product);
  const DigitalShiftVariance alone = digitalShiftVariance(ps, dyadicAutocorrelation(*ripple, 8));
  ASSERT_EQ(v.perSet.size(), alone.perSet.size());
  for (std::size_t s = 0; s < v.perSet.size(); ++s) {
    EXPECT_GT(alone.perSet[s], 0.0);
    EXPECT_NEAR(v.perSet[s], 1e6 * alone.perSet[s], kRelative * 1e6 * alone.perSet[s]) << "set " << s;
  }
  EXPECT_NEAR(product.mean(), 1e6, 1e-9 * 1e6);
}

TEST(DigitalShiftVariance, OfAPixelAveragedOverOwenScramblesIsItsExactOwenScrambledVariance) {
  // The product path against the Owen formula's own (owen_variance.h, gains): a battery pixel
  // made of its XU and YV factors, scale included, averaged over 1500 Owen scrambles of dofnet.
  const std::vector<std::string> specs = {"pixel:s=0.625,tex=gauss,tex.sigma=0.15"};
  const std::size_t n = 64, sets = 1500;
  const DigitalShiftVariance v = digitalShiftVariance(points("dofnet:randomize=owen", n, 4, sets, 3), dyadicProduct(specs, 4, 9));
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(points("dofnet:randomize=none", n, 4));
  const double owen = owenScrambledVariance(h, productIntegrand(specs, 4, 9).energies(4));
  const double allowed = 4 * v.standardError + 2 * v.resolution;
  EXPECT_NEAR(v.variance, owen, allowed) << "mean of " << sets << " scrambles " << v.variance << " (std. error "
                                         << v.standardError << "), Owen " << owen;
}

// The selection round trip: `first` (a `variance ... --method xor --json` run of `sets` sets)
// names set k's seed, and `again(seed)` (owen-xor with scramble = that seed) has set k's value on
// every realization. Returns the first run's report.
nlohmann::json expectXorSetReproducedByItsSeed(const std::string& first, std::size_t sets, std::size_t k,
                                               const std::function<std::string(uint64_t)>& again) {
  const double kRelative = 1e-12;
  std::string out;
  EXPECT_EQ(0, test::runAnisamp(first, &out)) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["xor"]["per_set"].size(), sets) << out;
  EXPECT_EQ(j["xor"]["set_seeds"].size(), sets) << out;
  if (j["xor"]["per_set"].size() <= k || j["xor"]["set_seeds"].size() <= k) return j;
  const uint64_t seed = j["xor"]["set_seeds"][k].get<uint64_t>();
  const double value = j["xor"]["per_set"][k].get<double>();
  EXPECT_EQ(0, test::runAnisamp(again(seed), &out)) << out;
  for (const auto& x : nlohmann::json::parse(out)["xor"]["per_set"]) EXPECT_NEAR(x.get<double>(), value, kRelative * value) << out;
  return j;
}

TEST(VarianceCli, FactorGivesAProductsXorVariancePerSetAndRefusesWhatItCannotMeasure) {
  std::string out;
  const std::string product = " --factor xu=lightfield:tex=gauss,s=0.5 --factor yv=lightfield:tex=box,s=0.5 --xor-levels 8 -q";
  // One fixed scramble, XORed: the same value on every realization.
  const auto j = expectXorSetReproducedByItsSeed("variance --sampler dofnet -n 128 -m 3 --json" + product, 3, 1, [&](uint64_t seed) {
    return "variance --sampler dofnet:randomize=owen-xor,scramble=" + std::to_string(seed) + " -n 128 -m 2 --seed 4 --json" +
           product;
  });
  EXPECT_NE(j["integrand"].get<std::string>().find(" x "), std::string::npos) << "both factors named: " << j.dump();
  EXPECT_EQ(j["dims"].get<int>(), 4) << j.dump();
  EXPECT_EQ(2, test::runAnisamp("variance --sampler dofnet -n 64 --integrand lightfield:d=4 --method xor" + product, &out));
  EXPECT_NE(out.find("not both"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler dofnet -n 64 --method exact" + product, &out));
  EXPECT_NE(out.find("--method xor alone"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler dofnet -n 64 --factor xu=lightfield:tex=gauss -q", &out));
  EXPECT_NE(out.find("no factor reads axis 1"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler dofnet -n 64 --factor xu=gauss:d=1 --factor yv=gauss -q", &out));
  EXPECT_NE(out.find("1-dimensional, read on 2 axes"), std::string::npos) << out;
}

TEST(VarianceCli, XorMethodNamesEachSetsSeedAndOwenXorReproducesThatSet) {
  // The selection round trip: `--method xor` on K Owen realizations gives each one's variance
  // and seed; owen-xor with scramble = that seed has that variance on every realization.
  std::string out;
  const std::string f = "--integrand embed:axes=uv,d=4,g=gauss,g.sigma=0.1 --method xor --xor-levels 9 --json -q";
  expectXorSetReproducedByItsSeed("variance --sampler dofnet:randomize=owen -n 256 -d 4 -m 6 --seed 3 " + f, 6, 4, [&](uint64_t seed) {
    return "variance --sampler dofnet:randomize=owen-xor,scramble=" + std::to_string(seed) + " -n 256 -d 4 -m 2 --seed 9 " + f;
  });
  EXPECT_EQ(2, test::runAnisamp("variance --sampler dofnet -n 64 -d 4 --integrand lightfield:d=4,tex=gauss --method xor -q", &out));
  EXPECT_NE(out.find("depends on 4 axes"), std::string::npos) << out;
}

}  // namespace
}  // namespace anisamp
