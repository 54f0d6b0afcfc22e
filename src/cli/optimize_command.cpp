// anisamp optimize [--target PRESET|FILE] [-n N] [-d D] [-m SETS] [--init SAMPLER|FILE]
//   [--method lbfgs|gd|pairing] [--iters K] [--time-limit S] [--eps E] [--checkpoint F] [--resume F]
//   [-o FILE | --run-dir DIR [--force]] [--report DIR] [--log FILE.jsonl] [--quiet]
// With no arguments: the main job, 16384 4D points toward dof-wedge-joint from the best of 16
// dofnet starts, snapped back to the start's XY and UV, written with their spectra before and
// after and the evaluation report into a fresh out/optimize/<run>/ (out/optimize/latest).
#include <cmath>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "evaluation/report.h"
#include "io/progress.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/run_directory.h"
#include "optimizers/design.h"
#include "optimizers/optimizer.h"
#include "optimizers/projection_snap.h"
#include "optimizers/start_selection.h"
#include "samplers/sampler.h"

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
  bool keepStrata = false, snapToStart = false, noSnapToStart = false;
  int initBestOf = 0;  // 0: resolveDesignDefaults decides
  int nested = 0;
  // Which outputs the command line names (the others come from a resumed checkpoint).
  bool outputGiven = false, reportGiven = false, checkpointGiven = false;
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

// The defaults that make `anisamp optimize` the design of docs/optimizer.md (optimizers/design.h
// resolveDesignStart: the start, its best-of count and whether XY and UV are snapped back).
void resolveDesignDefaults(Args& a, int d) {
  if (a.snapToStart && a.noSnapToStart) throw OptionError("--snap-to-start and --no-snap-to-start: give one");
  const DesignStart s = resolveDesignStart(d, a.init, a.initBestOf, a.snapToStart ? 1 : a.noSnapToStart ? 0 : -1,
                                           parseOptimizeMethod(a.method), a.nested, a.keepStrata);
  a.init = s.init;
  a.initBestOf = s.bestOf;
  a.snapToStart = s.snapToStart;
}

// The initial sets at global indices range.first ..: realizations of the init sampler, or those
// sets of an init file (which then holds every set of the table, or just these when not sharded).
PointSet initialSets(const Args& a, int d, std::size_t n, const SetRange& range) {
  const std::string& init = a.init;  // resolveDesignDefaults has filled it in
  if (isPointFileStart(init)) {
    if (a.initBestOf > 1) throw OptionError("--init-best-of chooses among a sampler's realizations, not a file's sets");
    PointSet ps = readPointSet(init, ReadOptions{true});
    if (int(ps.dims()) != d) throw OptionError("--init " + init + ": points are " + std::to_string(ps.dims()) + "D, the target is " + std::to_string(d) + "D");
    if (!a.shard.active()) return ps;
    if (ps.sets() != a.sets)
      throw OptionError("--init " + init + ": a shard takes its sets from a file of all -m " + std::to_string(a.sets) +
                       " sets; the file holds " + std::to_string(ps.sets()));
    PointSet part(range.count, ps.points(), ps.dims());
    for (std::size_t k = 0; k < range.count; ++k)
      std::copy(ps.set(range.first + k), ps.set(range.first + k) + ps.points() * ps.dims(), part.set(k));
    return part;
  }
  if (a.initBestOf > 1 && d != 4)
    throw OptionError("--init-best-of chooses 4D starts by their XY and UV low frequencies; the target is " +
                     std::to_string(d) + "D");
  return bestStarts(*makeSamplerFromSpec(init), n, d, range.first, range.count, a.seed, a.initBestOf, {{0, 1}, {2, 3}});
}

void run(Args& a) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  OptimizeState state;
  nlohmann::json settings;
  if (!a.resume.empty()) {
    std::string text;
    state = loadCheckpoint(a.resume, &text);
    try {
      settings = nlohmann::json::parse(text);
      a.target = settings.at("target");
      a.method = settings.at("method");
      a.objective = settings.at("objective");
      a.round = settings.at("round");
      a.eps = settings.at("eps");
      a.upsampling = settings.value("upsampling", std::string("2"));
      a.stopZeroMean = settings.at("stop_zero_mean");
      if (a.iters == 200 && settings.contains("iters")) a.iters = settings.at("iters");
      a.keepStrata = settings.value("keep_strata", false);
      // Checkpoints written before these keys existed ran without them.
      a.snapToStart = settings.value("snap_to_start", false);
      a.noSnapToStart = !a.snapToStart;
      a.initBestOf = settings.value("init_best_of", 1);
      a.init = settings.value("init", a.init);  // the start, for --snap-to-start
      a.seed = settings.value("seed", a.seed);
      a.nested = settings.value("nested", 0);
      // The interrupted run's outputs: a resumed run writes where it would have and keeps
      // checkpointing (to its checkpoint, or the file resumed from), unless told otherwise.
      const nlohmann::json outputs = settings.value("outputs", nlohmann::json::object());
      if (!a.outputGiven && outputs.contains("points")) a.output = outputs.at("points").get<std::string>();
      if (!a.reportGiven && outputs.contains("report")) a.report = outputs.at("report").get<std::string>();
      if (!a.checkpointGiven) a.checkpoint = outputs.value("checkpoint", a.resume);
      a.runDir = outputs.value("run_dir", std::string());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(a.resume + ": the checkpoint's settings have a missing or mistyped key (" + e.what() + ")");
    }
    if (!(a.round >= 1 && a.round <= 100000 && a.iters >= 1 && a.iters <= (1 << 30) && a.eps > 0 && a.eps <= 0.1))
      throw InputError(a.resume + ": the checkpoint's settings 'round', 'iters' or 'eps' are out of range");
    std::cerr << "anisamp: resuming " << state.points.describe() << " from " << a.resume << "\n";
  }
  Target target = loadTarget(a.target);
  const int d = a.dims ? a.dims : target.dims;
  if (d != target.dims) throw OptionError("-d " + std::to_string(d) + ": target " + target.name + " is " + std::to_string(target.dims) + "D");
  if (!a.resume.empty()) checkResumable(state, d, a.iters, a.resume);
  resolveDesignDefaults(a, d);
  // One spelling per value in the settings ("2.0" and "2" are the same run for resume and merge).
  const double upsampling = parseNufftUpsampling(a.upsampling, "--upsampling");
  a.upsampling = nufftUpsamplingName(upsampling);
  // A resumed run writes where the interrupted one would have (its checkpoint's outputs).
  const std::string runDir = a.resume.empty() ? resolveOutputs(a, a.n ? a.n : kMainJobPoints) : a.runDir;
  const SetRange range = resolveShard(a.shard, a.sets);
  const std::string checkpointPath = !a.checkpoint.empty() ? a.checkpoint : a.output + ".ckpt";
  // The run's settings, stored in its checkpoint; a farm shard adds what else decides set i's
  // content, which merge compares.
  const nlohmann::json runSettings = {{"target", a.target}, {"method", a.method}, {"objective", a.objective},
                                      {"round", a.round}, {"eps", a.eps}, {"upsampling", a.upsampling}, {"iters", a.iters},
                                      {"stop_zero_mean", a.stopZeroMean}, {"keep_strata", a.keepStrata}, {"nested", a.nested},
                                      {"snap_to_start", a.snapToStart}, {"init_best_of", a.initBestOf},
                                      {"init", a.init}, {"seed", a.seed}};
  nlohmann::json shardSettings;
  if (a.shard.active()) {
    std::ifstream targetFile(a.target);
    shardSettings = runSettings;
    shardSettings.update({{"time_limit", a.timeLimit}, {"points", a.n ? a.n : kMainJobPoints}, {"dims", d},
                          {"sets_total", a.sets},
                          {"target_sha256", targetFile ? sha256OfFile(a.target) : std::string("preset")}});
    if (shardIsComplete(manifestPathFor(a.output), "optimize", shardSettings)) {
      std::cerr << "anisamp: " << a.output << " already holds this shard (sets " << range.first << ".."
                << range.first + range.count - 1 << ", checksum verified); nothing to do\n";
      return;
    }
    bool alive = false;
    const std::string running = shardRunState(a.output, &alive);
    if (alive)
      throw InputError(a.output + ": this shard is " + running + "; two runs of one shard would race (remove " +
                       a.output + ".running if that process is gone)");
    std::ifstream previous(checkpointPath);
    if (previous && a.resume.empty()) {
      std::string text;
      state = loadCheckpoint(checkpointPath, &text);
      checkResumable(state, d, a.iters, checkpointPath);
      nlohmann::json saved;
      try {
        saved = nlohmann::json::parse(text);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(checkpointPath + ": the checkpoint's settings are not JSON (" + e.what() + ")");
      }
      const nlohmann::json savedShard = saved.value("shard", nlohmann::json());
      if (savedShard != shardSettings || state.firstSet != range.first || state.points.sets() != range.count)
        throw InputError(checkpointPath + ": a checkpoint of another run (its setting '" +
                         firstDifferentKey(savedShard, shardSettings) + "' or its sets differ); remove it or give "
                         "this shard another -o");
      std::cerr << "anisamp: resuming shard sets " << range.first << ".." << range.first + range.count - 1
                << " from " << checkpointPath << "\n";
    } else {
      state.points = initialSets(a, d, a.n ? a.n : kMainJobPoints, range);
      state.firstSet = range.first;
    }
  } else if (a.resume.empty()) {
    const std::size_t n = a.n ? a.n : kMainJobPoints;
    state.points = initialSets(a, d, n, range);
  }
  std::unique_ptr<ShardRunMark> runMark;
  if (a.shard.active()) runMark = std::make_unique<ShardRunMark>(a.output);
  const std::size_t n = state.points.points();
  PointSet initial = state.points;
  settings = runSettings;
  if (a.shard.active()) settings["shard"] = shardSettings;
  // Not part of runSettings (shards of one farm differ in them, and merge compares settings).
  settings["outputs"] = {{"points", a.output}, {"report", a.noReport ? std::string() : a.report},
                         {"checkpoint", a.checkpoint.empty() ? checkpointPath : a.checkpoint}, {"run_dir", runDir}};
  RenderedTarget rendered = renderTarget(target, n, 0);
  for (const auto& w : realizabilityWarnings(target, rendered, n)) std::cerr << "anisamp: warning: " << w << "\n";
  OptimizeOptions o;
  o.method = parseOptimizeMethod(a.method);
  if (a.objective != "nufft" && a.objective != "direct") throw OptionError("--objective: '" + a.objective + "' is not nufft or direct");
  o.objective = a.objective == "direct" ? ObjectiveMethod::Direct : ObjectiveMethod::Nufft;
  o.iterations = a.iters;
  o.roundIterations = a.round;
  o.timeLimit = a.timeLimit;
  o.stopZeroMean = a.stopZeroMean;
  o.nufft.eps = a.eps;
  o.nufft.upsampling = upsampling;
  o.nufft.planning = FftPlanning::Estimate;  // the same plan in every run: resumable bit for bit
  o.nestedLevels = a.nested;
  if (a.snapToStart && d != 4) throw OptionError("--snap-to-start snaps the XY and UV projections: the target must be 4D");
  if (a.keepStrata) {
    o.strataCells = int(std::lround(std::sqrt(double(n))));
    validateStrata(state.points, o.strataCells);
  }
  Optimizer optimizer(target, n, o);
  ProgressBar bar("optimize", a.quiet);
  std::ofstream log;
  if (!a.log.empty()) {
    log.open(a.log, std::ios::app);
    if (!log) throw InputError(a.log + ": cannot open the log");
  }
  if (a.shard.active() && a.checkpoint.empty()) a.checkpoint = checkpointPath;  // shards always checkpoint
  auto lastCheckpoint = std::chrono::steady_clock::now();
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
  auto checkpoint = [&](const OptimizeState& s) {
    if (a.checkpoint.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - lastCheckpoint).count() < a.checkpointEvery) return;
    saveCheckpoint(a.checkpoint, s, settings.dump());
    lastCheckpoint = now;
  };
  const bool finished = optimizer.run(state, progress, checkpoint, [] { return gInterrupted.load(); });
  bar.finish();
  if (!finished) {
    saveCheckpoint(checkpointPath, state, settings.dump());
    throw Interrupted("state at the last round boundary saved to " + checkpointPath + " (continue with " +
                      (a.shard.active() ? "the same command" : "--resume " + checkpointPath) + "); " + a.output +
                      " was not written");
  }
  if (!a.checkpoint.empty()) saveCheckpoint(a.checkpoint, state, settings.dump());
  if (a.snapToStart) {
    // The start again (a resumed run regenerates it from the settings), then the optimized
    // table's XY and UV replaced by the start's (optimizers/projection_snap.h).
    const PointSet start = initialSets(a, d, n, SetRange{state.firstSet, state.points.sets()});
    for (const SnapResult& r : snapProjections(state.points, start, {{0, 1}, {2, 3}}))
      std::cerr << "anisamp: set " << r.set << ": " << (r.axes[0] == 0 ? "XY" : "UV")
                << " snapped to the start's (mean move " << r.meanDisplacement << ", largest " << r.maxDisplacement
                << " point spacings)\n";
  }
  const std::size_t slash = a.output.rfind('/');
  if (slash != std::string::npos) ensureDirectory(a.output.substr(0, slash));
  if (a.shard.active()) {
    writeShard("optimize", shardSettings, a.sets, range, state.points, a.seed, a.output);
    std::remove(checkpointPath.c_str());  // the manifest now says the shard is done
    std::cerr << "anisamp: wrote shard sets " << range.first << ".." << range.first + range.count - 1 << " of " << a.sets
              << " to " << a.output << " and " << manifestPathFor(a.output) << "\n";
    return;
  }
  writePointSet(a.output, state.points, a.write);
  for (std::size_t s = 0; s < state.results.size(); ++s) {
    const auto& r = state.results[s];
    std::cerr << "anisamp: set " << s << ": loss " << r.initialLoss << " -> " << r.finalLoss << " after " << r.iterations
              << " iterations (" << r.stopReason << ")\n";
    for (const auto& e : r.events) std::cerr << "anisamp:   " << e << "\n";
  }
  std::cerr << "anisamp: wrote " << state.points.describe() << " to " << a.output << "\n";
  if (!a.noReport && !a.report.empty() && (d == 2 || d == 4)) {
    EvaluationOptions eo;
    eo.target = a.target;
    eo.dir = a.report;
    eo.label = "optimized";
    eo.quiet = a.quiet;
    eo.seed = a.seed;
    eo.batteryTrials = a.batteryTrials;
    // The main job's report at half evaluate's defaults (8 realizations per baseline, 200
    // trials), so that the whole job stays near two minutes on 2 cores.
    eo.baselineSets = 8;
    eo.trials = 200;
    eo.extraSpectra.push_back({"initial (" + settings.at("init").get<std::string>() + ")", initial});
    std::ostringstream made;
    made << "Made by `anisamp optimize`: target " << a.target << ", start " << a.init;
    if (a.initBestOf > 1) made << " (each set the best of " << a.initBestOf << " realizations)";
    made << ", " << a.method << ", " << a.iters << " iterations, seed " << a.seed
         << (a.snapToStart ? ", XY and UV snapped back to the start's" : ", not snapped") << ".";
    eo.provenance = made.str();
    std::cerr << "anisamp: evaluation report (spectra before and after, variance against the baselines): "
              << writeEvaluationReport(state.points, eo) << "\n";
  }
  // The main job's runs: out/optimize/latest is the newest finished one.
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
  addBatteryTrialsOption(*cmd, a->batteryTrials);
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
    run(*a);
  });
}

}  // namespace anisamp
