// An optimization run as one object, the same for every front end (`anisamp optimize`,
// designTables, Python's optimize and design): the settings that decide its points, where its
// outputs go, and its three steps.
//
//   start   a fresh run makes its start (resolveDesignStart's defaults filled in, then a
//           sampler's best-of realizations or a point file's sets); a resumed run reads its
//           checkpoint, whose settings JSON replaces the request's; a farm shard finds its own
//           checkpoint beside its output, or sees that its output is already complete.
//   run     the optimizer's rounds; a checkpoint at most every `checkpointEvery` seconds (when the
//           run has a checkpoint file: given, resumed from, or a shard's) and, when interrupted,
//           at the last round boundary.
//   finish  XY and UV snapped back to the start's (optimizers/projection_snap.h) when the
//           settings say so, then the points (or the shard and its manifest) written.
//
// Set i comes out bit for bit the same whichever of these runs it, resumed or not, on any thread
// count (optimizers/optimizer.h), and a checkpoint's file bytes depend only on the settings and
// the state. Messages a user should see (resuming, snapped, wrote, warnings) go to `notice`.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "io/point_io.h"
#include "io/shard_manifest.h"
#include "optimizers/optimizer.h"

namespace anisamp {

// What decides a run's points; stored in its checkpoint under these names (toJson), compared by a
// farm's merge. Zeros and empty strings are "as the defaults decide": resolved when the job starts
// (resolveDesignStart), and the resolved values are what the checkpoint holds.
struct OptimizeSettings {
  std::string target = "dof-wedge-joint";  // preset or target JSON file
  std::string init;                        // sampler spec or point file; "" defaultDesignStart
  std::string method = "lbfgs";            // parseOptimizeMethod
  std::string objective = "nufft";         // nufft or direct
  std::string upsampling = "auto";         // parseNufftUpsampling: 2, 1.25, auto
  std::size_t points = 0;                  // per set; 0: kDesignPoints
  std::size_t sets = 1;                    // of the whole table (a shard makes some of them)
  int dims = 0;                            // 0: the target's; otherwise must be the target's
  int iterations = 200, round = 25;
  int nested = 0;                          // OptimizeOptions::nestedLevels
  int initBestOf = 0;                      // 0: resolveDesignStart's
  int snapToStart = -1;                    // -1: resolveDesignStart's; 0 or 1
  bool keepStrata = false;                 // OptimizeOptions::strataCells = sqrt(N)
  double eps = 1e-3, stopZeroMean = 0;
  double timeLimit = 0;                    // seconds; 0 none (makes the result machine-dependent)
  uint64_t seed = 1;
};

// The settings with the defaults filled in (resolveDesignStart; dims the target's) and checked
// against the target, which the first form loads: what a job runs with and its checkpoint holds.
// InputError naming the key ("dims", "objective", "upsampling", "snap-to-start", ...).
OptimizeSettings resolveOptimizeSettings(const OptimizeSettings& settings);
OptimizeSettings resolveOptimizeSettings(const OptimizeSettings& settings, const Target& target, int dims);

// The settings' checkpoint keys: target, method, objective, round, eps, upsampling, iters,
// stop_zero_mean, keep_strata, nested, snap_to_start, init_best_of, init, seed.
nlohmann::json toJson(const OptimizeSettings& s);
// From a checkpoint's settings JSON; keys that checkpoints written before them lack take the
// value those runs ran with (upsampling 2, no snap, best of 1, no nesting). InputError naming
// `path` and the key when one is missing, mistyped or out of range.
OptimizeSettings optimizeSettingsFromJson(const nlohmann::json& j, const std::string& path);

// Where a run's outputs go; all empty for a run in memory (designTables, Python).
struct OptimizeOutputs {
  std::string points;      // the optimized points (any point format; .npy for a shard)
  std::string report;      // the evaluation report's directory ("" none); written by the front end
  std::string checkpoint;  // written every checkpointEvery seconds ("" only on interruption)
  std::string runDir;      // the run directory holding them, when there is one
  WriteOptions write;      // how a .h points file is written
};

// Resuming a checkpoint: what the resuming request may change. Unset outputs are the interrupted
// run's; the checkpoint keeps being written (to its own checkpoint, or to the file resumed from).
struct ResumeRequest {
  std::string checkpoint;  // the file to resume
  int iterations = 0;      // 0: the checkpoint's; more continues a finished run further
  int dims = 0;            // 0: the target's; otherwise checked against it
  std::optional<std::string> points, report, checkpointOutput;
  WriteOptions write;
};

class OptimizeJob {
 public:
  using Notice = std::function<void(const std::string&)>;

  // A fresh run of settings.sets sets, or of `shard`'s range of them (a farm shard: its output
  // must be a .npy file; it always checkpoints, to outputs.points + ".ckpt" unless given, and
  // resumes from that checkpoint by itself).
  OptimizeJob(const OptimizeSettings& settings, const OptimizeOutputs& outputs,
              const std::optional<SetRange>& shard = std::nullopt, Notice notice = {});
  // A run resumed from a checkpoint.
  OptimizeJob(const ResumeRequest& request, Notice notice = {});
  // A run in memory from given start points (Python's optimize): settings.init only names them
  // ("(given points)" when empty); nothing is written, no checkpoint either.
  OptimizeJob(const OptimizeSettings& settings, PointSet start, Notice notice = {});
  ~OptimizeJob();
  OptimizeJob(const OptimizeJob&) = delete;
  OptimizeJob& operator=(const OptimizeJob&) = delete;

  // A shard whose output already holds exactly these sets (checksums verified): nothing to do.
  bool alreadyComplete() const { return alreadyComplete_; }

  // Runs (or continues) every set. `progress` after every iteration; `shouldStop` polled at
  // round boundaries. Returns false when stopped: the state at the last round boundary is then
  // in interruptionCheckpoint() (when the run has one) and nothing else was written.
  bool run(const std::function<void(const ProgressInfo&)>& progress, const std::function<bool()>& shouldStop,
           double checkpointEvery = 5);
  // Where an interrupted run's state goes: outputs.checkpoint, else outputs.points + ".ckpt";
  // "" for a run in memory with neither.
  const std::string& interruptionCheckpoint() const { return interruptionCheckpoint_; }

  // After a finished run: the last checkpoint, the snap, then the points or the shard written.
  void finish();

  const OptimizeSettings& settings() const { return settings_; }  // resolved
  const OptimizeOutputs& outputs() const { return outputs_; }
  const Target& target() const { return target_; }
  bool isShard() const { return shard_.has_value(); }
  const SetRange& setRange() const { return range_; }
  const PointSet& points() const { return state_.points; }
  const std::vector<SetResult>& results() const { return state_.results; }
  // The start sets: those made or given, or after a resume regenerated from the settings (the
  // report's "before").
  PointSet startSets() const;

 private:
  void resolve(int requestedDims);
  void startShard();
  nlohmann::json checkpointSettings() const;
  void notify(const std::string& message) const;

  OptimizeSettings settings_;
  OptimizeOutputs outputs_;
  Notice notice_;
  Target target_;
  std::optional<SetRange> shard_;
  SetRange range_;
  nlohmann::json shardSettings_;  // what a farm's merge compares, for a shard
  OptimizeState state_;
  std::optional<PointSet> start_;  // the start, when this process made or was given it
  std::string interruptionCheckpoint_;
  bool alreadyComplete_ = false;
  std::unique_ptr<ShardRunMark> runMark_;
};

}  // namespace anisamp
