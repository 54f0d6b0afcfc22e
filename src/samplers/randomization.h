// Randomization policies for deterministic constructions (Halton, Sobol, stratified bases of
// warps). Each is a named choice reported with every result, applied to the base digits or the
// base set, never after a warp (docs/theory.md, sections 5 and 6).
//   none  the construction as published;
//   cp    Cranley-Patterson rotation: one uniform toroidal shift of the whole set;
//   xor   random digital shift (base 2): every coordinate XORed with one random 32-bit word;
//   perm  random digit permutations: digit k of dimension j permuted by a permutation that
//         depends on (seed, j, k) only (base b, Halton);
//   owen  nested uniform scrambling: the permutation of digit k also depends on the digits
//         before it (Owen 1995), drawn from a hash so that each point is computed on its own;
//   owen-cp  owen, then one Cranley-Patterson shift of the whole set. Why: an integrand that sits
//         still in the unit cube (a renderer's lens is the same in every pixel) meets a scrambled
//         net's dyadic grid at one alignment, and a smooth bump centred on the grid's coarsest
//         split is where Owen scrambling does worst; the shift averages Owen's variance over all
//         translations of the integrand. The set stays a shifted (0,m,s)-net of the same t (every
//         shifted elementary box, taken mod 1, holds its share), unbiased, and nested prefixes stay
//         nested. Measured in docs/lens-study.md (read in docs/battery-notes.md, "The lens-only
//         terms, exactly").
//   owen-xor  one fixed Owen scramble (the one a realization of seed `scramble` gets under owen),
//         then a random digital shift per realization: a renderer's fixed table XORed per pixel.
//         Why: a digital shift keeps every dyadic box a dyadic box (no seam through a pixel box,
//         which cp's wrap puts there), and averaged over the scramble seeds its variance is
//         Owen's; a seed chosen for its variance on smooth terms has less there
//         (variance/digital_shift_variance.h measures it exactly; docs/scramble-selection.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/rng.h"

namespace anisamp {

enum class Randomization { None, CranleyPatterson, DigitalShift, DigitPermutation, Owen, OwenShifted, OwenDigitalShift };

std::string toString(Randomization r);
// True for the randomizations that scramble digits (xor, perm, owen, owen-cp, owen-xor): a sampler so
// randomized is random on its own, and the evaluation battery does not rotate it again.
bool scramblesDigits(Randomization r);
// Reads key "randomize" from `params`, restricted to `allowed` (names as above).
Randomization readRandomization(const ParamSet& params, const std::string& fallback,
                                const std::vector<std::string>& allowed);

// A base-2 digital sampler's randomization (sobol, dofnet, dofseq): the policy and owen-xor's
// fixed scramble seed.
struct DigitalRandomization {
  Randomization kind = Randomization::None;
  uint64_t scramble = 0;  // owen-xor only
};
// Reads "randomize" (none, cp, xor, owen, owen-cp, owen-xor; `fallback` when absent) and, with
// owen-xor, "scramble" (a seed 0 .. 2^64 - 1; default 1, an arbitrary one: a chosen one is the
// point, docs/scramble-selection.md). InputError naming the key: scramble without owen-xor, or
// not a whole number.
DigitalRandomization readDigitalRandomization(const ParamSet& params, const std::string& fallback);

// Nested uniform (Owen) scramble of the 32 binary digits of v: bit b (from the top) is flipped
// by a hash of (seed, the bits above it). Exact nested scrambling, one hash per digit.
uint32_t owenScramble32(uint32_t v, uint64_t seed);

// A 32-bit binary fraction as a double in [0,1); `fill` in [0,1) supplies the digits below
// 2^-32 (random for scrambled sequences, 0 otherwise). Never returns 1.0.
double binaryFractionAsDouble(uint32_t v, double fill);
// The other way: the top 32 binary digits of x in [0,1), floor(x 2^32) (what the exact Owen and
// digital-shift variances read of a coordinate).
inline uint32_t binaryDigits32(double x) { return uint32_t(uint64_t(x * 4294967296.0)); }

// Applies one Cranley-Patterson shift, drawn from `seed`, to n points of dimension d in place.
void cranleyPattersonShift(double* points, std::size_t n, int d, uint64_t seed);

// Writes n points of dimension d (row-major) of a base-2 digital construction whose coordinate j
// of point k is the 32-bit binary fraction digits(k, j), randomized by r: xor and owen per
// dimension (seeds derived from `seed` and j; random digits below 2^-32), cp one shift of the
// whole set, owen-cp both (the shift drawn from `seed` as cp draws it), owen-xor the Owen
// scramble of seed r.scramble then xor's shift, none as is. Shared by the digital samplers
// (sobol, dofnet, dofseq), so each randomizes alike.
template <typename Digits>
void writeDigitalPoints(std::size_t n, int d, uint64_t seed, const DigitalRandomization& r, Digits&& digits, double* out);

template <typename Digits>
void writeDigitalPoints(std::size_t n, int d, uint64_t seed, const DigitalRandomization& r, Digits&& digits, double* out) {
  for (int j = 0; j < d; ++j) {
    const uint64_t dimSeed = deriveSeed(seed, uint64_t(j));
    const uint64_t scrambleSeed = deriveSeed(r.scramble, uint64_t(j));  // owen-xor: the fixed tree
    const uint32_t shift = uint32_t(mix64(dimSeed));
    Rng fill(dimSeed, 7);
    for (std::size_t k = 0; k < n; ++k) {
      uint32_t v = digits(k, j);
      double low = 0.0;
      if (r.kind == Randomization::DigitalShift) {
        v ^= shift;
        low = fill.uniform();
      } else if (r.kind == Randomization::Owen || r.kind == Randomization::OwenShifted) {
        v = owenScramble32(v, dimSeed);
        low = fill.uniform();
      } else if (r.kind == Randomization::OwenDigitalShift) {
        v = owenScramble32(v, scrambleSeed) ^ shift;
        low = fill.uniform();
      }
      out[k * d + j] = binaryFractionAsDouble(v, low);
    }
  }
  if (r.kind == Randomization::CranleyPatterson || r.kind == Randomization::OwenShifted) cranleyPattersonShift(out, n, d, seed);
}

}  // namespace anisamp
