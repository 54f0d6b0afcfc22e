// step: a half-plane indicator. 2D: f(x, y) = [x cos(theta) + y sin(theta) < c] on the unit
// square (theta in degrees; theta = 0 is the axis-aligned edge x = c). 1D (d=1, as a texture):
// f(x) = [x < c]. Coefficients in closed form (polygon.h; 1D: c E(nu c)).
// Keys: theta (0), c (0.5), d (2).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "integrands/analytic.h"
#include "integrands/autocovariance.h"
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
    // An edge along a grid axis makes the clipped square a strip [0,L) x [0,1) (or its mirror):
    // its energy lies on one frequency axis and its autocorrelation is the interval's.
    if (d == 1) {
      axis_ = 0;
      length_ = std::clamp(c, 0.0, 1.0);
    } else if (std::abs(b_) < 1e-15 || std::abs(a_) < 1e-15) {
      axis_ = std::abs(b_) < 1e-15 ? 0 : 1;
      length_ = poly_.area();
    }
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
  bool energyOnSupport(unsigned axes) const override {
    return axis_ < 0 || axes == (1u << axis_);
  }
  bool hasAutocovariance() const override { return true; }
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const double mean2 = integral() * integral();
    if (axis_ >= 0) {
      for (std::size_t i = 0; i < count; ++i)
        out[i] = periodicIntervalOverlap(length_, deltas[i * d_ + axis_]) - mean2;
      return;
    }
    for (std::size_t i = 0; i < count; ++i) out[i] = periodicOverlap(deltas[2 * i], deltas[2 * i + 1]) - mean2;
  }

 private:
  int d_;
  double theta_, c_, a_ = 1, b_ = 0;
  ConvexPolygon poly_;
  // sum over m in {-1,0}^2 of area(P and P + t), t = delta + m, P = square and half-plane H:
  // P and P + t = (square and square + t) and (H and H + t), a rectangle cut by the one of the
  // two parallel half-planes that lies inside the other.
  double periodicOverlap(double dx, double dy) const {
    dx -= std::floor(dx);
    dy -= std::floor(dy);
    double sum = 0;
    for (int mx = -1; mx <= 0; ++mx)
      for (int my = -1; my <= 0; ++my) {
        const double tx = dx + mx, ty = dy + my;
        const double x0 = std::max(0.0, tx), x1 = std::min(1.0, 1.0 + tx);
        const double y0 = std::max(0.0, ty), y1 = std::min(1.0, 1.0 + ty);
        if (x1 <= x0 || y1 <= y0) continue;
        sum += rectangleBelowLine(x0, x1, y0, y1, std::min(c_, c_ + a_ * tx + b_ * ty));
      }
    return sum;
  }
  // Area of [x0,x1] x [y0,y1] where a x + b y < c: a Sutherland-Hodgman cut of four corners.
  double rectangleBelowLine(double x0, double x1, double y0, double y1, double c) const {
    const double px[4] = {x0, x1, x1, x0}, py[4] = {y0, y0, y1, y1};
    double qx[8], qy[8];
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) & 3;
      const double fp = a_ * px[i] + b_ * py[i] - c, fq = a_ * px[j] + b_ * py[j] - c;
      if (fp < 0) {
        qx[n] = px[i];
        qy[n++] = py[i];
      }
      if ((fp < 0) != (fq < 0)) {
        const double t = fp / (fp - fq);
        qx[n] = px[i] + t * (px[j] - px[i]);
        qy[n++] = py[i] + t * (py[j] - py[i]);
      }
    }
    double area = 0;
    for (int i = 0; i < n; ++i) {
      const int j = i + 1 == n ? 0 : i + 1;
      area += qx[i] * qy[j] - qx[j] * qy[i];
    }
    return 0.5 * area;
  }
  int axis_ = -1;       // the one frequency axis holding the energy, or -1 (oblique edge)
  double length_ = 0;   // the strip's width along that axis
};
}  // namespace

std::unique_ptr<Integrand> createStep(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 1, 2));
  const double c = p.getDouble("c", 0.5, d == 1 ? 0.0 : -2.0, d == 1 ? 1.0 : 2.0);
  return std::make_unique<Step>(d, p.getDouble("theta", 0.0, -360.0, 360.0), c);
}

}  // namespace anisamp
