#include "samplers/randomization.h"

#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"

namespace anisamp {

std::string toString(Randomization r) {
  switch (r) {
    case Randomization::None: return "none";
    case Randomization::CranleyPatterson: return "cp";
    case Randomization::DigitalShift: return "xor";
    case Randomization::DigitPermutation: return "perm";
    case Randomization::Owen: return "owen";
    case Randomization::OwenShifted: return "owen-cp";
    case Randomization::OwenDigitalShift: return "owen-xor";
  }
  return "none";
}

Randomization readRandomization(const ParamSet& params, const std::string& fallback,
                                const std::vector<std::string>& allowed) {
  std::string v = params.getChoice("randomize", fallback, allowed);
  if (v == "cp") return Randomization::CranleyPatterson;
  if (v == "xor") return Randomization::DigitalShift;
  if (v == "perm") return Randomization::DigitPermutation;
  if (v == "owen") return Randomization::Owen;
  if (v == "owen-cp") return Randomization::OwenShifted;
  if (v == "owen-xor") return Randomization::OwenDigitalShift;
  return Randomization::None;
}

DigitalRandomization readDigitalRandomization(const ParamSet& params, const std::string& fallback) {
  DigitalRandomization r;
  r.kind = readRandomization(params, fallback, {"none", "cp", "xor", "owen", "owen-cp", "owen-xor"});
  if (r.kind == Randomization::OwenDigitalShift) {
    const std::string text = params.getString("scramble", "1");
    if (!parseUint64(text, r.scramble))
      throw InputError("scramble '" + text + "': expected a whole number 0 .. 2^64 - 1 (a realization's seed)", "scramble");
  } else if (params.has("scramble")) {
    throw InputError("scramble: only randomize=owen-xor has a fixed scramble", "scramble");
  }
  return r;
}

bool scramblesDigits(Randomization r) {
  return r == Randomization::DigitalShift || r == Randomization::DigitPermutation || r == Randomization::Owen ||
         r == Randomization::OwenShifted || r == Randomization::OwenDigitalShift;
}

uint32_t owenScramble32(uint32_t v, uint64_t seed) {
  uint32_t out = v;
  for (int depth = 0; depth < 32; ++depth) {
    const int bit = 31 - depth;
    // The digits above `bit`, tagged with their count so that prefixes of different lengths
    // never collide: (1 << depth) | prefix is unique for each (depth, prefix).
    const uint64_t prefix = (uint64_t(1) << depth) | (uint64_t(v) >> (bit + 1));
    if (mix64(seed ^ mix64(prefix)) & 1u) out ^= 1u << bit;
  }
  return out;
}

double binaryFractionAsDouble(uint32_t v, double fill) {
  // Keep only 20 bits of fill so that v + fill is exact in a double (33 + 20 bits < 53) and
  // stays below 2^32.
  double f = std::floor(fill * 1048576.0) / 1048576.0;
  return (double(v) + f) * 0x1.0p-32;
}

void cranleyPattersonShift(double* points, std::size_t n, int d, uint64_t seed) {
  Rng rng(seed, 0xc0ffee);
  std::vector<double> shift(d);
  for (int j = 0; j < d; ++j) shift[j] = rng.uniform();
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < d; ++j) points[k * d + j] = wrap01(points[k * d + j] + shift[j]);
}

}  // namespace anisamp
