// gauss: a periodized Gaussian (smooth on the torus), peak 1 at (cx, cy): sum over periodic
// images m of exp(-(x - c + m)^T S^-1 (x - c + m) / 2), S = R diag(sx^2, sy^2) R^T rotated by
// `angle` degrees. f^(nu) = 2 pi sx sy exp(-2 pi^2 nu^T S nu) exp(-2 pi i nu . c). 1D (d=1):
// sqrt(2 pi) sigma exp(-2 pi^2 sigma^2 nu^2). Keys: sigma (0.1; isotropic) or sx, sy, angle (0);
// cx, cy (0.5); d (2). sigma must be below 0.25 so that few images are needed.
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/torus.h"
#include "integrands/analytic.h"

namespace anisamp {

double parsevalSumOfSquares(const Integrand& f, int maxRadius) {
  const int d = f.dims();
  double total = 0;
  for (int r = 0; r <= maxRadius; ++r) {  // shells of the max-norm
    double shell = 0;
    if (d == 1) {
      int plus[2] = {r, 0}, minus[2] = {-r, 0};  // 2 entries: callers may read nu[1]
      shell = r == 0 ? std::norm(f.coefficient(plus))
                     : std::norm(f.coefficient(plus)) + std::norm(f.coefficient(minus));
    } else {
      for (int a = -r; a <= r; ++a)
        for (int b = -r; b <= r; ++b) {
          if (std::max(std::abs(a), std::abs(b)) != r) continue;
          int nu[2] = {a, b};
          shell += std::norm(f.coefficient(nu));
        }
    }
    total += shell;
    if (r > 0 && shell < 1e-18 * total) break;
  }
  return total;
}

namespace {
class Gauss final : public Integrand {
 public:
  Gauss(int d, double cx, double cy, double sx, double sy, double angleDeg)
      : d_(d), cx_(cx), cy_(cy), sx_(sx), sy_(sy), angle_(angleDeg) {
    const double t = angleDeg * M_PI / 180.0, c = std::cos(t), s = std::sin(t);
    // S = R diag(sx^2, sy^2) R^T and its inverse.
    s00_ = c * c * sx * sx + s * s * sy * sy;
    s11_ = s * s * sx * sx + c * c * sy * sy;
    s01_ = c * s * (sx * sx - sy * sy);
    const double det = s00_ * s11_ - s01_ * s01_;
    i00_ = s11_ / det;
    i11_ = s00_ / det;
    i01_ = -s01_ / det;
    images_ = int(std::ceil(7.0 * std::max(sx, sy))) + 1;
    square_ = parsevalSumOfSquares(*this, 4096);
  }
  std::string describe() const override {
    std::ostringstream os;
    os << "gauss:d=" << d_ << ",cx=" << cx_;
    if (d_ == 2) os << ",cy=" << cy_ << ",sx=" << sx_ << ",sy=" << sy_ << ",angle=" << angle_;
    else os << ",sigma=" << sx_;
    return os.str();
  }
  int dims() const override { return d_; }
  double eval(const double* x) const override {
    double sum = 0;
    for (int m = -images_; m <= images_; ++m) {
      const double dx = x[0] - cx_ + m;
      if (d_ == 1) {
        sum += std::exp(-0.5 * dx * dx / (sx_ * sx_));
        continue;
      }
      for (int n = -images_; n <= images_; ++n) {
        const double dy = x[1] - cy_ + n;
        sum += std::exp(-0.5 * (i00_ * dx * dx + 2 * i01_ * dx * dy + i11_ * dy * dy));
      }
    }
    return sum;
  }
  double integral() const override {
    return d_ == 1 ? std::sqrt(2 * M_PI) * sx_ : 2 * M_PI * sx_ * sy_;
  }
  double integralOfSquare() const override { return square_; }
  bool closedForm() const override { return true; }
  Complex coefficient(const int* nu) const override {
    double ph = nu[0] * cx_ + (d_ == 2 ? nu[1] * cy_ : 0.0);
    ph -= std::floor(ph);
    const Complex phase = std::polar(1.0, -2.0 * M_PI * ph);
    if (d_ == 1) return integral() * std::exp(-2 * M_PI * M_PI * sx_ * sx_ * nu[0] * nu[0]) * phase;
    const double q = s00_ * nu[0] * nu[0] + 2 * s01_ * nu[0] * nu[1] + s11_ * nu[1] * nu[1];
    return integral() * std::exp(-2 * M_PI * M_PI * q) * phase;
  }
  bool hasAutocovariance() const override { return true; }
  // The autocorrelation of a periodized Gaussian is the periodized Gaussian of twice the
  // covariance: int phi(z) phi(z + a) dz = pi sqrt(det S) exp(-a^T S^-1 a / 4) (1D: sqrt(pi)
  // sigma exp(-a^2 / (4 sigma^2))), summed over the images of delta reduced to [-1/2, 1/2).
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const double mean2 = integral() * integral();
    // Images beyond |delta + m| > 12.7 sigma_max + 1/2 add below 1e-17 of the peak.
    const int images = int(std::ceil(12.7 * std::max(sx_, sy_) + 0.5));
    for (std::size_t i = 0; i < count; ++i) {
      const double dx0 = torusDelta(deltas[i * d_], 0.0);
      double sum = 0;
      if (d_ == 1) {
        for (int m = -images; m <= images; ++m) {
          const double dx = dx0 + m;
          sum += std::exp(-0.25 * dx * dx / (sx_ * sx_));
        }
        out[i] = std::sqrt(M_PI) * sx_ * sum - mean2;
        continue;
      }
      const double dy0 = torusDelta(deltas[2 * i + 1], 0.0);
      if (s01_ == 0) {  // axis-aligned: the image sum factors into two 1D sums
        double sumX = 0, sumY = 0;
        for (int m = -images; m <= images; ++m) {
          sumX += std::exp(-0.25 * i00_ * (dx0 + m) * (dx0 + m));
          sumY += std::exp(-0.25 * i11_ * (dy0 + m) * (dy0 + m));
        }
        out[i] = M_PI * sx_ * sy_ * sumX * sumY - mean2;
        continue;
      }
      for (int m = -images; m <= images; ++m)
        for (int n = -images; n <= images; ++n) {
          const double dx = dx0 + m, dy = dy0 + n;
          sum += std::exp(-0.25 * (i00_ * dx * dx + 2 * i01_ * dx * dy + i11_ * dy * dy));
        }
      out[i] = M_PI * sx_ * sy_ * sum - mean2;
    }
  }

 private:
  int d_;
  double cx_, cy_, sx_, sy_, angle_;
  double s00_, s01_, s11_, i00_, i01_, i11_;
  int images_;
  double square_ = 0;
};
}  // namespace

std::unique_ptr<Integrand> createGauss(const ParamSet& p) {
  const int d = int(p.getInt("d", 2, 1, 2));
  const double cx = p.getDouble("cx", 0.5, 0, 1), cy = d == 2 ? p.getDouble("cy", 0.5, 0, 1) : 0.5;
  double sx, sy, angle = 0;
  if (p.has("sigma")) {
    if (p.has("sx") || p.has("sy"))
      throw InputError(p.context() + ": give 'sigma' or 'sx'/'sy', not both");
    sx = sy = p.getDouble("sigma", 0.1, 1e-3, 0.25);
  } else {
    sx = p.getDouble("sx", 0.1, 1e-3, 0.25);
    sy = d == 2 ? p.getDouble("sy", sx, 1e-3, 0.25) : sx;
  }
  if (d == 2) angle = p.getDouble("angle", 0.0, -360, 360);
  return std::make_unique<Gauss>(d, cx, cy, sx, sy, angle);
}

}  // namespace anisamp
