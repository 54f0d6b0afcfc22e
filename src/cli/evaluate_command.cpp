// anisamp evaluate FILE... | --sampler SPEC -n N [-d D]  [--target T] [--integrands SPEC;SPEC...] [-o DIR] [--trials T]
#include <iostream>

#include "cli/commands.h"
#include "evaluation/report.h"
#include "core/error.h"
#include "core/params.h"
#include "core/rng.h"
#include "samplers/sampler.h"

namespace anisamp {

namespace {
// Trials beyond this would take days at any N; a larger count is a typo, refused (exit 2).
constexpr std::size_t kMaxTrials = 10000000;
}  // namespace

void addEvaluateCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string sampler;
    std::size_t n = 0;
    int d = 4;
    std::string integrands;
    EvaluationOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("evaluate", "evaluation report of a designed pattern against baselines");
  cmd->add_option("inputs", a->inputs, "point-set files (all sets are the pattern)");
  cmd->add_option("--sampler", a->sampler, "judge a sampler instead of files: fresh realizations in the battery")
      ->excludes("inputs");
  cmd->add_option("-n,--points", a->n, "points per realization with --sampler")->check(CLI::Range(std::size_t(1), std::size_t(1) << 24));
  cmd->add_option("-d,--dims", a->d, "dimension with --sampler (2 or 4)")->capture_default_str()->check(CLI::IsMember({2, 4}));
  cmd->add_option("--target", a->options.target, "preset or target JSON for the matching metrics");
  cmd->add_option("--integrands", a->integrands, "integrand specs (default: from the target and dimension)");
  cmd->add_option("-o,--output", a->options.dir, "report directory")->capture_default_str();
  cmd->add_option("--trials", a->options.trials, "empirical trials per sampler and integrand")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(2), kMaxTrials));
  addBatteryOptions(*cmd, a->options.batteryTrials, a->options.batteryAlignments);
  cmd->add_option("--baseline-sets", a->options.baselineSets, "realizations of each baseline")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(1), std::size_t(4096)));
  cmd->add_option("--judge", a->options.judgedSamplers,
                  "also judge this sampler in the battery, with its own verdicts (repeatable; a fresh realization per "
                  "trial, rotated unless digitally randomized), e.g. --judge dofnet");
  cmd->add_option("-s,--seed", a->options.seed, "seed of the baselines and trials")->capture_default_str();
  cmd->add_flag("-q,--quiet", a->options.quiet, "no progress bar");
  cmd->callback([a] {
    PointSet points;
    if (!a->sampler.empty()) {
      if (a->n == 0) throw InputError("evaluate --sampler: give the number of points, -n N");
      // The spectra and the exact section read these realizations; the battery draws its own.
      points = generatePointSet(*makeSamplerFromSpec(a->sampler), a->n, a->d, a->options.baselineSets,
                                deriveSeed(a->options.seed, 0x7a77e54));
      a->options.patternSampler = a->sampler;
      a->options.label = a->sampler;
    } else {
      if (a->inputs.empty()) throw InputError("evaluate: give point-set files, or --sampler SPEC -n N");
      for (const auto& in : a->inputs) points.append(readPointSet(in), in);
      a->options.label = a->inputs.size() == 1 ? a->inputs[0] : "pattern";
    }
    if (!a->integrands.empty()) a->options.integrands = splitSpecList(a->integrands);
    std::cerr << "anisamp: wrote " << writeEvaluationReport(points, a->options) << "\n";
  });
}

void addBatteryOptions(CLI::App& cmd, std::size_t& trials, std::size_t& alignments) {
  cmd.add_option("--battery-trials", trials, "trials of the evaluation battery per row and integrand (0: no battery)")
      ->capture_default_str()
      ->check([](const std::string& v) { return v == "1" ? std::string("must be 0 or at least 2") : std::string(); })
      ->check(CLI::Range(std::size_t(0), kMaxTrials));
  cmd.add_option("--battery-alignments", alignments,
                 "the battery sees each texture at this many alignments to the pixel (translations under 1/8 of it; "
                 "variances pooled over them; 1: as the specs read); at most battery-trials / 2 are used")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(1), std::size_t(1024)));
}

}  // namespace anisamp
