// jitter: the expected spectrum of m x m jittered sampling with m = sqrt(N),
// T = 1 - sinc^2(pi a / m) sinc^2(pi b / m), a baseline (it has no zero region). W = `weight`
// inside radius rho (units of sqrt(N)). Keys: rho (1), weight (1).
#include "targets/shapes.h"

namespace anisamp {

namespace {
class JitterShape final : public Shape {
 public:
  JitterShape(double rho, double weight) : rho_(rho), weight_(weight) {}
  std::string kind() const override { return "jitter"; }
  ShapeValue at(double a, double b, double unit) const override {
    const double sa = sincPiShape(a / unit), sb = sincPiShape(b / unit);
    return {1.0 - sa * sa * sb * sb, std::hypot(a, b) / unit <= rho_ ? weight_ : 0.0};
  }
  double extent() const override { return rho_; }

 private:
  double rho_, weight_;
};
}  // namespace

std::unique_ptr<Shape> makeJitterShape(JsonKeys& k, const ShapeContext&) {
  auto s = std::make_unique<JitterShape>(k.number("rho", 1, 0, 10), k.number("weight", 1, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
