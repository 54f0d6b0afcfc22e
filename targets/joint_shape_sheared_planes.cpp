// sheared_planes (4 axes x, y, u, v): zero power on the 4D frequencies of defocused textures
// with slopes in [smin, smax]: nu with |nu_u - s nu_x| <= width_freq and
// |nu_v - s nu_y| <= width_freq for some s in the range, 0 < |nu| <= rho N^e. The width
// (default 1 integer frequency) covers the main lobe of the lens box's sinc, which spreads a
// slope's energy around its plane (the lightfield integrand's E(nu_u - s nu_x), theory notes
// section 5). Slopes are given as for the 2D wedge: smin/smax or dmin/dmax/focus/scale.
// T = 0 inside, 1 outside; W = `inside` / `outside`. Keys: rho (0.6), radius_exponent e (0.25:
// rho in units of N^(1/4), the 4D spacing; 1/3 grows the radius as fast as the planes' modes can
// stay below the set's 4 N degrees of freedom, about 1.6 w R^3 of them: docs/joint-study.md),
// radius_max (16), width_freq (1), inside (1), outside (0).
#include <algorithm>
#include <cmath>

#include "targets/joint_shape.h"
#include "targets/shapes.h"

namespace anisamp {

namespace {
class ShearedPlanes final : public JointShape {
 public:
  ShearedPlanes(SlopeRange s, double rho, double exponent, int radiusMax, double width, double inside, double outside)
      : slopes_(s), rho_(rho), exponent_(exponent), radiusMax_(radiusMax), width_(width), inside_(inside),
        outside_(outside) {}
  // rho N^e from unit = N^(1/4).
  double radius(double unit) const { return rho_ * std::pow(unit, 4.0 * exponent_); }
  std::string kind() const override { return "sheared_planes"; }
  bool inside(const int* nu, double unit) const {
    const double r2 = double(nu[0]) * nu[0] + double(nu[1]) * nu[1] + double(nu[2]) * nu[2] + double(nu[3]) * nu[3];
    if (r2 == 0 || std::sqrt(r2) > radius(unit)) return false;
    // The slopes s with |q - s p| <= width, for the pairs (p, q) = (nu_x, nu_u) and (nu_y, nu_v),
    // intersected with [smin, smax].
    double lo = slopes_.min, hi = slopes_.max;
    for (int pair = 0; pair < 2; ++pair) {
      const double p = nu[pair], q = nu[pair + 2];
      if (p == 0) {
        if (std::abs(q) > width_) return false;
        continue;
      }
      const double a = (q - width_) / p, b = (q + width_) / p;
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    }
    return lo <= hi;
  }
  ShapeValue at(const int* nu, double unit) const override {
    return inside(nu, unit) ? ShapeValue{0.0, inside_} : ShapeValue{1.0, outside_};
  }
  std::vector<Zone> zones() const override {
    return {{"sheared planes s=[" + num(slopes_.min) + "," + num(slopes_.max) + "]", true}};
  }
  int zoneOf(const int* nu, double unit) const override { return inside(nu, unit) ? 0 : -1; }
  double extent(double unit) const override { return radius(unit); }
  int maximumGridRadius() const override { return radiusMax_; }

 private:
  SlopeRange slopes_;
  double rho_, exponent_;
  int radiusMax_;
  double width_, inside_, outside_;
};
}  // namespace

std::unique_ptr<JointShape> makeShearedPlanesShape(JsonKeys& k, const ShapeContext& c) {
  if (c.axes != 4) throw InputError(k.where() + ": sheared_planes needs four axes (x, y, u, v), not " + std::to_string(c.axes));
  const SlopeRange s = readSlopeRange(k);
  auto shape = std::make_unique<ShearedPlanes>(s, k.number("rho", 0.6, 0, 10), k.number("radius_exponent", 0.25, 0.0, 1.0),
                                               int(k.number("radius_max", kJointDefaultMaxRadius, 1, 64)),
                                               k.number("width_freq", 1.0, 0, 1e6),
                                               k.number("inside", 1, 0, 1e12), k.number("outside", 0, 0, 1e12));
  k.done();
  return shape;
}

}  // namespace anisamp
