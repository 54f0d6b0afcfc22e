// random: white noise, independent uniform coordinates. Any dimension, any N.
#include "core/rng.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {
class RandomSampler final : public Sampler {
 public:
  std::string name() const override { return "random"; }
  DimensionRange dimensions() const override { return {1, int(kMaxDimensions)}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    Rng rng(seed);
    for (std::size_t i = 0; i < n * d; ++i) out[i] = rng.uniform();
  }
};
}  // namespace

std::unique_ptr<Sampler> createRandomSampler(const ParamSet&) {
  return std::make_unique<RandomSampler>();
}

}  // namespace anisamp
