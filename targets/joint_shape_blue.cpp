// blue (any number of axes): zero power inside the ball |nu| < rho N^(1/k), 1 outside: the
// joint form of step blue noise (a stealthy set in k dimensions). W = `inside` in the ball,
// `outside` beyond. Keys: rho (0.5), radius_max (16), inside (1), outside (0).
#include <cmath>

#include "targets/joint_shape.h"
#include "targets/shapes.h"

namespace anisamp {

namespace {
class JointBlue final : public JointShape {
 public:
  JointBlue(int axes, double rho, int radiusMax, double inside, double outside)
      : axes_(axes), rho_(rho), radiusMax_(radiusMax), inside_(inside), outside_(outside) {}
  std::string kind() const override { return "blue"; }
  bool inside(const int* nu, double unit) const {
    double r2 = 0;
    for (int j = 0; j < axes_; ++j) r2 += double(nu[j]) * nu[j];
    return r2 > 0 && std::sqrt(r2) < rho_ * unit;
  }
  ShapeValue at(const int* nu, double unit) const override {
    return inside(nu, unit) ? ShapeValue{0.0, inside_} : ShapeValue{1.0, outside_};
  }
  std::vector<Zone> zones() const override { return {{"zero ball rho=" + num(rho_), true}}; }
  int zoneOf(const int* nu, double unit) const override { return inside(nu, unit) ? 0 : -1; }
  double extent(double unit) const override { return rho_ * unit; }
  int maximumGridRadius() const override { return radiusMax_; }

 private:
  int axes_;
  double rho_;
  int radiusMax_;
  double inside_, outside_;
};
}  // namespace

std::unique_ptr<JointShape> makeJointBlueShape(JsonKeys& k, const ShapeContext& c) {
  auto s = std::make_unique<JointBlue>(c.axes, k.number("rho", 0.5, 0, 10),
                                       int(k.number("radius_max", kJointDefaultMaxRadius, 1, 64)),
                                       k.number("inside", 1, 0, 1e12), k.number("outside", 0, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
