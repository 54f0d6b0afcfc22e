// step: a half-plane indicator. 2D: f(x, y) = [x cos(theta) + y sin(theta) < c] on the unit
// square (theta in degrees; theta = 0 is the axis-aligned edge x = c). 1D (d=1, as a texture):
// f(x) = [x < c]. Coefficients in closed form (polygon.h; 1D: c E(nu c)).
// Keys: theta (0), c (0.5), d (2).
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "integrands/analytic.h"
#include "integrands/polygon.h"

namespace anisamp {

namespace {
class Step final : public Integrand {
 public:
  Step(int d, double thetaDeg, double c) : d_(d), theta_(thetaDeg), c_(c) {
    const double t = thetaDeg * M_PI / 180.0;
    a_ = std::cos(t);
    b_ = std::sin(t);
    if (d == 2) poly_ = ConvexPolygon::unitSquare().clip(a_, b_, c);
  }
  std::string describe() const override {
    std::ostringstream os;
    os << "step:d=" << d_ << ",theta=" << theta_ << ",c=" << c_;
    return os.str();
  }
  int dims() const override { return d_; }
  double eval(const double* x) const override {
    return d_ == 1 ? (x[0] < c_ ? 1.0 : 0.0) : (a_ * x[0] + b_ * x[1] < c_ ? 1.0 : 0.0);
  }
  double integral() const override { return d_ == 1 ? c_ : poly_.area(); }
  double integralOfSquare() const override { return integral(); }
  bool closedForm() const override { return true; }
  bool indicator() const override { return true; }
  Complex coefficient(const int* nu) const override {
    if (d_ == 1) return c_ * unitIntervalTransform(nu[0] * c_);
    return poly_.fourier(nu[0], nu[1]);
  }

 private:
  int d_;
  double theta_, c_, a_ = 1, b_ = 0;
  ConvexPolygon poly_;
};
}  // namespace

std::unique_ptr<Integrand> createStep(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 1, 2));
  const double c = p.getDouble("c", 0.5, d == 1 ? 0.0 : -2.0, d == 1 ? 1.0 : 2.0);
  return std::make_unique<Step>(d, p.getDouble("theta", 0.0, -360.0, 360.0), c);
}

}  // namespace anisamp
