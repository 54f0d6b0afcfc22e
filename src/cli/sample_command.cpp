// anisamp sample SAMPLER -n N [-d D] [-m SETS] [-s SEED] [-o FILE] [sampler options]
#include <iomanip>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "samplers/sampler.h"

namespace anisamp {

namespace {
struct SampleArgs {
  std::string sampler;
  std::size_t n = 0, sets = 1;
  int dims = 0;
  uint64_t seed = 1;
  bool list = false;
  // Sampler options; each set flag becomes a key of the sampler's ParamSet.
  std::string randomize, pairs, xu, yv, base, shear;
  double radius = 0;
  int64_t capacity = 0, iterations = 0;
  std::vector<std::string> params;
  PointOutputOptions out;
};

void printList() {
  std::cout << std::left << std::setw(9) << "name" << std::setw(12) << "dims"
            << std::setw(26) << "valid N" << "description [options]\n";
  for (const auto& e : samplerRegistry()) {
    std::cout << std::setw(9) << e.name << std::setw(12) << e.dims << std::setw(26) << e.validN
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
  if (a.sampler.empty()) throw InputError("sample: give a SAMPLER name (see --list)");
  if (cmd.count("-n") == 0) throw InputError("sample: -n (number of points) is required");
  ParamSet params("sampler " + a.sampler);
  auto flag = [&](const char* name, const std::string& key, const std::string& value) {
    if (cmd.count(name)) params.set(key, value);
  };
  flag("--randomize", "randomize", a.randomize);
  flag("--pairs", "pairs", a.pairs);
  flag("--xu", "xu", a.xu);
  flag("--yv", "yv", a.yv);
  flag("--base", "base", a.base);
  flag("--shear", "shear", a.shear);
  flag("--radius", "radius", std::to_string(a.radius));
  flag("--capacity", "capacity", std::to_string(a.capacity));
  flag("--iterations", "iterations", std::to_string(a.iterations));
  for (const auto& kv : a.params) {
    std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("sample: --param expects KEY=VALUE, got '" + kv + "'");
    params.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  auto sampler = makeSampler(a.sampler, params);
  const int d = a.dims ? a.dims : sampler->defaultDimension();
  PointSet ps = generatePointSet(*sampler, a.n, d, a.sets, a.seed);
  emitPoints(ps, a.out, a.sampler + " points");
}
}  // namespace

void addSampleCommand(CLI::App& app) {
  auto a = std::make_shared<SampleArgs>();
  CLI::App* cmd = app.add_subcommand("sample", "generate point sets with a classic sampler");
  cmd->add_option("sampler", a->sampler, "sampler name (see --list)");
  cmd->add_flag("--list", a->list, "list the samplers: name, dimensions, valid N, options");
  cmd->add_option("-n,--points", a->n, "points per set")->check(CLI::Range(1ul, 1ul << 31));
  cmd->add_option("-d,--dims", a->dims, "dimension (default: the sampler's natural one)")
      ->check(CLI::Range(1, int(kMaxDimensions)));
  cmd->add_option("-m,--sets", a->sets, "number of realizations")->capture_default_str()
      ->check(CLI::Range(1ul, 1ul << 24));
  cmd->add_option("-s,--seed", a->seed, "random seed")->capture_default_str();
  cmd->add_option("--randomize", a->randomize, "randomization (halton, sobol, sheared)");
  cmd->add_option("--radius", a->radius, "poisson: minimum distance relative to max packing");
  cmd->add_option("--capacity", a->capacity, "ccvt: density points per site");
  cmd->add_option("--iterations", a->iterations, "ccvt: maximum rounds");
  cmd->add_option("--pairs", a->pairs, "padded: 2D sampler(s) per pair, e.g. jitter or jitter,mj");
  cmd->add_option("--xu", a->xu, "xuyv: 2D sampler of the XU projection");
  cmd->add_option("--yv", a->yv, "xuyv: 2D sampler of the YV projection");
  cmd->add_option("--base", a->base, "sheared: base sampler");
  cmd->add_option("--shear", a->shear, "sheared: slopes s[,t]");
  cmd->add_option("--param", a->params, "any sampler key as KEY=VALUE (repeatable)");
  addPointOutputOptions(*cmd, a->out);
  cmd->callback([cmd, a] { run(*cmd, *a); });
}

}  // namespace anisamp
