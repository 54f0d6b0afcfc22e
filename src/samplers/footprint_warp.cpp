#include "samplers/footprint_warp.h"

#include <algorithm>
#include <cmath>

namespace anisamp {

namespace {

constexpr double kBelowOne = 0x1.fffffffffffffp-1;  // the largest double below 1

double clampUnit(double v) { return std::min(std::max(v, 0.0), kBelowOne); }

// The warp for s > 0 (footprint_warp.h). z = x + s u has the trapezoid density of the sum of
// U[0,1) and U[0,s): ramps of length p = min(1,s), plateau of height 1/q, q = max(1,s).
void warpPositive(double a, double b, double s, double& x, double& u) {
  const double p = std::min(1.0, s), q = std::max(1.0, s);
  const double ramp = p / (2 * q);  // F at the end of the first ramp
  double z;
  if (a < ramp)
    z = std::sqrt(2 * p * q * a);
  else if (a <= 1 - ramp)
    z = q * a + 0.5 * p;
  else
    z = p + q - std::sqrt(2 * p * q * (1 - a));
  const double lo = std::max(0.0, (z - 1) / s), hi = std::min(1.0, z / s);
  u = clampUnit(lo + b * (hi - lo));
  x = clampUnit(z - s * u);
}

}  // namespace

void footprintWarp(double a, double b, double s, double& x, double& u) {
  if (std::abs(s) < kFootprintIdentitySlope) {
    x = a;
    u = b;
  } else if (s > 0) {
    warpPositive(a, b, s, x, u);
  } else {
    // x + s (u - 1/2) = x + |s| ((1 - u) - 1/2): the positive warp in the mirrored lens axis.
    double mirrored;
    warpPositive(a, b, -s, x, mirrored);
    u = clampUnit(1 - mirrored);
  }
}

void applyFootprintWarp(double* pts, std::size_t n, int d, double s, double t) {
  for (std::size_t k = 0; k < n; ++k) {
    double* p = pts + k * d;
    if (d == 2) {
      footprintWarp(p[0], p[1], s, p[0], p[1]);
    } else {
      footprintWarp(p[0], p[2], s, p[0], p[2]);
      footprintWarp(p[1], p[3], t, p[1], p[3]);
    }
  }
}

}  // namespace anisamp
