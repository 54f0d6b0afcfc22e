// band: a low-power band through the origin along direction `angle` (degrees from the first
// axis: 0 is the first axis, 90 the second), half-width `width` and extent `rho` (units of
// sqrt(N); `width_freq` adds a half-width in integer frequencies so that a thin band still
// covers its lattice line). T = 0 inside, 1 outside; W = `inside` / `outside`.
// Keys: angle (0), width (0.05), width_freq (0.5), rho (1), inside (1), outside (0).
#include "targets/shapes.h"

namespace anisamp {

namespace {
class Band final : public Shape {
 public:
  Band(double angle, double width, double widthFreq, double rho, double inside, double outside)
      : angle_(angle), width_(width), widthFreq_(widthFreq), rho_(rho), inside_(inside), outside_(outside) {
    const double t = angle * M_PI / 180.0;
    ca_ = std::cos(t);
    sa_ = std::sin(t);
  }
  std::string kind() const override { return "band"; }
  bool inside(double a, double b, double unit) const {
    const double along = a * ca_ + b * sa_, across = -a * sa_ + b * ca_;
    return std::abs(across) <= width_ * unit + widthFreq_ && std::abs(along) <= rho_ * unit;
  }
  ShapeValue at(double a, double b, double unit) const override {
    return inside(a, b, unit) ? ShapeValue{0.0, inside_} : ShapeValue{1.0, outside_};
  }
  std::vector<Zone> zones() const override {
    return {{"band angle=" + num(angle_) + " width=" + num(width_), true}};
  }
  int zoneOf(double a, double b, double unit) const override { return inside(a, b, unit) ? 0 : -1; }
  double extent() const override { return std::hypot(rho_, width_); }

 private:
  double angle_, width_, widthFreq_, rho_, inside_, outside_, ca_ = 1, sa_ = 0;
};
}  // namespace

std::unique_ptr<Shape> makeBandShape(JsonKeys& k, const ShapeContext&) {
  auto s = std::make_unique<Band>(k.number("angle", 0, -360, 360), k.number("width", 0.05, 0, 10),
                                  k.number("width_freq", 0.5, 0, 1e6), k.number("rho", 1, 0, 10),
                                  k.number("inside", 1, 0, 1e12), k.number("outside", 0, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
