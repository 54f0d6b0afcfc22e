// The evaluation report that ends an optimization run (`anisamp optimize`, the main job): the
// optimized sets against the start and the baselines (evaluation/report.h), with a line saying
// how they were made.
#pragma once
#include <cstddef>
#include <string>

#include "optimizers/optimize_job.h"

namespace anisamp {

// Whether a finished job gets a report: it names a report directory, and its points are 2D or 4D
// (the dimensions the report's integrands and baselines exist for).
bool hasOptimizeReport(const OptimizeJob& job);

// Writes the report of a finished job into job.outputs().report and returns the path of its
// report.md: the start's spectra beside the optimized ones, `batteryTrials` trials of the battery
// (0: none) over `batteryAlignments` alignments, and at half `evaluate`'s defaults elsewhere (8 realizations per baseline, 200
// trials), so that the main job stays near two minutes on 2 cores.
std::string writeOptimizeReport(const OptimizeJob& job, std::size_t batteryTrials, std::size_t batteryAlignments, bool quiet);

}  // namespace anisamp
