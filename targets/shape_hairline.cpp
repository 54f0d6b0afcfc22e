// hairline: low power on the two axes only, what N-rooks and multi-jitter have:
// T(t, 0) = T(0, t) = 1 - sinc^2(pi t / N), 1 elsewhere; W = `weight` on the axes within radius
// rho (units of sqrt(N)), 0 elsewhere: a baseline. Keys: rho (1), weight (1).
#include "targets/shapes.h"

namespace anisamp {

namespace {
class Hairline final : public Shape {
 public:
  Hairline(double rho, double weight) : rho_(rho), weight_(weight) {}
  std::string kind() const override { return "hairline"; }
  ShapeValue at(double a, double b, double unit) const override {
    if (a != 0 && b != 0) return {1.0, 0.0};
    const double n = unit * unit, t = a != 0 ? a : b;
    const double s = sincPiShape(t / n);
    return {1.0 - s * s, std::abs(t) / unit <= rho_ ? weight_ : 0.0};
  }
  std::vector<Zone> zones() const override { return {{"axes", false}}; }
  int zoneOf(double a, double b, double unit) const override {
    return (a == 0 || b == 0) && std::hypot(a, b) / unit <= rho_ ? 0 : -1;
  }
  double extent() const override { return rho_; }

 private:
  double rho_, weight_;
};
}  // namespace

std::unique_ptr<Shape> makeHairlineShape(JsonKeys& k, const ShapeContext&) {
  auto s = std::make_unique<Hairline>(k.number("rho", 1, 0, 10), k.number("weight", 1, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
