// Factories of the concrete samplers (each defined in its own file) and the few per-sampler
// functions that tests and other modules call directly. Only registry.cpp and tests include
// this; the rest of the toolkit uses samplers by name through sampler.h.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "samplers/dofnet.h"
#include "samplers/sampler.h"

namespace anisamp {

std::unique_ptr<Sampler> createRandomSampler(const ParamSet&);
std::unique_ptr<Sampler> createJitterSampler(const ParamSet&);
std::unique_ptr<Sampler> createNRooksSampler(const ParamSet&);
std::unique_ptr<Sampler> createMultiJitterSampler(const ParamSet&);
std::unique_ptr<Sampler> createCmjSampler(const ParamSet&);
std::unique_ptr<Sampler> createPmj02Sampler(const ParamSet&);
std::unique_ptr<Sampler> createPoissonSampler(const ParamSet&);
std::unique_ptr<Sampler> createCcvtSampler(const ParamSet&);
std::unique_ptr<Sampler> createHaltonSampler(const ParamSet&);
std::unique_ptr<Sampler> createSobolSampler(const ParamSet&);
std::unique_ptr<Sampler> createPaddedSampler(const ParamSet&);
std::unique_ptr<Sampler> createXuyvSampler(const ParamSet&);
std::unique_ptr<Sampler> createShearedSampler(const ParamSet&);
std::unique_ptr<Sampler> createDofNetSampler(const ParamSet&);
std::unique_ptr<Sampler> createDofSeqSampler(const ParamSet&);

// Kensler's cmj sample s of pattern p on an m x n grid (cmj.cpp).
std::array<double, 2> cmjSample(uint32_t s, uint32_t m, uint32_t n, uint32_t p);

// Radical inverse of `index` in base `base` (halton.cpp), without randomization.
double radicalInverse(uint64_t index, uint32_t base);
// The d-th prime, d = 0 -> 2 (halton.cpp); dimensions up to kHaltonMaxDimensions.
constexpr int kHaltonMaxDimensions = 32;
uint32_t nthPrime(int d);

// Unscrambled Sobol' point `index` (Gray-code order, the order of Joe & Kuo's generator),
// dimension `dim` (0-based), as a 32-bit binary fraction (sobol.cpp).
constexpr int kSobolMaxDimensions = 1024;
uint32_t sobolSample32(uint32_t index, int dim);
// Sobol's generator matrix of dimension `dim` for 2^m points, m <= 32, as digital_net.h's rows
// (row r: the index bits whose direction numbers set digit r): the net sobolSample32 gives for
// the first 2^m indices (Gray-code order visits the same set). Dimensions 0 and 1 are van der
// Corput and the Pascal matrix mod 2.
std::vector<uint32_t> sobolGeneratorRows(int dim, int m);

// dofnet's matrices, seeds and designed tables: samplers/dofnet.h.

// Capacity-constrained Voronoi tessellation (ccvt.cpp), exposed for its property tests.
struct CcvtOptions {
  std::size_t capacity = 64;       // points of the underlying density per site
  int maxIterations = 100;         // swap-and-move rounds
  std::size_t neighbours = 12;     // nearest sites considered for swaps (all if >= n - 1)
};
struct CcvtResult {
  std::vector<double> sites;          // n x 2
  std::vector<double> points;         // (n * capacity) x 2
  std::vector<uint32_t> assignment;   // site of each point
  int iterations = 0;
  bool converged = false;             // a round without any swap
};
CcvtResult runCcvt(std::size_t n, uint64_t seed, const CcvtOptions& options);

}  // namespace anisamp
