// anisamp evaluate FILE... [--target T] [--integrands SPEC;SPEC...] [-o DIR] [--trials T]
#include <iostream>

#include "cli/commands.h"
#include "cli/evaluate_report.h"
#include "core/params.h"

namespace anisamp {

void addEvaluateCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string integrands;
    EvaluationOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("evaluate", "evaluation report of a designed pattern against baselines");
  cmd->add_option("inputs", a->inputs, "point-set files (all sets are the pattern)")->required();
  cmd->add_option("--target", a->options.target, "preset or target JSON for the matching metrics");
  cmd->add_option("--integrands", a->integrands, "integrand specs (default: from the target and dimension)");
  cmd->add_option("-o,--output", a->options.dir, "report directory")->capture_default_str();
  cmd->add_option("--trials", a->options.trials, "empirical trials per sampler and integrand")->capture_default_str();
  cmd->add_option("--baseline-sets", a->options.baselineSets, "realizations of each baseline")->capture_default_str();
  cmd->add_option("-s,--seed", a->options.seed, "seed of the baselines and trials")->capture_default_str();
  cmd->add_flag("-q,--quiet", a->options.quiet, "no progress bar");
  cmd->callback([a] {
    PointSet points;
    for (const auto& in : a->inputs) points.append(readPointSet(in), in);
    a->options.label = a->inputs.size() == 1 ? a->inputs[0] : "pattern";
    if (!a->integrands.empty()) a->options.integrands = splitSpecList(a->integrands);
    std::cerr << "anisamp: wrote " << writeEvaluationReport(points, a->options) << "\n";
  });
}

}  // namespace anisamp
