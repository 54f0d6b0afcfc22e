// The pairing search (optimizers/pairing.h, `optimize --method pairing`): it must keep the
// start's XY and UV point sets exactly, lower the objective, keep its incremental loss equal to
// the loss computed from scratch, and give the same table on any thread count and after a
// resume. Each property a named test; each fails if the search moved a coordinate, mis-signed a
// swap's change or summed in a thread-dependent order.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "optimizers/optimizer.h"
#include "io/point_io.h"
#include "optimizers/pairing.h"
#include "samplers/sampler.h"
#include "test_util.h"

namespace anisamp {
namespace {

PointSet dofnetTable(std::size_t n, uint64_t seed) {
  return generatePointSet(*makeSamplerFromSpec("dofnet"), n, 4, 1, seed);
}

OptimizeOptions pairing(int sweeps, int round) {
  OptimizeOptions o;
  o.method = OptimizeMethod::Pairing;
  o.iterations = sweeps;
  o.roundIterations = round;
  o.nufft.eps = 1e-9;
  o.nufft.planning = FftPlanning::Estimate;
  return o;
}

std::vector<std::array<double, 2>> pairsOf(const PointSet& p, int first) {
  std::vector<std::array<double, 2>> v(p.points());
  for (std::size_t i = 0; i < p.points(); ++i) v[i] = {p.at(0, i, first), p.at(0, i, first + 1)};
  return v;
}

TEST(Pairing, KeepsXyInPlaceAndUvAsASetWhileTheLossFalls) {
  const std::size_t n = 512;
  const PointSet init = dofnetTable(n, 3);
  Optimizer opt(loadTarget("dof-wedge"), n, pairing(6, 3));
  OptimizeState st;
  st.points = init;
  ASSERT_TRUE(opt.run(st, {}, {}, {}));
  EXPECT_TRUE(pairsOf(st.points, 0) == pairsOf(init, 0)) << "a pixel position (x, y) moved";
  auto before = pairsOf(init, 2), after = pairsOf(st.points, 2);
  EXPECT_FALSE(before == after) << "no lens position changed partner";
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  EXPECT_TRUE(before == after) << "the lens positions (u, v) are not the start's";
  const SetResult& r = st.results[0];
  // The loss falls by more than the NUFFT tolerance could explain (the fall is measured in the
  // objective at eps 1e-9; a mis-signed change of loss would raise it).
  EXPECT_LT(r.finalLoss, 0.9 * r.initialLoss) << "initial " << r.initialLoss << ", final " << r.finalLoss;
}

TEST(Pairing, IncrementalLossEqualsTheLossComputedFromScratch) {
  const std::size_t n = 256;
  PointSet p = dofnetTable(n, 5);
  const RenderedTarget rendered = renderTarget(loadTarget("dof-wedge"), n, 0);
  PairingSearch search(rendered);
  const double start = search.reset(p.set(0), n);
  const std::size_t kept = search.run(p.set(0), 4, 11, 0);
  ASSERT_GT(kept, 0u);
  const double incremental = search.loss();
  PairingSearch fresh(rendered);
  const double scratch = fresh.reset(p.set(0), n);
  constexpr double kRelative = 1e-9;  // ~1e4 accepted updates of F in double precision
  EXPECT_LT(incremental, start);
  EXPECT_NEAR(incremental, scratch, kRelative * scratch) << "start " << start << ", " << kept << " swaps kept";
}

TEST(Pairing, SameTableAndLossBitsOnOneAndTwoThreads) {
  // The exact restart of every round (reset) sums through the threaded NUFFT; the table and the
  // loss (a sum of the kept changes, which would differ in its last bits if any sum's order
  // depended on the thread count) must not depend on it.
  const std::size_t n = 1024;
  const PointSet init = dofnetTable(n, 7);
  const RenderedTarget rendered = renderTarget(loadTarget("dof-wedge"), n, 0);
  auto run = [&](int threads, double* loss) {
    omp_set_num_threads(threads);
    PointSet p = init;
    PairingSearch search(rendered);
    search.reset(p.set(0), n);
    EXPECT_GT(search.run(p.set(0), 2, 5, 0), 0u);
    *loss = search.reset(p.set(0), n);
    return p;
  };
  double lossOne = 0, lossTwo = 0;
  const PointSet one = run(1, &lossOne), two = run(2, &lossTwo);
  omp_set_num_threads(2);
  EXPECT_EQ(0, std::memcmp(one.data().data(), two.data().data(), one.data().size() * 8))
      << "the paired table depends on the thread count";
  EXPECT_EQ(0, std::memcmp(&lossOne, &lossTwo, sizeof(double)))
      << "loss on 1 thread " << lossOne << ", on 2 threads " << lossTwo;
}

TEST(Pairing, ResumedRunEqualsTheUninterruptedOne) {
  const std::size_t n = 256;
  const PointSet init = dofnetTable(n, 9);
  const Target t = loadTarget("dof-wedge");
  Optimizer whole(t, n, pairing(6, 2));
  OptimizeState full;
  full.points = init;
  ASSERT_TRUE(whole.run(full, {}, {}, {}));
  Optimizer first(t, n, pairing(6, 2));
  OptimizeState part;
  part.points = init;
  bool stop = false;
  EXPECT_FALSE(first.run(part, {}, [&](const OptimizeState&) { stop = true; }, [&] { return stop; }));
  EXPECT_EQ(part.iterationsDone[0], 2);
  const std::string path = test::tempDir() + "/pairing.ckpt";
  saveCheckpoint(path, part, "{}");
  std::string settings;
  OptimizeState resumed = loadCheckpoint(path, &settings);
  Optimizer second(t, n, pairing(6, 2));
  ASSERT_TRUE(second.run(resumed, {}, {}, {}));
  EXPECT_EQ(0, std::memcmp(resumed.points.data().data(), full.points.data().data(), full.points.data().size() * 8))
      << "resumed pairing differs from the uninterrupted one";
}

TEST(Pairing, RefusesWhatItCannotDo) {
  EXPECT_THROW(Optimizer(loadTarget("blue"), 64, pairing(2, 1)), InputError);  // 2D: nothing to pair
  OptimizeOptions strata = pairing(2, 1);
  strata.strataCells = 8;
  EXPECT_THROW(Optimizer(loadTarget("dof-wedge"), 64, strata), InputError);
  OptimizeOptions nested = pairing(2, 1);
  nested.nestedLevels = 2;
  EXPECT_THROW(Optimizer(loadTarget("dof-wedge"), 64, nested), InputError);
  // A 4D target whose terms are all XY or UV alone: a swap changes nothing.
  const Target xyOnly = parseTarget(
      R"({"name": "t", "dims": 4, "projections": [{"axes": "xy", "shape": {"type": "blue", "rho": 0.4}},
          {"axes": "uv", "shape": {"type": "blue", "rho": 0.4}}]})",
      "test", ".");
  EXPECT_THROW(PairingSearch(renderTarget(xyOnly, 64, 0)), InputError);
}

TEST(PairingCli, MethodPairingKeepsTheStartsXyColumnsByteForByte) {
  const std::string dir = test::freshTempDir();
  const std::string init = dir + "/init.npy", out = dir + "/paired.npy";
  ASSERT_EQ(0, test::runAnisamp("sample dofnet -n 256 -d 4 -s 2 -o " + init));
  ASSERT_EQ(0, test::runAnisamp("optimize -n 256 --init " + init + " --method pairing --iters 4 -o " + out +
                                " --no-report -q"));
  const PointSet a = readPointSet(init), b = readPointSet(out);
  EXPECT_TRUE(pairsOf(a, 0) == pairsOf(b, 0));
  EXPECT_EQ(2, test::runAnisamp("optimize -n 64 -d 2 --target blue --method pairing --iters 2 -o " + dir +
                                "/x.npy --no-report -q"))
      << "a 2D pairing run must be refused as bad input";
}

}  // namespace
}  // namespace anisamp
