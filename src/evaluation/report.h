// The evaluation report of a designed pattern (`anisamp evaluate`, and the last step of
// `anisamp optimize`): spectra and profiles of every projection, the matching metrics against
// a target, and the predicted variance (exact and cones) of the pattern beside the baseline
// samplers at the same N on integrands chosen from the target (defocused lightfields with slopes
// inside and outside its wedges, an occluder spanning them), the evaluation battery with its
// verdicts per integrand group (evaluation/battery.h), written as report.md (with the images) and
// report.json in one directory.
#pragma once
#include <string>
#include <vector>

#include "core/point_set.h"

namespace anisamp {

struct EvaluationOptions {
  std::string target;                   // preset or file; empty: none
  std::vector<std::string> integrands;  // empty: defaults from the target / dimension
  std::string dir = "evaluation";
  std::string label = "pattern";        // how the report names the evaluated sets
  std::size_t baselineSets = 16;        // realizations of each baseline sampler
  std::size_t trials = 400;             // empirical trials (CP-rotated) per sampler and integrand
  uint64_t seed = 1;
  bool quiet = false;
  // The evaluation battery (evaluation/battery.h): the pattern, rotated, and with the footprint
  // warp, against renderers' samplers on the integrands a defocus pixel holds; 0 trials: none.
  std::size_t batteryTrials = 400;
  std::size_t batteryAlignments = 8;  // BatteryOptions::alignments
  // When the pattern is a sampler rather than a table (`evaluate --sampler SPEC`): its spec. The
  // battery then draws a fresh realization per trial (rotated unless its own randomization is
  // digital, owen or xor), the other sections use the realizations given as points.
  std::string patternSampler;
  // Samplers judged in the battery beside the pattern (its own verdicts each, a fresh
  // realization per trial, rotated unless digitally randomized), e.g. the main job's dofnet: the
  // design a renderer would use scrambled per pixel, next to the optimized table.
  std::vector<std::string> judgedSamplers;
  // How the points were made, one line under the title (e.g. the optimizer's settings); empty: none.
  std::string provenance;
  // Extra point sets shown as spectra only (e.g. the optimizer's initial sets), with labels.
  std::vector<std::pair<std::string, PointSet>> extraSpectra;
};

// Writes the report; returns the path of report.md.
std::string writeEvaluationReport(const PointSet& points, const EvaluationOptions& options);

}  // namespace anisamp
