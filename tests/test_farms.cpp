// Farms (io/shard_manifest.h, `anisamp farm`, `anisamp merge`): shard ranges, set i bit-identical
// whichever shard, process or thread count made it, merge refusing gaps, overlaps, mismatched
// settings and damaged files (exit 2 naming them), resumable and idempotent shards, and the two
// engines run for real: GNU parallel with -j2, and the generated Slurm array script run for each
// index with SLURM_ARRAY_TASK_ID set as Slurm sets it.
#include <omp.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/checksum.h"
#include "io/point_io.h"
#include "io/shard_manifest.h"
#include "optimizers/optimizer.h"
#include "samplers/sampler.h"
#include "test_util.h"

namespace anisamp {
namespace {

TEST(Farm, ShardsPartitionTheSetsExactly) {
  for (std::size_t total : {1, 7, 64, 1000, 16777216}) {
    for (std::size_t shards : {std::size_t(1), std::size_t(3), std::size_t(7), total}) {
      if (shards > total || shards > 100000) continue;
      std::size_t next = 0, smallest = total, largest = 0;
      for (std::size_t k = 0; k < shards; ++k) {
        const SetRange r = parseShard(std::to_string(k) + "/" + std::to_string(shards), total);
        ASSERT_EQ(r.first, next) << k << "/" << shards << " of " << total;
        next += r.count;
        smallest = std::min(smallest, r.count);
        largest = std::max(largest, r.count);
      }
      EXPECT_EQ(next, total);
      EXPECT_LE(largest - smallest, 1u) << shards << " shards of " << total;
      EXPECT_GE(smallest, 1u);
    }
  }
  for (const char* bad : {"3/3", "1/0", "-1/4", "a/b", "1", "1/2/3", "", "2/9"})
    EXPECT_THROW(parseShard(bad, 8), InputError) << bad;
  EXPECT_EQ(parseSetRange("2:5", 8).first, 2u);
  EXPECT_EQ(parseSetRange("2:5", 8).count, 3u);
  for (const char* bad : {"5:2", "3:3", "0:9", "x:1", "1"}) EXPECT_THROW(parseSetRange(bad, 8), InputError) << bad;
}

// Set i of a sampler's table and of an optimized table is the same bits whether made alone, in a
// shard, or in one run of all sets, on 1 or 2 threads.
TEST(Farm, SetIIsBitIdenticalWhicheverShardAndThreadCountMakesIt) {
  auto sampler = makeSamplerFromSpec("sobol:randomize=owen");
  const PointSet all = generatePointSet(*sampler, 256, 4, 6, 9);
  const PointSet part = generatePointSetRange(*sampler, 256, 4, 3, 2, 9);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(sha256OfSet(all, 3 + k), sha256OfSet(part, k));

  Target target = loadTarget("blue");
  OptimizeOptions o;
  o.iterations = 12;
  o.roundIterations = 4;
  o.nufft.planning = FftPlanning::Estimate;  // as optimize runs: MEASURE plans differ run to run
  auto optimize = [&](std::size_t first, std::size_t count, int threads) {
    omp_set_num_threads(threads);
    OptimizeState st;
    st.points = generatePointSetRange(*makeSamplerFromSpec("jitter"), 144, 2, first, count, 4);
    st.firstSet = first;
    Optimizer opt(target, 144, o);
    EXPECT_TRUE(opt.run(st, nullptr, nullptr, nullptr));
    return st.points;
  };
  const PointSet whole = optimize(0, 4, 2), shard = optimize(2, 2, 1);
  omp_set_num_threads(2);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(sha256OfSet(whole, 2 + k), sha256OfSet(shard, k)) << "set " << 2 + k;
}

// merge: set order whatever the argument order, and a refusal naming the cause for each way
// shards can disagree.
TEST(Farm, MergeAssemblesShardsAndRefusesGapsOverlapsMismatchesAndDamage) {
  const std::string dir = test::freshTempDir();
  std::string out;
  const std::string base = "sample jitter -n 64 -m 6 -s 3";
  for (const char* range : {"0:2", "2:4", "4:6"})
    ASSERT_EQ(0, test::runAnisamp(base + " --set-range " + std::string(range) + " -o " + dir + "/r" +
                                  std::string(range).substr(0, 1) + ".npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("merge " + dir + "/r4.npy " + dir + "/r0.npy " + dir + "/r2.npy -o " + dir + "/m.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp(base + " -o " + dir + "/single.npy", &out)) << out;
  EXPECT_EQ(test::readFile(dir + "/m.npy"), test::readFile(dir + "/single.npy"));
  const ShardManifest merged = readShardManifest(dir + "/m.npy.manifest.json");
  EXPECT_EQ(merged.first, 0u);
  EXPECT_EQ(merged.count, 6u);
  EXPECT_EQ(merged.fileSha256, sha256OfFile(dir + "/m.npy"));
  // A merged table is a table like any other: check, spectrum and variance read it.
  ASSERT_EQ(0, test::runAnisamp("variance " + dir + "/m.npy --integrand gauss --method exact -q", &out)) << out;

  auto refused = [&](const std::string& args, const std::string& words) {
    EXPECT_EQ(2, test::runAnisamp("merge " + args + " -o " + dir + "/bad.npy", &out)) << args << "\n" << out;
    EXPECT_NE(out.find(words), std::string::npos) << args << "\n" << out;
    EXPECT_FALSE(test::fileExists(dir + "/bad.npy")) << args;
  };
  refused(dir + "/r0.npy " + dir + "/r4.npy", "sets 2 .. 3 are missing");
  refused(dir + "/r0.npy " + dir + "/r2.npy", "sets 4 .. 5 are missing");
  ASSERT_EQ(0, test::runAnisamp(base + " --set-range 1:3 -o " + dir + "/o1.npy", &out)) << out;
  refused(dir + "/r0.npy " + dir + "/o1.npy " + dir + "/r4.npy", "overlap");
  ASSERT_EQ(0, test::runAnisamp("sample jitter -n 64 -m 6 -s 4 --set-range 2:4 -o " + dir + "/seed4.npy", &out)) << out;
  refused(dir + "/r0.npy " + dir + "/seed4.npy " + dir + "/r4.npy", "setting 'seed'");
  ASSERT_EQ(0, test::runAnisamp("sample jitter -n 64 -m 7 -s 3 --set-range 4:6 -o " + dir + "/m7.npy", &out)) << out;
  refused(dir + "/r0.npy " + dir + "/r2.npy " + dir + "/m7.npy", "sets_total");
  // A damaged points file (one byte changed) and a manifest whose set checksum was edited.
  std::string bytes = test::readFile(dir + "/r2.npy");
  bytes[bytes.size() - 3] ^= 1;
  test::writeRaw(dir + "/r2.npy", bytes);
  refused(dir + "/r0.npy " + dir + "/r2.npy " + dir + "/r4.npy", "SHA-256 differs");
  ASSERT_EQ(0, test::runAnisamp(base + " --set-range 2:4 -o " + dir + "/r2.npy", &out)) << out;
  auto j = nlohmann::json::parse(test::readFile(dir + "/r4.npy.manifest.json"));
  j["set_sha256"][0] = std::string(64, '0');
  test::writeRaw(dir + "/r4.npy.manifest.json", j.dump());
  refused(dir + "/r0.npy " + dir + "/r2.npy " + dir + "/r4.npy", "set 4 does not match its checksum");
  j["format_version"] = 7;
  test::writeRaw(dir + "/r4.npy.manifest.json", j.dump());
  refused(dir + "/r4.npy", "format_version");
  refused(dir + "/nothing.npy", "no shard manifest");
  // A shard must be lossless: .npy only.
  EXPECT_EQ(2, test::runAnisamp(base + " --shard 0/2 -o " + dir + "/s.txt", &out));
  EXPECT_NE(out.find(".npy"), std::string::npos) << out;
}

// A killed optimize shard resumes from its checkpoint and ends at the uninterrupted shard's bits;
// re-running a finished shard is a no-op; status tells done, running, interrupted and missing.
TEST(Farm, ShardsResumeAfterAKillAndRerunsAreNoOps) {
  const std::string dir = test::freshTempDir();
  std::string out;
  const std::string cmd = "optimize --target blue -d 2 -n 144 -m 4 --iters 24 --round 4 --init jitter";
  ASSERT_EQ(0, test::runAnisamp("farm init " + dir + "/f --shards 2 -- " + cmd, &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("farm status " + dir + "/f --json", &out)) << out;
  EXPECT_EQ(nlohmann::json::parse(out.substr(out.find('{')))["missing"], 2);
  // Shard 1 interrupted after 10 iterations (the test hook raises SIGINT): checkpoint kept.
  EXPECT_EQ(130, test::runAnisamp(cmd + " --shard 1/2 -o " + dir + "/f/shard-00001.npy -q --interrupt-after-iters 10", &out)) << out;
  EXPECT_TRUE(test::fileExists(dir + "/f/shard-00001.npy.ckpt"));
  ASSERT_EQ(0, test::runAnisamp("farm status " + dir + "/f --json", &out)) << out;
  EXPECT_EQ(nlohmann::json::parse(out.substr(out.find('{')))["interrupted"], 1);
  EXPECT_FALSE(test::fileExists(dir + "/f/shard-00001.npy.running"));  // the interrupted run unwound
  // A run mark of a live process on this host (this test) makes the shard "running", and a second
  // run of it is refused; a mark whose process is gone is "interrupted", and a run proceeds.
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  test::writeRaw(dir + "/f/shard-00000.npy.running",
                 nlohmann::json({{"host", host}, {"pid", long(::getpid())}, {"started", 0}}).dump());
  ASSERT_EQ(0, test::runAnisamp("farm status " + dir + "/f --json", &out)) << out;
  EXPECT_EQ(nlohmann::json::parse(out.substr(out.find('{')))["running"], 1);
  EXPECT_EQ(2, test::runAnisamp("farm run " + dir + "/f --shard 0", &out));
  EXPECT_NE(out.find("would race"), std::string::npos) << out;
  ::unlink((dir + "/f/shard-00000.npy.running").c_str());
  for (int k : {0, 1}) ASSERT_EQ(0, test::runAnisamp("farm run " + dir + "/f --shard " + std::to_string(k), &out)) << out;
  EXPECT_NE(out.find("resuming"), std::string::npos) << out;
  EXPECT_FALSE(test::fileExists(dir + "/f/shard-00001.npy.ckpt"));
  ASSERT_EQ(0, test::runAnisamp("farm run " + dir + "/f --shard 1", &out)) << out;
  EXPECT_NE(out.find("nothing to do"), std::string::npos) << out;
  ASSERT_EQ(0, test::runAnisamp("farm merge " + dir + "/f -o " + dir + "/merged.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp(cmd + " -o " + dir + "/single.npy --no-report -q", &out)) << out;
  EXPECT_EQ(test::readFile(dir + "/merged.npy"), test::readFile(dir + "/single.npy"));
  // farm merge refuses a farm with a shard missing, naming it.
  ASSERT_EQ(0, test::runAnisamp("farm init " + dir + "/g --shards 3 -- sample jitter -n 16 -m 3", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("farm run " + dir + "/g --shard 0", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("farm merge " + dir + "/g -o " + dir + "/g.npy", &out));
  EXPECT_NE(out.find("2 of 3 shards are not done (1, 2)"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("farm init " + dir + "/h --shards 2 -- sample jitter -n 16 -m 2 -o x.npy", &out));
  EXPECT_NE(out.find("leave -o out"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("farm init " + dir + "/h --shards 5 -- sample jitter -n 16 -m 2", &out));
}

// The engines, for real: a farm of 4 optimize shards run by GNU parallel with two jobs, and the
// generated sbatch script run for each array index as Slurm runs it; both merged tables equal the
// single-process table bit for bit.
TEST(Farm, GnuParallelAndTheSlurmArrayScriptMakeTheSingleProcessTable) {
  const std::string dir = test::freshTempDir();
  std::string out;
  const std::string cmd = "optimize --target blue -d 2 -n 144 -m 5 --iters 8 --init jitter";
  ASSERT_EQ(0, test::runAnisamp(cmd + " -o " + dir + "/single.npy --no-report -q", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("farm init " + dir + "/p --shards 4 -- " + cmd, &out)) << out;
  const std::string parallel = "parallel -j2 " + std::string(ANISAMP_EXE) + " farm run " + dir + "/p --shard {} ::: 0 1 2 3 > " +
                               dir + "/parallel.log 2>&1";
  ASSERT_EQ(0, std::system(parallel.c_str())) << test::readFile(dir + "/parallel.log");
  ASSERT_EQ(0, test::runAnisamp("farm merge " + dir + "/p -o " + dir + "/parallel.npy", &out)) << out;
  EXPECT_EQ(test::readFile(dir + "/parallel.npy"), test::readFile(dir + "/single.npy"));

  ASSERT_EQ(0, test::runAnisamp("farm init " + dir + "/s --shards 3 -- " + cmd, &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("farm slurm " + dir + "/s --time 00:10:00 --cpus-per-task 1", &out)) << out;
  const std::string script = test::readFile(dir + "/s/farm.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-2"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --time=00:10:00"), std::string::npos) << script;
  for (int k = 0; k < 3; ++k) {
    const std::string task = "env SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " SLURM_CPUS_PER_TASK=1 bash " + dir +
                             "/s/farm.sbatch > " + dir + "/task.log 2>&1";
    ASSERT_EQ(0, std::system(task.c_str())) << test::readFile(dir + "/task.log");
  }
  // Outside an array task the script refuses instead of guessing a shard.
  EXPECT_NE(0, std::system(("env -u SLURM_ARRAY_TASK_ID bash " + dir + "/s/farm.sbatch > /dev/null 2>&1").c_str()));
  ASSERT_EQ(0, test::runAnisamp("farm merge " + dir + "/s -o " + dir + "/slurm.npy", &out)) << out;
  EXPECT_EQ(test::readFile(dir + "/slurm.npy"), test::readFile(dir + "/single.npy"));
  // And `check` sees a table made in shards as it sees the single-process one: the same verdict
  // and the same metrics.
  std::string single, sharded;
  const int rcSingle = test::runAnisamp("check " + dir + "/single.npy --target blue --json", &single);
  const int rcSharded = test::runAnisamp("check " + dir + "/slurm.npy --target blue --json", &sharded);
  EXPECT_TRUE(rcSingle == 0 || rcSingle == 1) << single;
  EXPECT_EQ(rcSingle, rcSharded);
  EXPECT_EQ(single.substr(single.find('{')), sharded.substr(sharded.find('{')));
}

}  // namespace
}  // namespace anisamp
