// Runs that never collide (io/run_directory.h, `optimize --run-dir / --force`): every default
// run gets its own directory, a named one is taken only when empty or an earlier run's with
// --force, a directory anisamp did not make is never emptied, and a resumed run writes into the
// interrupted run's directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"
#include "io/run_directory.h"
#include "test_util.h"

namespace anisamp {
namespace {

namespace fs = std::filesystem;

std::set<std::string> entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(RunDirectory, NameCarriesTargetSizeSeedAndUtcTime) {
  // 2026-12-15 03:04:05 UTC.
  const std::time_t when = 1797303845;
  EXPECT_EQ(runDirectoryName("dof-wedge-joint", 16384, 1, when), "dof-wedge-joint-n16384-s1-20261215-030405");
  EXPECT_EQ(runDirectoryName("targets/my wedge.json", 64, 7, when), "my_wedge-n64-s7-20261215-030405");
  EXPECT_EQ(runDirectoryName("", 64, 7, when), "run-n64-s7-20261215-030405");
}

TEST(RunDirectory, FreshClaimsNeverShareAndNamedOnesNeedForceAndTheMarker) {
  const std::string dir = test::freshTempDir();
  const std::string a = claimFreshRunDirectory(dir + "/runs", "same");
  const std::string b = claimFreshRunDirectory(dir + "/runs", "same");
  EXPECT_EQ(a, dir + "/runs/same");
  EXPECT_EQ(b, dir + "/runs/same-2");
  EXPECT_TRUE(fs::exists(a + "/" + kRunMarkerName));
  // Named: missing and empty are taken; an earlier run's needs force, and force empties it.
  takeRunDirectory(dir + "/named", false);
  takeRunDirectory(dir + "/named", false);  // only the marker: a run that wrote nothing
  std::ofstream(dir + "/named/points.npy") << "x";
  EXPECT_THROW(takeRunDirectory(dir + "/named", false), InputError);
  EXPECT_EQ(entries(dir + "/named"), (std::set<std::string>{kRunMarkerName, "points.npy"}));
  takeRunDirectory(dir + "/named", true);
  EXPECT_EQ(entries(dir + "/named"), (std::set<std::string>{kRunMarkerName}));
  // A directory anisamp did not make keeps its files, force or not.
  fs::create_directories(dir + "/foreign");
  std::ofstream(dir + "/foreign/thesis.tex") << "y";
  try {
    takeRunDirectory(dir + "/foreign", true);
    ADD_FAILURE() << "a foreign directory was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(kRunMarkerName), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir + "/foreign/thesis.tex"));
  // latest follows the newest, as a relative link.
  pointLatestAt(dir + "/runs", a);
  EXPECT_EQ(fs::read_symlink(dir + "/runs/latest").string(), "same");
  pointLatestAt(dir + "/runs", b);
  EXPECT_EQ(fs::read_symlink(dir + "/runs/latest").string(), "same-2");
}

TEST(RunDirectoryCli, TwoDefaultRunsKeepTheirOwnFilesAndLatestIsTheNewest) {
  const std::string dir = test::freshTempDir();
  std::string out;
  const std::string run = "optimize -n 64 -d 2 --target blue --iters 2 -q --battery-trials 2";
  ASSERT_EQ(0, test::runAnisampIn(dir, run + " -s 1", &out)) << out;
  ASSERT_EQ(0, test::runAnisampIn(dir, run + " -s 2", &out)) << out;
  ASSERT_EQ(0, test::runAnisampIn(dir, run + " -s 2", &out)) << out;  // same second is likely: -2
  std::set<std::string> runs;
  for (const auto& name : entries(dir + "/out/optimize"))
    if (name != "latest") runs.insert(name);
  ASSERT_EQ(runs.size(), 3u) << out;
  for (const auto& name : runs) {
    const std::string d = dir + "/out/optimize/" + name;
    EXPECT_TRUE(fs::exists(d + "/points.npy")) << d;
    EXPECT_TRUE(fs::exists(d + "/report.md")) << d;
    EXPECT_EQ(name.rfind("blue-n64-s", 0), 0u) << name;
  }
  const std::string latest = fs::read_symlink(dir + "/out/optimize/latest").string();
  EXPECT_TRUE(runs.count(latest)) << latest;
  EXPECT_NE(out.find(latest), std::string::npos) << "the last run did not point latest at itself: " << out;
}

TEST(RunDirectoryCli, NamedRunDirRefusesAnotherRunWithoutForceAndResumeWritesIntoIt) {
  const std::string dir = test::freshTempDir();
  std::string out;
  const std::string run = "optimize -n 64 -d 2 --target blue --iters 4 -q --no-report --run-dir " + dir + "/r";
  ASSERT_EQ(0, test::runAnisamp(run, &out)) << out;
  const std::string first = test::readFile(dir + "/r/points.npy");
  EXPECT_EQ(2, test::runAnisamp(run + " -s 9", &out)) << out;
  EXPECT_NE(out.find(dir + "/r: holds another run's files"), std::string::npos) << out;
  EXPECT_EQ(test::readFile(dir + "/r/points.npy"), first) << "a refused run touched the directory";
  ASSERT_EQ(0, test::runAnisamp(run + " -s 9 --force", &out)) << out;
  EXPECT_NE(test::readFile(dir + "/r/points.npy"), first);
  // -o and --run-dir together, and --force without a run directory to replace, are refused.
  EXPECT_EQ(2, test::runAnisamp(run + "2 -o " + dir + "/x.npy", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("optimize -n 64 -d 2 --target blue --iters 2 -q --no-report --force -o " + dir + "/y.npy",
                                &out))
      << out;
  // Interrupted in its run directory, resumed from the checkpoint alone: the points and the
  // report land in that directory, and nothing in the working directory.
  const std::string cwd = dir + "/cwd";
  fs::create_directories(cwd);
  EXPECT_EQ(130, test::runAnisampIn(cwd, "optimize -n 64 -d 2 --target blue --iters 6 --round 2 -q --battery-trials 2 "
                                         "--interrupt-after-iters 3 --run-dir " + dir + "/i", &out))
      << out;
  EXPECT_FALSE(fs::exists(dir + "/i/points.npy"));
  ASSERT_EQ(0, test::runAnisampIn(cwd, "optimize --resume " + dir + "/i/points.npy.ckpt -q", &out)) << out;
  EXPECT_TRUE(fs::exists(dir + "/i/points.npy")) << out;
  EXPECT_TRUE(fs::exists(dir + "/i/report.md")) << out;
  EXPECT_TRUE(fs::is_empty(cwd)) << "a resumed run wrote into the working directory";
}

TEST(RunDirectoryCli, AnOutputFileGetsItsReportBesideIt) {
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisampIn(dir, "optimize -n 64 -d 2 --target blue --iters 2 -q --battery-trials 2 -o tables/a.npy",
                                  &out))
      << out;
  EXPECT_TRUE(fs::exists(dir + "/tables/a.npy"));
  EXPECT_TRUE(fs::exists(dir + "/tables/a-report/report.md"));
  EXPECT_FALSE(fs::exists(dir + "/out")) << "a run with -o made a run directory too";
}

}  // namespace
}  // namespace anisamp
