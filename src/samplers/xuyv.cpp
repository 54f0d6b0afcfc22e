// xuyv: 4D sets that stratify the light field instead of the image and the lens: the XU
// projection (axes 0, 2) is one stratified 2D set (key `xu`, default jitter) and the YV
// projection (axes 1, 3) another (key `yv`, default jitter), joined through a uniform random
// permutation. Depth of field shears energy into XU and YV, which is where this stratifies.
#include <numeric>

#include "core/rng.h"
#include "samplers/composite.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {
class XuyvSampler final : public Sampler {
 public:
  XuyvSampler(const std::string& xu, const std::string& yv)
      : xu_(makeComponentSampler(xu, 2, "sampler xuyv: key 'xu'")),
        yv_(makeComponentSampler(yv, 2, "sampler xuyv: key 'yv'")) {}
  std::string name() const override { return "xuyv"; }
  DimensionRange dimensions() const override { return {4, 4}; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    xu_->validate(n, 2);
    yv_->validate(n, 2);
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    std::vector<double> buf(2 * n);
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    xu_->generate(n, 2, deriveSeed(seed, 0), buf.data());
    scatterPair(buf, order, 0, 2, 4, out);
    yv_->generate(n, 2, deriveSeed(seed, 1), buf.data());
    Rng rng(seed, 0x77);
    order = randomPermutation(uint32_t(n), rng);
    scatterPair(buf, order, 1, 3, 4, out);
  }

 private:
  std::unique_ptr<Sampler> xu_, yv_;
};
}  // namespace

std::unique_ptr<Sampler> createXuyvSampler(const ParamSet& p) {
  return std::make_unique<XuyvSampler>(p.getString("xu", "jitter"), p.getString("yv", "jitter"));
}

}  // namespace anisamp
