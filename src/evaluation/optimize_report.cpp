#include "evaluation/optimize_report.h"

#include <sstream>

#include "evaluation/report.h"

namespace anisamp {

bool hasOptimizeReport(const OptimizeJob& job) {
  const std::size_t d = job.points().dims();
  return !job.outputs().report.empty() && (d == 2 || d == 4);
}

std::string writeOptimizeReport(const OptimizeJob& job, std::size_t batteryTrials, std::size_t batteryAlignments, bool quiet) {
  const OptimizeSettings& s = job.settings();
  EvaluationOptions eo;
  eo.target = s.target;
  eo.dir = job.outputs().report;
  eo.label = "optimized";
  eo.quiet = quiet;
  eo.seed = s.seed;
  eo.batteryTrials = batteryTrials;
  eo.batteryAlignments = batteryAlignments;
  eo.baselineSets = 8;
  // In 4D the design a renderer would scramble per pixel (dofnet's table at this N, the start's
  // nets) is judged beside the optimized table: the main job shows both.
  if (job.points().dims() == 4) eo.judgedSamplers = {"dofnet"};
  eo.trials = 200;
  eo.extraSpectra.push_back({"initial (" + s.init + ")", job.startSets()});
  std::ostringstream made;
  made << "Made by `anisamp optimize`: target " << s.target << ", start " << s.init;
  if (s.initBestOf > 1) made << " (each set the best of " << s.initBestOf << " realizations)";
  made << ", " << s.method << ", " << s.iterations << " iterations, seed " << s.seed
       << (s.snapToStart == 1 ? ", XY and UV snapped back to the start's" : ", not snapped") << ".";
  eo.provenance = made.str();
  return writeEvaluationReport(job.points(), eo);
}

}  // namespace anisamp
