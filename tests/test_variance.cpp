// Variance engine: the identity against closed forms and against real Monte Carlo runs, cones
// tending to exact, randomize-then-warp, known rates, and the numerically hard cases.
#include <cmath>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "variance/variance.h"
#include "variance/variance_run.h"
#include "test_util.h"

namespace anisamp {
namespace {

struct Predicted {
  SpectralVariance exact;
  EmpiricalVariance empirical;
};

SpectrumOptions exactSpectrum() {
  SpectrumOptions o;
  o.method = SpectrumMethod::Nufft;
  o.nufft.eps = 1e-10;
  o.nufft.planning = FftPlanning::Estimate;
  return o;
}

Predicted predict(const std::string& sampler, const std::string& params, std::size_t n, int d,
                  const std::string& integrand, std::size_t sets, std::size_t trials, int radius = 0) {
  auto s = makeSampler(sampler, ParamSet::parse(params, sampler));
  auto f = makeIntegrand(integrand);
  PointSet ps = generatePointSet(*s, n, d, sets, 77);
  SpectralVarianceOptions so;
  so.radius = radius;
  so.spectrum = exactSpectrum();
  SpectralInputs in = convergedSpectralInputs(ps, *f, so);
  return {exactVariance(in), empiricalVariance(*s, n, d, *f, trials, 5, VarianceRandomization::CranleyPatterson)};
}

// The empirical 95% interval, widened by 3 standard errors of the prediction (which itself is
// an average over finitely many realizations) and its truncation bound.
::testing::AssertionResult agree(const Predicted& p) {
  const double slack = 3 * p.exact.standardError + p.exact.truncationBound;
  if (p.exact.variance >= p.empirical.ciLow - slack && p.exact.variance <= p.empirical.ciHigh + slack)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "exact " << p.exact.variance << " (se " << p.exact.standardError
                                       << ") outside empirical CI [" << p.empirical.ciLow << ", "
                                       << p.empirical.ciHigh << "]";
}

TEST(VarianceIdentity, NRooksOnACosineIsTheAxisSpectrumOver2N) {
  // Var = E[P_S(3,0)] / (2N) with the closed-form N-rooks axis spectrum 1 - sinc^2(3 pi / N).
  const std::size_t n = 64;
  Predicted p = predict("nrooks", "", n, 2, "cosine:k=3;0", 400, 4000, 8);
  const double x = 3 * M_PI / n;
  const double expected = (1 - std::pow(std::sin(x) / x, 2)) / (2.0 * n);
  EXPECT_NEAR(p.exact.variance, expected, 4 * p.exact.standardError + 1e-12);
  EXPECT_TRUE(agree(p));
  EXPECT_EQ(p.exact.truncationBound, 0.0);  // a single frequency: nothing beyond K
}

TEST(VarianceIdentity, ExactLiesInsideTheEmpiricalIntervalAcrossSamplersAndIntegrands) {
  const std::vector<std::tuple<std::string, std::string, std::size_t, int, std::string>> cases = {
      {"random", "", 256, 2, "disk:r=0.3"},
      {"jitter", "", 256, 2, "disk:r=0.3"},
      {"nrooks", "", 256, 2, "step:theta=0,c=0.37"},
      {"mj", "", 240, 2, "step:theta=20,c=0.5"},
      {"cmj", "", 256, 2, "gauss:sx=0.1,sy=0.05,angle=30"},
      {"sobol", "", 256, 2, "disk:r=0.25"},
      {"padded", "pairs=mj", 64, 4, "lightfield:d=4,tex=gauss,tex.sigma=0.15,s=0.5"},
      {"xuyv", "", 64, 4, "lightfield:d=4,tex=gauss,tex.sigma=0.15,s=0.5"},
  };
  for (const auto& [sampler, params, n, d, integrand] : cases) {
    Predicted p = predict(sampler, params, n, d, integrand, 32, 3000, d == 4 ? 14 : 0);
    EXPECT_TRUE(agree(p)) << sampler << " on " << integrand;
  }
}

TEST(VarianceCones, IsotropicFormulaMissesNRooksAxesAndManyConesRecoverExact) {
  auto s = makeSampler("nrooks");
  auto f = makeIntegrand("step:theta=0,c=0.37");
  PointSet ps = generatePointSet(*s, 256, 2, 32, 3);
  SpectralInputs in = prepareSpectralInputs(ps, *f, 128, exactSpectrum());
  const double exact = exactVariance(in).variance;
  const double isotropic = conesVariance(in, 1).variance;
  EXPECT_GT(isotropic / exact, 10.0) << "the paper's point: one cone is wrong by a large factor";
  double previous = 1e300;
  for (int k : {1, 4, 16, 64, 256, 1024}) {
    const double err = std::abs(conesVariance(in, k).variance - exact) / exact;
    EXPECT_LE(err, previous * 1.05 + 1e-12) << "K=" << k;
    previous = err;
  }
  EXPECT_LT(previous, 0.05) << "1024 cones";
}

TEST(VarianceCones, FourDimensionalConesTendToExact) {
  auto s = makeSampler("padded", ParamSet::parse("pairs=mj", "padded"));
  auto f = makeIntegrand("lightfield:d=4,tex=step,tex.c=0.37,s=0.5");
  PointSet ps = generatePointSet(*s, 64, 4, 16, 3);
  SpectralInputs in = prepareSpectralInputs(ps, *f, 10, exactSpectrum());
  const double exact = exactVariance(in).variance;
  const double coarse = std::abs(conesVariance(in, 1).variance - exact) / exact;
  const double fine = std::abs(conesVariance(in, 24).variance - exact) / exact;
  EXPECT_LT(fine, coarse);
  EXPECT_LT(fine, 0.1);
}

TEST(VarianceRandomizeThenWarp, ShearedBaseCpMatchesThePulledBackIdentity) {
  // Sheared N-rooks randomized before the shear: exact = the base set's spectrum against
  // h = f o shear; empirical = the sampler's own trials.
  const std::size_t n = 256;
  auto f = makeIntegrand("lightfield:tex=step,tex.c=0.8,s=0.5");
  auto sheared = makeSampler("sheared", ParamSet::parse("shear=0.5,base=nrooks,randomize=cp", "s"));
  auto base = makeSampler("nrooks");
  PointSet baseSets = generatePointSet(*base, n, 2, 32, 9);
  auto h = pullBackThroughShear(*f, 0.5, 0.5);
  SpectralInputs in = prepareSpectralInputs(baseSets, *h, 256, exactSpectrum());
  Predicted p{exactVariance(in), empiricalVariance(*sheared, n, 2, *f, 4000, 4, VarianceRandomization::None)};
  EXPECT_TRUE(agree(p));
  // Randomized after the shear the variance is far larger (the alignment is lost).
  auto plain = makeSampler("sheared", ParamSet::parse("shear=0.5,base=nrooks,randomize=none", "s"));
  EmpiricalVariance after = empiricalVariance(*plain, n, 2, *f, 2000, 4, VarianceRandomization::CranleyPatterson);
  EXPECT_GT(after.ciLow, 5 * p.empirical.ciHigh);
}

SlopeFit measuredSlope(const std::string& sampler, const std::string& params, const std::string& integrand,
                       VarianceRandomization r, const std::vector<std::size_t>& ns) {
  auto s = makeSampler(sampler, ParamSet::parse(params, sampler));
  auto f = makeIntegrand(integrand);
  std::vector<double> x, v;
  for (std::size_t n : ns) {
    x.push_back(double(n));
    v.push_back(empiricalVariance(*s, n, f->dims(), *f, 1500, 21, r).variance);
  }
  return fitLogLogSlope(x, v);
}

// The acceptance rule for known rates.
constexpr double kRateTolerance = 0.15;

TEST(VarianceRates, KnownRatesComeOutWithinTolerance) {
  const std::vector<std::size_t> squares = {256, 1024, 4096, 16384};
  const auto cp = VarianceRandomization::CranleyPatterson;
  EXPECT_NEAR(measuredSlope("random", "", "disk:r=0.3", cp, squares).slope, -1.0, kRateTolerance);
  EXPECT_NEAR(measuredSlope("jitter", "", "disk:r=0.3", cp, squares).slope, -1.5, kRateTolerance);
  EXPECT_NEAR(measuredSlope("jitter", "", "gauss:sigma=0.1", cp, squares).slope, -2.0, kRateTolerance);
  EXPECT_NEAR(measuredSlope("nrooks", "", "step:theta=0,c=0.37", cp, squares).slope, -2.0, kRateTolerance);
  EXPECT_NEAR(measuredSlope("nrooks", "", "step:theta=30,c=0.4", cp, squares).slope, -1.0, kRateTolerance);
  EXPECT_NEAR(measuredSlope("mj", "", "disk:r=0.3", cp, squares).slope, -1.5, kRateTolerance);
  EXPECT_NEAR(measuredSlope("xuyv", "", "lightfield:d=4,tex=step,tex.c=0.37,s=0.5", cp, squares).slope, -1.5,
              kRateTolerance);
  EXPECT_NEAR(measuredSlope("sheared", "shear=0.5,randomize=cp", "lightfield:tex=step,tex.c=0.8,s=0.5",
                            VarianceRandomization::None, squares).slope,
              -2.0, kRateTolerance);
  EXPECT_NEAR(measuredSlope("sheared", "shear=0.5,randomize=none", "lightfield:tex=step,tex.c=0.8,s=0.5", cp,
                            squares).slope,
              -1.0, kRateTolerance);
}

// f = 1 + 1e-8 cos(2 pi x): Var = (1e-8)^2 / 2 / N, about 2e-19 of (int f)^2 = 1 at N = 256.
TEST(VarianceHardCases, TinyVariancesRelativeToTheSquaredIntegral) {
  auto s = makeSampler("random");
  auto f = makeIntegrand("cosine:k=1;0,a=1e-8,c=1");
  const std::size_t n = 256;
  const double expected = 1e-16 / 2 / n;
  PointSet ps = generatePointSet(*s, n, 2, 8, 1);
  SpectralInputs in = prepareSpectralInputs(ps, *f, 4, exactSpectrum());
  SpectralVariance ex = exactVariance(in);
  EXPECT_NEAR(ex.variance, expected, 5 * ex.standardError + 1e-30);
  EmpiricalVariance em = empiricalVariance(*s, n, 2, *f, 4000, 2, VarianceRandomization::CranleyPatterson);
  EXPECT_GT(em.variance, 0.0);
  EXPECT_LT(expected, em.ciHigh);
  EXPECT_GT(expected, em.ciLow);
}

TEST(VarianceHardCases, SlopeFitsOverTwelveDecades) {
  std::vector<double> n, v;
  for (double x = 1; x <= 1e6; x *= 2) {
    n.push_back(x);
    v.push_back(3.7e-3 * std::pow(x, -2.0));  // 1e-3 .. 1e-15
  }
  SlopeFit fit = fitLogLogSlope(n, v);
  EXPECT_NEAR(fit.slope, -2.0, 1e-12);
  EXPECT_LT(fit.standardError, 1e-12);
  EXPECT_NEAR(std::exp(fit.intercept), 3.7e-3, 1e-12);
}

TEST(VarianceHardCases, InFocusAndVerySteepLightfields) {
  for (const char* spec : {"lightfield:tex=gauss,tex.sigma=0.1,s=0", "lightfield:tex=gauss,tex.sigma=0.1,s=60"}) {
    Predicted p = predict("jitter", "", 256, 2, spec, 32, 3000, 0);
    EXPECT_TRUE(agree(p)) << spec;
    EXPECT_TRUE(std::isfinite(p.exact.variance));
  }
}

TEST(VarianceHardCases, IntegrandWithTinySupport) {
  // disk r = 1e-3 with white noise: E[P_S] = 1, so Var = p (1 - p) / N exactly.
  auto s = makeSampler("random");
  auto f = makeIntegrand("disk:r=0.001");
  const std::size_t n = 16384;
  const double p = M_PI * 1e-6, expected = p * (1 - p) / n;
  PointSet ps = generatePointSet(*s, 1024, 2, 4, 1);
  SpectralInputs in = prepareSpectralInputs(ps, *f, 64, exactSpectrum());
  SpectralVariance ex = exactVariance(in);
  const double expected1024 = p * (1 - p) / 1024;
  EXPECT_NEAR(ex.variance, expected1024, 5 * ex.standardError + ex.truncationBound + 1e-3 * expected1024);
  const std::size_t trials = 20000;
  EmpiricalVariance em = empiricalVariance(*s, n, 2, *f, trials, 3, VarianceRandomization::CranleyPatterson);
  // About T N p = 1000 hits in all: the sample variance is Poisson-limited, relative error
  // 1/sqrt(hits); allow 4 of those.
  EXPECT_NEAR(em.variance / expected, 1.0, 4.0 / std::sqrt(trials * n * p));
}

TEST(VarianceHardCases, TruncationBoundCoversTheSlowTailOfADiscontinuity) {
  // P_f of an edge decays like |nu|^-3: compare K against 4K; the difference must lie within
  // the bound reported at K plus the statistical error of both.
  auto s = makeSampler("jitter");
  auto f = makeIntegrand("step:theta=25,c=0.55");
  PointSet ps = generatePointSet(*s, 256, 2, 16, 5);
  SpectralVariance small = exactVariance(prepareSpectralInputs(ps, *f, 32, exactSpectrum()));
  SpectralVariance large = exactVariance(prepareSpectralInputs(ps, *f, 128, exactSpectrum()));
  EXPECT_GT(small.tailEnergy, large.tailEnergy);
  EXPECT_LE(std::abs(small.variance - large.variance),
            small.truncationBound + 3 * (small.standardError + large.standardError))
      << "bound " << small.truncationBound;
  EXPECT_GT(small.truncationBound, 0.0);
}

TEST(VarianceCli, ReportsEveryMethodAndRejectsBadInput) {
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("variance --sampler nrooks -n 64 --integrand step:c=0.3 --trials 200 --json -q", &out));
  EXPECT_NE(out.find("\"exact\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"isotropic\""), std::string::npos);
  EXPECT_NE(out.find("\"randomization\": \"cp\""), std::string::npos);
  EXPECT_EQ(2, test::runAnisamp("variance --sampler nrooks -n 64 --integrand disk:rr=0.3", &out));
  EXPECT_NE(out.find("'rr'"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler jitter -n 64 --integrand disk --randomize base-cp", &out));
  EXPECT_EQ(2, test::runAnisamp("variance --sampler jitter -n 64 --integrand disk --method fast", &out));
  const std::string dir = test::tempDir();
  ASSERT_EQ(0, test::runAnisamp("converge --sampler random,jitter --integrand disk:r=0.3 -n 64,256,1024 "
                                "--trials 300 -o " + dir + "/c.csv --plot " + dir + "/c.png -q", &out));
  EXPECT_TRUE(test::fileExists(dir + "/c.png"));
  EXPECT_TRUE(test::fileExists(dir + "/c.csv"));
  // -n means points in every subcommand: a sweep takes a list, -n repeated, or the old --n; the
  // three spellings give the same table.
  ASSERT_EQ(0, test::runAnisamp("converge --sampler jitter --integrand disk:r=0.3 -n 64 -n 256 --trials 50 -o " + dir +
                                "/r.csv -q", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("converge --sampler jitter --integrand disk:r=0.3 --n 64,256 --trials 50 -o " + dir +
                                "/o.csv -q", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("converge --sampler jitter --integrand disk:r=0.3 -n 64,256 --trials 50 -o " + dir +
                                "/l.csv -q", &out)) << out;
  EXPECT_EQ(test::readFile(dir + "/r.csv"), test::readFile(dir + "/l.csv"));
  EXPECT_EQ(test::readFile(dir + "/o.csv"), test::readFile(dir + "/l.csv"));
  EXPECT_EQ(2, test::runAnisamp("converge --sampler jitter --integrand disk -n 64 -q", &out));
  EXPECT_NE(out.find("at least two point counts"), std::string::npos) << out;
}

TEST(VarianceCli, ConvergeXorIsVariancesXorAtEachN) {
  // converge --method xor fits the same per-N values that variance --method xor gives on the
  // same sampler, seed and sets, labelled as a digital shift.
  std::string out;
  const std::string common = " --integrand box:w=0.2,h=0.3 --method xor -m 4 --json -q";
  ASSERT_EQ(0, test::runAnisamp("converge --sampler sobol:randomize=owen -n 64,256" + common, &out)) << out;
  const auto series = nlohmann::json::parse(out);
  ASSERT_EQ(series.size(), 1u) << out;
  EXPECT_EQ(series[0]["method"], "xor");
  EXPECT_EQ(series[0]["randomization"], kDigitalShiftOfEachSet);
  for (const auto& point : series[0]["points"]) {
    const int n = int(point["n"].get<double>());
    std::string one;
    ASSERT_EQ(0, test::runAnisamp("variance --sampler sobol:randomize=owen -d 2 -n " + std::to_string(n) + common, &one)) << one;
    const double expected = nlohmann::json::parse(one)["xor"]["variance"].get<double>();
    EXPECT_NEAR(point["variance"].get<double>(), expected, 1e-12 * expected) << "N = " << n;
  }
}

TEST(Verdict, DisjointIntervalsDecideOverlappingOnesTie) {
  EmpiricalVariance low, high, overlap;
  low.ciLow = 1.0, low.ciHigh = 2.0;
  high.ciLow = 2.5, high.ciHigh = 3.0;
  overlap.ciLow = 1.9, overlap.ciHigh = 2.6;
  EXPECT_EQ(compareByIntervals(low, high), Verdict::Win);
  EXPECT_EQ(compareByIntervals(high, low), Verdict::Loss);
  EXPECT_EQ(compareByIntervals(low, overlap), Verdict::Tie);
  EXPECT_EQ(compareByIntervals(overlap, high), Verdict::Tie);
  EXPECT_STREQ(toString(Verdict::Win), "win");
}

}  // namespace
}  // namespace anisamp

namespace anisamp {
namespace {

// The F interval of a variance ratio: for equal trial counts it is symmetric on a log scale
// (the F quantiles are reciprocal: low * high = ratio^2), and over many pairs of normal samples
// whose true variances differ by 2 it covers 2 about 95 % of the time (400 repetitions: the
// coverage's binomial standard deviation is 0.011; kCoverageSlack is 3 of them).
TEST(VarianceRatio, FIntervalIsLogSymmetricAndCoversTheTrueRatio) {
  constexpr double kCoverageSlack = 0.033;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  int covered = 0;
  constexpr int kRepetitions = 400;
  for (int r = 0; r < kRepetitions; ++r) {
    std::vector<double> a(50), b(50);
    for (double& x : a) x = std::sqrt(2.0) * normal(rng);
    for (double& x : b) x = normal(rng);
    const VarianceRatio v = varianceRatio(summarizeEstimates(a), summarizeEstimates(b));
    ASSERT_LT(v.low, v.ratio);
    ASSERT_GT(v.high, v.ratio);
    ASSERT_NEAR(v.low * v.high / (v.ratio * v.ratio), 1.0, 1e-9) << "equal trials: reciprocal F quantiles";
    covered += v.low <= 2.0 && 2.0 <= v.high;
  }
  EXPECT_NEAR(double(covered) / kRepetitions, 0.95, kCoverageSlack) << covered << " of " << kRepetitions;
}

// A zero variance (a net integrating an aligned texture exactly) gives no interval: both zero
// is a ratio of 1, only the other zero an infinite ratio; never a NaN.
TEST(VarianceRatio, ZeroVariancesGiveNoNaN) {
  EmpiricalVariance zero, some;
  zero.trials = some.trials = 10;
  some.variance = 1e-6;
  const VarianceRatio both = varianceRatio(zero, zero), other = varianceRatio(some, zero), mine = varianceRatio(zero, some);
  EXPECT_EQ(both.ratio, 1.0);
  EXPECT_TRUE(std::isinf(other.ratio));
  EXPECT_EQ(mine.ratio, 0.0);
  EXPECT_EQ(mine.low, 0.0);
  EXPECT_EQ(mine.high, 0.0);
}

}  // namespace
}  // namespace anisamp
