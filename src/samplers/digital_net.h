// Base-2 digital nets: generator matrices, their quality (t-values), and a search for matrices
// whose chosen 2D projections are (0,m,2)-nets while the whole set keeps a small t.
//
// A digital net of 2^m points in s dimensions has one m x m matrix C_j over GF(2) per
// dimension. Point i (its m binary digits a, a_0 the least significant) has coordinate j with
// binary digits y = C_j a: y_r, the r-th digit after the point (r = 0 the most significant), is
// the parity of (row r of C_j) AND i. The set is a (t,m,s)-net (every elementary interval of
// volume 2^(t-m) holds 2^t points) iff for every k_1 + ... + k_s = m - t the first k_j rows of
// every C_j are linearly independent (Niederreiter 1992, Theorem 4.28).
//
// Why a search: a 4D depth-of-field table wants XY, UV (the pixel and the lens) and XU, YV (the
// defocus projections) all stratified as (0,m,2)-nets. Sobol's first four dimensions give that
// only for XY (t = 1..2 for the others), and the trivial answer, reusing two matrices (x and v,
// y and u equal), puts the points on a 2D surface (4D t = m - 1). searchDigitalNet finds
// matrices row by row (all dimensions' row r at once, random candidates, backtracking), keeping
// every condition that the rows so far can violate: t = 0 on the required pairs, t <= pairT on
// the other pairs, t <= netT for the whole set. Deterministic in (m, requirements, seed).
//
// Matrices are stored as rows: rows[j][r] is row r of C_j as an m-bit mask over index digits.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace anisamp {

using GeneratorMatrices = std::vector<std::vector<uint32_t>>;  // [dimension][row], m rows

// The t-value of the projection of the net onto `dims` (indices into `rows`), first 2^m points:
// the smallest t for which the rank condition holds. m <= 32.
int digitalNetTValue(const GeneratorMatrices& rows, const std::vector<int>& dims, int m);

// Coordinate j of point i as a 32-bit binary fraction (digits below 2^-m are 0).
uint32_t digitalNetCoordinate(const GeneratorMatrices& rows, int j, uint32_t i);

struct DigitalNetRequirements {
  int dims = 4;
  std::vector<std::pair<int, int>> zeroPairs;  // projections that must be (0,m,2)-nets
  int pairT = 1;                               // the most t of every other 2D projection
  int netT = 2;                                // the most t of the whole s-dimensional net
  // Dimensions whose matrices are given (m rows each), not searched: e.g. Sobol's first two,
  // so that the XY projection is exactly Sobol's. Empty: all searched.
  std::vector<std::pair<int, std::vector<uint32_t>>> fixedRows;
};


// True when the first 2^m points of `rows` meet `req`: t = 0 on every zero pair, t <= pairT on
// the other pairs, t <= netT for the whole set, and every fixed dimension's first m rows equal
// the given ones (a designer's moves are checked with it).
bool meetsRequirements(const GeneratorMatrices& rows, const DigitalNetRequirements& req, int m);

// Throws std::runtime_error when the search's attempt budget runs out (not seen for the
// toolkit's requirements, m <= 20; tests/test_samplers.cpp runs every m the sampler uses).
GeneratorMatrices searchDigitalNet(int m, const DigitalNetRequirements& req, uint64_t seed);

}  // namespace anisamp
