// Deterministic random numbers. No global state: every stream is built from an explicit 64-bit
// seed, so a result depends only on the seeds, never on thread count or call order elsewhere.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace anisamp {

// SplitMix64 finalizer: a bijective 64-bit mix, used to derive independent seeds.
inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Seed of sub-stream `stream` of `seed` (e.g. realization m of a batch, dimension j).
inline uint64_t deriveSeed(uint64_t seed, uint64_t stream) {
  return mix64(seed ^ mix64(stream + 0x632be59bd9b4e019ULL));
}

// PCG32 (O'Neill 2014, XSH-RR): small state, good statistics, fully specified output, unlike
// std::uniform_real_distribution whose results differ between standard libraries.
class Rng {
 public:
  explicit Rng(uint64_t seed, uint64_t stream = 0) {
    inc_ = (mix64(stream) << 1u) | 1u;
    state_ = 0;
    next32();
    state_ += mix64(seed);
    next32();
  }
  uint32_t next32() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  uint64_t next64() { return (uint64_t(next32()) << 32) | next32(); }
  // Uniform double in [0,1) with 53 random bits.
  double uniform() { return double(next64() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, bound), unbiased (Lemire's multiply-and-reject).
  uint32_t below(uint32_t bound) {
    uint64_t m = uint64_t(next32()) * bound;
    uint32_t low = static_cast<uint32_t>(m);
    if (low < bound) {
      uint32_t threshold = (0u - bound) % bound;
      while (low < threshold) {
        m = uint64_t(next32()) * bound;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }
  // Unbiased Fisher-Yates shuffle.
  template <typename T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(uint32_t(i))]);
  }

 private:
  uint64_t state_, inc_;
};

// A uniformly random permutation of 0..n-1.
std::vector<uint32_t> randomPermutation(uint32_t n, Rng& rng);

}  // namespace anisamp
