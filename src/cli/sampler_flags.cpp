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
  // One flag per flagged key of any sampler, its help naming the samplers that read it (and the
  // values, where they all take the same).
  struct Flag {
    const ParamDecl* decl = nullptr;
    std::string users;
    bool sameValues = true;
  };
  std::map<std::string, Flag> flagged;
  for (const auto& e : samplerRegistry())
    for (const auto& k : e.keys)
      if (k.flag && (withRandomize || k.key != "randomize")) {
        Flag& g = flagged[k.key];
        if (g.decl && g.decl->values != k.values) g.sameValues = false;
        if (!g.decl) g.decl = &k;
        g.users += (g.users.empty() ? "" : ", ") + e.name;
      }
  for (const auto& [key, g] : flagged)
    cmd.add_option("--" + key, f.keyFlags[key],
                   g.users + ": " + g.decl->help + (g.sameValues ? " (" + g.decl->values + ")" : ""));
  cmd.add_option("--param", f.params, "any sampler key as KEY=VALUE (repeatable)");
}

std::string samplerName(const SamplerFlags& f) { return parseComponentSpec(f.name, "sampler").name; }

ParamSet samplerParams(const CLI::App& cmd, const SamplerFlags& f) {
  // A spec "NAME:KEY=V,..." carries its own keys; the flags add to them.
  ParamSet params = parseComponentSpec(f.name, "sampler").params;
  for (const auto& [key, value] : f.keyFlags)
    if (cmd.count("--" + key)) params.set(key, value);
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
