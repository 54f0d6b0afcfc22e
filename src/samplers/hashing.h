// Stateless hashed randomness for low-discrepancy samplers: a sample can be drawn on its own
// from (index, dimension, seed), which is what renderers need.
#pragma once
#include <cstdint>

namespace anisamp {

// Kensler's hashed permutation (Pixar technical memo 13-01, "Correlated Multi-Jittered
// Sampling", section 3): element i of a pseudo-random permutation of 0..l-1 chosen by p.
// Cycle-walks a bijection on the next power of two, so it is a true permutation for any l.
uint32_t kenslerPermute(uint32_t i, uint32_t l, uint32_t p);

// Kensler's hashed uniform float in [0,1) from (i, p), same memo; returned as double.
double kenslerRandFloat(uint32_t i, uint32_t p);

// 32-bit integer hash (a bijection of uint32) for digit scrambling.
inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

}  // namespace anisamp
