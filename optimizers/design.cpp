#include "optimizers/design.h"

#include "core/error.h"
#include "optimizers/optimize_job.h"
#include "samplers/sampler.h"

namespace anisamp {

std::string defaultDesignStart(int d) { return d == 2 ? "cmj" : d == 4 ? "dofnet:randomize=owen" : "sobol:randomize=owen"; }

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
  // The settings `anisamp optimize` runs with by default, so that the tables are its tables.
  OptimizeSettings s;
  s.target = r.target;
  s.points = r.points;
  s.sets = r.sets;
  s.seed = r.seed;
  s.iterations = r.iterations;
  s.eps = r.eps;
  s.init = r.init;
  s.initBestOf = r.bestOf;
  s.snapToStart = r.snap;
  s = resolveOptimizeSettings(s);
  if (isPointFileStart(s.init))
    throw InputError("init '" + s.init + "' is a file; a design starts from a sampler", "init");
  OptimizeJob job(s, OptimizeOutputs{});
  if (!job.run(progress, shouldStop)) throw Interrupted("design: stopped at a round boundary; no tables were made");
  job.finish();
  return job.points();
}

}  // namespace anisamp
