// Stratification arithmetic shared by the stratified samplers.
#pragma once
#include <cstddef>
#include <string>

namespace anisamp {

// Grid side m with m^d == n, or 0 when n is not a perfect d-th power.
std::size_t exactRoot(std::size_t n, int d);
// "nearest valid N are A and B" for n that is not a perfect d-th power.
std::string nearestPerfectPowers(std::size_t n, int d);

// n = columns * rows with columns >= rows and both as close to sqrt(n) as possible
// (rows = the largest divisor of n not above sqrt(n)).
struct GridShape {
  std::size_t columns, rows;
};
GridShape nearSquareFactors(std::size_t n);

}  // namespace anisamp
