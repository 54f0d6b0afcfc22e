// anisamp sample SAMPLER -n N [-d D] [-m SETS] [-s SEED] [-o FILE] [sampler options]
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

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
  ShardFlags shard;
};

void printList() {
  std::cout << std::left << std::setw(9) << "name" << std::setw(12) << "dims"
            << std::setw(32) << "valid N" << "description [options]\n";
  for (const auto& e : samplerRegistry()) {
    std::cout << std::setw(9) << e.name << std::setw(12) << e.dims << std::setw(32) << e.validN
              << e.summary;
    if (!e.keys.empty()) std::cout << " [" << describeParams(e.keys) << "]";
    std::cout << "\n";
  }
}

void run(CLI::App& cmd, SampleArgs& a) {
  if (a.list) {
    printList();
    return;
  }
  if (a.sampler.name.empty()) throw InputError("sample: give a SAMPLER name (see --list)");
  if (!a.shard.active()) {
    PointSet ps = generateFromFlags(cmd, a.sampler);
    emitPoints(ps, a.out, a.sampler.name + " points");
    return;
  }
  // One shard of a farm: the sets at its global indices, and a manifest that merge checks.
  checkShardOutput(a.shard, a.out.path);
  if (cmd.count("-n") == 0) throw OptionError("-n (number of points) is required with a sampler");
  const SetRange range = resolveShard(a.shard, a.sampler.sets);
  const ParamSet params = samplerParams(cmd, a.sampler);
  auto sampler = makeSampler(samplerName(a.sampler), params);
  const int d = a.sampler.dims ? a.sampler.dims : sampler->defaultDimension();
  nlohmann::json keys = nlohmann::json::object();
  for (const auto& [k, v] : params.entries()) keys[k] = v;
  const nlohmann::json settings = {{"sampler", samplerName(a.sampler)}, {"keys", keys}, {"points", a.sampler.n},
                                   {"dims", d}, {"seed", a.sampler.seed}, {"sets_total", a.sampler.sets}};
  const PointSet ps = generatePointSetRange(*sampler, a.sampler.n, d, range.first, range.count, a.sampler.seed);
  writeShard("sample", settings, a.sampler.sets, range, ps, a.sampler.seed, a.out.path);
  std::cerr << "anisamp: wrote sets " << range.first << ".." << range.first + range.count - 1 << " of "
            << a.sampler.sets << " (" << ps.describe() << ") to " << a.out.path << " and its manifest\n";
}
}  // namespace

void addSampleCommand(CLI::App& app) {
  auto a = std::make_shared<SampleArgs>();
  CLI::App* cmd = app.add_subcommand("sample", "generate point sets with a classic sampler");
  cmd->add_option("sampler", a->sampler.name, "sampler name (see --list)");
  cmd->add_flag("--list", a->list, "list the samplers: name, dimensions, valid N, options");
  addSamplerFlags(*cmd, a->sampler);
  addPointOutputOptions(*cmd, a->out);
  addShardFlags(*cmd, a->shard);
  cmd->callback([cmd, a] { run(*cmd, *a); });
}

}  // namespace anisamp
