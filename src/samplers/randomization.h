// Randomization policies for deterministic constructions (Halton, Sobol, stratified bases of
// warps). Each is a named choice reported with every result, applied to the base digits or the
// base set, never after a warp (../shared/notes/theory.md, section 5).
//   none  the construction as published;
//   cp    Cranley-Patterson rotation: one uniform toroidal shift of the whole set;
//   xor   random digital shift (base 2): every coordinate XORed with one random 32-bit word;
//   perm  random digit permutations: digit k of dimension j permuted by a permutation that
//         depends on (seed, j, k) only (base b, Halton);
//   owen  nested uniform scrambling: the permutation of digit k also depends on the digits
//         before it (Owen 1995), drawn from a hash so that each point is computed on its own.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/params.h"

namespace anisamp {

enum class Randomization { None, CranleyPatterson, DigitalShift, DigitPermutation, Owen };

std::string toString(Randomization r);
// Reads key "randomize" from `params`, restricted to `allowed` (names as above).
Randomization readRandomization(const ParamSet& params, const std::string& fallback,
                                const std::vector<std::string>& allowed);

// Nested uniform (Owen) scramble of the 32 binary digits of v: bit b (from the top) is flipped
// by a hash of (seed, the bits above it). Exact nested scrambling, one hash per digit.
uint32_t owenScramble32(uint32_t v, uint64_t seed);

// A 32-bit binary fraction as a double in [0,1); `fill` in [0,1) supplies the digits below
// 2^-32 (random for scrambled sequences, 0 otherwise). Never returns 1.0.
double binaryFractionAsDouble(uint32_t v, double fill);

// Applies one Cranley-Patterson shift, drawn from `seed`, to n points of dimension d in place.
void cranleyPattersonShift(double* points, std::size_t n, int d, uint64_t seed);

}  // namespace anisamp
