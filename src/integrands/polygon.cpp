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

namespace {
// Sutherland-Hodgman on fixed-size buffers: the pair sum calls this ~1e8 times, so no heap.
// A convex n-gon clipped by m half-planes has at most n + m vertices.
constexpr int kMaxClipVertices = 32;
struct SmallPolygon {
  int n = 0;
  double x[kMaxClipVertices], y[kMaxClipVertices];
};
void clipInto(const SmallPolygon& in, double a, double b, double c, SmallPolygon& out) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const int j = i + 1 == in.n ? 0 : i + 1;
    const double fp = a * in.x[i] + b * in.y[i] - c, fq = a * in.x[j] + b * in.y[j] - c;
    if (fp < 0 && out.n < kMaxClipVertices) {
      out.x[out.n] = in.x[i];
      out.y[out.n++] = in.y[i];
    }
    if ((fp < 0) != (fq < 0) && out.n < kMaxClipVertices) {
      const double t = fp / (fp - fq);
      out.x[out.n] = in.x[i] + t * (in.x[j] - in.x[i]);
      out.y[out.n++] = in.y[i] + t * (in.y[j] - in.y[i]);
    }
  }
}
}  // namespace

double ConvexPolygon::overlapWithTranslate(double tx, double ty) const {
  const int n = int(vertices.size());
  if (n < 3 || n > kMaxClipVertices / 2) {
    if (n < 3) return 0.0;
    // Beyond the fixed buffers (never for the integrands here): the general path.
    ConvexPolygon cut = *this;
    for (int i = 0; i < n && cut.vertices.size() >= 3; ++i) {
      const auto& a = vertices[i];
      const auto& b = vertices[(i + 1) % n];
      const double ex = b[0] - a[0], ey = b[1] - a[1];
      cut = cut.clip(ey, -ex, ey * (a[0] + tx) - ex * (a[1] + ty));
    }
    return cut.vertices.size() >= 3 ? cut.area() : 0.0;
  }
  SmallPolygon buf[2];
  for (int i = 0; i < n; ++i) {
    buf[0].x[i] = vertices[i][0];
    buf[0].y[i] = vertices[i][1];
  }
  buf[0].n = n;
  int cur = 0;
  for (int i = 0; i < n && buf[cur].n >= 3; ++i) {
    const auto& a = vertices[i];
    const auto& b = vertices[(i + 1) % n];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    // Inside the translated copy: left of its edge (a + t) -> (b + t): ey px - ex py < c.
    clipInto(buf[cur], ey, -ex, ey * (a[0] + tx) - ex * (a[1] + ty), buf[1 - cur]);
    cur = 1 - cur;
  }
  const SmallPolygon& p = buf[cur];
  if (p.n < 3) return 0.0;
  double area = 0;
  for (int i = 0; i < p.n; ++i) {
    const int j = i + 1 == p.n ? 0 : i + 1;
    area += p.x[i] * p.y[j] - p.x[j] * p.y[i];
  }
  return 0.5 * area;
}

double ConvexPolygon::periodicAutocorrelation(double dx, double dy) const {
  dx -= std::floor(dx);
  dy -= std::floor(dy);
  double lo[2] = {1, 1}, hi[2] = {0, 0};
  for (const auto& v : vertices)
    for (int j = 0; j < 2; ++j) {
      lo[j] = std::min(lo[j], v[j]);
      hi[j] = std::max(hi[j], v[j]);
    }
  double sum = 0;
  for (int mx = -1; mx <= 0; ++mx)
    for (int my = -1; my <= 0; ++my) {
      const double tx = dx + mx, ty = dy + my;
      // Bounding boxes first: most translates of a small polygon miss it.
      if (lo[0] + tx >= hi[0] || hi[0] + tx <= lo[0] || lo[1] + ty >= hi[1] || hi[1] + ty <= lo[1]) continue;
      sum += overlapWithTranslate(tx, ty);
    }
  return sum;
}

}  // namespace anisamp
