#include "core/rng.h"

#include <numeric>

namespace anisamp {

std::vector<uint32_t> randomPermutation(uint32_t n, Rng& rng) {
  std::vector<uint32_t> p(n);
  std::iota(p.begin(), p.end(), 0u);
  rng.shuffle(p);
  return p;
}

}  // namespace anisamp
