// lightfield: the defocus integrand of a textured plane (docs/theory.md, sections 5 and 6).
// 2D (XU): f(x, u) = g((x + s u) mod 1) with a 1D texture g; 4D (XYUV):
// f(x, y, u, v) = g((x + s u) mod 1, (y + t v) mod 1) with a 2D texture g. On the torus
//   f^(nu_x, nu_u) = g^(nu_x) E(nu_u - s nu_x),          E(w) = exp(-pi i w) sinc(pi w)
// (4D: g^(nu_x, nu_y) E(nu_u - s nu_x) E(nu_v - t nu_y)); derivation: integrate over x with
// x' = x + s u, which leaves g^(nu_x) exp(2 pi i nu_x s u), then over u. E is evaluated by its
// series at w -> 0 and is exactly 0 at non-zero integer w, so s = 0 (in focus) puts all energy
// on the nu_u = 0 axis. int f = int g and int f^2 = int g^2 because the shear preserves measure.
// Keys: tex (step), tex.KEY (texture keys), s (0.5), t (= s), d (2 or 4).
#include <cmath>
#include <vector>
#include <sstream>

#include "core/error.h"
#include "core/torus.h"
#include "integrands/analytic.h"

namespace anisamp {

namespace {
class Lightfield final : public Integrand {
 public:
  Lightfield(std::shared_ptr<const Integrand> tex, double s, double t)
      : tex_(std::move(tex)), s_(s), t_(t), d_(2 * tex_->dims()) {}
  std::string describe() const override {
    std::ostringstream os;
    os << "lightfield:d=" << d_ << ",s=" << s_;
    if (d_ == 4) os << ",t=" << t_;
    os << ",tex=[" << tex_->describe() << "]";
    return os.str();
  }
  int dims() const override { return d_; }
  double eval(const double* x) const override {
    if (d_ == 2) {
      const double a[4] = {wrap01(x[0] + s_ * x[1]), 0, 0, 0};  // 4 wide: any texture's read
      return tex_->eval(a);
    }
    const double a[4] = {wrap01(x[0] + s_ * x[2]), wrap01(x[1] + t_ * x[3]), 0, 0};
    return tex_->eval(a);
  }
  double integral() const override { return tex_->integral(); }
  double integralOfSquare() const override { return tex_->integralOfSquare(); }
  double spectralEnergy() const override { return tex_->spectralEnergy(); }
  bool closedForm() const override { return tex_->closedForm(); }
  Complex coefficient(const int* nu) const override {
    if (d_ == 2) {
      const Complex e = unitIntervalTransform(nu[1] - s_ * nu[0]);
      return e == 0.0 ? Complex(0.0) : tex_->coefficient(nu) * e;
    }
    const Complex e = unitIntervalTransform(nu[2] - s_ * nu[0]) *
                      unitIntervalTransform(nu[3] - t_ * nu[1]);
    return e == 0.0 ? Complex(0.0) : tex_->coefficient(nu) * e;
  }
  // P_f = |g^(nu_x)|^2 |E(nu_u - s nu_x)|^2 (and the same in y, v): zero unless the texture has
  // energy on the image axes; nu_u may be non-zero only with nu_x (E(nu_u) = 0 at non-zero
  // integers); s = 0 forces nu_u = 0, a non-zero integer s forces nu_u != 0 with nu_x.
  bool energyOnSupport(unsigned axes) const override {
    const int half = d_ / 2;
    unsigned texMask = 0;
    for (int j = 0; j < half; ++j) {
      const bool image = axes >> j & 1u, lens = axes >> (j + half) & 1u;
      const double slope = j == 0 ? s_ : t_;
      if (lens && !image) return false;
      if (image && slope == 0 && lens) return false;
      if (image && slope != 0 && slope == std::round(slope) && !lens) return false;
      if (image) texMask |= 1u << j;
    }
    return texMask != 0 && tex_->energyOnSupport(texMask);
  }
  bool hasAutocovariance() const override { return tex_->hasAutocovariance(); }
  // g(((a - s' b) mod 1) + s b) = g(a + (s - s') b) because g is periodic: a lightfield again.
  std::unique_ptr<Integrand> pulledBackThroughShear(double s, double t) const override {
    return std::make_unique<Lightfield>(tex_, s_ - s, t_ - t);
  }
  // The lens coordinate wraps on the torus, and with it the texture argument jumps by s: for
  // r = delta_u mod 1, a fraction 1 - r of the lens sees x + s u shifted by s r and a fraction r
  // by s (r - 1), so
  //   c_f(delta) = (1 - r) c_g(delta_x + s r) + r c_g(delta_x + s (r - 1)),
  // and in 4D the product of those weights over (u, v) with the four combinations. (The Fourier
  // side says the same: |E(nu_u - s nu_x)|^2 is the transform of the triangle 1 - |r|.)
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const int half = d_ / 2;
    const int combos = half == 1 ? 2 : 4;
    // Per-thread scratch: the pair sum calls this for every batch of 512 pairs.
    thread_local std::vector<double> texDeltas, weights, values;
    texDeltas.resize(count * combos * half);
    weights.resize(count * combos);
    values.resize(count * combos);
    for (std::size_t i = 0; i < count; ++i) {
      const double* dl = deltas + i * d_;
      double r[2] = {0, 0}, w[2][2];
      for (int j = 0; j < half; ++j) {
        r[j] = dl[half + j] - std::floor(dl[half + j]);
        if (r[j] >= 1.0) r[j] = 0.0;
        w[j][0] = 1.0 - r[j];
        w[j][1] = r[j];
      }
      for (int c = 0; c < combos; ++c) {
        const int wu = c & 1, wv = c >> 1;
        double* td = &texDeltas[(i * combos + c) * half];
        td[0] = dl[0] + s_ * (r[0] - wu);
        double weight = w[0][wu];
        if (half == 2) {
          td[1] = dl[1] + t_ * (r[1] - wv);
          weight *= w[1][wv];
        }
        weights[i * combos + c] = weight;
      }
    }
    tex_->autocovariance(count * combos, texDeltas.data(), values.data());
    for (std::size_t i = 0; i < count; ++i) {
      double sum = 0;
      for (int c = 0; c < combos; ++c) sum += weights[i * combos + c] * values[i * combos + c];
      out[i] = sum;
    }
  }

 private:
  std::shared_ptr<const Integrand> tex_;  // immutable, shared with pulled-back copies
  double s_, t_;
  int d_;
};
}  // namespace

std::unique_ptr<Integrand> createLightfield(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 2, 4));
  if (d != 2 && d != 4) throw InputError(p.context() + ": key 'd' must be 2 (XU) or 4 (XYUV)");
  const double s = p.getDouble("s", 0.5, -1e6, 1e6);
  const double t = d == 4 ? p.getDouble("t", s, -1e6, 1e6) : s;
  ParamSet texParams = p.extractPrefixed("tex", "texture");
  if (texParams.has("d")) throw InputError(p.context() + ": the texture's dimension follows from 'd'");
  texParams.set("d", std::to_string(d / 2));
  auto tex = makeIntegrand(p.getString("tex", "step"), texParams);
  return std::make_unique<Lightfield>(std::move(tex), s, t);
}

}  // namespace anisamp
