// anisamp sample SAMPLER -n N [-d D] [-m SETS] [-s SEED] [-o FILE] [sampler options]
#include <iomanip>
#include <iostream>

#include "cli/commands.h"
#include "cli/sampler_flags.h"
#include "core/error.h"
#include "samplers/sampler.h"

namespace anisamp {

namespace {
struct SampleArgs {
  SamplerFlags sampler;
  bool list = false;
  PointOutputOptions out;
};

void printList() {
  std::cout << std::left << std::setw(9) << "name" << std::setw(12) << "dims"
            << std::setw(32) << "valid N" << "description [options]\n";
  for (const auto& e : samplerRegistry()) {
    std::cout << std::setw(9) << e.name << std::setw(12) << e.dims << std::setw(32) << e.validN
              << e.summary;
    if (!e.options.empty()) std::cout << " [" << e.options << "]";
    std::cout << "\n";
  }
}

void run(CLI::App& cmd, SampleArgs& a) {
  if (a.list) {
    printList();
    return;
  }
  if (a.sampler.name.empty()) throw InputError("sample: give a SAMPLER name (see --list)");
  PointSet ps = generateFromFlags(cmd, a.sampler);
  emitPoints(ps, a.out, a.sampler.name + " points");
}
}  // namespace

void addSampleCommand(CLI::App& app) {
  auto a = std::make_shared<SampleArgs>();
  CLI::App* cmd = app.add_subcommand("sample", "generate point sets with a classic sampler");
  cmd->add_option("sampler", a->sampler.name, "sampler name (see --list)");
  cmd->add_flag("--list", a->list, "list the samplers: name, dimensions, valid N, options");
  addSamplerFlags(*cmd, a->sampler);
  addPointOutputOptions(*cmd, a->out);
  cmd->callback([cmd, a] { run(*cmd, *a); });
}

}  // namespace anisamp
