// disk: a disk indicator on the torus (it wraps across the edges), centre (cx, cy), radius
// r < 1/2. Closed form f^(nu) = r J1(2 pi r |nu|) / |nu| exp(-2 pi i nu . c), via
// Boost.Math's cyl_bessel_j; the radial factor 2 J1(z) / z is evaluated by its series for z < 1e-3, so
// it is smooth at nu -> 0 (f^(0) = pi r^2). 1D (d=1): the interval of half-width r around cx,
// wrapped: f^ = 2 r sinc(2 pi r nu) exp(-2 pi i nu cx). Keys: cx, cy (0.5), r (0.3), d (2).
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/torus.h"
#include "integrands/analytic.h"
#include "integrands/autocovariance.h"

namespace anisamp {

// 2 J1(z) / z, exact limit 1 at z = 0.
double besselJ1Ratio(double z) {
  if (std::abs(z) < 1e-3) {
    const double z2 = z * z;  // 1 - z^2/8 + z^4/192 - ...: truncation error < 1e-16
    return 1.0 - z2 / 8.0 + z2 * z2 / 192.0;
  }
  // Boost's J1 (minimax rational approximations, full double accuracy) is ~8x faster than
  // libstdc++'s std::cyl_bessel_j, and the variance engine evaluates millions of coefficients.
  // Double precision throughout: Boost's default policy promotes to long double, 4x slower.
  static const auto inDouble = boost::math::policies::make_policy(boost::math::policies::promote_double<false>());
  return 2.0 * boost::math::cyl_bessel_j(1, z, inDouble) / z;
}

namespace {
class Disk final : public Integrand {
 public:
  Disk(int d, double cx, double cy, double r) : d_(d), cx_(cx), cy_(cy), r_(r) {}
  std::string describe() const override {
    std::ostringstream os;
    os << "disk:d=" << d_ << ",cx=" << cx_;
    if (d_ == 2) os << ",cy=" << cy_;
    os << ",r=" << r_;
    return os.str();
  }
  int dims() const override { return d_; }
  double eval(const double* x) const override {
    const double dx = torusDelta(x[0], cx_);
    if (d_ == 1) return std::abs(dx) < r_ ? 1.0 : 0.0;
    const double dy = torusDelta(x[1], cy_);
    return dx * dx + dy * dy < r_ * r_ ? 1.0 : 0.0;
  }
  double integral() const override { return d_ == 1 ? 2 * r_ : M_PI * r_ * r_; }
  double integralOfSquare() const override { return integral(); }
  bool closedForm() const override { return true; }
  bool indicator() const override { return true; }
  Complex coefficient(const int* nu) const override {
    double ph = nu[0] * cx_ + (d_ == 2 ? nu[1] * cy_ : 0.0);
    ph -= std::floor(ph);
    const Complex phase = std::polar(1.0, -2.0 * M_PI * ph);
    if (d_ == 1) return 2.0 * r_ * sincPi(2.0 * r_ * nu[0]) * phase;
    const double k = std::hypot(double(nu[0]), double(nu[1]));
    return M_PI * r_ * r_ * besselJ1Ratio(2.0 * M_PI * r_ * k) * phase;
  }
  bool hasAutocovariance() const override { return true; }
  // Periodized lens areas: with delta reduced to [-1/2, 1/2)^2 and 2r < 1, only the images
  // m in {-1, 0, 1}^2 come within 2r of the origin.
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const double mean2 = integral() * integral();
    for (std::size_t i = 0; i < count; ++i) {
      if (d_ == 1) {
        out[i] = periodicIntervalOverlap(2.0 * r_, deltas[i]) - mean2;
        continue;
      }
      const double dx = torusDelta(deltas[2 * i], 0.0), dy = torusDelta(deltas[2 * i + 1], 0.0);
      double sum = 0;
      for (int mx = -1; mx <= 1; ++mx)
        for (int my = -1; my <= 1; ++my) {
          const double ex = dx + mx, ey = dy + my, d2 = ex * ex + ey * ey;
          if (d2 < 4.0 * r_ * r_) sum += diskLensArea(r_, std::sqrt(d2));
        }
      out[i] = sum - mean2;
    }
  }

 private:
  int d_;
  double cx_, cy_, r_;
};
}  // namespace

std::unique_ptr<Integrand> createDisk(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 1, 2));
  const double cx = p.getDouble("cx", 0.5, 0.0, 1.0);
  const double cy = d == 2 ? p.getDouble("cy", 0.5, 0.0, 1.0) : 0.0;
  const double r = p.getDouble("r", 0.3, 1e-9, 0.5);
  return std::make_unique<Disk>(d, cx, cy, r);
}

}  // namespace anisamp
