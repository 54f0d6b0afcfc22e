// Command-line flags that choose and configure a sampler, shared by every command that can
// generate point sets in memory (sample, spectrum, and the commands built on them).
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/point_set.h"

namespace anisamp {

struct SamplerFlags {
  std::string name;  // NAME or a spec NAME:KEY=VALUE,...
  std::size_t n = 0, sets = 1;
  int dims = 0;  // 0: the sampler's default
  uint64_t seed = 1;
  // The sampler keys declared with `flag` (ParamDecl), as given by --KEY VALUE: made from the
  // sampler registry by addSamplerFlags, so a new sampler key becomes a flag by declaring it.
  std::map<std::string, std::string> keyFlags;
  std::vector<std::string> params;  // KEY=VALUE
};

// Adds -n -d -m -s, --param and one flag --KEY per flagged sampler key (not the sampler name
// itself). Commands that own the meaning of --randomize (variance) pass withRandomize = false.
// `withPoints` false leaves -n to the command (converge: -n is its list of point counts).
void addSamplerFlags(CLI::App& cmd, SamplerFlags& f, bool withRandomize = true, bool withPoints = true);
// The sampler's name without the keys of a spec.
std::string samplerName(const SamplerFlags& f);
// The ParamSet made of the spec's keys and the flags that were given; InputError for malformed --param.
ParamSet samplerParams(const CLI::App& cmd, const SamplerFlags& f);
// Generates f.sets realizations of f.n points; InputError when -n is missing.
PointSet generateFromFlags(const CLI::App& cmd, const SamplerFlags& f);

}  // namespace anisamp
