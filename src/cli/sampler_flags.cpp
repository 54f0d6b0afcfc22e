#include "cli/sampler_flags.h"

#include "core/error.h"
#include "samplers/sampler.h"

namespace anisamp {

void addSamplerFlags(CLI::App& cmd, SamplerFlags& f, bool withRandomize, bool withPoints) {
  if (withPoints) cmd.add_option("-n,--points", f.n, "points per set")->check(CLI::Range(1ul, 1ul << 31));
  cmd.add_option("-d,--dims", f.dims, "dimension (default: the sampler's natural one)")
      ->check(CLI::Range(1, int(kMaxDimensions)));
  cmd.add_option("-m,--sets", f.sets, "number of realizations")->capture_default_str()
      ->check(CLI::Range(1ul, 1ul << 24));
  cmd.add_option("-s,--seed", f.seed, "random seed")->capture_default_str();
  f.ownsRandomize = withRandomize;
  if (withRandomize)
    cmd.add_option("--randomize", f.randomize, "randomization (halton, sobol, sheared)");
  cmd.add_option("--radius", f.radius, "poisson: minimum distance relative to max packing");
  cmd.add_option("--capacity", f.capacity, "ccvt: density points per site");
  cmd.add_option("--iterations", f.iterations, "ccvt: maximum rounds");
  cmd.add_option("--pairs", f.pairs, "padded: 2D sampler(s) per pair, e.g. jitter or jitter,mj");
  cmd.add_option("--xu", f.xu, "xuyv: 2D sampler of the XU projection");
  cmd.add_option("--yv", f.yv, "xuyv: 2D sampler of the YV projection");
  cmd.add_option("--base", f.base, "sheared: base sampler");
  cmd.add_option("--shear", f.shear, "sheared: slopes s[,t]");
  cmd.add_option("--param", f.params, "any sampler key as KEY=VALUE (repeatable)");
}

std::string samplerName(const SamplerFlags& f) { return parseComponentSpec(f.name, "sampler").name; }

ParamSet samplerParams(const CLI::App& cmd, const SamplerFlags& f) {
  // A spec "NAME:KEY=V,..." carries its own keys; the flags add to them.
  ParamSet params = parseComponentSpec(f.name, "sampler").params;
  auto flag = [&](const char* name, const std::string& key, const std::string& value) {
    if (cmd.count(name)) params.set(key, value);
  };
  if (f.ownsRandomize) flag("--randomize", "randomize", f.randomize);
  flag("--pairs", "pairs", f.pairs);
  flag("--xu", "xu", f.xu);
  flag("--yv", "yv", f.yv);
  flag("--base", "base", f.base);
  flag("--shear", "shear", f.shear);
  flag("--radius", "radius", std::to_string(f.radius));
  flag("--capacity", "capacity", std::to_string(f.capacity));
  flag("--iterations", "iterations", std::to_string(f.iterations));
  for (const auto& kv : f.params) {
    std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw OptionError("--param expects KEY=VALUE, got '" + kv + "'");
    params.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return params;
}

PointSet generateFromFlags(const CLI::App& cmd, const SamplerFlags& f) {
  if (cmd.count("-n") == 0) throw OptionError("-n (number of points) is required with a sampler");
  auto sampler = makeSampler(samplerName(f), samplerParams(cmd, f));
  const int d = f.dims ? f.dims : sampler->defaultDimension();
  return generatePointSet(*sampler, f.n, d, f.sets, f.seed);
}

}  // namespace anisamp
