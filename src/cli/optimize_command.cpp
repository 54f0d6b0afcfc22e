// anisamp optimize [--target PRESET|FILE] [-n N] [-d D] [-m SETS] [--init SAMPLER|FILE]
//   [--method lbfgs|gd|pairing] [--iters K] [--time-limit S] [--eps E] [--checkpoint F] [--resume F]
//   [-o FILE | --run-dir DIR [--force]] [--report DIR] [--log FILE.jsonl] [--quiet]
// With no arguments: the main job, 16384 4D points toward dof-wedge-joint from the best of 16
// dofnet starts, snapped back to the start's XY and UV, written with their spectra before and
// after and the evaluation report into a fresh out/optimize/<run>/ (out/optimize/latest).
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "evaluation/optimize_report.h"
#include "io/progress.h"
#include "io/run_directory.h"
#include "optimizers/design.h"
#include "optimizers/optimize_job.h"
#include "core/error.h"

namespace anisamp {

namespace {

std::atomic<bool> gInterrupted{false};
extern "C" void onSignal(int) { gInterrupted = true; }

struct Args {
  // NUFFT upsampling of the objective; a checkpoint without the key (written before the
  // choice existed) resumes with 2, as it ran.
  std::string upsampling = "auto";
  std::string target = "dof-wedge-joint", init, method = "lbfgs", objective = "nufft";
  std::size_t n = 0, sets = 1;
  int dims = 0, iters = 200, round = 25, interruptAfter = -1;
  double timeLimit = 0, eps = 1e-3, stopZeroMean = 0, checkpointEvery = 5;
  uint64_t seed = 1;
  // Outputs: by default each run gets its own directory under kRunsParent (resolveOutputs).
  std::string checkpoint, resume, output, report, runDir, log;
  bool force = false;
  WriteOptions write;  // .h outputs: value type, namespace, array name
  ShardFlags shard;
  bool quiet = false, noReport = false;
  // The report's battery: 100 trials (~0.3 s each at N = 49152 on 2 cores); `evaluate`
  // defaults to 400 for tighter intervals.
  std::size_t batteryTrials = 100;
  std::size_t batteryAlignments = 8;
  bool keepStrata = false, snapToStart = false, noSnapToStart = false;
  int initBestOf = 0;  // 0: resolveDesignDefaults decides
  int nested = 0;
  // Which outputs the command line names (the others come from a resumed checkpoint).
  bool outputGiven = false, reportGiven = false, checkpointGiven = false, itersGiven = false;
};

// The main job is optimizers/design.h's design: kDesignPoints points, kDesignBestOf starts.
constexpr std::size_t kMainJobPoints = kDesignPoints;

// Where runs without -o, --report or --run-dir go: one directory each, and `latest`.
constexpr const char* kRunsParent = "out/optimize";

// The run's outputs (a resumed run's come from its checkpoint, see run()):
//   --run-dir DIR          points DIR/points.npy, report DIR, checkpoint DIR/points.npy.ckpt;
//   -o FILE                points FILE, report beside it in FILE-without-extension + "-report";
//   neither (the main job) a fresh directory kRunsParent/<target>-n<N>-s<seed>-<UTC time>.
// A run directory is never another run's: a fresh one is claimed exclusively, a named one must be
// missing or empty, or an earlier run's with --force (io/run_directory.h). Returns the run
// directory, empty when the outputs are plain files.
std::string resolveOutputs(Args& a, std::size_t n) {
  if (!a.runDir.empty() && a.outputGiven) throw OptionError("--run-dir holds the points as points.npy: give --run-dir or -o, not both");
  if (a.force && a.runDir.empty() && a.outputGiven)
    throw OptionError("--force replaces an earlier run's --run-dir; -o files are replaced atomically without it");
  std::string dir;
  if (!a.runDir.empty()) {
    try {
      takeRunDirectory(a.runDir, a.force);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + (a.force ? "; give another --run-dir" : "; give --force to replace an earlier run's files, or another --run-dir"));
    }
    dir = a.runDir;
  } else if (!a.outputGiven) {
    if (a.force) throw OptionError("--force needs the --run-dir to replace (a fresh run directory is never another run's)");
    dir = claimFreshRunDirectory(kRunsParent, runDirectoryName(a.target, n, a.seed, std::time(nullptr)));
  }
  if (!dir.empty()) {
    a.output = dir + "/points.npy";
    if (!a.reportGiven) a.report = dir;
  } else if (!a.reportGiven) {
    a.report = std::filesystem::path(a.output).replace_extension().string() + "-report";
  }
  return dir;
}

// The job's settings from the flags (zeros and empty strings: optimizers/optimize_job.h decides).
OptimizeSettings settingsFromArgs(const Args& a) {
  if (a.snapToStart && a.noSnapToStart) throw OptionError("--snap-to-start and --no-snap-to-start: give one");
  OptimizeSettings s;
  s.target = a.target;
  s.init = a.init;
  s.method = a.method;
  s.objective = a.objective;
  s.upsampling = a.upsampling;
  s.points = a.n;
  s.sets = a.sets;
  s.dims = a.dims;
  s.iterations = a.iters;
  s.round = a.round;
  s.nested = a.nested;
  s.initBestOf = a.initBestOf;
  s.snapToStart = a.snapToStart ? 1 : a.noSnapToStart ? 0 : -1;
  s.keepStrata = a.keepStrata;
  s.eps = a.eps;
  s.stopZeroMean = a.stopZeroMean;
  s.timeLimit = a.timeLimit;
  s.seed = a.seed;
  return s;
}

std::unique_ptr<OptimizeJob> startJob(Args& a, const OptimizeJob::Notice& notice) {
  if (!a.resume.empty()) {
    ResumeRequest r;
    r.checkpoint = a.resume;
    r.iterations = a.itersGiven ? a.iters : 0;
    r.dims = a.dims;
    if (a.outputGiven) r.points = a.output;
    if (a.reportGiven) r.report = a.noReport ? std::string() : a.report;
    if (a.checkpointGiven) r.checkpointOutput = a.checkpoint;
    r.write = a.write;
    auto job = std::make_unique<OptimizeJob>(r, notice);
    if (job->outputs().points.empty())
      throw OptionError("--resume " + a.resume + ": the checkpoint names no output file; give -o FILE");
    return job;
  }
  // Checked before a run directory is claimed for it.
  const OptimizeSettings settings = resolveOptimizeSettings(settingsFromArgs(a));
  OptimizeOutputs outputs;
  outputs.runDir = resolveOutputs(a, a.n ? a.n : kMainJobPoints);
  outputs.points = a.output;
  outputs.report = a.noReport ? std::string() : a.report;
  outputs.checkpoint = a.checkpoint;
  outputs.write = a.write;
  std::optional<SetRange> shard;
  if (a.shard.active()) shard = resolveShard(a.shard, a.sets);
  return std::make_unique<OptimizeJob>(settings, outputs, shard, notice);
}

void run(Args& a) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto notice = [](const std::string& message) { std::cerr << "anisamp: " << message << "\n"; };
  const std::unique_ptr<OptimizeJob> job = startJob(a, notice);
  if (job->alreadyComplete()) return;
  ProgressBar bar("optimize", a.quiet);
  std::ofstream log;
  if (!a.log.empty()) {
    log.open(a.log, std::ios::app);
    if (!log) throw InputError(a.log + ": cannot open the log");
  }
  int totalIterations = 0;
  auto progress = [&](const ProgressInfo& p) {
    ++totalIterations;
    char detail[160];
    std::snprintf(detail, sizeof detail, "set %zu/%zu it %d/%d loss %.4g", p.set + 1, p.sets, p.iteration, p.iterations, p.loss);
    const double frac = (double(p.set) + double(p.iteration) / std::max(1, p.iterations)) / double(p.sets);
    bar.update(frac, detail);
    if (log) log << nlohmann::json({{"set", p.set}, {"iteration", p.iteration}, {"loss", p.loss}, {"seconds", p.elapsed}}).dump() << "\n";
    if (a.interruptAfter >= 0 && totalIterations >= a.interruptAfter) std::raise(SIGINT);
  };
  const bool finished = job->run(progress, [] { return gInterrupted.load(); }, a.checkpointEvery);
  bar.finish();
  if (!finished)
    throw Interrupted("state at the last round boundary saved to " + job->interruptionCheckpoint() + " (continue with " +
                      (job->isShard() ? "the same command" : "--resume " + job->interruptionCheckpoint()) + "); " +
                      job->outputs().points + " was not written");
  job->finish();
  if (job->isShard()) return;
  for (std::size_t s = 0; s < job->results().size(); ++s) {
    const SetResult& r = job->results()[s];
    std::cerr << "anisamp: set " << s << ": loss " << r.initialLoss << " -> " << r.finalLoss << " after " << r.iterations
              << " iterations (" << r.stopReason << ")\n";
    for (const auto& e : r.events) std::cerr << "anisamp:   " << e << "\n";
  }
  if (hasOptimizeReport(*job))
    std::cerr << "anisamp: evaluation report (spectra before and after, variance against the baselines): "
              << writeOptimizeReport(*job, a.batteryTrials, a.batteryAlignments, a.quiet) << "\n";
  // The main job's runs: out/optimize/latest is the newest finished one.
  const std::string& runDir = job->outputs().runDir;
  if (!runDir.empty() && std::filesystem::path(runDir).parent_path() == kRunsParent) {
    try {
      pointLatestAt(kRunsParent, runDir);
      std::cerr << "anisamp: " << kRunsParent << "/latest -> " << runDir << "\n";
    } catch (const InputError& e) {
      std::cerr << "anisamp: warning: " << e.what() << "\n";
    }
  }
}

}  // namespace

void addOptimizeCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("optimize", "optimize point sets toward a target spectrum (the main job)");
  cmd->add_option("--target", a->target, "preset or target JSON")->capture_default_str();
  cmd->add_option("-n,--points", a->n, "points per set (default 16384, the main job's size)");
  cmd->add_option("-d,--dims", a->dims, "dimension (default: the target's)");
  cmd->add_option("-m,--sets", a->sets, "independent sets (different seeds), for sample tables")->capture_default_str();
  cmd->add_option("-s,--seed", a->seed, "seed of the initial sets and the report")->capture_default_str();
  cmd->add_option("--init", a->init, "initial sampler spec or point file (default cmj in 2D, dofnet in 4D, sobol:randomize=owen otherwise)");
  cmd->add_option("--method", a->method, "lbfgs (Ceres), gd (gradient descent) or pairing (4D: swaps which (u, v) goes with which (x, y); XY and UV stay the start's, e.g. --init dofnet; an iteration is a sweep of N proposals)")->capture_default_str();
  cmd->add_option("--objective", a->objective, "nufft or direct (exact sums, small problems)")->capture_default_str();
  cmd->add_option("--iters", a->iters, "iterations per set")->capture_default_str();
  cmd->add_option("--round", a->round, "iterations per round (wrap, metrics, checkpoint)")->capture_default_str();
  cmd->add_option("--time-limit", a->timeLimit, "seconds for the whole run (0: none)")->capture_default_str();
  cmd->add_option("--stop-zero-mean", a->stopZeroMean, "stop once every zero-region mean is below this")->capture_default_str();
  cmd->add_option("--eps", a->eps, "NUFFT tolerance of the objective")->capture_default_str();
  cmd->add_option("--upsampling", a->upsampling, "NUFFT grid upsampling of the objective: 2, 1.25 or auto (per projection, whichever is faster; in 4D 1.25 is 2.5-4x faster per transform)")->capture_default_str();
  cmd->add_option("--checkpoint", a->checkpoint, "checkpoint file, written every few seconds and on SIGINT/SIGTERM");
  cmd->add_option("--checkpoint-every", a->checkpointEvery, "seconds between checkpoints")->capture_default_str();
  cmd->add_option("--resume", a->resume, "continue from a checkpoint");
  cmd->add_option("-o,--output", a->output,
                  "optimized points (.npy .txt .bin .h); the report then goes beside it, to FILE-without-extension-report/ "
                  "(default: points.npy in the run directory)");
  cmd->add_option("--run-dir", a->runDir,
                  "directory for this run's points, report and checkpoint; must be missing or empty (default: a fresh "
                  "out/optimize/<target>-n<N>-s<seed>-<UTC time>/, and out/optimize/latest points at the newest)");
  cmd->add_flag("--force", a->force, "empty an earlier run's --run-dir first (only one that anisamp made)");
  addHeaderOptions(*cmd, a->write);
  cmd->add_option("--report", a->report, "evaluation report directory ('' for none; default: the run directory)");
  cmd->add_flag("--no-report", a->noReport, "skip the evaluation report");
  addBatteryOptions(*cmd, a->batteryTrials, a->batteryAlignments);
  cmd->add_option("--nested", a->nested,
                  "progressive table: also match the prefixes of N/2, ..., N/2^L points to their own targets")
      ->capture_default_str()
      ->check(CLI::Range(0, 30));
  cmd->add_flag("--keep-strata", a->keepStrata,
                "keep every point in the K x K XY (and UV) cell it starts in, N = K^2 (start: dofnet or jitter)");
  cmd->add_option("--init-best-of", a->initBestOf,
                  "4D: each set starts from the best of K realizations of --init, the one with the least power at "
                  "its lowest XY and UV frequencies (optimizers/start_selection.h); default 16 for a 4D sampler "
                  "start, 1 otherwise")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--snap-to-start", a->snapToStart,
                "4D: after optimizing, give each point the start's XY and UV positions matched to its own by a "
                "minimum-cost assignment (from dofnet: XY and UV are nets again, the pairing is the optimized one); "
                "the default for a 4D start that is a digitally randomized net (dofnet, sobol), unless --nested "
                "or --keep-strata");
  cmd->add_flag("--no-snap-to-start", a->noSnapToStart, "4D: keep the optimized XY and UV as they are");
  cmd->add_option("--log", a->log, "JSON-lines log of every iteration");
  cmd->add_option("--interrupt-after-iters", a->interruptAfter, "raise SIGINT after K iterations (tests)")->group("");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  addShardFlags(*cmd, a->shard);
  cmd->callback([a, cmd] {
    if (cmd->count("-n") && a->n == 0) throw OptionError("-n 0: a set needs at least one point");
    if (a->shard.active()) {
      if (cmd->count("-o") == 0) throw OptionError("--shard/--set-range: give each shard its own -o FILE.npy");
      if (!a->resume.empty()) throw OptionError("--resume: a shard resumes from its own checkpoint (-o FILE.ckpt) by itself");
      checkShardOutput(a->shard, a->output);
    }
    a->outputGiven = cmd->count("-o") > 0;
    a->reportGiven = cmd->count("--report") > 0 || a->noReport;
    a->checkpointGiven = cmd->count("--checkpoint") > 0;
    a->itersGiven = cmd->count("--iters") > 0;
    run(*a);
  });
}

}  // namespace anisamp
