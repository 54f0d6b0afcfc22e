// Closed-form pieces of periodic autocorrelations c_f(delta) = int f(x) f(x + delta) dx on the
// torus, shared by the integrands' autocovariance() (integrand.h). Each is exact (no series
// truncation) and continuous in delta.
#pragma once
#include <algorithm>
#include <cmath>

namespace anisamp {

// Overlap length of an interval of length L in [0, 1] with its copy shifted by delta on the
// unit circle: max(0, L - r) + max(0, L - (1 - r)), r = delta mod 1. (Both copies lie in one
// period, so at most two of the shifted copy's images meet the original.)
inline double periodicIntervalOverlap(double length, double delta) {
  double r = delta - std::floor(delta);
  if (r >= 1.0) r = 0.0;
  return std::max(0.0, length - r) + std::max(0.0, length - (1.0 - r));
}

// Area of the intersection of two disks of radius r whose centres are `dist` apart (the lens):
// 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2) for d < 2r, else 0.
inline double diskLensArea(double r, double dist) {
  if (dist >= 2.0 * r) return 0.0;
  const double q = dist / (2.0 * r);
  return 2.0 * r * r * std::acos(q) - 0.5 * dist * std::sqrt(std::max(0.0, 4.0 * r * r - dist * dist));
}

}  // namespace anisamp
