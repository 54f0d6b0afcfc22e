#include "integrands/polygon.h"

#include <cmath>

#include "integrands/integrand.h"

namespace anisamp {

ConvexPolygon ConvexPolygon::unitSquare() { return {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}; }

ConvexPolygon ConvexPolygon::clip(double a, double b, double c) const {
  ConvexPolygon out;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = vertices[i];
    const auto& q = vertices[(i + 1) % n];
    const double fp = a * p[0] + b * p[1] - c, fq = a * q[0] + b * q[1] - c;
    if (fp < 0) out.vertices.push_back(p);
    if ((fp < 0) != (fq < 0)) {
      const double t = fp / (fp - fq);
      out.vertices.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

double ConvexPolygon::area() const {
  double s = 0;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = vertices[i];
    const auto& q = vertices[(i + 1) % n];
    s += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * s;
}

std::complex<double> ConvexPolygon::fourier(int nu0, int nu1) const {
  if (nu0 == 0 && nu1 == 0) return area();
  const std::size_t n = vertices.size();
  std::complex<double> sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = vertices[i];
    const auto& b = vertices[(i + 1) % n];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double nDotNormal = nu0 * dy - nu1 * dx;
    if (nDotNormal == 0) continue;
    // exp(-2 pi i nu . a), with the phase reduced mod 1 first.
    double ph = nu0 * a[0] + nu1 * a[1];
    ph -= std::floor(ph);
    sum += nDotNormal * std::polar(1.0, -2.0 * M_PI * ph) * unitIntervalTransform(nu0 * dx + nu1 * dy);
  }
  const double k2 = double(nu0) * nu0 + double(nu1) * nu1;
  return sum * std::complex<double>(0.0, 1.0 / (2.0 * M_PI * k2));
}

}  // namespace anisamp
