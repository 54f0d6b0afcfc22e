// anisamp target PRESET|FILE [-n N] [--res R] [-o DIR] [--list] [--list-shapes]: each projection's T and W as
// data and figures (targets/target_files.h), with the realizability warnings on standard error.
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "targets/target.h"
#include "targets/shapes.h"
#include "targets/target_files.h"

namespace anisamp {

void addTargetCommand(CLI::App& app) {
  struct Args {
    std::string target, dir = ".";
    std::size_t n = 4096;
    int radius = 0;
    bool list = false, listShapes = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("target", "render a target spectrum (T and W per projection)");
  cmd->add_option("target", a->target, "preset name or target JSON file");
  cmd->add_option("-n,--points", a->n, "number of points the target is rendered for")
      ->check(CLI::Range(std::size_t(1), std::size_t(1) << 24))
      ->capture_default_str();
  cmd->add_option("--res", a->radius, "grid radius R (default: what the target needs; at most 4096)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("-o,--output", a->dir, "output directory")->capture_default_str();
  cmd->add_flag("--list", a->list, "list the preset targets");
  cmd->add_flag("--list-shapes", a->listShapes, "list the shape types of a target file's projections, with their keys");
  cmd->callback([a] {
    if (a->listShapes) {
      for (const auto& e : shapeRegistry())
        std::cout << e.type << (e.makeJoint ? " (joint)" : "") << ": " << e.summary << " [" << describeParams(e.keys)
                  << "]\n";
      return;
    }
    if (a->list) {
      for (const auto& name : presetNames()) {
        Target t = loadTarget(name);
        std::cout << name << " (" << t.dims << "D): " << t.description << "\n";
      }
      return;
    }
    if (a->target.empty()) throw InputError("target: give a PRESET or FILE (see --list)");
    Target t = loadTarget(a->target);
    RenderedTarget r = renderTarget(t, a->n, a->radius);
    for (const auto& w : realizabilityWarnings(t, r, a->n)) std::cerr << "anisamp: warning: " << w << "\n";
    StagedDirectory out(a->dir);  // all of the target's files appear together, or none
    const std::vector<std::string> written = writeRenderedTarget(t, r, out);
    out.commit();
    for (const auto& line : written) std::cerr << "anisamp: wrote " << line << "\n";
  });
}

}  // namespace anisamp
