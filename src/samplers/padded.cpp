// padded: Cook's uncorrelated sets (Cook 1986). For 2k dimensions, k independent 2D sets, one per
// pair of axes (0,1), (2,3), ... (in 4D: (x,y) and (u,v)), each from a chosen 2D sampler
// (key `pairs`, default jitter; one name for all pairs or one per pair, "jitter+mj"), joined
// through independent uniform random permutations (pair 0 keeps its order). Each pair's
// projection keeps its sampler's stratification; across pairs the points are uncorrelated.
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/composite.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {
class PaddedSampler final : public Sampler {
 public:
  explicit PaddedSampler(std::vector<std::string> names) : names_(std::move(names)) {
    for (std::size_t i = 0; i < names_.size(); ++i)
      pairs_.push_back(makeComponentSampler(names_[i], 2, "sampler padded: pair " +
                                                              std::to_string(i + 1)));
  }
  std::string name() const override { return "padded"; }
  DimensionRange dimensions() const override { return {2, int(kMaxDimensions)}; }
  int defaultDimension() const override { return 4; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (d % 2) throw InputError("sampler padded: dimension " + std::to_string(d) +
                                " is odd; padding joins pairs of axes");
    if (pairs_.size() != 1 && pairs_.size() != std::size_t(d / 2))
      throw InputError("sampler padded: key 'pairs' names " + std::to_string(pairs_.size()) +
                       " samplers for " + std::to_string(d / 2) + " pairs");
    for (int p = 0; p < d / 2; ++p) pair(p).validate(n, 2);
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    std::vector<double> buf(2 * n);
    for (int p = 0; p < d / 2; ++p) {
      const uint64_t s = deriveSeed(seed, uint64_t(p));
      pair(p).generate(n, 2, s, buf.data());
      Rng rng(s, 0x9ad);
      std::vector<uint32_t> order = randomPermutation(uint32_t(n), rng);
      if (p == 0) std::iota(order.begin(), order.end(), 0u);
      scatterPair(buf, order, 2 * p, 2 * p + 1, d, out);
    }
  }

 private:
  const Sampler& pair(int p) const { return *pairs_[pairs_.size() == 1 ? 0 : p]; }
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Sampler>> pairs_;
};
}  // namespace

std::unique_ptr<Sampler> createPaddedSampler(const ParamSet& p) {
  return std::make_unique<PaddedSampler>(splitNames(p.getString("pairs", "jitter")));
}

}  // namespace anisamp
