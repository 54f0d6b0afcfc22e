// blue: zero power inside radius rho (units of sqrt(N)), 1 outside, with an optional peak of
// height `peak` and width `peak_width` just outside the zero region (Heck, Schlomer & Deussen
// 2013: step blue noise has none). W = `inside` in the zero region, `outside` beyond.
// Keys: rho (0.7), peak (0), peak_width (0.1), inside (1), outside (0).
#include <cmath>

#include "targets/shapes.h"

namespace anisamp {

namespace {
class Blue final : public Shape {
 public:
  Blue(double rho, double peak, double peakWidth, double inside, double outside)
      : rho_(rho), peak_(peak), peakWidth_(peakWidth), inside_(inside), outside_(outside) {}
  std::string kind() const override { return "blue"; }
  ShapeValue at(double a, double b, double unit) const override {
    const double r = std::hypot(a, b) / unit;
    if (r < rho_) return {0.0, inside_};
    const double t = (r - rho_) / peakWidth_;
    return {1.0 + peak_ * std::exp(-t * t), outside_};
  }
  std::vector<Zone> zones() const override { return {{"zero disk rho=" + num(rho_), true}}; }
  int zoneOf(double a, double b, double unit) const override {
    return std::hypot(a, b) / unit < rho_ ? 0 : -1;
  }
  double extent() const override { return rho_ + (peak_ > 0 ? 3 * peakWidth_ : 0.0); }

 private:
  double rho_, peak_, peakWidth_, inside_, outside_;
};
}  // namespace

std::unique_ptr<Shape> makeBlueShape(JsonKeys& k, const ShapeContext&) {
  auto s = std::make_unique<Blue>(k.number("rho", 0.7, 0, 10), k.number("peak", 0, 0, 100),
                                  k.number("peak_width", 0.1, 1e-3, 10), k.number("inside", 1, 0, 1e12),
                                  k.number("outside", 0, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
