// Variance you can trust at any N: the pair-sum identity (no truncation) against closed forms
// and brute force, the support-shaped frequency set of `exact` against the pair sum on the same
// sets, its remainder bound, the seed's N-rooks rate, and the hard cases of issue #12.
#include <omp.h>

#include <cmath>

#include "core/error.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "variance/frequency_set.h"
#include "variance/grid_autocovariance.h"
#include "variance/pair_variance.h"
#include "variance/variance.h"
#include "test_util.h"

namespace anisamp {
namespace {

SpectralVarianceOptions defaults() {
  SpectralVarianceOptions o;
  o.spectrum.method = SpectrumMethod::Auto;
  o.spectrum.nufft.eps = 1e-9;
  o.spectrum.nufft.planning = FftPlanning::Estimate;
  return o;
}

double autocov(const Integrand& f, const std::vector<double>& delta) {
  double out = 0;
  f.autocovariance(1, delta.data(), &out);
  return out;
}

// Brute force: int f(x) f(x + delta) dx - (int f)^2 by the midpoint rule on a G^2 grid. For
// indicators the error is about perimeter / G (cells cut by an edge), so kMidpointTolerance.
double midpointAutocovariance(const Integrand& f, double dx, double dy, int G) {
  double sum = 0;
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j) {
      const double a[2] = {(i + 0.5) / G, (j + 0.5) / G};
      double b[2] = {a[0] + dx, a[1] + dy};
      for (double& v : b) v -= std::floor(v);
      sum += f.eval(a) * f.eval(b);
    }
  return sum / (double(G) * G) - f.integral() * f.integral();
}

TEST(Autocovariance, ClosedFormsMatchTheMidpointRuleAndTheirEnergyAtZero) {
  const double kMidpointTolerance = 3e-3;  // G = 1000: perimeter / G for unit-perimeter shapes
  const std::vector<std::string> specs = {"step:theta=0,c=0.37", "step:theta=30,c=0.6", "step:theta=200,c=-0.3",
                                          "box:w=0.2,h=0.3", "box:angle=20,w=0.2,cx=0.4", "disk:r=0.3,cx=0.2",
                                          "disk:r=0.45", "gauss:sigma=0.1", "gauss:sx=0.12,sy=0.05,angle=35",
                                          "cosine:k=3;-2,a=0.7,c=2",
                                          "lightfield:d=2,tex=step,tex.c=0.37,s=0.625",
                                          "lightfield:d=2,tex=disk,tex.r=0.2,s=-1.7"};
  const double deltas[][2] = {{0.0, 0.0}, {0.13, 0.0}, {0.31, 0.77}, {-0.45, 0.2}, {0.9, 0.95}};
  for (const auto& spec : specs) {
    auto f = makeIntegrand(spec);
    ASSERT_TRUE(f->hasAutocovariance()) << spec;
    EXPECT_NEAR(autocov(*f, {0.0, 0.0}), f->spectralEnergy(), 1e-12) << spec << ": C_f(0) = sigma_f^2";
    for (const auto& d : deltas) {
      const double closed = autocov(*f, {d[0], d[1]});
      const double brute = midpointAutocovariance(*f, d[0], d[1], 1000);
      EXPECT_NEAR(closed, brute, kMidpointTolerance) << spec << " at (" << d[0] << ", " << d[1] << ")";
      EXPECT_NEAR(closed, autocov(*f, {d[0] + 1.0, d[1] - 2.0}), 1e-12) << spec << ": periodic";
      EXPECT_NEAR(closed, autocov(*f, {-d[0], -d[1]}), 1e-12) << spec << ": even";
    }
  }
}

TEST(Autocovariance, FourDimensionalLightfieldOfAProductTextureFactors) {
  // g(x, y) = [x in Ix] [y in Iy] makes f = gx(x + s u) gy(y + t v): C_f + m^2 factors into
  // the two 2D lightfields' (C + m^2), each with its own wrap of the lens coordinate.
  auto f4 = makeIntegrand("lightfield:d=4,tex=box,tex.cx=0.4,tex.cy=0.5,tex.w=0.2,tex.h=0.3,s=0.625,t=-1.3");
  auto fx = makeIntegrand("lightfield:d=2,tex=box,tex.a=0.2,tex.b=0.6,s=0.625");
  auto fy = makeIntegrand("lightfield:d=2,tex=box,tex.a=0.2,tex.b=0.8,s=-1.3");
  const double mx = fx->integral(), my = fy->integral();
  for (const auto& d : std::vector<std::vector<double>>{{0.1, 0.2, 0.3, 0.4}, {-0.4, 0.7, 0.95, 0.05}, {0, 0, 0, 0}}) {
    const double c4 = autocov(*f4, d) + f4->integral() * f4->integral();
    const double c2 = (autocov(*fx, {d[0], d[2]}) + mx * mx) * (autocov(*fy, {d[1], d[3]}) + my * my);
    EXPECT_NEAR(c4, c2, 1e-13);
  }
}

TEST(PairVariance, OnePointAndCoincidentPointsGiveTheIntegrandsVariance) {
  // N = 1, or N copies of one point: only C_f(0) enters, Var = sigma_f^2.
  auto f = makeIntegrand("disk:r=0.3");
  PointSet one(1, 1, 2);
  one.at(0, 0, 0) = 0.3;
  one.at(0, 0, 1) = 0.8;
  EXPECT_NEAR(pairVariance(one, *f).variance, f->spectralEnergy(), 1e-15);
  PointSet same(1, 500, 2);
  for (std::size_t k = 0; k < 500; ++k) {
    same.at(0, k, 0) = 0.3;
    same.at(0, k, 1) = 0.8;
  }
  EXPECT_NEAR(pairVariance(same, *f).variance, f->spectralEnergy(), 1e-14);
}

TEST(PairVariance, EquispacedLatticeOnAStepIsTheClosedForm) {
  // x_k = (k + 1/2) / N (below 1e-6 of white noise on the x axis out to |nu| = N: exactly 0)
  // against [x < c]: a CP shift leaves Var = q (1 - q) / N^2, q = frac(N c).
  const std::size_t n = 1000;
  const double c = 0.3737;
  PointSet ps(1, n, 2);
  for (std::size_t k = 0; k < n; ++k) {
    ps.at(0, k, 0) = (k + 0.5) / n;
    ps.at(0, k, 1) = std::fmod(0.618 * k, 1.0);
  }
  auto f = makeIntegrand("step:theta=0,c=" + std::to_string(c));
  const double q = n * c - std::floor(n * c), expected = q * (1 - q) / double(n * n);
  EXPECT_NEAR(pairVariance(ps, *f).variance, expected, 1e-6 * expected);
  SpectralInputs in = convergedSpectralInputs(ps, *f, defaults());
  SpectralVariance ex = exactVariance(in);
  EXPECT_NEAR(ex.variance, expected, 0.01 * expected) << "frequencies " << ex.frequencies;
  // A single line of support: only the x axis is summed.
  ASSERT_EQ(in.components.size(), 1u);
  EXPECT_EQ(in.components[0].component.mask, 1u);
}

TEST(PairVariance, TinyVarianceOnALargeMeanKeepsItsDigits) {
  // f = 1 + 1e-8 cos(2 pi k.x): Var ~ 1e-16 / (2N) E[P_S(k)], 1e-16 of (int f)^2 and below.
  auto s = makeSampler("jitter");
  PointSet ps = generatePointSet(*s, 256, 2, 8, 4);
  auto f = makeIntegrand("cosine:k=3;1,a=1e-8,c=1");
  const double pairs = pairVariance(ps, *f).variance;
  const SpectralVariance ex = exactVariance(convergedSpectralInputs(ps, *f, defaults()));
  ASSERT_GT(pairs, 0.0);
  EXPECT_LT(pairs, 1e-16);
  EXPECT_NEAR(pairs, ex.variance, 1e-6 * pairs);
}

TEST(PairVariance, BitIdenticalOnAnyThreadCount) {
  auto s = makeSampler("cmj");
  PointSet ps = generatePointSet(*s, 777, 2, 2, 9);
  auto f = makeIntegrand("step:theta=30,c=0.6");
  omp_set_num_threads(1);
  const double one = pairVariance(ps, *f).variance;
  omp_set_num_threads(2);
  const double two = pairVariance(ps, *f).variance;
  EXPECT_EQ(one, two);
}

// The grid table (variance/grid_autocovariance.h) against the closed forms it stands in for:
// the pair sum over the table differs from the closed-form pair sum on the same sets by no more
// than the table's own resolution estimate, which is itself small.
void expectGridMatchesClosedForm(const std::string& spec, const std::string& sampler, std::size_t n, int d,
                                 double estimateAtMost, GridAutocovarianceOptions options = {}) {
  auto f = makeIntegrand(spec);
  ASSERT_TRUE(f->hasAutocovariance()) << spec;
  const GridAutocovariance table(*f, options);
  auto s = makeSampler(sampler);
  PointSet ps = generatePointSet(*s, n, d, 2, 5);
  const double estimate = table.unresolvedEnergy() / double(n);
  for (std::size_t k = 0; k < ps.sets(); ++k) {
    const double closed = pairVarianceOfSet(ps.set(k), n, d, *f);
    const double grid = pairVarianceOfSet(ps.set(k), n, d, table);
    EXPECT_LE(std::abs(grid - closed), estimate)
        << spec << " " << sampler << " N=" << n << ": closed form " << closed << ", grid " << grid;
    EXPECT_LE(estimate, estimateAtMost * closed) << spec << ": estimate " << estimate << " of " << closed;
  }
}

TEST(GridAutocovariance, PairSumMatchesTheClosedFormsIn2D) {
  // Edges parallel to the grid, oblique edges, a curved edge, a lightfield; 25 %: the estimate
  // is conservative (the actual differences are 10-30x smaller), but must stay well below the value.
  const double kEstimateAtMost = 0.25;
  for (const char* spec : {"step:theta=0,c=0.37", "step:theta=30,c=0.6", "disk:r=0.3",
                           "lightfield:d=2,tex=step,tex.c=0.37,s=0.625"})
    expectGridMatchesClosedForm(spec, "jitter", 1024, 2, kEstimateAtMost);
  expectGridMatchesClosedForm("gauss:sigma=0.1", "random", 1024, 2, 1e-3);
}

TEST(GridAutocovariance, PairSumMatchesTheClosedFormIn4D) {
  // 32^4 lags (a coarser table than the default 48^4, for the suite's time): a smooth texture
  // (its lightfield still has the lens's edge at u = 0, 1) and a disk's edge.
  GridAutocovarianceOptions coarse;
  coarse.grid = 32;
  coarse.supersample = 1;
  expectGridMatchesClosedForm("lightfield:d=4,tex=gauss,tex.sigma=0.15,s=0.625", "random", 256, 4, 0.2, coarse);
  expectGridMatchesClosedForm("lightfield:d=4,tex=disk,tex.r=0.3,s=0.625", "random", 256, 4, 0.5, coarse);
}

TEST(GridAutocovariance, AtZeroIsTheEnergyOfASmoothIntegrand) {
  auto f = makeIntegrand("gauss:sigma=0.1");
  const GridAutocovariance table(*f, {});
  const double kRelative = 1e-9;  // the averaging filter divided out exactly; no aliasing to speak of
  EXPECT_NEAR(table.atZero() / f->spectralEnergy(), 1.0, kRelative);
}

TEST(PairVariance, IntegrandWithoutAClosedFormGoesThroughTheGridTable) {
  // The 2D occluder: pairs over the table against exact over its frequency set, same sets.
  auto s = makeSampler("jitter");
  PointSet ps = generatePointSet(*s, 1024, 2, 4, 1);
  auto f = makeIntegrand("occluder");
  ASSERT_FALSE(f->hasAutocovariance());
  const PairVariance pr = pairVariance(ps, *f);
  EXPECT_NE(pr.autocovariance, "closed form");
  EXPECT_GT(pr.resolutionError, 0.0);
  const SpectralInputs in = convergedSpectralInputs(ps, *f, defaults());
  const SpectralVariance ex = exactVariance(in);
  const VarianceDifference diff = exactMinusPairs(exactVariancePerSet(in), pr);
  EXPECT_LE(std::abs(diff.mean), pr.resolutionError + ex.truncationBound + 3 * diff.standardError)
      << "exact " << ex.variance << ", pairs " << pr.variance;
  // Beyond 4D there is no table: a clear error.
  auto r5 = makeSampler("random");
  PointSet five = generatePointSet(*r5, 8, 5, 1, 1);
  EXPECT_THROW(pairVariance(five, *makeIntegrand("lightfield:d=2,tex=step,s=0.5")), InputError);
}

struct Case {
  std::string sampler, params;
  std::size_t n;
  int d;
  std::string integrand;
};

// exact (defaults) and pairs on the same sets: within 3 %, and the difference inside the
// remainder bound plus three standard errors of the per-set differences.
void expectAgreement(const Case& c, std::size_t sets) {
  auto s = makeSampler(c.sampler, ParamSet::parse(c.params, c.sampler));
  auto f = makeIntegrand(c.integrand);
  PointSet ps = generatePointSet(*s, c.n, c.d, sets, 21);
  SpectralInputs in = convergedSpectralInputs(ps, *f, defaults());
  const SpectralVariance ex = exactVariance(in);
  const PairVariance pr = pairVariance(ps, *f);
  const VarianceDifference diff = exactMinusPairs(exactVariancePerSet(in), pr);
  const std::string what = c.sampler + " " + c.params + " N=" + std::to_string(c.n) + " on " + c.integrand;
  const double kAgreement = 0.03;  // issue #12: default exact within 3 % of pairs
  EXPECT_NEAR(ex.variance / pr.variance, 1.0, kAgreement) << what;
  EXPECT_LE(std::abs(diff.mean), ex.truncationBound + 3 * diff.standardError + 1e-12 * pr.variance)
      << what << ": exact - pairs = " << diff.mean << " +- " << diff.standardError << ", bound "
      << ex.truncationBound;
}

TEST(ExactVariance, AgreesWithThePairSumForEverySamplerIn2D) {
  const std::vector<std::string> integrands = {"step:theta=0,c=0.37", "step:theta=30,c=0.6", "box:w=0.2,h=0.3",
                                               "disk:r=0.3", "gauss:sigma=0.1",
                                               "lightfield:d=2,tex=step,tex.c=0.37,s=0.625"};
  const std::vector<std::pair<std::string, std::string>> samplers = {
      {"random", ""}, {"jitter", ""}, {"nrooks", ""}, {"mj", ""}, {"cmj", ""}, {"poisson", ""}, {"ccvt", ""},
      {"halton", "randomize=owen"}, {"sobol", "randomize=owen"}, {"padded", ""}, {"sheared", "shear=0.5,randomize=none"}};
  for (const auto& [sampler, params] : samplers)
    for (const auto& f : integrands) expectAgreement({sampler, params, 256, 2, f}, 8);
}

TEST(ExactVariance, AgreesWithThePairSumIn4D) {
  const std::vector<std::string> integrands = {"lightfield:d=4,tex=disk,tex.r=0.3,s=0.625",
                                               "lightfield:d=4,tex=step,tex.theta=30,tex.c=0.6,s=0.3"};
  const std::vector<std::pair<std::string, std::string>> samplers = {
      {"random", ""}, {"padded", "pairs=mj"}, {"xuyv", "xu=mj,yv=mj"}, {"sobol", "randomize=owen"}, {"nrooks", ""}};
  for (const auto& [sampler, params] : samplers)
    for (const auto& f : integrands) expectAgreement({sampler, params, 256, 4, f}, 4);
}

TEST(ExactVariance, NRooksOnAnAxisAlignedStepConvergesAtMinusTwo) {
  // The seed's first result, which the old K-ball truncation missed (slope -1.56).
  std::vector<double> ns, vs;
  auto s = makeSampler("nrooks");
  auto f = makeIntegrand("step:theta=0,c=0.37");
  for (std::size_t n : {256, 1024, 4096, 16384}) {
    PointSet ps = generatePointSet(*s, n, 2, 16, 3);
    const SpectralVariance ex = exactVariance(convergedSpectralInputs(ps, *f, defaults()));
    EXPECT_TRUE(ex.converged) << ex.warning;
    ns.push_back(double(n));
    vs.push_back(ex.variance);
  }
  const SlopeFit fit = fitLogLogSlope(ns, vs);
  EXPECT_NEAR(fit.slope, -2.0, 0.1) << "se " << fit.standardError;
}

TEST(ExactVariance, SheerInFocusAndSteepLightfieldsAgreeWithThePairSum) {
  // s = 0: all energy on the x axis (one line); |s| = 50: the energy far out along the shear.
  auto zero = makeIntegrand("lightfield:d=2,tex=step,tex.c=0.37,s=0");
  EXPECT_TRUE(zero->energyOnSupport(1u));
  EXPECT_FALSE(zero->energyOnSupport(3u)) << "in focus: nothing off the nu_u = 0 axis";
  EXPECT_FALSE(zero->energyOnSupport(2u));
  for (const char* spec : {"lightfield:d=2,tex=step,tex.c=0.37,s=0", "lightfield:d=2,tex=disk,tex.r=0.2,s=50",
                           "lightfield:d=2,tex=disk,tex.r=0.2,s=-50"})
    expectAgreement({"jitter", "", 256, 2, spec}, 8);
}

TEST(ExactVariance, WarnsWhenACapStopsTheFrequencySet) {
  // Planes capped at 4 cannot hold a jittered disk: the remainder bound exceeds 1 % and says so.
  auto s = makeSampler("jitter");
  PointSet ps = generatePointSet(*s, 1024, 2, 4, 3);
  auto f = makeIntegrand("disk:r=0.3");
  SpectralVarianceOptions o = defaults();
  o.caps.plane = 4;
  o.timeBudget = 5;
  const SpectralVariance ex = exactVariance(convergedSpectralInputs(ps, *f, o));
  EXPECT_FALSE(ex.converged);
  EXPECT_NE(ex.warning.find("remainder bound"), std::string::npos) << ex.warning;
  // ... and the bound it names covers the truth.
  const double pairs = pairVariance(ps, *f).variance;
  EXPECT_LE(std::abs(ex.variance - pairs), ex.truncationBound) << "pairs " << pairs;
}

TEST(ExactVariance, BoundCoversAStratifiedSetBeyondACoefficientTable) {
  // The 4D occluder has a numeric coefficient table of radius 8, so its frequency set stops
  // there; Owen-scrambled Sobol' stays far below white noise beyond it, where the outer halves'
  // deviation cannot see. The bound must still cover exact - empirical on the same sets. (It
  // did not before |D| >= 1 beyond a table: 4.9e-8 against a difference of 1.4e-7 here.)
  auto s = makeSampler("sobol", ParamSet::parse("randomize=owen", "sobol"));
  PointSet ps = generatePointSet(*s, 49152, 4, 2, 5);  // the main job's N
  // The evaluation report's occluder (a disk card at slope 1 over a step at 0.25).
  auto f = makeIntegrand("occluder:d=4,s1=1,s2=0.25,mask=disk,mask.r=0.25,bg=step,bg.c=0.45");
  // The evaluation report's frequency set (src/evaluation/report.cpp): no slabs, every component, one
  // set for all its integrands, so a closed-form lightfield takes the set past the table.
  auto lightfield = makeIntegrand("lightfield:d=4,tex=disk,tex.r=0.3,s=0.625");
  SpectralVarianceOptions o = defaults();
  o.caps.axis = 16384;
  o.caps.plane = 256;
  o.caps.generic = 10;
  o.caps.slab = 0;
  o.everyComponent = true;
  const SpectralInputs in = convergedSpectralInputs(ps, {lightfield.get(), f.get()}, o)[1];
  EXPECT_TRUE(in.tableLimited);
  const SpectralVariance ex = exactVariance(in);
  const EmpiricalVariance em = empiricalVarianceOfSets(ps, *f, 4000, 3, VarianceRandomization::CranleyPatterson);
  const double halfWidth = 0.5 * (em.ciHigh - em.ciLow);
  EXPECT_LE(std::abs(ex.variance - em.variance), ex.truncationBound + halfWidth)
      << "exact " << ex.variance << " (bound " << ex.truncationBound << ") against empirical " << em.variance << " ["
      << em.ciLow << ", " << em.ciHigh << "]";
  EXPECT_FALSE(ex.converged);
  EXPECT_NE(ex.warning.find("coefficient table"), std::string::npos) << ex.warning;
}

TEST(ExactVariance, ConesOnTheConvergedSetTendToExactAtLargeN) {
  // N-rooks on an axis-aligned step at N = 4096: the axis line runs to 8 N. One cone (the
  // isotropic formula) is off by orders of magnitude; the binned form approaches exact as cones
  // narrow, but a bin at radius r of K cones spans pi r / K frequencies across, mixing the axis
  // with white neighbours until K ~ N: each fourfold K must cut the error at least twofold.
  auto s = makeSampler("nrooks");
  auto f = makeIntegrand("step:theta=0,c=0.37");
  PointSet ps = generatePointSet(*s, 4096, 2, 8, 3);
  SpectralVarianceOptions o = defaults();
  o.everyComponent = true;
  SpectralInputs in = convergedSpectralInputs(ps, *f, o);
  const double exact = exactVariance(in).variance;
  EXPECT_GT(conesVariance(in, 1).variance / exact, 100.0);
  double previous = INFINITY;
  for (int k : {16, 64, 256, 1024}) {
    const double err = std::abs(conesVariance(in, k).variance / exact - 1.0);
    EXPECT_LT(err, previous / 2) << k << " cones";
    previous = err;
  }
}

TEST(ExactVariance, LightfieldPulledBackThroughAShearIsALightfieldAgain) {
  // h(a, b) = f((a - sigma b) mod 1, b) pointwise, and closed form (so base-cp reaches radius N).
  for (int d : {2, 4}) {
    auto f = makeIntegrand(d == 2 ? "lightfield:d=2,tex=step,tex.c=0.8,s=0.5"
                                  : "lightfield:d=4,tex=disk,tex.r=0.3,s=0.625,t=-0.4");
    auto h = pullBackThroughShear(*f, 0.3, 0.7);
    EXPECT_TRUE(h->closedForm());
    EXPECT_TRUE(h->hasAutocovariance());
    for (int i = 0; i < 200; ++i) {
      double a[4], x[4];
      for (int j = 0; j < d; ++j) a[j] = std::fmod(0.1234 + 0.6180339887 * (i * d + j), 1.0);
      for (int j = 0; j < d; ++j) x[j] = a[j];
      if (d == 2) {
        x[0] = a[0] - 0.3 * a[1];
      } else {
        x[0] = a[0] - 0.3 * a[2];
        x[1] = a[1] - 0.7 * a[3];
      }
      for (int j = 0; j < d; ++j) x[j] -= std::floor(x[j]);
      EXPECT_EQ(h->eval(a), f->eval(x)) << d << "D point " << i;
    }
  }
}

TEST(FrequencySet, ComponentsPartitionTheBox) {
  // With one radius for every kind the components are exactly the box -K..K^d minus 0.
  for (int d : {1, 2, 3, 4}) {
    const int K = 3;
    std::size_t members = 0;
    for (const auto& c : frequencyComponents(d, {K, K, K})) {
      int nu[8];
      for (std::size_t m = 0; m < c.gridSize(); ++m) members += c.member(m, d, nu) > 0;
    }
    EXPECT_EQ(members, std::size_t(std::pow(2 * K + 1, d)) - 1) << d << "D";
  }
}

TEST(VarianceCli, PairsMethodAndTheDifferenceAreReported) {
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("variance --sampler nrooks -n 256 -m 4 --integrand step:c=0.37 --method exact,pairs "
                                "--json -q", &out));
  EXPECT_NE(out.find("\"pairs\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"exact_minus_pairs\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"converged\": true"), std::string::npos) << out;
  // No closed form: the grid table, named with its resolution error; a bad grid is an input error.
  EXPECT_EQ(0, test::runAnisamp("variance --sampler random -n 64 --integrand occluder --method pairs -q", &out)) << out;
  EXPECT_NE(out.find("grid table"), std::string::npos) << out;
  EXPECT_NE(out.find("resolution error"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler random -n 64 --integrand occluder --method pairs --pairs-grid 7 -q", &out));
  EXPECT_NE(out.find("--pairs-grid"), std::string::npos) << out;
}

}  // namespace
}  // namespace anisamp
