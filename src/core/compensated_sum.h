// Neumaier-compensated summation: the running sum plus the rounding it lost, so that sums of
// millions of terms (variance corrections, pair sums) keep their digits whatever their order
// of magnitude.
#pragma once
#include <cmath>

namespace anisamp {

struct CompensatedSum {
  double sum = 0, c = 0;
  void add(double x) {
    const double t = sum + x;
    c += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + c; }
};

}  // namespace anisamp
