// cross: zero power on the hyperbolic cross (|a| + 1)(|b| + 1) <= kappa N inside radius rho
// (units of sqrt(N)), 1 elsewhere: the low-power region of a (0,m,2)-net's projection, whose
// elementary intervals of every aspect ratio hold one point each, so frequencies far along one
// axis are low where the other is small. A defocused pixel's box edges put their energy there
// (jumps at the pixel and lens borders spread along the axes), and an optimizer that is told
// nothing about it fills it with white noise (measured on XU: 1.0 against dofnet's 0.07-0.4 at
// |nu_u| <= 3, docs/optimizer.md). W = `inside` in the zero region, `outside` beyond.
// Keys: kappa (0.0625), rho (1), inside (1), outside (0).
#include <cmath>

#include "targets/shapes.h"

namespace anisamp {

namespace {
class Cross final : public Shape {
 public:
  Cross(double kappa, double rho, double inside, double outside)
      : kappa_(kappa), rho_(rho), inside_(inside), outside_(outside) {}
  std::string kind() const override { return "cross"; }
  bool inZero(double a, double b, double unit) const {
    if (a == 0 && b == 0) return false;
    return (std::abs(a) + 1) * (std::abs(b) + 1) <= kappa_ * unit * unit && std::hypot(a, b) / unit <= rho_;
  }
  ShapeValue at(double a, double b, double unit) const override {
    return inZero(a, b, unit) ? ShapeValue{0.0, inside_} : ShapeValue{1.0, outside_};
  }
  std::vector<Zone> zones() const override { return {{"hyperbolic cross kappa=" + num(kappa_), true}}; }
  int zoneOf(double a, double b, double unit) const override { return inZero(a, b, unit) ? 0 : -1; }
  double extent() const override { return rho_; }

 private:
  double kappa_, rho_, inside_, outside_;
};
}  // namespace

std::unique_ptr<Shape> makeCrossShape(JsonKeys& k, const ShapeContext&) {
  auto s = std::make_unique<Cross>(k.number("kappa", 0.0625, 0, 1), k.number("rho", 1, 0, 10),
                                   k.number("inside", 1, 0, 1e12), k.number("outside", 0, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
