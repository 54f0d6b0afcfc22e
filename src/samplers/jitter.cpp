// jitter: one uniform point in each cell of an m^d grid, N = m^d. Cells in row-major order
// (the last axis fastest).
#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "samplers/samplers.h"
#include "samplers/strata.h"

namespace anisamp {

namespace {
class JitterSampler final : public Sampler {
 public:
  std::string name() const override { return "jitter"; }
  DimensionRange dimensions() const override { return {1, int(kMaxDimensions)}; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (exactRoot(n, d) == 0)
      throw InputError("sampler jitter: N = " + std::to_string(n) + " is not a perfect power m^d with d = " +
                       std::to_string(d) + "; " + nearestPerfectPowers(n, d));
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const std::size_t m = exactRoot(n, d);
    Rng rng(seed);
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t cell = k;
      for (int j = d - 1; j >= 0; --j) {
        out[k * d + j] = clampBelowOne((double(cell % m) + rng.uniform()) / double(m));
        cell /= m;
      }
    }
  }
};
}  // namespace

std::unique_ptr<Sampler> createJitterSampler(const ParamSet&) {
  return std::make_unique<JitterSampler>();
}

}  // namespace anisamp
