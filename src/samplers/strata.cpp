#include "samplers/strata.h"

#include <cmath>

namespace anisamp {

namespace {
std::size_t ipow(std::size_t b, int e) {
  std::size_t r = 1;
  for (int i = 0; i < e; ++i) r *= b;
  return r;
}
}  // namespace

std::size_t exactRoot(std::size_t n, int d) {
  std::size_t m = static_cast<std::size_t>(std::llround(std::pow(double(n), 1.0 / d)));
  for (std::size_t c = (m > 1 ? m - 1 : 1); c <= m + 1; ++c)
    if (ipow(c, d) == n) return c;
  return 0;
}

std::string nearestPerfectPowers(std::size_t n, int d) {
  std::size_t m = static_cast<std::size_t>(std::floor(std::pow(double(n), 1.0 / d)));
  while (m > 1 && ipow(m, d) > n) --m;
  while (ipow(m + 1, d) <= n) ++m;
  std::size_t lo = ipow(m, d), hi = ipow(m + 1, d);
  return "nearest valid N: " + std::to_string(lo) + " (" + std::to_string(m) + "^" +
         std::to_string(d) + ") or " + std::to_string(hi) + " (" + std::to_string(m + 1) + "^" +
         std::to_string(d) + ")";
}

GridShape nearSquareFactors(std::size_t n) {
  std::size_t rows = static_cast<std::size_t>(std::floor(std::sqrt(double(n))));
  while (rows * rows > n) --rows;
  while ((rows + 1) * (rows + 1) <= n) ++rows;
  while (rows > 1 && n % rows != 0) --rows;
  if (rows == 0) rows = 1;
  return {n / rows, rows};
}

}  // namespace anisamp
