// Arithmetic on the unit torus [0,1).
#pragma once
#include <cmath>

namespace anisamp {

// x mod 1 in [0,1). x - floor(x) rounds to exactly 1.0 for tiny negative x (e.g. -1e-17), which
// is the torus point 0; return 0 then, so that every result is strictly below 1.
inline double wrap01(double x) {
  double r = x - std::floor(x);
  return r >= 1.0 ? 0.0 : r;
}

// Signed toroidal difference a - b mapped to [-0.5, 0.5).
inline double torusDelta(double a, double b) {
  double d = a - b;
  return d - std::floor(d + 0.5);
}

}  // namespace anisamp

namespace anisamp {

// The largest double below 1: where a computed coordinate that must lie in [0,1) rounded up.
inline double clampBelowOne(double x) { return x < 1.0 ? x : 0x1.fffffffffffffp-1; }

}  // namespace anisamp
