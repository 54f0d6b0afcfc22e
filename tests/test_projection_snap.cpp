// Snapping projections (optimizers/projection_snap.h, `optimize --snap-to-start`, `convert
// --snap-to`): the assignment against a brute-force optimum (wrap-around included), the snapped
// table's XY and UV exactly the start's, and the two CLI paths giving the same table.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <vector>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "io/point_io.h"
#include "optimizers/optimizer.h"
#include "optimizers/projection_snap.h"
#include "samplers/sampler.h"
#include "targets/target.h"
#include "test_util.h"

namespace anisamp {
namespace {

double torus2(const double* a, const double* b, int k) {
  double s = 0;
  for (int j = 0; j < k; ++j) {
    const double d = std::min(std::abs(a[j] - b[j]), 1 - std::abs(a[j] - b[j]));
    s += d * d;
  }
  return s;
}

double cost(const std::vector<double>& from, const std::vector<double>& to, const std::vector<uint32_t>& p, int k) {
  double c = 0;
  for (std::size_t i = 0; i < p.size(); ++i) c += torus2(&from[i * k], &to[p[i] * k], k);
  return c;
}

TEST(ProjectionSnap, AssignmentIsTheBruteForceOptimumIncludingAcrossTheWrap) {
  constexpr double kTolerance = 1e-12;  // costs are rounded to 1e-9 of a spacing squared
  for (int k : {1, 2}) {
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      const std::size_t n = 7;
      Rng rng(seed);
      std::vector<double> from(n * k), to(n * k);
      // Half the points near 0 and half near 1 on the first axis: optimal partners lie across
      // the wrap, which a distance without it would get wrong.
      for (std::size_t i = 0; i < n * k; ++i) from[i] = rng.uniform();
      for (std::size_t i = 0; i < n * k; ++i) to[i] = rng.uniform();
      for (std::size_t i = 0; i < n; ++i) from[i * k] = i % 2 ? 0.02 * rng.uniform() : 1 - 0.02 * rng.uniform();
      const std::vector<uint32_t> got = torusAssignment(from.data(), to.data(), n, k);
      std::vector<uint32_t> p(n);
      std::iota(p.begin(), p.end(), 0);
      double best = INFINITY;
      do best = std::min(best, cost(from, to, p, k));
      while (std::next_permutation(p.begin(), p.end()));
      std::vector<uint32_t> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i) << "not a permutation (k = " << k << ")";
      EXPECT_NEAR(cost(from, to, got, k), best, kTolerance) << "k = " << k << ", seed " << seed;
    }
  }
}

TEST(ProjectionSnap, SnappedTableHoldsTheStartsXyAndUvExactly) {
  const std::size_t n = 1024;
  const PointSet start = generatePointSet(*makeSamplerFromSpec("dofnet"), n, 4, 2, 5);
  // An "optimized" table: the start moved by a third of a spacing at random and re-paired.
  PointSet table = start;
  Rng rng(9);
  for (double& v : table.data()) v = std::fmod(v + (rng.uniform() - 0.5) * 0.66 / 32 + 1.0, 1.0);
  const std::vector<SnapResult> r = snapProjections(table, start, {{0, 1}, {2, 3}});
  ASSERT_EQ(r.size(), 4u);  // 2 sets x 2 groups
  for (std::size_t s = 0; s < 2; ++s)
    for (int first : {0, 2}) {
      std::vector<std::array<double, 2>> a(n), b(n);
      for (std::size_t i = 0; i < n; ++i) {
        a[i] = {start.at(s, i, first), start.at(s, i, first + 1)};
        b[i] = {table.at(s, i, first), table.at(s, i, first + 1)};
      }
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      EXPECT_TRUE(a == b) << "set " << s << " axes " << first << "," << first + 1 << " are not the start's";
    }
  // Moves of a third of a spacing are undone: mean displacement below half a spacing.
  for (const SnapResult& x : r) EXPECT_LT(x.meanDisplacement, 0.5) << "set " << x.set;
  PointSet wrong(1, n, 4);
  EXPECT_THROW(snapProjections(table, wrong, {{0, 1}}), InputError);
}

TEST(ProjectionSnapCli, OptimizeSnapToStartEqualsOptimizeThenConvertSnapTo) {
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("sample dofnet -n 256 -d 4 -s 4 -o " + dir + "/start.npy", &out)) << out;
  const std::string common = "optimize -n 256 --init " + dir + "/start.npy --iters 20 --no-report -q ";
  ASSERT_EQ(0, test::runAnisamp(common + "-o " + dir + "/free.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp(common + "--snap-to-start -o " + dir + "/snapped.npy", &out)) << out;
  EXPECT_NE(out.find("snapped to the start's"), std::string::npos) << out;
  ASSERT_EQ(0, test::runAnisamp("convert " + dir + "/free.npy --snap-to " + dir + "/start.npy -o " + dir + "/converted.npy",
                                &out))
      << out;
  const PointSet a = readPointSet(dir + "/snapped.npy"), b = readPointSet(dir + "/converted.npy");
  ASSERT_EQ(a.data().size(), b.data().size());
  EXPECT_EQ(0, std::memcmp(a.data().data(), b.data().data(), a.data().size() * 8));
  EXPECT_EQ(2, test::runAnisamp("optimize -n 64 -d 2 --target blue --snap-to-start --iters 2 --no-report -q -o " + dir +
                                "/x.npy", &out))
      << out;
  EXPECT_EQ(2, test::runAnisamp("convert " + dir + "/free.npy --snap-to " + dir + "/missing.npy -o " + dir + "/y.npy", &out))
      << out;
}

// Which runs snap and choose their start by default (optimize's resolveDesignDefaults): a 4D
// digitally randomized net start does, a random start, a point file, --nested and
// --no-snap-to-start do not; the checkpoint records what was resolved, so a resumed run does
// what the interrupted one would have.
TEST(ProjectionSnapCli, DefaultsSnapOnlyANetStartAndTheCheckpointRecordsIt) {
  const std::string dir = test::freshTempDir();
  std::string out;
  auto run = [&](const std::string& flags, const std::string& name) {
    EXPECT_EQ(0, test::runAnisamp("optimize -n 256 --iters 2 --no-report " + flags + " --checkpoint " + dir + "/" + name +
                                  ".ck -o " + dir + "/" + name + ".npy", &out))
        << out;
    std::string settings;
    loadCheckpoint(dir + "/" + name + ".ck", &settings);
    return std::make_pair(out.find("snapped to the start's") != std::string::npos, settings);
  };
  auto [netSnapped, netCk] = run("", "net");
  EXPECT_TRUE(netSnapped) << "the default dofnet start is not snapped";
  EXPECT_NE(netCk.find("\"snap_to_start\":true"), std::string::npos);
  EXPECT_NE(netCk.find("\"init_best_of\":16"), std::string::npos);
  EXPECT_NE(netCk.find("\"init\":\"dofnet:randomize=owen\""), std::string::npos);
  EXPECT_FALSE(run("--no-snap-to-start", "off").first);
  auto [randomSnapped, randomCk] = run("--init random", "random");
  EXPECT_FALSE(randomSnapped) << "a random start is snapped";
  EXPECT_NE(randomCk.find("\"snap_to_start\":false"), std::string::npos);
  EXPECT_FALSE(run("--nested 1", "nested").first);
  ASSERT_EQ(0, test::runAnisamp("sample dofnet -n 256 -d 4 -o " + dir + "/start.npy", &out)) << out;
  auto [fileSnapped, fileCk] = run("--init " + dir + "/start.npy", "file");
  EXPECT_FALSE(fileSnapped) << "a point-file start is snapped without --snap-to-start";
  EXPECT_NE(fileCk.find("\"init_best_of\":1"), std::string::npos);
  EXPECT_EQ(2, test::runAnisamp("optimize -n 256 --iters 2 --no-report --snap-to-start --no-snap-to-start -o " + dir +
                                "/x.npy", &out))
      << out;
}

// The main job's defaults at N = 1024 (docs/optimizer.md): dof-wedge-joint (the XYUV radius at
// 0.7 N^(1/3)), the best of 16 dofnet starts, snapped back to dofnet's XY and UV; judged by the
// evaluation battery as a renderer would use it (the table rotated per pixel, Owen-scrambled
// Sobol' freshly scrambled). Its in-wedge periodic lightfields must beat the best baseline
// (geometric-mean ratio below 0.9; measured 0.67-0.76 at 200 trials), and in focus, XY-only and
// UV-only it must lose nowhere (its XY and UV are the start's nets; a free optimization loses
// there at larger N).
TEST(ProjectionSnapAcceptance, SnappedJointDesignWinsInTheWedgeAndLosesNowhereInFocusXyOrUv) {
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("optimize -n 1024 --no-report -o " + dir + "/table.npy", &out)) << out;
  EXPECT_NE(out.find("snapped to the start's"), std::string::npos) << out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/table.npy --target dof-wedge-joint --trials 20 "
                                "--baseline-sets 8 --battery-trials 200 -q -o " + dir + "/ev", &out))
      << out;
  std::ifstream in(dir + "/ev/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  constexpr double kWedgeRatio = 0.9;
  bool sawWedge = false;
  for (const auto& g : report["battery"]["judgements"][0]["groups"]) {
    const std::string name = g["group"];
    if (name == "wedge-periodic") {
      sawWedge = true;
      EXPECT_LT(g["geometric_mean_ratio"].get<double>(), kWedgeRatio) << g.dump();
      EXPECT_EQ(g["losses"].get<int>(), 0) << g.dump();
    }
    if (name == "in-focus" || name == "xy-only" || name == "uv-only") {
      EXPECT_EQ(g["losses"].get<int>(), 0) << name << ": " << g.dump();
    }
  }
  EXPECT_TRUE(sawWedge);
}

}  // namespace
}  // namespace anisamp
