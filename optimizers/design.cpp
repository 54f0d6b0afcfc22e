#include "optimizers/design.h"

#include "core/error.h"
#include "optimizers/projection_snap.h"
#include "optimizers/start_selection.h"
#include "samplers/sampler.h"
#include "targets/target.h"

namespace anisamp {

namespace {
// The axis pairs a 4D start is chosen by and snapped back on: XY (the pixel) and UV (the lens).
const std::vector<std::vector<int>> kPixelAndLens = {{0, 1}, {2, 3}};
}  // namespace

std::string defaultDesignStart(int d) { return d == 2 ? "cmj" : d == 4 ? "dofnet" : "sobol:randomize=owen"; }

bool isPointFileStart(const std::string& init) {
  return init.find('.') != std::string::npos && init.find(':') == std::string::npos;
}

DesignStart resolveDesignStart(int d, const std::string& init, int bestOf, int snap, OptimizeMethod method,
                               int nestedLevels, bool keepStrata) {
  DesignStart s;
  s.init = init.empty() ? defaultDesignStart(d) : init;
  const bool samplerStart = !isPointFileStart(s.init);
  s.bestOf = bestOf > 0 ? bestOf : d == 4 && samplerStart ? kDesignBestOf : 1;
  s.snapToStart = snap >= 0 ? snap == 1
                            : d == 4 && samplerStart && method != OptimizeMethod::Pairing && nestedLevels == 0 &&
                                  !keepStrata && makeSamplerFromSpec(s.init)->randomizedDigitally();
  return s;
}

PointSet designTables(const DesignRequest& r, const std::function<void(const ProgressInfo&)>& progress,
                      const std::function<bool()>& shouldStop) {
  const Target target = loadTarget(r.target);
  const int d = target.dims;
  const DesignStart start = resolveDesignStart(d, r.init, r.bestOf, r.snap, OptimizeMethod::Lbfgs, 0, false);
  if (isPointFileStart(start.init))
    throw InputError("design: init '" + start.init + "' is a file; a design starts from a sampler", "init");
  if (start.snapToStart && d != 4) throw InputError("design: snap needs a 4D target (XY and UV)", "snap");
  if (start.bestOf > 1 && d != 4)
    throw InputError("design: bestOf chooses 4D starts by their XY and UV low frequencies", "bestOf");
  const PointSet initial =
      bestStarts(*makeSamplerFromSpec(start.init), r.points, d, 0, r.sets, r.seed, start.bestOf, kPixelAndLens);
  // The options `anisamp optimize` runs with by default (so that the tables are its tables).
  OptimizeOptions o;
  o.iterations = r.iterations;
  o.nufft.eps = r.eps;
  o.nufft.upsampling = kNufftAutoUpsampling;
  o.nufft.planning = FftPlanning::Estimate;
  Optimizer optimizer(target, r.points, o);
  OptimizeState state;
  state.points = initial;
  const bool finished = optimizer.run(
      state, progress ? progress : [](const ProgressInfo&) {}, [](const OptimizeState&) {},
      shouldStop ? shouldStop : [] { return false; });
  if (!finished) throw Interrupted("design: stopped at a round boundary; no tables were made");
  if (start.snapToStart) snapProjections(state.points, initial, kPixelAndLens);
  return state.points;
}

}  // namespace anisamp
