#include "optimizers/optimize_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "optimizers/design.h"
#include "optimizers/projection_snap.h"
#include "optimizers/start_selection.h"
#include "samplers/sampler.h"
#include "spectra/nufft.h"

namespace anisamp {

namespace {

// The axis pairs a 4D start is chosen by and snapped back on: XY (the pixel) and UV (the lens).
const std::vector<std::vector<int>> kPixelAndLens = {{0, 1}, {2, 3}};

std::size_t pointsOf(const OptimizeSettings& s) { return s.points ? s.points : kDesignPoints; }

// The start sets (settings resolved) at global indices range.first ..: realizations of the init sampler, or those
// sets of an init file (which then holds every set of the table, or just these when not a shard).
PointSet makeStartSets(const OptimizeSettings& s, std::size_t n, const SetRange& range, bool shard) {
  const int d = s.dims;  // resolved: the target's
  if (isPointFileStart(s.init)) {
    if (s.initBestOf > 1)
      throw InputError("init-best-of chooses among a sampler's realizations, not a file's sets", "init-best-of");
    PointSet ps = readPointSet(s.init, ReadOptions{true});
    if (int(ps.dims()) != d)
      throw InputError("init " + s.init + ": points are " + std::to_string(ps.dims()) + "D, the target is " +
                           std::to_string(d) + "D",
                       "init");
    if (!shard) return ps;
    if (ps.sets() != s.sets)
      throw InputError("init " + s.init + ": a shard takes its sets from a file of all " + std::to_string(s.sets) +
                           " sets; the file holds " + std::to_string(ps.sets()),
                       "init");
    PointSet part(range.count, ps.points(), ps.dims());
    for (std::size_t k = 0; k < range.count; ++k)
      std::copy(ps.set(range.first + k), ps.set(range.first + k) + ps.points() * ps.dims(), part.set(k));
    return part;
  }
  if (s.initBestOf > 1 && d != 4)
    throw InputError("init-best-of chooses 4D starts by their XY and UV low frequencies; the target is " +
                         std::to_string(d) + "D",
                     "init-best-of");
  return bestStarts(*makeSamplerFromSpec(s.init), n, d, range.first, range.count, s.seed, s.initBestOf, kPixelAndLens);
}

}  // namespace

OptimizeSettings resolveOptimizeSettings(const OptimizeSettings& settings) {
  return resolveOptimizeSettings(settings, loadTarget(settings.target), settings.dims);
}

OptimizeSettings resolveOptimizeSettings(const OptimizeSettings& settings, const Target& target, int dims) {
  OptimizeSettings s = settings;
  const int d = dims ? dims : target.dims;
  if (d != target.dims)
    throw InputError("dims " + std::to_string(d) + ": target " + target.name + " is " + std::to_string(target.dims) + "D",
                     "dims");
  s.dims = d;
  const DesignStart start = resolveDesignStart(d, s.init, s.initBestOf, s.snapToStart, parseOptimizeMethod(s.method),
                                               s.nested, s.keepStrata);
  s.init = start.init;
  s.initBestOf = start.bestOf;
  s.snapToStart = start.snapToStart ? 1 : 0;
  // One spelling per value ("2.0" and "2" are the same run for resume and merge).
  s.upsampling = nufftUpsamplingName(parseNufftUpsampling(s.upsampling, "upsampling"));
  if (s.objective != "nufft" && s.objective != "direct")
    throw InputError("objective: '" + s.objective + "' is not nufft or direct", "objective");
  if (s.snapToStart == 1 && d != 4)
    throw InputError("snap-to-start snaps the XY and UV projections: the target must be 4D", "snap-to-start");
  return s;
}

nlohmann::json toJson(const OptimizeSettings& s) {
  return {{"target", s.target},         {"method", s.method},
          {"objective", s.objective},   {"round", s.round},
          {"eps", s.eps},               {"upsampling", s.upsampling},
          {"iters", s.iterations},      {"stop_zero_mean", s.stopZeroMean},
          {"keep_strata", s.keepStrata}, {"nested", s.nested},
          {"snap_to_start", s.snapToStart == 1}, {"init_best_of", s.initBestOf},
          {"init", s.init},             {"seed", s.seed}};
}

OptimizeSettings optimizeSettingsFromJson(const nlohmann::json& j, const std::string& path) {
  OptimizeSettings s;
  try {
    s.target = j.at("target");
    s.method = j.at("method");
    s.objective = j.at("objective");
    s.round = j.at("round");
    s.eps = j.at("eps");
    s.stopZeroMean = j.at("stop_zero_mean");
    s.iterations = j.value("iters", s.iterations);
    // Checkpoints written before these keys existed ran without them.
    s.upsampling = j.value("upsampling", std::string("2"));
    s.keepStrata = j.value("keep_strata", false);
    s.snapToStart = j.value("snap_to_start", false) ? 1 : 0;
    s.initBestOf = j.value("init_best_of", 1);
    s.init = j.value("init", std::string());
    s.seed = j.value("seed", s.seed);
    s.nested = j.value("nested", 0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": the checkpoint's settings have a missing or mistyped key (" + e.what() + ")");
  }
  if (!(s.round >= 1 && s.round <= 100000 && s.iterations >= 1 && s.iterations <= (1 << 30) && s.eps > 0 &&
        s.eps <= 0.1))
    throw InputError(path + ": the checkpoint's settings 'round', 'iters' or 'eps' are out of range");
  if (!(s.initBestOf >= 1 && s.initBestOf <= 1024 && s.nested >= 0 && s.nested <= 30 && std::isfinite(s.stopZeroMean)))
    throw InputError(path + ": the checkpoint's settings 'init_best_of', 'nested' or 'stop_zero_mean' are out of range");
  return s;
}

OptimizeJob::OptimizeJob(const OptimizeSettings& settings, const OptimizeOutputs& outputs,
                         const std::optional<SetRange>& shard, Notice notice)
    : settings_(settings), outputs_(outputs), notice_(std::move(notice)), shard_(shard) {
  target_ = loadTarget(settings_.target);
  resolve(settings.dims);
  range_ = shard_ ? *shard_ : SetRange{0, settings_.sets};
  if (shard_) {
    if (outputs_.points.size() < 4 || outputs_.points.compare(outputs_.points.size() - 4, 4, ".npy") != 0)
      throw InputError("output " + outputs_.points + ": a shard is written as .npy (lossless doubles)", "output");
    if (outputs_.checkpoint.empty()) outputs_.checkpoint = interruptionCheckpoint_;  // shards always checkpoint
    startShard();
    if (alreadyComplete_) return;
  } else {
    start_ = makeStartSets(settings_, pointsOf(settings_), range_, false);
    state_.points = *start_;
  }
  if (shard_) runMark_ = std::make_unique<ShardRunMark>(outputs_.points);
}

OptimizeJob::OptimizeJob(const ResumeRequest& request, Notice notice) : notice_(std::move(notice)) {
  std::string text;
  state_ = loadCheckpoint(request.checkpoint, &text);
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(request.checkpoint + ": the checkpoint's settings are not JSON (" + e.what() + ")");
  }
  settings_ = optimizeSettingsFromJson(saved, request.checkpoint);
  if (request.iterations > 0) settings_.iterations = request.iterations;
  settings_.sets = state_.points.sets();
  settings_.points = state_.points.points();
  // The interrupted run's outputs: a resumed run writes where it would have and keeps
  // checkpointing (to its checkpoint, or the file resumed from), unless told otherwise.
  try {
    const nlohmann::json outputs = saved.value("outputs", nlohmann::json::object());
    outputs_.points = request.points ? *request.points : outputs.value("points", std::string());
    outputs_.report = request.report ? *request.report : outputs.value("report", std::string());
    outputs_.checkpoint = request.checkpointOutput ? *request.checkpointOutput
                                                   : outputs.value("checkpoint", request.checkpoint);
    outputs_.runDir = outputs.value("run_dir", std::string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(request.checkpoint + ": the checkpoint's outputs have a mistyped key (" + e.what() + ")");
  }
  outputs_.write = request.write;
  notify("resuming " + state_.points.describe() + " from " + request.checkpoint);
  target_ = loadTarget(settings_.target);
  resolve(request.dims);
  checkResumable(state_, settings_.dims, settings_.iterations, request.checkpoint);
  range_ = SetRange{state_.firstSet, state_.points.sets()};
}

OptimizeJob::OptimizeJob(const OptimizeSettings& settings, PointSet start, Notice notice)
    : settings_(settings), notice_(std::move(notice)) {
  settings_.points = start.points();
  settings_.sets = start.sets();
  target_ = loadTarget(settings_.target);
  if (int(start.dims()) != target_.dims)
    throw InputError("start: the start is " + std::to_string(start.dims()) + "D, target " + target_.name + " is " +
                         std::to_string(target_.dims) + "D",
                     "start");
  if (settings_.init.empty()) settings_.init = "(given points)";
  if (settings_.initBestOf == 0) settings_.initBestOf = 1;
  if (settings_.snapToStart < 0) settings_.snapToStart = 0;
  resolve(target_.dims);
  range_ = SetRange{0, start.sets()};
  start_ = start;
  state_.points = std::move(start);
}

OptimizeJob::~OptimizeJob() = default;

void OptimizeJob::notify(const std::string& message) const {
  if (notice_) notice_(message);
}

void OptimizeJob::resolve(int requestedDims) {
  settings_ = resolveOptimizeSettings(settings_, target_, requestedDims);
  if (!outputs_.checkpoint.empty())
    interruptionCheckpoint_ = outputs_.checkpoint;
  else if (!outputs_.points.empty())
    interruptionCheckpoint_ = outputs_.points + ".ckpt";
}

// A farm shard: done already, running elsewhere, resumed from its own checkpoint, or fresh.
void OptimizeJob::startShard() {
  std::ifstream targetFile(settings_.target);
  shardSettings_ = toJson(settings_);
  shardSettings_.update({{"time_limit", settings_.timeLimit}, {"points", pointsOf(settings_)}, {"dims", settings_.dims},
                         {"sets_total", settings_.sets},
                         {"target_sha256", targetFile ? sha256OfFile(settings_.target) : std::string("preset")}});
  const std::string sets = "sets " + std::to_string(range_.first) + ".." + std::to_string(range_.first + range_.count - 1);
  if (shardIsComplete(manifestPathFor(outputs_.points), "optimize", shardSettings_)) {
    notify(outputs_.points + " already holds this shard (" + sets + ", checksum verified); nothing to do");
    alreadyComplete_ = true;
    return;
  }
  bool alive = false;
  const std::string running = shardRunState(outputs_.points, &alive);
  if (alive)
    throw InputError(outputs_.points + ": this shard is " + running + "; two runs of one shard would race (remove " +
                     outputs_.points + ".running if that process is gone)");
  const std::string& checkpoint = interruptionCheckpoint_;
  if (!std::ifstream(checkpoint)) {
    start_ = makeStartSets(settings_, pointsOf(settings_), range_, true);
    state_.points = *start_;
    state_.firstSet = range_.first;
    return;
  }
  std::string text;
  state_ = loadCheckpoint(checkpoint, &text);
  checkResumable(state_, settings_.dims, settings_.iterations, checkpoint);
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(checkpoint + ": the checkpoint's settings are not JSON (" + e.what() + ")");
  }
  const nlohmann::json savedShard = saved.value("shard", nlohmann::json());
  if (savedShard != shardSettings_ || state_.firstSet != range_.first || state_.points.sets() != range_.count)
    throw InputError(checkpoint + ": a checkpoint of another run (its setting '" +
                     firstDifferentKey(savedShard, shardSettings_) +
                     "' or its sets differ); remove it or give this shard another output");
  notify("resuming shard " + sets + " from " + checkpoint);
}

// The run's settings, stored in its checkpoint; a shard adds what merge compares, and every run
// where its outputs go (not part of the settings: shards of one farm differ in them).
nlohmann::json OptimizeJob::checkpointSettings() const {
  nlohmann::json j = toJson(settings_);
  if (shard_) j["shard"] = shardSettings_;
  j["outputs"] = {{"points", outputs_.points},
                  {"report", outputs_.report},
                  {"checkpoint", outputs_.checkpoint.empty() ? interruptionCheckpoint_ : outputs_.checkpoint},
                  {"run_dir", outputs_.runDir}};
  return j;
}

PointSet OptimizeJob::startSets() const {
  if (start_) return *start_;
  return makeStartSets(settings_, state_.points.points(), range_, shard_.has_value());
}

bool OptimizeJob::run(const std::function<void(const ProgressInfo&)>& progress,
                      const std::function<bool()>& shouldStop, double checkpointEvery) {
  if (alreadyComplete_) return true;
  const std::size_t n = state_.points.points();
  const RenderedTarget rendered = renderTarget(target_, n, 0);
  for (const auto& w : realizabilityWarnings(target_, rendered, n)) notify("warning: " + w);
  OptimizeOptions o;
  o.method = parseOptimizeMethod(settings_.method);
  o.objective = settings_.objective == "direct" ? ObjectiveMethod::Direct : ObjectiveMethod::Nufft;
  o.iterations = settings_.iterations;
  o.roundIterations = settings_.round;
  o.timeLimit = settings_.timeLimit;
  o.stopZeroMean = settings_.stopZeroMean;
  o.nufft.eps = settings_.eps;
  o.nufft.upsampling = parseNufftUpsampling(settings_.upsampling, "upsampling");
  o.nufft.planning = FftPlanning::Estimate;  // the same plan in every run: resumable bit for bit
  o.nestedLevels = settings_.nested;
  if (settings_.keepStrata) {
    o.strataCells = int(std::lround(std::sqrt(double(n))));
    validateStrata(state_.points, o.strataCells);
  }
  Optimizer optimizer(target_, n, o);
  const std::string settingsText = checkpointSettings().dump();
  auto lastCheckpoint = std::chrono::steady_clock::now();
  auto checkpoint = [&](const OptimizeState& s) {
    if (outputs_.checkpoint.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - lastCheckpoint).count() < checkpointEvery) return;
    saveCheckpoint(outputs_.checkpoint, s, settingsText);
    lastCheckpoint = now;
  };
  const bool finished = optimizer.run(state_, progress ? progress : [](const ProgressInfo&) {}, checkpoint,
                                      shouldStop ? shouldStop : [] { return false; });
  if (!finished && !interruptionCheckpoint_.empty()) saveCheckpoint(interruptionCheckpoint_, state_, settingsText);
  return finished;
}

void OptimizeJob::finish() {
  if (alreadyComplete_) return;
  if (!outputs_.checkpoint.empty()) saveCheckpoint(outputs_.checkpoint, state_, checkpointSettings().dump());
  if (settings_.snapToStart == 1) {
    // The start again (a resumed run regenerates it from the settings), then the optimized
    // table's XY and UV replaced by the start's.
    const PointSet start = startSets();
    for (const SnapResult& r : snapProjections(state_.points, start, kPixelAndLens)) {
      char line[200];
      std::snprintf(line, sizeof line, "set %zu: %s snapped to the start's (mean move %g, largest %g point spacings)",
                    r.set, r.axes[0] == 0 ? "XY" : "UV", r.meanDisplacement, r.maxDisplacement);
      notify(line);
    }
  }
  if (outputs_.points.empty()) return;
  const std::string parent = std::filesystem::path(outputs_.points).parent_path().string();
  if (!parent.empty()) ensureDirectory(parent);
  if (shard_) {
    writeShard("optimize", shardSettings_, settings_.sets, range_, state_.points, settings_.seed, outputs_.points);
    std::remove(interruptionCheckpoint_.c_str());  // the manifest now says the shard is done
    notify("wrote shard sets " + std::to_string(range_.first) + ".." + std::to_string(range_.first + range_.count - 1) +
           " of " + std::to_string(settings_.sets) + " to " + outputs_.points + " and " +
           manifestPathFor(outputs_.points));
    return;
  }
  writePointSet(outputs_.points, state_.points, outputs_.write);
  notify("wrote " + state_.points.describe() + " to " + outputs_.points);
}

}  // namespace anisamp
