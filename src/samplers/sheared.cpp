// sheared: a shear of a base set, per projection, with slope s on the (x, u) pair and t on the
// (y, v) pair of a 4D (x, y, u, v) set, or s on a 2D (x, u) set. Two maps (key wrap):
//   torus      x <- (x - s u) mod 1, y <- (y - t v) mod 1: a linear bijection of the torus; a
//              periodic lightfield integrand g(x + s u) then varies only along the base set's
//              first axis. A box-filtered pixel is not periodic in x + s u: the wrap puts the
//              pixel's box edge on a sheared line of the base set.
//   footprint  the footprint warp (footprint_warp.h): the base square onto the pixel's sheared
//              footprint without wrapping; the pixel and lens box edges stay on the base
//              square's boundary, and a one-depth pixel depends on the base's x (and y) alone.
// Both preserve measure, so estimators stay unbiased.
// Keys: shear (slopes "s" or "s,t"; required), wrap (torus or footprint, default torus),
// base (4D or 2D base sampler, default nrooks),
// randomize (cp (default) or none: a Cranley-Patterson shift of the base set BEFORE the shear,
// as docs/theory.md sections 5 and 6 requires), and base.KEY=VALUE forwarded to the base
// sampler (e.g. base.randomize=owen with base=sobol).
#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "samplers/footprint_warp.h"
#include "samplers/randomization.h"
#include "samplers/samplers.h"
#include "samplers/shear.h"

namespace anisamp {

ShearWrap parseShearWrap(const std::string& name, const std::string& context) {
  if (name == "torus") return ShearWrap::Torus;
  if (name == "footprint") return ShearWrap::Footprint;
  throw InputError(context + ": key 'wrap' is torus or footprint, got '" + name + "'");
}

const char* toString(ShearWrap wrap) { return wrap == ShearWrap::Footprint ? "footprint" : "torus"; }

void applyShear(double* pts, std::size_t n, int d, double s, double t, ShearWrap wrap) {
  if (wrap == ShearWrap::Footprint) {
    applyFootprintWarp(pts, n, d, s, t);
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    double* p = pts + k * d;
    if (d == 2) {
      p[0] = wrap01(p[0] - s * p[1]);
    } else {
      p[0] = wrap01(p[0] - s * p[2]);
      p[1] = wrap01(p[1] - t * p[3]);
    }
  }
}

namespace {
class ShearedSampler final : public Sampler {
 public:
  ShearedSampler(std::unique_ptr<Sampler> base, double s, double t, ShearWrap wrap, Randomization r)
      : base_(std::move(base)), s_(s), t_(t), wrap_(wrap), randomization_(r) {}
  std::string name() const override { return "sheared"; }
  DimensionRange dimensions() const override { return {2, 4}; }
  int defaultDimension() const override { return 4; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (d == 3) throw InputError("sampler sheared: dimension 3 has no (x,u)/(y,v) pairs; use 2 or 4");
    base_->validate(n, d);
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    base_->generate(n, d, deriveSeed(seed, 1), out);
    if (randomization_ == Randomization::CranleyPatterson) cranleyPattersonShift(out, n, d, seed);
    applyShear(out, n, d, s_, t_, wrap_);
  }

 private:
  std::unique_ptr<Sampler> base_;
  double s_, t_;
  ShearWrap wrap_;
  Randomization randomization_;
};
}  // namespace

std::unique_ptr<Sampler> createShearedSampler(const ParamSet& p) {
  if (!p.has("shear"))
    throw InputError(p.context() + ": key 'shear' (slopes s or s,t) is required");
  std::vector<double> slopes = p.getDoubles("shear", {});
  if (slopes.size() > 2)
    throw InputError(p.context() + ": key 'shear' takes one or two slopes, got " +
                     std::to_string(slopes.size()));
  const double s = slopes[0], t = slopes.size() == 2 ? slopes[1] : slopes[0];
  const std::string baseName = p.getString("base", "nrooks");
  if (baseName == "sheared") throw InputError(p.context() + ": key 'base' cannot be sheared");
  auto base = makeSampler(baseName, p.extractPrefixed("base", "sampler " + baseName));
  const ShearWrap wrap = parseShearWrap(p.getString("wrap", "torus"), p.context());
  Randomization r = readRandomization(p, "cp", {"cp", "none"});
  return std::make_unique<ShearedSampler>(std::move(base), s, t, wrap, r);
}

}  // namespace anisamp
