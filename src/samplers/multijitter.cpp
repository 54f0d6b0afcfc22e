// mj: multi-jittered sampling (Chiu, Shirley & Wang 1994), 2D. N = columns x rows, both as
// close to sqrt(N) as possible. Start from the canonical arrangement, where the point of cell
// (i, j) sits in x-substratum j of column i and y-substratum i of row j, then shuffle the x
// substrata among the cells of each column and the y substrata among the cells of each row.
// Both shuffles keep the columns x rows jitter property and the N-rooks property.
#include <vector>

#include "core/rng.h"
#include "core/torus.h"
#include "samplers/samplers.h"
#include "samplers/strata.h"

namespace anisamp {

namespace {
class MultiJitterSampler final : public Sampler {
 public:
  std::string name() const override { return "mj"; }
  DimensionRange dimensions() const override { return {2, 2}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const auto [m, r] = nearSquareFactors(n);  // m columns, r rows
    Rng rng(seed);
    // xsub[j*m + i]: x-substratum (0..r-1) of the cell in column i, row j; likewise ysub.
    std::vector<uint32_t> xsub(n), ysub(n);
    for (std::size_t j = 0; j < r; ++j)
      for (std::size_t i = 0; i < m; ++i) {
        xsub[j * m + i] = uint32_t(j);
        ysub[j * m + i] = uint32_t(i);
      }
    for (std::size_t i = 0; i < m; ++i)  // shuffle x substrata within column i
      for (std::size_t j = r; j > 1; --j) {
        std::size_t k = rng.below(uint32_t(j));
        std::swap(xsub[(j - 1) * m + i], xsub[k * m + i]);
      }
    for (std::size_t j = 0; j < r; ++j)  // shuffle y substrata within row j
      for (std::size_t i = m; i > 1; --i) {
        std::size_t k = rng.below(uint32_t(i));
        std::swap(ysub[j * m + i - 1], ysub[j * m + k]);
      }
    for (std::size_t j = 0; j < r; ++j)
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t c = j * m + i;
        out[2 * c] = clampBelowOne((double(i) + (double(xsub[c]) + rng.uniform()) / r) / m);
        out[2 * c + 1] = clampBelowOne((double(j) + (double(ysub[c]) + rng.uniform()) / m) / r);
      }
  }
};
}  // namespace

std::unique_ptr<Sampler> createMultiJitterSampler(const ParamSet&) {
  return std::make_unique<MultiJitterSampler>();
}

}  // namespace anisamp
