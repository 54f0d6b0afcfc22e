// anisamp convert IN... -o OUT [--wrap] [--prefix M] [--snap-to START]: read point sets (all
// realizations of all inputs, which must agree in N and d), check them, optionally keep the
// first M points of each (a progressive table cut at M) or give a 4D table the XY and UV
// positions of START's sets (optimizers/projection_snap.h), and write them in the format of OUT.
#include "cli/commands.h"
#include "core/error.h"
#include "optimizers/projection_snap.h"

namespace anisamp {

void addConvertCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    bool wrap = false;
    std::size_t prefix = 0;
    std::string snapTo;
    PointOutputOptions out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("convert", "convert and validate point-set files");
  cmd->add_option("inputs", a->inputs, "input files (.txt .bin .npy)")->required();
  cmd->add_flag("--wrap", a->wrap, "map coordinates outside [0,1) into it (mod 1)");
  cmd->add_option("--prefix", a->prefix, "keep the first M points of every set (a progressive table cut at M)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1) << 31));
  cmd->add_option("--snap-to", a->snapTo,
                  "4D: replace each set's XY and UV by those of START's set (same N, d and sets), matched by a "
                  "minimum-cost assignment (what optimize --snap-to-start does)");
  addPointOutputOptions(*cmd, a->out);
  cmd->callback([a] {
    PointSet all;
    ReadOptions ro;
    ro.wrap = a->wrap;
    for (const auto& in : a->inputs) all.append(readPointSet(in, ro), in);
    if (a->prefix) all = all.prefix(a->prefix);
    if (!a->snapTo.empty()) {
      if (all.dims() != 4) throw OptionError("--snap-to snaps the XY and UV projections of 4D points, not " + all.describe());
      const PointSet start = readPointSet(a->snapTo);
      snapProjections(all, start, {{0, 1}, {2, 3}});
    }
    emitPoints(all, a->out, "points");
  });
}

}  // namespace anisamp
