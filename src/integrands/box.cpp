// box: a rectangle indicator. 2D: centre (cx, cy), half-sizes (w, h), rotated by `angle` degrees,
// clipped to the unit square (no wrap-around); 1D (d=1): the interval [a, b). Closed-form
// coefficients (polygon.h). Keys: cx, cy (0.5), w, h (0.25), angle (0); 1D: a (0.25), b (0.75); d (2).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "integrands/analytic.h"
#include "integrands/autocovariance.h"
#include "integrands/polygon.h"

namespace anisamp {

namespace {
class Box final : public Integrand {
 public:
  // 1D
  Box(double a, double b) : d_(1), a_(a), b_(b) {}
  // 2D
  Box(double cx, double cy, double w, double h, double angleDeg)
      : d_(2), cx_(cx), cy_(cy), w_(w), h_(h), angle_(angleDeg) {
    const double t = angleDeg * M_PI / 180.0;
    ux_ = std::cos(t);
    uy_ = std::sin(t);
    // Inside: |(p - c) . u| < w and |(p - c) . u_perp| < h, as four half-planes.
    poly_ = ConvexPolygon::unitSquare()
                .clip(ux_, uy_, w + ux_ * cx + uy_ * cy)
                .clip(-ux_, -uy_, w - ux_ * cx - uy_ * cy)
                .clip(-uy_, ux_, h - uy_ * cx + ux_ * cy)
                .clip(uy_, -ux_, h + uy_ * cx - ux_ * cy);
    // Axis-aligned (angle a multiple of 90 degrees): the clipped box is a product of intervals.
    if (std::abs(uy_) < 1e-15 || std::abs(ux_) < 1e-15) {
      const bool swap = std::abs(ux_) < 1e-15;
      const double hw = swap ? h : w, hh = swap ? w : h;
      lengthX_ = std::max(0.0, std::min(1.0, cx + hw) - std::max(0.0, cx - hw));
      lengthY_ = std::max(0.0, std::min(1.0, cy + hh) - std::max(0.0, cy - hh));
      product_ = true;
    }
  }
  std::string describe() const override {
    std::ostringstream os;
    if (d_ == 1) os << "box:d=1,a=" << a_ << ",b=" << b_;
    else os << "box:cx=" << cx_ << ",cy=" << cy_ << ",w=" << w_ << ",h=" << h_ << ",angle=" << angle_;
    return os.str();
  }
  int dims() const override { return d_; }
  double eval(const double* x) const override {
    if (d_ == 1) return (x[0] >= a_ && x[0] < b_) ? 1.0 : 0.0;
    const double dx = x[0] - cx_, dy = x[1] - cy_;
    return (std::abs(dx * ux_ + dy * uy_) < w_ && std::abs(-dx * uy_ + dy * ux_) < h_) ? 1.0 : 0.0;
  }
  double integral() const override { return d_ == 1 ? b_ - a_ : poly_.area(); }
  double integralOfSquare() const override { return integral(); }
  bool closedForm() const override { return true; }
  bool indicator() const override { return true; }
  Complex coefficient(const int* nu) const override {
    if (d_ == 1) {
      double ph = nu[0] * a_;
      ph -= std::floor(ph);
      return (b_ - a_) * std::polar(1.0, -2.0 * M_PI * ph) * unitIntervalTransform(nu[0] * (b_ - a_));
    }
    return poly_.fourier(nu[0], nu[1]);
  }
  bool hasAutocovariance() const override { return true; }
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const double mean2 = integral() * integral();
    if (d_ == 1) {
      for (std::size_t i = 0; i < count; ++i) out[i] = periodicIntervalOverlap(b_ - a_, deltas[i]) - mean2;
    } else if (product_) {
      for (std::size_t i = 0; i < count; ++i)
        out[i] = periodicIntervalOverlap(lengthX_, deltas[2 * i]) *
                     periodicIntervalOverlap(lengthY_, deltas[2 * i + 1]) - mean2;
    } else {
      for (std::size_t i = 0; i < count; ++i)
        out[i] = poly_.periodicAutocorrelation(deltas[2 * i], deltas[2 * i + 1]) - mean2;
    }
  }

 private:
  int d_;
  double a_ = 0, b_ = 0, cx_ = 0, cy_ = 0, w_ = 0, h_ = 0, angle_ = 0, ux_ = 1, uy_ = 0;
  ConvexPolygon poly_;
  bool product_ = false;              // axis-aligned: the indicator of an interval product
  double lengthX_ = 0, lengthY_ = 0;  // its side lengths inside the square
};
}  // namespace

std::unique_ptr<Integrand> createBox(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 1, 2));
  if (d == 1) {
    const double a = p.getDouble("a", 0.25, 0.0, 1.0), b = p.getDouble("b", 0.75, 0.0, 1.0);
    if (b < a) throw InputError(p.context() + ": key 'b' must not be below 'a'");
    return std::make_unique<Box>(a, b);
  }
  return std::make_unique<Box>(p.getDouble("cx", 0.5, -1, 2), p.getDouble("cy", 0.5, -1, 2),
                               p.getDouble("w", 0.25, 0, 2), p.getDouble("h", 0.25, 0, 2),
                               p.getDouble("angle", 0.0, -360, 360));
}

}  // namespace anisamp
