// sobol: the base-2 Sobol' sequence with the Joe & Kuo (2008) direction numbers
// (new-joe-kuo-6.21201, as tabulated in Boost.Random), points in Gray-code order as in Joe &
// Kuo's own generator, so the unscrambled points equal the published sequence (point 0 is the
// origin). 32-bit digits; up to kSobolMaxDimensions dimensions.
// randomize: none (default), cp (Cranley-Patterson shift), xor (random digital shift), owen
// (nested uniform scrambling, hash-based; see randomization.h), owen-cp (owen, then one shift)
// or owen-xor with scramble=SEED (one fixed scramble, XORed per realization). Scrambled points
// get random digits below 2^-32 as well.
#include <boost/random/sobol.hpp>
#include <mutex>

#include "core/rng.h"
#include "samplers/randomization.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

constexpr int kBits = 32;

// Direction numbers V[dim][bit], bit 0 being the most significant digit's column.
const std::vector<std::array<uint32_t, kBits>>& directionNumbers() {
  static const std::vector<std::array<uint32_t, kBits>> table = [] {
    using Table = boost::random::default_sobol_table;
    std::vector<std::array<uint32_t, kBits>> v(kSobolMaxDimensions);
    for (int b = 0; b < kBits; ++b) v[0][b] = 1u << (kBits - 1 - b);  // van der Corput
    for (int dim = 1; dim < kSobolMaxDimensions; ++dim) {
      const uint32_t poly = Table::polynomial(dim - 1);  // x^s + a_1 x^(s-1) + ... + 1
      int s = 0;
      while ((poly >> (s + 1)) != 0) ++s;
      std::array<uint32_t, kBits> m{};
      for (int k = 0; k < s && k < kBits; ++k) m[k] = Table::minit(dim - 1, k);
      // Bratley & Fox recurrence: m_k = 2 a_1 m_{k-1} ^ ... ^ 2^(s-1) a_(s-1) m_(k-s+1)
      //                                  ^ 2^s m_(k-s) ^ m_(k-s).
      for (int k = s; k < kBits; ++k) {
        uint32_t value = m[k - s] ^ (m[k - s] << s);
        for (int l = 1; l < s; ++l)
          if ((poly >> (s - l)) & 1u) value ^= m[k - l] << l;
        m[k] = value;
      }
      for (int b = 0; b < kBits; ++b) v[dim][b] = m[b] << (kBits - 1 - b);
    }
    return v;
  }();
  return table;
}

class SobolSampler final : public Sampler {
 public:
  explicit SobolSampler(DigitalRandomization r) : randomization_(r) { directionNumbers(); }
  bool randomizedDigitally() const override {
    return scramblesDigits(randomization_.kind);
  }
  std::string name() const override { return "sobol"; }
  DimensionRange dimensions() const override { return {1, kSobolMaxDimensions}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    writeDigitalPoints(n, d, seed, randomization_,
                       [&](std::size_t k, int j) { return sobolSample32(uint32_t(k), j); }, out);
  }

 private:
  DigitalRandomization randomization_;
};
}  // namespace

uint32_t sobolSample32(uint32_t index, int dim) {
  const auto& v = directionNumbers()[dim];
  uint32_t gray = index ^ (index >> 1);
  uint32_t x = 0;
  for (int b = 0; gray; ++b, gray >>= 1)
    if (gray & 1u) x ^= v[b];
  return x;
}

std::vector<uint32_t> sobolGeneratorRows(int dim, int m) {
  const auto& v = directionNumbers()[std::size_t(dim)];
  std::vector<uint32_t> rows(static_cast<std::size_t>(m), 0u);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c)
      if ((v[std::size_t(c)] >> (kBits - 1 - r)) & 1u) rows[std::size_t(r)] |= 1u << c;
  return rows;
}

std::unique_ptr<Sampler> createSobolSampler(const ParamSet& p) {
  return std::make_unique<SobolSampler>(
      readDigitalRandomization(p, "none"));
}

}  // namespace anisamp
