// wedge: a double wedge through the origin between slopes s_min and s_max, up to radius rho
// (units of sqrt(N)), for the XU and YV projections: a defocused texture at slope s puts its
// energy on nu_b = s nu_a (lightfield integrand), so zero power there removes its variance. The
// slopes: readSlopeRange (shapes.h). The wedge is widened by `width_freq` integer
// frequencies (default 0.5) so that a single slope still covers its lattice line.
// T = 0 inside, 1 outside; W = `inside` / `outside`.
#include <algorithm>

#include "targets/shapes.h"

namespace anisamp {

double slopeFromDepth(double depth, double focus, double scale) { return scale * (focus / depth - 1.0); }

namespace {
class Wedge final : public Shape {
 public:
  Wedge(double smin, double smax, double rho, double widthFreq, double inside, double outside)
      : smin_(smin), smax_(smax), rho_(rho), widthFreq_(widthFreq), inside_(inside), outside_(outside) {}
  std::string kind() const override { return "wedge"; }
  bool inside(double a, double b, double unit) const {
    if (a == 0 && b == 0) return false;
    if (std::hypot(a, b) > rho_ * unit) return false;
    if (a < 0) {  // the double wedge is symmetric: nu ~ -nu
      a = -a;
      b = -b;
    }
    return b >= smin_ * a - widthFreq_ && b <= smax_ * a + widthFreq_;
  }
  ShapeValue at(double a, double b, double unit) const override {
    return inside(a, b, unit) ? ShapeValue{0.0, inside_} : ShapeValue{1.0, outside_};
  }
  std::vector<Zone> zones() const override {
    return {{"wedge s=[" + num(smin_) + "," + num(smax_) + "]", true, true, smin_, smax_}};
  }
  int zoneOf(double a, double b, double unit) const override { return inside(a, b, unit) ? 0 : -1; }
  double extent() const override { return rho_; }

 private:
  double smin_, smax_, rho_, widthFreq_, inside_, outside_;
};
}  // namespace

SlopeRange readSlopeRange(JsonKeys& k) {
  SlopeRange r;
  const bool slopes = k.has("smin") || k.has("smax");
  const bool depths = k.has("dmin") || k.has("dmax");
  if (slopes == depths)
    throw InputError(k.where() + ": give the slopes (smin, smax) or the depths (dmin, dmax, focus, scale)");
  if (slopes) {
    r.min = k.number("smin", 0.0, -1e6, 1e6);
    r.max = k.number("smax", r.min, -1e6, 1e6);
  } else {
    const double dmin = k.number("dmin", 1.0, 1e-9, 1e12), dmax = k.number("dmax", dmin, 1e-9, 1e12);
    const double focus = k.number("focus", 1.0, 1e-9, 1e12), scale = k.number("scale", 1.0, -1e6, 1e6);
    if (dmax < dmin) throw InputError(k.where() + ".\"dmax\": must not be below dmin");
    const double a = slopeFromDepth(dmin, focus, scale), b = slopeFromDepth(dmax, focus, scale);
    r.min = std::min(a, b);
    r.max = std::max(a, b);
  }
  if (r.max < r.min) throw InputError(k.where() + ".\"smax\": must not be below smin");
  return r;
}

std::unique_ptr<Shape> makeWedgeShape(JsonKeys& k, const ShapeContext&) {
  const SlopeRange r = readSlopeRange(k);
  auto s = std::make_unique<Wedge>(r.min, r.max, k.number("rho", 1.0, 0, 10), k.number("width_freq", 0.5, 0, 1e6),
                                   k.number("inside", 1, 0, 1e12), k.number("outside", 0, 0, 1e12));
  k.done();
  return s;
}

}  // namespace anisamp
