#include "samplers/sampler.h"

#include <exception>

#include "core/error.h"
#include "core/rng.h"

namespace anisamp {

void Sampler::validate(std::size_t n, int d) const {
  DimensionRange r = dimensions();
  if (!r.contains(d))
    throw InputError("sampler " + name() + ": dimension " + std::to_string(d) +
                     " is not supported (supported: " + std::to_string(r.min) +
                     (r.max > r.min ? ".." + std::to_string(r.max) : "") + ")");
  if (n < 1) throw InputError("sampler " + name() + ": need at least one point");
  if (n > (std::size_t(1) << 31))
    throw InputError("sampler " + name() + ": " + std::to_string(n) + " points exceed 2^31");
}

int Sampler::defaultDimension() const {
  DimensionRange r = dimensions();
  return r.contains(2) ? 2 : r.min;
}

std::unique_ptr<Sampler> makeSampler(const std::string& name, const ParamSet& params) {
  for (const auto& e : samplerRegistry()) {
    if (e.name == name) {
      ParamSet p = params;
      p.setContext("sampler " + name);
      p.declare(e.keys);
      auto s = e.create(p);
      p.checkAllUsed();
      return s;
    }
  }
  std::string names;
  for (const auto& e : samplerRegistry()) names += (names.empty() ? "" : ", ") + e.name;
  throw InputError("unknown sampler '" + name + "' (known: " + names + ")");
}

std::unique_ptr<Sampler> makeSampler(const std::string& name) {
  return makeSampler(name, ParamSet("sampler " + name));
}

std::unique_ptr<Sampler> makeSamplerFromSpec(const std::string& spec) {
  const ComponentSpec c = parseComponentSpec(spec, "sampler");
  return makeSampler(c.name, c.params);
}

PointSet generatePointSet(const Sampler& sampler, std::size_t n, int d, std::size_t sets,
                          uint64_t seed) {
  return generatePointSetRange(sampler, n, d, 0, sets, seed);
}

PointSet generatePointSetRange(const Sampler& sampler, std::size_t n, int d, std::size_t first,
                               std::size_t count, uint64_t seed) {
  sampler.validate(n, d);
  PointSet ps(count, n, d);
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t m = 0; m < count; ++m) {
    try {
      sampler.generate(n, d, deriveSeed(seed, first + m), ps.set(m));
    } catch (...) {
#pragma omp critical
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return ps;
}

}  // namespace anisamp
