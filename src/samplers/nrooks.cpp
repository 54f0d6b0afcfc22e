// nrooks: Latin hypercube. Coordinate j of point k is (pi_j(k) + xi)/N with an independent
// uniform permutation pi_j per dimension (unbiased Fisher-Yates) and xi uniform in the stratum.
#include "core/rng.h"
#include "core/torus.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {
class NRooksSampler final : public Sampler {
 public:
  std::string name() const override { return "nrooks"; }
  DimensionRange dimensions() const override { return {1, int(kMaxDimensions)}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    Rng rng(seed);
    for (int j = 0; j < d; ++j) {
      std::vector<uint32_t> perm = randomPermutation(uint32_t(n), rng);
      for (std::size_t k = 0; k < n; ++k)
        out[k * d + j] = clampBelowOne((double(perm[k]) + rng.uniform()) / double(n));
    }
  }
};
}  // namespace

std::unique_ptr<Sampler> createNRooksSampler(const ParamSet&) {
  return std::make_unique<NRooksSampler>();
}

}  // namespace anisamp
