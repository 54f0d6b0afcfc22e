// Optimizers: the analytic gradient against finite differences (NUFFT and direct objectives),
// a problem whose optimum is known, wrap invariance, checkpoint/resume identity, interruption,
// and the numerically hard cases, each a named test.
#include <omp.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "io/point_io.h"
#include "optimizers/design.h"
#include "optimizers/optimize_job.h"
#include "optimizers/optimizer.h"
#include "samplers/sampler.h"
#include "test_util.h"

namespace anisamp {
namespace {

Target targetFrom(const std::string& shapeJson, int dims = 2, const std::string& axes = "xy") {
  return parseTarget("{\"name\": \"t\", \"dims\": " + std::to_string(dims) + ", \"projections\": [{\"axes\": \"" + axes +
                         "\", \"shape\": " + shapeJson + "}]}",
                     "test", ".");
}

PointSet start(const std::string& sampler, std::size_t n, int d, uint64_t seed, const std::string& params = "") {
  auto s = makeSampler(sampler, ParamSet::parse(params, sampler));
  return generatePointSet(*s, n, d, 1, seed);
}

NufftOptions tight() {
  NufftOptions o;
  o.eps = 1e-12;
  o.planning = FftPlanning::Estimate;
  return o;
}

// Central differences; relative error of the analytic gradient in the max norm.
double gradientError(SpectralObjective& f, std::vector<double> x, double h) {
  std::vector<double> g(x.size());
  double c;
  f.evaluate(x.data(), &c, g.data());
  double worst = 0, scale = 0;
  for (double v : g) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < x.size(); i += std::max<std::size_t>(1, x.size() / 40)) {
    const double keep = x[i];
    double cp, cm;
    x[i] = keep + h;
    f.evaluate(x.data(), &cp, nullptr);
    x[i] = keep - h;
    f.evaluate(x.data(), &cm, nullptr);
    x[i] = keep;
    worst = std::max(worst, std::abs((cp - cm) / (2 * h) - g[i]));
  }
  return worst / scale;
}

// Finite differences with h = 1e-6 of a cost ~1e3 leave ~1e-7 relative; the analytic gradient
// must agree to this.
constexpr double kGradientTolerance = 1e-5;

TEST(OptimizerGradient, MatchesFiniteDifferencesForNufftAndDirectAtSeveralSizes) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.6, "outside": 0.3})");
  Target wedge = parseTarget(R"({"name": "w", "dims": 4, "projections": [
      {"axes": "xu", "shape": {"type": "wedge", "smin": 0.2, "smax": 0.9, "rho": 0.8}},
      {"axes": "xy", "lambda": 0.5, "shape": {"type": "blue", "rho": 0.4}}]})", "test", ".");
  for (std::size_t n : {16u, 64u, 256u}) {
    for (ObjectiveMethod m : {ObjectiveMethod::Nufft, ObjectiveMethod::Direct}) {
      SpectralObjective f2(blue, n, tight(), m);
      PointSet p2 = start("random", n, 2, n);
      EXPECT_LT(gradientError(f2, p2.data(), 1e-6), kGradientTolerance) << "2D n=" << n;
      SpectralObjective f4(wedge, n, tight(), m);
      PointSet p4 = start("random", n, 4, n + 1);
      EXPECT_LT(gradientError(f4, p4.data(), 1e-6), kGradientTolerance) << "4D n=" << n;
    }
  }
}

TEST(OptimizerGradient, JointTermsOfThreeAndFourAxesMatchFiniteDifferences) {
  // Four axes (two packed type-2 transforms) and three axes (one packed, one alone).
  Target joint = parseTarget(R"({"name": "j", "dims": 4, "projections": [
      {"axes": "xyuv", "shape": {"type": "sheared_planes", "smin": 0.25, "smax": 1.0, "rho": 1.0}},
      {"axes": "xyu", "lambda": 0.5, "shape": {"type": "blue", "rho": 0.8, "outside": 0.2}},
      {"axes": "yv", "shape": {"type": "blue", "rho": 0.5}, "low_frequency_boost": {"radius": 3}}]})", "test", ".");
  for (std::size_t n : {16u, 64u, 256u}) {
    for (ObjectiveMethod m : {ObjectiveMethod::Nufft, ObjectiveMethod::Direct}) {
      if (m == ObjectiveMethod::Direct && n > 64) continue;  // O(N M) per evaluation: the small sizes suffice
      SpectralObjective f(joint, n, tight(), m);
      PointSet p = start("random", n, 4, n + 2);
      EXPECT_LT(gradientError(f, p.data(), 1e-6), kGradientTolerance) << "n=" << n << " " << (m == ObjectiveMethod::Nufft ? "nufft" : "direct");
    }
  }
}

TEST(OptimizerGradient, NufftAndDirectObjectivesAgree) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  PointSet p = start("cmj", 100, 2, 4);
  SpectralObjective a(blue, 100, tight(), ObjectiveMethod::Nufft), b(blue, 100, tight(), ObjectiveMethod::Direct);
  std::vector<double> ga(200), gb(200);
  double ca, cb;
  a.evaluate(p.set(0), &ca, ga.data());
  b.evaluate(p.set(0), &cb, gb.data());
  EXPECT_NEAR(ca, cb, 1e-9 * cb);
  for (int i = 0; i < 200; ++i) EXPECT_NEAR(ga[i], gb[i], 1e-8 * std::abs(gb[i]) + 1e-9);
}

TEST(OptimizerObjective, IsInvariantUnderWrappingModOne) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7, "outside": 0.5})");
  PointSet p = start("random", 200, 2, 8);
  std::vector<double> shifted = p.data();
  for (std::size_t i = 0; i < shifted.size(); ++i) shifted[i] += (i % 3 == 0) ? 3.0 : -2.0;  // integers
  SpectralObjective f(blue, 200, tight(), ObjectiveMethod::Nufft);
  double c0, c1;
  std::vector<double> g0(400), g1(400);
  f.evaluate(p.set(0), &c0, g0.data());
  f.evaluate(shifted.data(), &c1, g1.data());
  EXPECT_NEAR(c0, c1, 1e-9 * c0);
  for (int i = 0; i < 400; ++i) EXPECT_NEAR(g0[i], g1[i], 1e-7 * (std::abs(g0[i]) + 1));
}

OptimizeOptions options(int iters, int round = 10) {
  OptimizeOptions o;
  o.iterations = iters;
  o.roundIterations = round;
  o.nufft = tight();
  o.nufft.eps = 1e-9;
  o.functionTolerance = 0;  // run every iteration (comparisons below need equal counts)
  return o;
}

TEST(Optimizer, ReachesTheKnownOptimumOfASmallProblem) {
  // 16 points: a 4 x 4 lattice has P = 0 for every nu with |nu| < 4, so the blue target with a
  // zero disk of radius 0.9 sqrt(16) = 3.6 has optimum L = 0. Start from jitter.
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.9})");
  for (OptimizeMethod m : {OptimizeMethod::Lbfgs}) {
    OptimizeOptions o = options(300, 50);
    o.method = m;
    o.functionTolerance = 1e-14;
    Optimizer opt(blue, 16, o);
    OptimizeState st;
    st.points = start("jitter", 16, 2, 3);
    ASSERT_TRUE(opt.run(st, {}, {}, {}));
    EXPECT_LT(st.results[0].finalLoss, 1e-10 * st.results[0].initialLoss) << toString(m) << " " << st.results[0].stopReason;
  }
}

TEST(Optimizer, GradientDescentDriverAlsoDecreasesTheLoss) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  OptimizeOptions o = options(60, 20);
  o.method = OptimizeMethod::GradientDescent;
  Optimizer opt(blue, 256, o);
  OptimizeState st;
  st.points = start("random", 256, 2, 5);
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  EXPECT_LT(st.results[0].finalLoss, 0.5 * st.results[0].initialLoss);
}

// --keep-strata: every coordinate stays in the 1/K cell it starts in, so a start with one point
// per XY and UV cell keeps it, with both drivers, while the loss still falls; starts without
// that stratification and non-square N are refused.
TEST(Optimizer, KeptStrataStayOnePointPerCellWhileTheLossFalls) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  for (OptimizeMethod m : {OptimizeMethod::Lbfgs, OptimizeMethod::GradientDescent}) {
    OptimizeOptions o = options(60, 20);
    o.method = m;
    o.strataCells = 16;
    Optimizer opt(blue, 256, o);
    OptimizeState st;
    st.points = start("jitter", 256, 2, 5);
    const PointSet before = st.points;
    ASSERT_TRUE(opt.run(st, {}, {}, {}));
    EXPECT_LT(st.results[0].finalLoss, 0.7 * st.results[0].initialLoss) << toString(m);
    EXPECT_NO_THROW(validateStrata(st.points, 16)) << toString(m);
    double moved = 0;
    for (std::size_t k = 0; k < 256; ++k)
      for (int j = 0; j < 2; ++j) {
        const double a = before.at(0, k, j), b = st.points.at(0, k, j);
        EXPECT_EQ(std::floor(a * 16), std::floor(b * 16)) << "point " << k << " left its cell (" << toString(m) << ")";
        moved = std::max(moved, std::abs(a - b));
      }
    EXPECT_GT(moved, 1e-3) << toString(m);
  }
  // 4D: XY and UV cells at once (dofnet is one point per cell in both).
  OptimizeOptions o = options(20, 10);
  o.strataCells = 16;
  Target wedge = loadTarget("dof-wedge");
  Optimizer opt(wedge, 256, o);
  OptimizeState st;
  st.points = start("dofnet", 256, 4, 2);
  EXPECT_NO_THROW(validateStrata(st.points, 16));
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  EXPECT_NO_THROW(validateStrata(st.points, 16));
  EXPECT_LT(st.results[0].finalLoss, st.results[0].initialLoss);
  EXPECT_THROW(validateStrata(start("random", 256, 4, 1), 16), InputError);
  EXPECT_THROW(validateStrata(start("random", 200, 2, 1), 14), InputError);
  const std::string dir = test::freshTempDir();
  std::string out;
  EXPECT_EQ(2, test::runAnisamp("optimize -n 256 --init random --keep-strata -q --no-report -o " + dir + "/a.npy", &out));
  EXPECT_NE(out.find("two points in one"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("optimize -n 200 --init dofnet --keep-strata -q --no-report -o " + dir + "/b.npy", &out));
  EXPECT_NE(out.find("not a square"), std::string::npos) << out;
  EXPECT_FALSE(test::fileExists(dir + "/a.npy"));
}

// --nested: a progressive table's prefixes match the targets of their own sizes. The loss of
// the first N/4 points against the N/4 target is what the nested run also minimizes; an
// unnested run leaves that prefix a quarter of a blue-noise set, far from blue noise itself.
TEST(Optimizer, NestedTablePrefixesMeetTheirOwnTargets) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  const std::size_t n = 1024;
  auto optimizeWith = [&](int levels) {
    OptimizeOptions o = options(100, 25);
    o.nestedLevels = levels;
    Optimizer opt(blue, n, o);
    EXPECT_EQ(opt.objective().prefixTerms(), std::size_t(levels));
    OptimizeState st;
    st.points = start("random", n, 2, 4);
    EXPECT_TRUE(opt.run(st, {}, {}, {}));
    return st.points;
  };
  const PointSet flat = optimizeWith(0), nested = optimizeWith(2);
  auto lossOf = [&](const PointSet& ps, std::size_t m) {
    SpectralObjective f(blue, m, NufftOptions{}, ObjectiveMethod::Nufft);
    double c = 0;
    f.evaluate(ps.prefix(m).set(0), &c, nullptr);
    return c;
  };
  constexpr double kPrefixGain = 0.5;  // the nested prefix at least halves the flat one's loss
  for (std::size_t m : {n / 2, n / 4}) {
    const double lf = lossOf(flat, m), ln = lossOf(nested, m);
    EXPECT_LT(ln, kPrefixGain * lf) << "prefix of " << m << ": nested " << ln << ", flat " << lf;
  }
  // The price is paid at full size: the whole nested table is no longer at the flat optimum
  // (which is near 0 here), but it stays far below its random start.
  constexpr double kFullGain = 0.05;
  const double startLoss = lossOf(start("random", n, 2, 4), n);
  EXPECT_LT(lossOf(nested, n), kFullGain * startLoss) << "nested " << lossOf(nested, n) << ", start " << startLoss;
  EXPECT_GT(lossOf(nested, n), lossOf(flat, n));
  EXPECT_THROW(PointSet(1, 8, 2).prefix(9), InputError);
  // The CLI: optimize --nested and convert --prefix.
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("optimize --target blue -d 2 -n 256 --nested 2 --iters 20 -q --no-report -o " + dir +
                                "/t.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("convert " + dir + "/t.npy --prefix 64 -o " + dir + "/p.npy", &out)) << out;
  const PointSet whole = readPointSet(dir + "/t.npy"), cut = readPointSet(dir + "/p.npy");
  ASSERT_EQ(cut.points(), 64u);
  for (std::size_t i = 0; i < 64 * 2; ++i) EXPECT_EQ(cut.data()[i], whole.data()[i]);
  EXPECT_EQ(2, test::runAnisamp("optimize --target blue -d 2 -n 256 --nested -1 -q --no-report -o " + dir + "/x.npy", &out));
}

TEST(Optimizer, CheckpointAndResumeGiveBitIdenticalPoints) {
  Target t = loadTarget("dof-wedge");
  const std::size_t n = 128;
  PointSet init = start("padded", n, 4, 7, "pairs=mj");
  Optimizer whole(t, n, options(40, 10));
  OptimizeState full;
  full.points = init;
  ASSERT_TRUE(whole.run(full, {}, {}, {}));
  // Interrupt after the second round boundary, save, load, continue in a fresh optimizer.
  const std::string path = test::tempDir() + "/run.ckpt";
  int boundaries = 0;
  Optimizer first(t, n, options(40, 10));
  OptimizeState part;
  part.points = init;
  bool stop = false;
  EXPECT_FALSE(first.run(part, {}, [&](const OptimizeState&) { stop = ++boundaries == 2; }, [&] { return stop; }));
  saveCheckpoint(path, part, "{}");
  std::string settings;
  OptimizeState resumed = loadCheckpoint(path, &settings);
  EXPECT_EQ(resumed.iterationsDone[0], 20);
  Optimizer second(t, n, options(40, 10));
  ASSERT_TRUE(second.run(resumed, {}, {}, {}));
  ASSERT_EQ(resumed.points.data().size(), full.points.data().size());
  EXPECT_EQ(0, std::memcmp(resumed.points.data().data(), full.points.data().data(), full.points.data().size() * 8))
      << "resumed run differs from the uninterrupted one";
}

TEST(Optimizer, BitIdenticalOnAnyThreadCount) {
  Target t = loadTarget("dof-wedge");
  const std::size_t n = 256;
  PointSet init = start("padded", n, 4, 9, "pairs=mj");
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Optimizer opt(t, n, options(30, 10));
    OptimizeState st;
    st.points = init;
    EXPECT_TRUE(opt.run(st, {}, {}, {}));
    return st.points;
  };
  const PointSet one = run(1), three = run(3);
  omp_set_num_threads(2);
  EXPECT_EQ(0, std::memcmp(one.data().data(), three.data().data(), one.data().size() * 8))
      << "the optimized points depend on the thread count";
}

TEST(Optimizer, InterruptedCliRunLeavesAValidCheckpointAndNoOutput) {
  const std::string dir = test::tempDir();
  const std::string out = dir + "/opt.npy", ck = dir + "/opt.ckpt";
  std::remove(out.c_str());
  std::remove(ck.c_str());
  std::string log;
  const std::string common = "optimize --target blue -n 256 --iters 60 --round 10 --eps 1e-9 --no-report -q ";
  const int rc = test::runAnisamp(common + "-o " + out + " --checkpoint " + ck + " --interrupt-after-iters 25", &log);
  EXPECT_EQ(rc, 130) << log;
  EXPECT_FALSE(test::fileExists(out)) << "an interrupted run wrote its output";
  std::string settings;
  OptimizeState st = loadCheckpoint(ck, &settings);  // valid, loadable
  EXPECT_EQ(st.iterationsDone[0], 20);
  ASSERT_EQ(0, test::runAnisamp(common + "-o " + out + " --resume " + ck, &log)) << log;
  ASSERT_EQ(0, test::runAnisamp(common + "-o " + dir + "/straight.npy", &log)) << log;
  PointSet a = readPointSet(out), b = readPointSet(dir + "/straight.npy");
  EXPECT_EQ(0, std::memcmp(a.data().data(), b.data().data(), a.data().size() * 8));
  // --resume alone continues exactly the interrupted run: it writes the run's -o (not the
  // default), keeps checkpointing to the run's checkpoint, and ends with the same points.
  const std::string out2 = dir + "/opt2.npy", ck2 = dir + "/opt2.ckpt";
  std::remove(out2.c_str());
  std::remove(ck2.c_str());
  EXPECT_EQ(130, test::runAnisamp(common + "-o " + out2 + " --checkpoint " + ck2 + " --interrupt-after-iters 25", &log));
  ASSERT_EQ(0, test::runAnisamp("optimize --resume " + ck2 + " -q", &log)) << log;
  ASSERT_TRUE(test::fileExists(out2)) << log;
  PointSet c = readPointSet(out2);
  EXPECT_EQ(0, std::memcmp(c.data().data(), b.data().data(), c.data().size() * 8));
  EXPECT_EQ(loadCheckpoint(ck2, &settings).iterationsDone[0], 60) << "the resumed run stopped checkpointing";
  EXPECT_NE(settings.find("\"outputs\""), std::string::npos) << settings;
  // A corrupted checkpoint is an error naming the file, not a crash.
  test::writeRaw(dir + "/bad.ckpt", "anisamp-checkpoint 1\n{\"sets\": 1}\n");
  EXPECT_EQ(2, test::runAnisamp(common + "--resume " + dir + "/bad.ckpt", &log));
  EXPECT_NE(log.find("bad.ckpt"), std::string::npos) << log;
}

// The checkpoint carries the tightened NUFFT tolerance: a run interrupted after its tolerance
// was tightened and resumed in a fresh optimizer (built with the original eps) ends with the
// uninterrupted run's points, bit for bit.
TEST(Optimizer, ResumeAfterATighteningEqualsTheUninterruptedRun) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  OptimizeOptions o = options(400, 20);
  o.nufft.eps = 1e-2;
  o.functionTolerance = 1e-12;
  const std::size_t n = 256;
  const PointSet init = start("cmj", n, 2, 4);
  Optimizer whole(blue, n, o);
  OptimizeState full;
  full.points = init;
  ASSERT_TRUE(whole.run(full, {}, {}, {}));
  ASSERT_FALSE(full.results[0].events.empty()) << "no tightening to resume across";
  Optimizer first(blue, n, o);
  OptimizeState part;
  part.points = init;
  bool stop = false;
  EXPECT_FALSE(first.run(part, {}, [&](const OptimizeState& s) { stop = s.tolerance[0] < o.nufft.eps; },
                         [&] { return stop; }));
  ASSERT_LT(part.tolerance[0], o.nufft.eps) << "stopped before the tightening";
  const std::string path = test::tempDir() + "/tightened.ckpt";
  saveCheckpoint(path, part, "{}");
  std::string settings;
  OptimizeState resumed = loadCheckpoint(path, &settings);
  EXPECT_EQ(resumed.tolerance[0], part.tolerance[0]);
  Optimizer second(blue, n, o);
  ASSERT_TRUE(second.run(resumed, {}, {}, {}));
  EXPECT_EQ(0, std::memcmp(resumed.points.data().data(), full.points.data().data(), full.points.data().size() * 8))
      << "the run resumed at eps " << part.tolerance[0] << " differs from the uninterrupted one";
}

TEST(OptimizerHardCases, DuplicatePointsInTheInitialSet) {
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.6})");
  PointSet p = start("random", 64, 2, 1);
  for (std::size_t k = 32; k < 64; ++k) {  // half the points duplicate the other half
    p.at(0, k, 0) = p.at(0, k - 32, 0);
    p.at(0, k, 1) = p.at(0, k - 32, 1);
  }
  Optimizer opt(blue, 64, options(50, 10));
  OptimizeState st;
  st.points = p;
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  for (double v : st.points.data()) ASSERT_TRUE(std::isfinite(v) && v >= 0 && v < 1);
  EXPECT_LT(st.results[0].finalLoss, 0.1 * st.results[0].initialLoss);
  double closest = 1;
  for (int a = 0; a < 64; ++a)
    for (int b = a + 1; b < 64; ++b)
      closest = std::min(closest, std::hypot(torusDelta(st.points.at(0, a, 0), st.points.at(0, b, 0)),
                                             torusDelta(st.points.at(0, a, 1), st.points.at(0, b, 1))));
  // The blue loss only constrains low frequencies, which a close pair satisfies like one
  // heavier point, so pairs need not drift apart; they must merely stop being identical.
  EXPECT_GT(closest, 0.0) << "duplicates were not separated";
  ASSERT_FALSE(st.results[0].events.empty());
  EXPECT_NE(st.results[0].events[0].find("32 duplicate points separated"), std::string::npos) << st.results[0].events[0];
}

TEST(OptimizerHardCases, UnrealizableAllZeroTargetWarnsAndStaysFinite) {
  Target zero = targetFrom(R"({"type": "blue", "rho": 3})");  // zero almost everywhere
  auto warnings = realizabilityWarnings(zero, renderTarget(zero, 64, 0), 64);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("more than the points can satisfy"), std::string::npos) << warnings[0];
  Optimizer opt(zero, 64, options(40, 10));
  OptimizeState st;
  st.points = start("random", 64, 2, 2);
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  EXPECT_TRUE(std::isfinite(st.results[0].finalLoss));
  EXPECT_GT(st.results[0].finalLoss, 0.0);
  for (double v : st.points.data()) ASSERT_TRUE(std::isfinite(v));
}

TEST(OptimizerHardCases, WeightsSpanningTwelveDecades) {
  Target t = targetFrom(R"({"type": "sum", "shapes": [{"type": "blue", "rho": 0.3, "inside": 1e6},
                                                      {"type": "blue", "rho": 0.7, "inside": 1e-6}]})");
  SpectralObjective f(t, 128, tight(), ObjectiveMethod::Nufft);
  PointSet p = start("random", 128, 2, 3);
  EXPECT_LT(gradientError(f, p.data(), 1e-6), kGradientTolerance);
  Optimizer opt(t, 128, options(40, 10));
  OptimizeState st;
  st.points = p;
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  EXPECT_LT(st.results[0].finalLoss, 0.01 * st.results[0].initialLoss);
}

TEST(OptimizerHardCases, GradientNearZeroLoss) {
  // At a 4 x 4 lattice the blue loss is 0 and so is its gradient; slightly off it, the analytic
  // gradient still matches finite differences (no cancellation blow-up).
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.9})");
  PointSet lattice(1, 16, 2);
  for (int k = 0; k < 16; ++k) {
    lattice.at(0, k, 0) = (k % 4) / 4.0 + 0.1;
    lattice.at(0, k, 1) = (k / 4) / 4.0 + 0.2;
  }
  SpectralObjective f(blue, 16, tight(), ObjectiveMethod::Direct);
  double c;
  std::vector<double> g(32);
  f.evaluate(lattice.set(0), &c, g.data());
  EXPECT_LT(c, 1e-24);
  for (double v : g) EXPECT_LT(std::abs(v), 1e-10);
  lattice.at(0, 5, 0) += 1e-3;
  EXPECT_LT(gradientError(f, lattice.data(), 1e-7), 1e-4);
}

TEST(OptimizerHardCases, LooseNufftToleranceIsDetectedAndTightened) {
  // At eps = 1e-2 the gradient is only ~1% accurate: once the loss is small the line search
  // fails, the tolerance is tightened and the run continues to a much lower loss.
  Target blue = targetFrom(R"({"type": "blue", "rho": 0.7})");
  OptimizeOptions o = options(400, 20);
  o.nufft.eps = 1e-2;
  o.functionTolerance = 1e-12;
  Optimizer opt(blue, 256, o);
  OptimizeState st;
  st.points = start("cmj", 256, 2, 4);
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  const auto& r = st.results[0];
  ASSERT_FALSE(r.events.empty()) << "never detected; stop: " << r.stopReason;
  EXPECT_NE(r.events[0].find("tightened"), std::string::npos) << r.events[0];
  EXPECT_LT(opt.objective().tolerance(), 1e-2);
  EXPECT_LT(r.finalLoss, 1e-3 * r.initialLoss);
}

// Item 3 of the optimizer's contract, at a size a test can afford: the main job's defaults at
// N = 1024 must beat what renderers ship on defocused textures whose slopes lie inside the wedge.
TEST(OptimizerAcceptance, DofWedgeBeatsOwenSobolAndPmj02OnInWedgeLightfieldsAtSmallN) {
  // The main job's design at N = 1024: four tables made by the defaults (dof-wedge-joint from
  // the best of 16 dofnet starts, snapped back to the start's XY and UV; sets 0..3) against what
  // renderers ship, Owen-scrambled Sobol' 4D and PMJ02 padded to 4D (32 realizations each), and
  // xuyv. Variance by the pair sum (no truncation; the mean over the sets), on defocused disk
  // textures at three slopes inside the wedge. The tables must be lower than PMJ02 and xuyv by
  // more than two standard errors of the difference, and lower than Owen-Sobol' by more than one
  // (the periodic in-wedge edge textures are at 0.3-0.9 of Owen-Sobol's variance at this N,
  // docs/battery.md, which has the same comparison from N = 256 to 65536).
  const std::string dir = test::tempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("optimize -n 1024 -m 4 -q --no-report -o " + dir + "/opt.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("sample sobol --randomize owen -n 1024 -d 4 -m 32 -s 3 -o " + dir + "/sobol.npy", &out))
      << out;
  ASSERT_EQ(0, test::runAnisamp("sample padded --pairs pmj02 -n 1024 -d 4 -m 32 -s 3 -o " + dir + "/pmj02.npy", &out))
      << out;
  ASSERT_EQ(0, test::runAnisamp("sample xuyv --xu mj --yv mj -n 1024 -d 4 -m 32 -s 3 -o " + dir + "/xuyv.npy", &out)) << out;
  struct Estimate {
    double value, se;
  };
  auto pairs = [&](const std::string& file, double slope) {
    std::string json;
    const std::string cmd = "variance " + dir + "/" + file + " --integrand lightfield:d=4,tex=disk,tex.r=0.3,s=" +
                            std::to_string(slope) + " --method pairs --json -q";
    EXPECT_EQ(0, test::runAnisamp(cmd, &json)) << json;
    const auto e = nlohmann::json::parse(json)["pairs"];
    return Estimate{e["variance"].get<double>(), e["standard_error"].get<double>()};
  };
  for (double slope : {0.3, 0.625, 0.95}) {
    const Estimate opt = pairs("opt.npy", slope);
    for (const std::string baseline : {"sobol.npy", "pmj02.npy", "xuyv.npy"}) {
      const Estimate b = pairs(baseline, slope);
      const double sigmas = baseline == "sobol.npy" ? 1.0 : 2.0;
      const double margin = sigmas * std::sqrt(opt.se * opt.se + b.se * b.se);
      EXPECT_LT(opt.value + margin, b.value)
          << "slope " << slope << ": optimized " << opt.value << " +- " << opt.se << " against " << baseline << " "
          << b.value << " +- " << b.se;
    }
  }
}

// optimizers/design.h is the main job's design as a library call: the same tables as `anisamp
// optimize` with its defaults (best of 16 dofnet starts, optimized, XY and UV snapped back), and
// the same resolution of defaults.
TEST(Design, LibraryTablesEqualTheMainJobsBitForBit) {
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("optimize -n 256 -m 2 -s 5 --iters 10 --no-report -q -o " + dir + "/t.npy", &out)) << out;
  DesignRequest r;
  r.points = 256;
  r.sets = 2;
  r.seed = 5;
  r.iterations = 10;
  const PointSet cli = readPointSet(dir + "/t.npy"), lib = designTables(r);
  ASSERT_EQ(cli.data().size(), lib.data().size());
  EXPECT_TRUE(cli.data() == lib.data());
  const DesignStart s = resolveDesignStart(4, "", 0, -1, OptimizeMethod::Lbfgs, 0, false);
  EXPECT_EQ(s.init, "dofnet:randomize=owen");
  EXPECT_EQ(s.bestOf, kDesignBestOf);
  EXPECT_TRUE(s.snapToStart);
  // A random start is not a net: nothing to snap back to.
  EXPECT_FALSE(resolveDesignStart(4, "random", 0, -1, OptimizeMethod::Lbfgs, 0, false).snapToStart);
  EXPECT_FALSE(resolveDesignStart(4, "", 0, -1, OptimizeMethod::Lbfgs, 3, false).snapToStart);  // nested
  EXPECT_EQ(resolveDesignStart(4, "start.npy", 0, -1, OptimizeMethod::Lbfgs, 0, false).bestOf, 1);
  EXPECT_EQ(resolveDesignStart(2, "", 0, -1, OptimizeMethod::Lbfgs, 0, false).init, "cmj");
}

// optimizers/optimize_job.h is the run every front end makes: interrupted in the library, its
// checkpoint resumes (as `optimize --resume` does) to the uninterrupted job's points and files,
// its settings survive the checkpoint's JSON, and a job never leaves a file it was not asked for.
TEST(OptimizeJob, InterruptedJobResumesToTheUninterruptedPointsAndCheckpoint) {
  const std::string dir = test::freshTempDir();
  OptimizeSettings s;
  s.points = 128;
  s.sets = 2;
  s.seed = 4;
  s.iterations = 30;
  s.round = 10;
  OptimizeOutputs whole;
  whole.points = dir + "/whole.npy";
  whole.checkpoint = dir + "/whole.ckpt";
  OptimizeJob uninterrupted(s, whole);
  ASSERT_TRUE(uninterrupted.run({}, {}));
  uninterrupted.finish();

  OptimizeOutputs part;
  part.points = dir + "/part.npy";
  int iterations = 0;
  std::string resumedFrom;
  {
    OptimizeJob first(s, part);
    EXPECT_FALSE(first.run([&](const ProgressInfo&) { ++iterations; }, [&] { return iterations >= 45; }));
    resumedFrom = first.interruptionCheckpoint();
  }
  EXPECT_EQ(resumedFrom, part.points + ".ckpt") << "the default place of an interrupted run's state";
  EXPECT_FALSE(std::ifstream(part.points)) << "an interrupted job wrote its points";
  ResumeRequest r;
  r.checkpoint = resumedFrom;
  std::vector<std::string> notices;
  OptimizeJob resumed(r, [&](const std::string& m) { notices.push_back(m); });
  ASSERT_FALSE(notices.empty());
  EXPECT_NE(notices[0].find("resuming"), std::string::npos) << notices[0];
  EXPECT_EQ(resumed.outputs().points, part.points) << "a resumed job writes where the interrupted one would have";
  EXPECT_EQ(toJson(resumed.settings()), toJson(uninterrupted.settings()));
  ASSERT_TRUE(resumed.run({}, {}));
  resumed.finish();
  EXPECT_TRUE(readPointSet(part.points).data() == readPointSet(whole.points).data())
      << "the resumed job's points differ from the uninterrupted job's";
  // The start the report shows is the start, regenerated from the settings, not the resumed state.
  EXPECT_TRUE(resumed.startSets().data() == OptimizeJob(s, OptimizeOutputs{}).points().data());
}

TEST(OptimizeJob, SettingsSurviveTheirCheckpointJsonAndOldCheckpointsKeepTheirMeaning) {
  OptimizeSettings s;
  s.target = "blue";
  s.dims = 2;
  s.method = "gd";
  s.upsampling = "2.0";
  s.iterations = 7;
  s.round = 3;
  s.nested = 2;
  s.eps = 1e-4;
  s.stopZeroMean = 0.01;
  s.seed = 99;
  const OptimizeSettings resolved = resolveOptimizeSettings(s);
  EXPECT_EQ(resolved.init, "cmj");
  EXPECT_EQ(resolved.upsampling, "2") << "one spelling per value";
  EXPECT_EQ(resolved.snapToStart, 0);
  EXPECT_EQ(resolved.initBestOf, 1);
  const nlohmann::json j = toJson(resolved);
  EXPECT_EQ(toJson(optimizeSettingsFromJson(j, "ck")), j);
  // A checkpoint from before upsampling, snapping, best-of and nesting existed ran without them.
  nlohmann::json old = j;
  for (const char* key : {"upsampling", "snap_to_start", "init_best_of", "nested", "keep_strata"}) old.erase(key);
  const OptimizeSettings o = optimizeSettingsFromJson(old, "ck");
  EXPECT_EQ(o.upsampling, "2");
  EXPECT_EQ(o.snapToStart, 0);
  EXPECT_EQ(o.initBestOf, 1);
  EXPECT_EQ(o.nested, 0);
  nlohmann::json broken = j;
  broken["round"] = "ten";
  try {
    optimizeSettingsFromJson(broken, "ck.ckpt");
    ADD_FAILURE() << "a mistyped key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ck.ckpt"), std::string::npos) << e.what();
  }
  OptimizeSettings wrong = s;
  wrong.dims = 4;
  EXPECT_THROW(resolveOptimizeSettings(wrong), InputError) << "a 4D run of a 2D target";
  wrong = s;
  wrong.snapToStart = 1;
  EXPECT_THROW(resolveOptimizeSettings(wrong), InputError) << "snapping a 2D run";
}

TEST(OptimizeJob, InMemoryJobWritesNothingAndMatchesTheOptimizer) {
  const std::string dir = test::freshTempDir();
  PointSet init = start("random", 64, 2, 3, "");
  OptimizeSettings s;
  s.target = "blue";
  s.iterations = 10;
  OptimizeJob job(s, init);
  EXPECT_EQ(job.interruptionCheckpoint(), "");
  ASSERT_TRUE(job.run({}, {}));
  job.finish();
  OptimizeOptions o;
  o.iterations = 10;
  o.nufft.eps = s.eps;
  o.nufft.upsampling = kNufftAutoUpsampling;
  o.nufft.planning = FftPlanning::Estimate;
  Optimizer direct(loadTarget("blue"), 64, o);
  OptimizeState st;
  st.points = init;
  ASSERT_TRUE(direct.run(st, {}, {}, {}));
  EXPECT_TRUE(job.points().data() == st.points.data());
  EXPECT_TRUE(job.startSets().data() == init.data());
  EXPECT_THROW(OptimizeJob(s, start("random", 64, 4, 3, "")), InputError) << "a 4D start for a 2D target";
}

}  // namespace
}  // namespace anisamp
