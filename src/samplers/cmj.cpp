// cmj: correlated multi-jittered sampling (Kensler 2013, Pixar technical memo 13-01), 2D, in the
// stateless form of the memo: sample s of pattern p is computed on its own from hashed
// permutations, so a renderer can draw any sample without storing the pattern. N = m x n as for
// mj (m columns, n rows). The x substratum of a cell depends only on its row (one permutation
// shared by all columns) and the y substratum only on its column: "correlated".
#include "samplers/hashing.h"
#include "core/torus.h"
#include "samplers/samplers.h"
#include "samplers/strata.h"

namespace anisamp {

std::array<double, 2> cmjSample(uint32_t s, uint32_t m, uint32_t n, uint32_t p) {
  const uint32_t sx = kenslerPermute(s % m, m, p * 0xa511e9b3u);
  const uint32_t sy = kenslerPermute(s / m, n, p * 0x63d83595u);
  const double jx = kenslerRandFloat(s, p * 0xa399d265u);
  const double jy = kenslerRandFloat(s, p * 0x711ad6a5u);
  return {clampBelowOne((double(s % m) + (double(sy) + jx) / n) / m),
          clampBelowOne((double(s / m) + (double(sx) + jy) / m) / n)};
}

namespace {
class CmjSampler final : public Sampler {
 public:
  std::string name() const override { return "cmj"; }
  DimensionRange dimensions() const override { return {2, 2}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const auto [m, r] = nearSquareFactors(n);
    // The memo's pattern index is 32-bit; fold the 64-bit seed into it.
    const uint32_t p = uint32_t(seed ^ (seed >> 32));
    for (std::size_t s = 0; s < n; ++s) {
      auto xy = cmjSample(uint32_t(s), uint32_t(m), uint32_t(r), p);
      out[2 * s] = xy[0];
      out[2 * s + 1] = xy[1];
    }
  }
};
}  // namespace

std::unique_ptr<Sampler> createCmjSampler(const ParamSet&) {
  return std::make_unique<CmjSampler>();
}

}  // namespace anisamp
