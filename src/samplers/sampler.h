// Sampler: the one interface every point-set generator implements (one file per sampler, listed
// in registry.cpp). A sampler is configured once from a ParamSet at construction and is then
// immutable and thread-safe: generate() may be called concurrently for different seeds.
//
// Contract of generate(n, d, seed, out): writes n points of dimension d, row-major (n*d values),
// every coordinate in [0,1); the output depends only on (configuration, n, d, seed), never on
// thread count or on earlier calls. validate(n, d) throws InputError when the sampler cannot
// make n points in d dimensions, naming the nearest valid n where that makes sense.
//
// Example:
//   ParamSet params("sampler halton"); params.set("randomize", "owen");
//   auto sampler = makeSampler("halton", params);
//   PointSet ps = generatePointSet(*sampler, 1024, 2, /*sets=*/8, /*seed=*/1);
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/point_set.h"

namespace anisamp {

struct DimensionRange {
  int min = 1, max = 1;
  bool contains(int d) const { return d >= min && d <= max; }
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  virtual std::string name() const = 0;
  virtual DimensionRange dimensions() const = 0;
  // Throws InputError if (n, d) is not supported. The base checks d and n >= 1.
  virtual void validate(std::size_t n, int d) const;
  virtual void generate(std::size_t n, int d, uint64_t seed, double* out) const = 0;
  // Dimension used when the user gives none (the smallest supported, at least 2 if possible).
  virtual int defaultDimension() const;
  // True for digital constructions randomized digitally (Owen scrambling, digit permutations, a
  // digital shift): their realizations keep their nets, and a Cranley-Patterson rotation on top
  // would lose them on non-periodic integrands (the evaluation battery asks).
  virtual bool randomizedDigitally() const { return false; }
};

using SamplerFactory = std::function<std::unique_ptr<Sampler>(const ParamSet&)>;

struct SamplerEntry {
  std::string name;
  std::string dims;     // supported dimensions, for `sample --list`
  std::string validN;   // which N are valid
  std::string summary;  // one line
  ParamDecls keys;      // the keys it reads (describeParams prints them for `sample --list`)
  SamplerFactory create;
};

// Every sampler, in listing order.
const std::vector<SamplerEntry>& samplerRegistry();

// Creates a sampler by name; InputError for an unknown name or for keys it does not use (the
// message lists the keys it declares); a factory that reads an undeclared key is InternalError.
std::unique_ptr<Sampler> makeSampler(const std::string& name, const ParamSet& params);
std::unique_ptr<Sampler> makeSampler(const std::string& name);
// A spec "NAME[:KEY=VALUE,...]" (the form every command accepts), e.g. "padded:pairs=mj".
std::unique_ptr<Sampler> makeSamplerFromSpec(const std::string& spec);

// `sets` realizations; realization m uses seed deriveSeed(seed, m). Threads over realizations
// (OpenMP); the result is bit-identical for any thread count.
PointSet generatePointSet(const Sampler& sampler, std::size_t n, int d, std::size_t sets,
                          uint64_t seed);
// Realizations first .. first + count - 1 of the same sequence (set k of the result is
// realization first + k, seed deriveSeed(seed, first + k)): what one shard of a farm makes, bit
// for bit the sets a single run of first + count realizations makes at those indices.
PointSet generatePointSetRange(const Sampler& sampler, std::size_t n, int d, std::size_t first,
                               std::size_t count, uint64_t seed);

}  // namespace anisamp
