// The variance of a point set under nested uniform (Owen) scrambling in base 2, exactly: no
// trials, so that designs of base-2 nets (generator matrices, docs/net-validation.md) can be
// compared without Monte Carlo noise.
//
// Owen (1997), base 2. Write k = (k_1..k_d) with k_j >= 0 for the Haar multiresolution levels
// of each axis: k_j = 0 the axis' constant part, k_j >= 1 the detail between resolutions
// 2^-(k_j-1) and 2^-k_j (constant on the halves of a dyadic interval of length 2^-(k_j-1)).
// Every square-integrable f splits into orthogonal parts f_k, sigma2_k = ||f_k||^2 their
// energies (sum over k != 0 = Var f). For N points x_i scrambled by one nested uniform scramble,
//   Var( (1/N) sum_i f(x_i) ) = (1/N) sum_{k != 0} Gamma_k sigma2_k,
//   Gamma_k = (1/N) sum_{i,i'} prod_j w_{k_j}(c_j(x_i, x_i')),
// c_j the number of leading binary digits coordinate j of the two points share, w_0 = 1 and,
// for k >= 1, w_k(c) = 1 if c >= k, -1 if c = k - 1, 0 otherwise: after one scramble, two
// points that share digit k share the half of their level-(k-1) interval, so the level-k
// detail (+-1 on the halves) is the same at both; points that share the interval but not the
// half still differ in that digit and see opposite signs; points in different intervals get
// independent permutations, so their detail parts are uncorrelated. Gamma_k = 1 for every k for N independent uniform points; a
// (t,m,d)-net has Gamma_k = 0 whenever k_1 + ... + k_d <= m - t (Owen 1997, in these 1-based
// levels), which is where nets get their rates.
//
// The gains depend on the point set only through the histogram of (c_1..c_d) over pairs, which
// SharedDigitHistogram holds. For a base-2 digital net (a set closed under XOR of its binary
// digits, as the unrandomized Sobol' and dofnet sets are) the pair (x_i, x_i') shares what
// x_i XOR x_i' shares with 0, and x_i XOR x_i' runs over the set N times: the histogram is one
// pass over the points (leading zero digits of each coordinate), O(N d). Any other set takes
// the pair sum, O(N^2 d).
//
// Digits: coordinates are read as 32-bit binary fractions (floor(x 2^32)); two coordinates equal
// in all 32 digits count as sharing every digit (c = kAllDigits). The scrambler of this toolkit
// scrambles 32 digits and fills below them with independent uniform digits
// (samplers/randomization.h), so the formula is exact to detail energies below 2^-32.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "integrands/integrand.h"
#include "samplers/digital_net.h"

namespace anisamp {

class SharedDigitHistogram {
 public:
  static constexpr int kAllDigits = 32;
  static constexpr std::size_t kMaxPairSumPoints = 16384;  // 2.7e8 pairs: about a second

  // Both: d in 1..5 (the histogram has 33^d cells), InputError otherwise.

  // Set 0 of `points`, which must be a base-2 digital net: distinct points closed under XOR of
  // their 32-bit digits (checked: a clear error names what fails). O(N d).
  static SharedDigitHistogram ofDigitalNet(const PointSet& points);
  // Any set (set 0 of `points`), by the pair sum; O(N^2 d), N <= kMaxPairSumPoints.
  static SharedDigitHistogram ofPairs(const PointSet& points);

  int dims() const { return dims_; }
  std::size_t points() const { return points_; }
  // Gamma_k, k_j in 0..kAllDigits + 1: an exact count over N.
  double gain(const std::vector<int>& k) const;
  // N Gamma_k for every k in {0..levels}^d (axis 0 slowest), exact integers.
  std::vector<int64_t> scaledGains(int levels) const;
  // The most digits coordinate j of two distinct points share (m - 1 for a net of 2^m points
  // whose generator matrix j is nonsingular; kAllDigits when two points repeat a coordinate):
  // levels above it + 1 have Gamma = 1.
  int deepestSharedDigits(int axis) const { return deepest_[axis]; }

 private:
  int dims_ = 0;
  std::size_t points_ = 0;
  // The number of ordered pairs (i, i'), i = i' included, whose coordinates share exactly c_j
  // leading digits on every axis j, c_j in 0..kAllDigits: (kAllDigits + 1)^d cells, axis 0 slowest.
  std::vector<int64_t> counts_;
  std::vector<int> deepest_;
  void count(const uint32_t* a, const uint32_t* b, bool samePoint);
};

// A projection's gains by total level: what a net's t-value promises and what it leaves.
struct GainProfile {
  std::vector<int> axes;  // the projection (ascending)
  // Every Gamma_k supported on exactly these axes (k_j >= 1 on them, 0 elsewhere) with
  // k_1 + ... + k_d <= zeroThrough vanishes (m - t for a projection that is a (t,m)-net;
  // |axes| - 1 when even the coarsest gain is nonzero).
  int zeroThrough = 0;
  std::vector<double> maxGain;   // [s]: the largest such Gamma_k with level sum s (0 below |axes|)
  std::vector<double> meanGain;  // [s]: their mean: the variance factor for energy spread evenly over them
};
// One profile per non-empty projection (ordered by size, then axes), level sums to maxLevelSum.
std::vector<GainProfile> gainProfiles(const SharedDigitHistogram& h, int maxLevelSum);
// The axes of a projection given as a bit mask (bit j: axis j), ascending: how gainProfiles and
// OwenVarianceParts (below) index projections.
std::vector<int> projectionAxes(unsigned mask, int d);

// Factors of a product integrand f = prod g, each reading one coordinate or two (a defocus
// pixel through a square lens with a separable texture is g(x,u) h(y,v)).
//
// One coordinate's factor: its values and the points where it (or a derivative) jumps, so
// that quadrature can split there.
struct AxisFactor {
  std::function<double(double)> value;
  std::vector<double> breakpoints;  // in (0,1)
};
// Two coordinates' factor g(a, b), on [0,1)^2. Both kinds' `value` is called from several
// threads at once.
struct PlaneFactor {
  std::function<double(double, double)> value;
};

// The Haar energies of one factor on its axes, to `levels` per axis: energy[k] =
// ||(Q_k1 (x) Q_k2) g||^2 for the level vector k on the factor's axes (first axis slowest,
// (levels + 1)^|axes| entries; Q_0 the mean over the axis, Q_k = P_k - P_(k-1), P_k the average
// over dyadic intervals of length 2^-k), so energy[0] = mean^2; residual = ||g - P_levels g||^2,
// the energy above `levels` on some axis. Both from the integrals of g over the 2^levels cells
// per axis and the variance inside each cell, taken about g at the cell's centre so that a
// smooth g keeps its digits at fine levels (no cancellation).
//   1D: 16-point Gauss-Legendre on every piece between breakpoints: exact to rounding for
//       piecewise polynomials of degree <= 15; levels <= 26.
//   2D: 4 x 4 Gauss-Legendre per cell: exact for bicubic g, O(h^8) for smooth g; a cell cut by
//       an edge of g is integrated with an error of about its area times the jump (the
//       checks in tests/test_owen_variance.cpp bound what that does to the variance);
//       levels <= 13 (4^levels cells: 67 million at 13, 0.5 GB).
//
// Deep energies (haarEnergies with DeepLevels): a 2D factor's energies past 13 levels, where
// 4^levels cells no longer fit, on the two strips {k_a <= deep.levels, k_b <= deep.strip} and
// its mirror, besides the square {k_a, k_b <= levels}. That is every level a net of 2^m points
// can weigh differently from 1 when the factor's projection is a (t,m,2)-net and
// deep.levels = m, levels + deep.strip >= m + t: distinct points then share at most m - 1 + t
// digits between the two axes, and every k outside (sum of (k_j - 1) >= levels + strip >= m + t)
// has Gamma = 1 (owenScrambledVariance checks this on the gains it is given, not trusting t).
// A strip's cells (2^-deep.levels by 2^-strip) are integrated by 4 x 4 Gauss-Legendre, halved
// along the long side wherever the halves disagree with the whole by more than 1e-3 of a
// square cell's integral bound, down to square pieces: a cut by an edge costs a few hundred
// evaluations, a smooth cell 48, and the error at an edge is that of a square cell of the same
// side, as in the 2D grid above.
struct HaarEnergies {
  std::vector<int> axes;
  int levels = 0;  // the per-axis extent of `energy`
  double mean = 0;
  std::vector<double> energy;  // 0 where not known
  // Empty: every entry of `energy` is known. Otherwise one flag per entry (deep energies: the
  // square and the strips); the unknown entries' energy is in `residual`.
  std::vector<uint8_t> known;
  double residual = 0;  // the energy at every level not in `energy`: unknown entries and above `levels`
  double projectedSquaredNorm() const;  // sum of energy = ||g||^2 - residual
  bool isKnown(std::size_t index) const { return known.empty() || known[index]; }
  // energy at level k on an axis of a 1D factor.
  double operator[](int k) const { return energy[std::size_t(k)]; }
};
// The integrals of a factor over its 2^levels cells per axis (2D: side x side, axis a slowest),
// by the quadrature described above, and `residual` = ||g - P_levels g||^2, the energy inside the
// cells: what haarEnergies transforms, and the digital-shift variance (digital_shift_variance.h)
// autocorrelates. Levels: 1D <= 26, 2D <= kPlaneSquareLevels; InputError otherwise.
struct CellIntegrals {
  std::vector<double> integral;
  double residual = 0;
};
CellIntegrals cellIntegrals(const AxisFactor& factor, int levels);
CellIntegrals cellIntegrals(const PlaneFactor& factor, int levels);
HaarEnergies haarEnergies(const AxisFactor& factor, int axis, int levels);
HaarEnergies haarEnergies(const PlaneFactor& factor, int axisA, int axisB, int levels);

// The most levels of a 2D factor's square grid (4^13 cells, 0.5 GB).
constexpr int kPlaneSquareLevels = 13;

// Where a 2D factor's energies go past its square grid (above). levels = 0: no deep energies.
struct DeepLevels {
  int levels = 0;  // the extent: up to 26, above the square's levels
  int strip = 0;   // the short side's levels, 0..square levels; 2^(levels + strip) cells per strip, at most 2^24
  bool enabled() const { return levels > 0; }
};
// The square to `levels` (<= 13) and the strips of `deep`; the result's extent is deep.levels,
// with `known` set on the square and the strips. InputError on limits broken.
HaarEnergies haarEnergies(const PlaneFactor& factor, int axisA, int axisB, int levels, const DeepLevels& deep);
// A registry integrand read as a factor: InputError naming it unless dims() == axes.size() and
// that is 1 or 2; its coordinates 0, 1 are then read as axes[0], axes[1]. The factors call
// `factor`, which must outlive them. Shared by the Owen energies and the dyadic tables
// (digital_shift_variance.h).
void checkIntegrandFactor(const Integrand& factor, const std::vector<int>& axes);
AxisFactor integrandAxisFactor(const Integrand& factor);
PlaneFactor integrandPlaneFactor(const Integrand& factor);
// An integrand of the registry with dims() == axes.size() (1 or 2) as the factor on `axes`
// (its coordinates 0, 1 read as axes[0], axes[1]); InputError otherwise. No breakpoints: a 1D
// integrand's jumps are integrated like the 2D factor's edges.
HaarEnergies haarEnergies(const Integrand& factor, const std::vector<int>& axes, int levels);
// With deep energies for a 2D integrand; a 1D one is taken to deep.levels (its energies are all known).
HaarEnergies haarEnergies(const Integrand& factor, const std::vector<int>& axes, int levels, const DeepLevels& deep);

// Var((1/N) sum f(x_i)) under Owen scrambling of the set `h` describes, for the product f of
// the factors whose `energies` are given (their axes a partition of 0..d-1; all computed to the
// same `levels`, at least one above every deepestSharedDigits, or the call throws): the sum
// over k in {0..levels}^d, k != 0, of Gamma_k prod_factors energy(k on its axes), plus the part
// above `levels` with Gamma = 1. Every term is >= 0 (gains and energies are), so nothing
// cancels: the result has the energies' relative accuracy, also for variances 1e-12 of Var f.
double owenScrambledVariance(const SharedDigitHistogram& h, const std::vector<HaarEnergies>& energies);

// The same sum split for a designer's inner loop, where one integrand meets many nets: the
// product of the factors' energies at every k in {0..levels}^d (axis 0 slowest, the layout of
// scaledGains), computed once, and the energy above `levels` (where Gamma = 1).
struct ProductEnergies {
  int dims = 0, levels = 0;
  std::vector<double> energy;  // [k]: prod over factors of energy(k on its axes); energy[0] = mean^2
  // Empty: all known. Otherwise [k]: every factor's energy at k is known; the others are 0 in
  // `energy` and counted in aboveLevels at gain 1, which the variance checks.
  std::vector<uint8_t> known;
  double aboveLevels = 0;      // sum_f (prod_{g<f} K_g) residual_f (prod_{g>f} ||g||^2), K_g the known part of ||g||^2
  double varianceOfF() const;  // sum of energy[k != 0] + aboveLevels
};
// The factors' axes must partition 0..d-1 and share one `levels` (InputError otherwise).
ProductEnergies productEnergies(const std::vector<HaarEnergies>& energies, int d);
// The same energies to fewer levels (1..f.levels): every k with a level above `levels` moves
// into aboveLevels, at gain 1, which holds for a set whose axes' deepest shared digits are
// below `levels` (a net of 2^levels points with nonsingular matrices): one deep computation to
// 16 levels serves nets of 2^14, 2^15 and 2^16 points.
ProductEnergies truncatedProductEnergies(const ProductEnergies& f, int levels);
// The same for energies given as their product (checked like the call above).
double owenScrambledVariance(const SharedDigitHistogram& h, const ProductEnergies& f);
// Var under Owen scrambling from N Gamma_k (scaledGains(f.levels) of a set of `points`, or
// netScaledGains) and the product's energies; the caller answers for levels reaching past the
// set's deepest shared digit (owenScrambledVariance above checks it). Where f.known is not
// empty, every unknown k must have Gamma_k = 1 exactly (InputError naming k otherwise: the
// energies need a wider strip).
double owenScrambledVariance(const std::vector<int64_t>& scaledGains, std::size_t points, const ProductEnergies& f);

// The same variance split by where its terms sit, to see which projections and levels a set
// leaves its error in: part[mask][s] = (1/N) sum of Gamma_k energy(k) over the k whose nonzero
// levels are on the axes of `mask` (bit j: axis j) and whose level sum k_1 + ... + k_d is s
// (mask 0, the constant, is 0); aboveLevels = (1/N) f.aboveLevels, the part above the energies'
// levels, at gain 1 and on no single k. Same checks as owenScrambledVariance; the parts sum to it.
struct OwenVarianceParts {
  int dims = 0, levels = 0;
  std::vector<std::vector<double>> part;  // [mask 0 .. 2^dims - 1][level sum 0 .. dims * levels]
  double aboveLevels = 0;
  double ofProjection(unsigned mask) const;  // sum over the level sums
  double total() const;                      // every part and aboveLevels: the variance
};
OwenVarianceParts owenScrambledVarianceParts(const std::vector<int64_t>& scaledGains, std::size_t points,
                                             const ProductEnergies& f);
OwenVarianceParts owenScrambledVarianceParts(const SharedDigitHistogram& h, const ProductEnergies& f);

// N Gamma_k, k in {0..levels}^d, of the base-2 digital net of the first 2^m points of `rows`
// (digital_net.h), straight from its matrices: the same integers as
// SharedDigitHistogram::ofDigitalNet(points).scaledGains(levels), in O(2^m d + (levels+1)^d d)
// (shared digits >= levels weigh alike for every k <= levels, so the histogram keeps levels + 1
// cells per axis). Every matrix must be nonsingular (InputError otherwise); then distinct points
// share at most m - 1 digits on every axis, and with levels >= m owenScrambledVariance of the
// result is exact. levels < m gives the exact gains up to `levels`, and the variance from them
// counts the energy above `levels` at gain 1: an approximation, not a bound (a net's gains there
// are 0 below its strength and can exceed 1 above it), for ranking nets larger than 2^levels.
std::vector<int64_t> netScaledGains(const GeneratorMatrices& rows, int m, int levels);
// The same into `gains`, with `scratch` as working space: a caller that scores many nets (a design
// walk) keeps both and allocates nothing per net.
void netScaledGains(const GeneratorMatrices& rows, int m, int levels, std::vector<int64_t>& gains,
                    std::vector<int64_t>& scratch);

}  // namespace anisamp
