#include "variance/owen_variance.h"

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/compensated_sum.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "samplers/randomization.h"

namespace anisamp {

namespace {

constexpr int kCells = SharedDigitHistogram::kAllDigits + 1;

// Coordinates of set 0 as 32-bit binary fractions, point-major.
std::vector<uint32_t> binaryDigits(const PointSet& points) {
  const std::size_t n = points.points();
  const int d = int(points.dims());
  std::vector<uint32_t> digits(n * std::size_t(d));
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) digits[i * d + j] = binaryDigits32(points.at(0, i, j));
  return digits;
}

int sharedDigits(uint32_t a, uint32_t b) {
  const uint32_t x = a ^ b;
  return x == 0 ? SharedDigitHistogram::kAllDigits : __builtin_clz(x);
}

// The rank over GF(2) of the points' digit vectors (d words each).
int digitRank(const std::vector<uint32_t>& digits, int d) {
  std::vector<std::vector<uint32_t>> basis;  // each with a distinct leading (word, bit)
  std::vector<std::pair<int, int>> pivots;
  for (std::size_t i = 0; i < digits.size() / d; ++i) {
    std::vector<uint32_t> v(digits.begin() + i * d, digits.begin() + (i + 1) * d);
    for (std::size_t b = 0; b < basis.size(); ++b)
      if (v[pivots[b].first] >> pivots[b].second & 1u)
        for (int j = 0; j < d; ++j) v[j] ^= basis[b][j];
    for (int j = 0; j < d; ++j)
      if (v[j]) {
        pivots.push_back({j, 31 - __builtin_clz(v[j])});
        basis.push_back(v);
        break;
      }
  }
  return int(basis.size());
}

// The histogram has 33^d cells: 1.2 million in 4D, 39 million (313 MB) in 5D.
void checkDimension(std::size_t d) {
  if (d < 1 || d > 5)
    throw InputError("owen gains: " + std::to_string(d) + " dimensions; the shared-digit histogram holds 1 to 5 (33^d cells)");
}

}  // namespace

void SharedDigitHistogram::count(const uint32_t* a, const uint32_t* b, bool samePoint) {
  std::size_t at = 0;
  for (int j = 0; j < dims_; ++j) {
    const int c = sharedDigits(a[j], b[j]);
    if (!samePoint) deepest_[j] = std::max(deepest_[j], c);
    at = at * kCells + std::size_t(c);
  }
  ++counts_[at];
}

SharedDigitHistogram SharedDigitHistogram::ofDigitalNet(const PointSet& points) {
  checkDimension(points.dims());
  SharedDigitHistogram h;
  h.dims_ = int(points.dims());
  h.points_ = points.points();
  const int d = h.dims_;
  const std::vector<uint32_t> digits = binaryDigits(points);
  // Distinct points whose span has 2^rank = N elements are the whole span: a subspace, closed
  // under XOR.
  std::vector<std::vector<uint32_t>> sorted(h.points_);
  for (std::size_t i = 0; i < h.points_; ++i) sorted[i].assign(digits.begin() + i * d, digits.begin() + (i + 1) * d);
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw InputError("owen gains: the set repeats a point (in 32 binary digits), so it is not a digital net; "
                     "use the pair sum");
  const int rank = digitRank(digits, d);
  if (rank > 62 || (std::size_t(1) << rank) != h.points_)
    throw InputError("owen gains: the " + std::to_string(h.points_) + " points span a GF(2) space of 2^" +
                     std::to_string(rank) + " points: not a base-2 digital net (unrandomized), use the pair sum");
  h.counts_.assign(std::size_t(std::pow(double(kCells), d)), 0);
  h.deepest_.assign(d, 0);
  const std::vector<uint32_t> zero(d, 0u);
  // Each difference x_i XOR x_0 = x_i occurs for N ordered pairs.
  for (std::size_t i = 0; i < h.points_; ++i) {
    const uint32_t* x = digits.data() + i * d;
    h.count(x, zero.data(), std::all_of(x, x + d, [](uint32_t v) { return v == 0; }));
  }
  for (int64_t& c : h.counts_) c *= int64_t(h.points_);
  return h;
}

SharedDigitHistogram SharedDigitHistogram::ofPairs(const PointSet& points) {
  checkDimension(points.dims());
  if (points.points() > kMaxPairSumPoints)
    throw InputError("owen gains: the pair sum over " + std::to_string(points.points()) + " points is O(N^2); it takes at most " +
                     std::to_string(kMaxPairSumPoints) + " (a digital net takes the shortcut at any N)");
  SharedDigitHistogram h;
  h.dims_ = int(points.dims());
  h.points_ = points.points();
  const int d = h.dims_;
  const std::vector<uint32_t> digits = binaryDigits(points);
  h.counts_.assign(std::size_t(std::pow(double(kCells), d)), 0);
  h.deepest_.assign(d, 0);
  for (std::size_t i = 0; i < h.points_; ++i)
    for (std::size_t k = 0; k < h.points_; ++k) h.count(digits.data() + i * d, digits.data() + k * d, i == k);
  return h;
}

double SharedDigitHistogram::gain(const std::vector<int>& k) const {
  for (int j = 0; j < dims_; ++j)
    if (k[j] < 0 || k[j] > kAllDigits) throw std::invalid_argument("owen gains: level outside 0..32");
  int64_t sum = 0;
  std::vector<int> c(dims_, 0);
  for (std::size_t at = 0; at < counts_.size(); ++at) {
    std::size_t rest = at;
    int w = 1;
    for (int j = dims_ - 1; j >= 0 && w; --j) {
      c[j] = int(rest % kCells);
      rest /= kCells;
      // c = kAllDigits: the coordinates are equal, so they share every digit.
      if (k[j] > 0) w *= c[j] >= k[j] ? 1 : c[j] == k[j] - 1 ? -1 : 0;
    }
    if (w) sum += w * counts_[at];
  }
  return double(sum) / double(points_);
}

namespace {

// From a histogram over shared digits (cellsPerAxis cells per axis, axis 0 slowest) to N Gamma_k
// for k in {0..levels}^d, one axis at a time: out[k] = sum_c w_k(c) in[c] = (sum_{c >= k} in[c]) - in[k-1].
// In place: `current` ends as the gains, `scratch` is the other buffer of the ping-pong (both keep
// their capacity, so a caller that keeps them allocates nothing).
void gainsFromSharedDigits(std::vector<int64_t>& current, std::vector<int64_t>& scratch, int d, std::size_t cellsPerAxis,
                           int levels) {
  std::vector<std::size_t> sizes(d, cellsPerAxis);
  std::vector<int64_t> suffix(cellsPerAxis + 1);
  for (int axis = 0; axis < d; ++axis) {
    std::size_t outer = 1, inner = 1;
    for (int j = 0; j < axis; ++j) outer *= sizes[j];
    for (int j = axis + 1; j < d; ++j) inner *= sizes[j];
    const std::size_t from = sizes[axis], to = std::size_t(levels) + 1;
    scratch.resize(outer * to * inner);
    for (std::size_t o = 0; o < outer; ++o)
      for (std::size_t i = 0; i < inner; ++i) {
        suffix[from] = 0;
        for (std::size_t c = from; c-- > 0;) suffix[c] = suffix[c + 1] + current[(o * from + c) * inner + i];
        for (std::size_t k = 0; k < to; ++k)
          scratch[(o * to + k) * inner + i] = suffix[k] - (k > 0 ? current[(o * from + k - 1) * inner + i] : 0);
      }
    current.swap(scratch);
    sizes[axis] = to;
  }
}

}  // namespace

std::vector<int64_t> SharedDigitHistogram::scaledGains(int levels) const {
  if (levels < 0 || levels > kAllDigits) throw std::invalid_argument("owen gains: levels outside 0..32");
  std::vector<int64_t> gains = counts_, scratch;
  gainsFromSharedDigits(gains, scratch, dims_, kCells, levels);
  return gains;
}

void netScaledGains(const GeneratorMatrices& rows, int m, int levels, std::vector<int64_t>& gains,
                    std::vector<int64_t>& scratch) {
  const int d = int(rows.size());
  checkDimension(rows.size());
  if (m < 1 || m > 24) throw InputError("netScaledGains: m = " + std::to_string(m) + " outside 1..24");
  if (levels < 1 || levels > SharedDigitHistogram::kAllDigits)
    throw InputError("netScaledGains: levels " + std::to_string(levels) + " outside 1..32");
  for (int j = 0; j < d; ++j)
    if (int(rows[j].size()) < m || digitalNetTValue(rows, {j}, m) != 0)
      throw InputError("netScaledGains: generator matrix " + std::to_string(j) + " is singular or has fewer than m rows");
  const std::size_t cells = std::size_t(levels) + 1, n = std::size_t(1) << m;
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= cells;
  gains.assign(total, 0);
  // Column c of axis j: the coordinate's digits (digitalNetCoordinate's layout, digit r at bit
  // 31 - r) that index digit c switches. The coordinate of index i is the XOR of its set bits'
  // columns, so visiting the indices in Gray-code order (one bit changes per step) costs one XOR
  // per axis and point instead of m parities; the histogram does not depend on the order.
  std::vector<uint32_t> columns(std::size_t(d) * std::size_t(m), 0), x(std::size_t(d), 0);
  for (int j = 0; j < d; ++j)
    for (std::size_t r = 0; r < rows[j].size(); ++r)
      for (int c = 0; c < m; ++c)
        if (rows[j][r] >> c & 1u) columns[std::size_t(j) * std::size_t(m) + std::size_t(c)] |= 1u << (31 - r);
  // The differences x_i XOR x_i' of the net are its points, each N times (a linear image).
  for (std::size_t step = 0; step < n; ++step) {
    if (step > 0) {
      const int c = __builtin_ctzll(uint64_t(step));
      for (int j = 0; j < d; ++j) x[std::size_t(j)] ^= columns[std::size_t(j) * std::size_t(m) + std::size_t(c)];
    }
    std::size_t at = 0;
    for (int j = 0; j < d; ++j) {
      const uint32_t v = x[std::size_t(j)];
      const int c = v == 0 ? levels : std::min(levels, __builtin_clz(v));
      at = at * cells + std::size_t(c);
    }
    gains[at] += int64_t(n);
  }
  gainsFromSharedDigits(gains, scratch, d, cells, levels);
}

std::vector<int64_t> netScaledGains(const GeneratorMatrices& rows, int m, int levels) {
  std::vector<int64_t> gains, scratch;
  netScaledGains(rows, m, levels, gains, scratch);
  return gains;
}

namespace {

// Where the k at flat index `at` of {0..levels}^d (axis 0 slowest, the layout of scaledGains)
// sits: its projection (bit j set when k_j > 0) and its level sum k_1 + ... + k_d.
struct LevelPlace {
  unsigned mask = 0;
  int sum = 0;
};
LevelPlace levelPlace(std::size_t at, int d, int levels) {
  LevelPlace place;
  for (int j = d - 1; j >= 0; --j) {
    const int k = int(at % std::size_t(levels + 1));
    at /= std::size_t(levels + 1);
    if (k > 0) place.mask |= 1u << j;
    place.sum += k;
  }
  return place;
}

}  // namespace

std::vector<int> projectionAxes(unsigned mask, int d) {
  std::vector<int> axes;
  for (int j = 0; j < d; ++j)
    if (mask >> j & 1) axes.push_back(j);
  return axes;
}

std::vector<GainProfile> gainProfiles(const SharedDigitHistogram& h, int maxLevelSum) {
  const int d = h.dims();
  if (maxLevelSum < 1 || maxLevelSum > SharedDigitHistogram::kAllDigits)
    throw std::invalid_argument("gainProfiles: level sum outside 1..32");
  const std::vector<int64_t> gains = h.scaledGains(maxLevelSum);
  std::vector<GainProfile> profiles(std::size_t(1) << d);
  for (int mask = 1; mask < (1 << d); ++mask) {
    profiles[mask].axes = projectionAxes(unsigned(mask), d);
    profiles[mask].maxGain.assign(std::size_t(maxLevelSum) + 1, 0.0);
    profiles[mask].meanGain.assign(std::size_t(maxLevelSum) + 1, 0.0);
  }
  std::vector<std::vector<int64_t>> members(std::size_t(1) << d, std::vector<int64_t>(std::size_t(maxLevelSum) + 1, 0));
  std::vector<int> lowestNonzero(std::size_t(1) << d, maxLevelSum + 1);
  const double n = double(h.points());
  for (std::size_t at = 0; at < gains.size(); ++at) {
    const LevelPlace place = levelPlace(at, d, maxLevelSum);
    const unsigned mask = place.mask;
    const int sum = place.sum;
    if (mask == 0 || sum > maxLevelSum) continue;
    GainProfile& p = profiles[mask];
    p.maxGain[sum] = std::max(p.maxGain[sum], double(gains[at]) / n);
    p.meanGain[sum] += double(gains[at]) / n;
    ++members[mask][sum];
    if (gains[at] != 0) lowestNonzero[mask] = std::min(lowestNonzero[mask], sum);
  }
  for (int mask = 1; mask < (1 << d); ++mask) {
    profiles[mask].zeroThrough = lowestNonzero[mask] - 1;
    for (int sum = 0; sum <= maxLevelSum; ++sum)
      if (members[mask][sum]) profiles[mask].meanGain[sum] /= double(members[mask][sum]);
  }
  profiles.erase(profiles.begin());
  std::stable_sort(profiles.begin(), profiles.end(),
                   [](const GainProfile& a, const GainProfile& b) {
                     return a.axes.size() != b.axes.size() ? a.axes.size() < b.axes.size() : a.axes < b.axes;
                   });
  return profiles;
}

double HaarEnergies::projectedSquaredNorm() const {
  CompensatedSum s;
  for (double e : energy) s.add(e);
  return s.value();
}

namespace {

// In place along one axis of `cells` (shape `sides`, C order), n = 2^levels long: the
// unnormalized Haar transform, x[0] the sum of the line and x[2^(k-1) + b] the level-k
// difference (left half minus right half) of interval b.
void haarAlongAxis(std::vector<double>& cells, const std::vector<std::size_t>& sides, int axis) {
  std::size_t stride = 1, outer = 1;
  for (std::size_t j = axis + 1; j < sides.size(); ++j) stride *= sides[j];
  for (int j = 0; j < axis; ++j) outer *= sides[j];
  const std::size_t n = sides[axis];
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t line = 0; line < std::ptrdiff_t(outer * stride); ++line) {
    const std::size_t o = std::size_t(line) / stride, i = std::size_t(line) % stride;
    double* x = cells.data() + o * n * stride + i;
    std::vector<double> work(n), out(n);
    for (std::size_t c = 0; c < n; ++c) work[c] = x[c * stride];
    for (std::size_t half = n / 2; half >= 1; half /= 2) {
      for (std::size_t b = 0; b < half; ++b) {
        out[half + b] = work[2 * b] - work[2 * b + 1];
        work[b] = work[2 * b] + work[2 * b + 1];
      }
    }
    out[0] = work[0];
    for (std::size_t c = 0; c < n; ++c) x[c * stride] = out[c];
  }
}

// Energies of the level blocks of Haar-transformed cell integrals: block 0 = {0}, block k =
// [2^(k-1), 2^k) per axis, weight 2^(k-1) per axis for k >= 1 (1 / the interval's length).
// 1D: levelsB < 0, (levelsA + 1) blocks; 2D: 2^levelsA x 2^levelsB cells, (levelsA + 1) x
// (levelsB + 1) blocks.
std::vector<double> blockEnergies(const std::vector<double>& transformed, int levelsA, int levelsB = -1) {
  const bool plane = levelsB >= 0;
  const std::size_t sideA = std::size_t(1) << levelsA, sideB = plane ? std::size_t(1) << levelsB : 1;
  const std::size_t LA = std::size_t(levelsA) + 1, LB = plane ? std::size_t(levelsB) + 1 : 1;
  auto level = [](std::size_t c) { return c == 0 ? 0 : 64 - __builtin_clzll(uint64_t(c)); };
  std::vector<CompensatedSum> sums(LA * LB);
  for (std::size_t a = 0; a < sideA; ++a)
    for (std::size_t b = 0; b < sideB; ++b) {
      const double t = transformed[a * sideB + b];
      sums[std::size_t(level(a)) * LB + std::size_t(level(b))].add(t * t);
    }
  std::vector<double> energy(sums.size());
  for (std::size_t at = 0; at < sums.size(); ++at) {
    const int ka = int(at / LB), kb = int(at % LB);
    energy[at] = sums[at].value() * std::ldexp(1.0, std::max(ka - 1, 0) + std::max(kb - 1, 0));
  }
  return energy;
}

// The 4 Gauss-Legendre nodes and weights on [-1, 1], from boost's non-negative half.
struct GaussRule4 {
  std::vector<double> node, weight;
  GaussRule4() {
    using Gauss = boost::math::quadrature::gauss<double, 4>;
    for (std::size_t i = 0; i < Gauss::abscissa().size(); ++i) {
      const double x = Gauss::abscissa()[i], w = Gauss::weights()[i];
      node.push_back(x);
      weight.push_back(w);
      if (x != 0) {
        node.push_back(-x);
        weight.push_back(w);
      }
    }
  }
};

// The integral of g over [a0, a0 + ha] x [b0, b0 + hb] by the 4 x 4 rule; maxAbs grows to the
// largest |g| it saw.
double gaussCell(const PlaneFactor& g, const GaussRule4& rule, double a0, double ha, double b0, double hb, double& maxAbs) {
  double sum = 0;
  for (std::size_t p = 0; p < rule.node.size(); ++p)
    for (std::size_t q = 0; q < rule.node.size(); ++q) {
      const double v = g.value(a0 + 0.5 * ha * (1 + rule.node[p]), b0 + 0.5 * hb * (1 + rule.node[q]));
      maxAbs = std::max(maxAbs, std::abs(v));
      sum += rule.weight[p] * rule.weight[q] * v;
    }
  return 0.25 * ha * hb * sum;
}

// A strip cell, thin (ha) along a and long (hb >= ha) along b: the whole's rule against its two
// halves along b, halving on where they differ by more than 1e-3 ha^2 max|g|, to square pieces.
double stripCell(const PlaneFactor& g, const GaussRule4& rule, double a0, double ha, double b0, double hb, double whole,
                 double maxAbs) {
  if (hb <= ha) return whole;
  double seen = maxAbs;
  const double left = gaussCell(g, rule, a0, ha, b0, 0.5 * hb, seen);
  const double right = gaussCell(g, rule, a0, ha, b0 + 0.5 * hb, 0.5 * hb, seen);
  if (std::abs(left + right - whole) <= 1e-3 * ha * ha * seen) return left + right;
  return stripCell(g, rule, a0, ha, b0, 0.5 * hb, left, seen) + stripCell(g, rule, a0, ha, b0 + 0.5 * hb, 0.5 * hb, right, seen);
}

// Energies (fineLevels + 1) x (stripLevels + 1) of g from its integrals over 2^fineLevels cells
// along a times 2^stripLevels along b.
std::vector<double> stripEnergies(const PlaneFactor& g, int fineLevels, int stripLevels) {
  static const GaussRule4 rule;
  const std::size_t na = std::size_t(1) << fineLevels, nb = std::size_t(1) << stripLevels;
  const double ha = 1.0 / double(na), hb = 1.0 / double(nb);
  requireMemory(na * nb, sizeof(double), "a 2D factor's strip cells (" + std::to_string(na) + " x " + std::to_string(nb) + ")");
  std::vector<double> integral(na * nb);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t ia = 0; ia < std::ptrdiff_t(na); ++ia)
    for (std::size_t ib = 0; ib < nb; ++ib) {
      const double a0 = double(ia) * ha, b0 = double(ib) * hb;
      double maxAbs = 0;
      const double whole = gaussCell(g, rule, a0, ha, b0, hb, maxAbs);
      integral[std::size_t(ia) * nb + ib] = stripCell(g, rule, a0, ha, b0, hb, whole, maxAbs);
    }
  haarAlongAxis(integral, {na, nb}, 0);
  haarAlongAxis(integral, {na, nb}, 1);
  return blockEnergies(integral, fineLevels, stripLevels);
}

}  // namespace

CellIntegrals cellIntegrals(const AxisFactor& factor, int levels) {
  if (levels < 0 || levels > 26) throw InputError("owen variance: a 1D factor's energies go to 26 levels, not " + std::to_string(levels));
  using Gauss = boost::math::quadrature::gauss<double, 16>;
  const std::size_t boxes = std::size_t(1) << levels;
  const double h = 1.0 / double(boxes);
  requireMemory(boxes, sizeof(double), "a 1D factor's cell integrals (" + std::to_string(levels) + " levels)");
  std::vector<double> breaks = factor.breakpoints;
  std::sort(breaks.begin(), breaks.end());
  CellIntegrals c;
  c.integral.resize(boxes);
  CompensatedSum residual;
  for (std::size_t b = 0; b < boxes; ++b) {
    const double lo = double(b) * h, hi = double(b + 1) * h;
    const double centre = factor.value(lo + 0.5 * h);
    // Pieces of the box between breakpoints: the quadrature is exact on each polynomial piece.
    double offset = 0, squared = 0;  // integrals of g - centre and (g - centre)^2
    const auto piece = [&](double from, double to) {
      offset += Gauss::integrate([&](double x) { return factor.value(x) - centre; }, from, to);
      squared += Gauss::integrate([&](double x) { const double e = factor.value(x) - centre; return e * e; }, from, to);
    };
    double start = lo;
    for (auto it = std::upper_bound(breaks.begin(), breaks.end(), lo); it != breaks.end() && *it < hi; ++it) {
      piece(start, *it);
      start = *it;
    }
    piece(start, hi);
    c.integral[b] = centre * h + offset;
    residual.add(std::max(0.0, squared - offset * offset / h));
  }
  c.residual = residual.value();
  return c;
}

CellIntegrals cellIntegrals(const PlaneFactor& factor, int levels) {
  if (levels < 0 || levels > kPlaneSquareLevels)
    throw InputError("owen variance: a 2D factor's square grid goes to " + std::to_string(kPlaneSquareLevels) +
                     " levels per axis (4^levels cells; past them, deep strips), not " + std::to_string(levels));
  static const GaussRule4 rule;
  const std::vector<double>& node = rule.node;
  const std::vector<double>& weight = rule.weight;
  const std::size_t side = std::size_t(1) << levels;
  const double h = 1.0 / double(side);
  requireMemory(side * side, sizeof(double),
                "a 2D factor's cell integrals (" + std::to_string(side) + " x " + std::to_string(side) + ", " +
                    std::to_string(levels) + " levels)");
  CellIntegrals c;
  c.integral.resize(side * side);
  std::vector<double> rowResidual(side);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < std::ptrdiff_t(side); ++ia) {
    CompensatedSum rowSum;
    for (std::size_t ib = 0; ib < side; ++ib) {
      const double ca = (double(ia) + 0.5) * h, cb = (double(ib) + 0.5) * h;
      const double centre = factor.value(ca, cb);
      double offset = 0, squared = 0;
      for (std::size_t p = 0; p < node.size(); ++p)
        for (std::size_t q = 0; q < node.size(); ++q) {
          const double e = factor.value(ca + 0.5 * h * node[p], cb + 0.5 * h * node[q]) - centre;
          const double w = weight[p] * weight[q] * 0.25 * h * h;
          offset += w * e;
          squared += w * e * e;
        }
      c.integral[std::size_t(ia) * side + ib] = centre * h * h + offset;
      rowSum.add(std::max(0.0, squared - offset * offset / (h * h)));
    }
    rowResidual[std::size_t(ia)] = rowSum.value();
  }
  CompensatedSum residual;
  for (double r : rowResidual) residual.add(r);  // rows in order: the same sum on any thread count
  c.residual = residual.value();
  return c;
}

HaarEnergies haarEnergies(const AxisFactor& factor, int axis, int levels) {
  CellIntegrals c = cellIntegrals(factor, levels);
  HaarEnergies e;
  e.axes = {axis};
  e.levels = levels;
  e.residual = c.residual;
  haarAlongAxis(c.integral, {std::size_t(1) << levels}, 0);
  e.mean = c.integral[0];
  e.energy = blockEnergies(c.integral, levels);
  return e;
}

HaarEnergies haarEnergies(const PlaneFactor& factor, int axisA, int axisB, int levels) {
  if (axisA == axisB) throw InputError("haarEnergies: a plane factor needs two different axes");
  CellIntegrals c = cellIntegrals(factor, levels);
  const std::size_t side = std::size_t(1) << levels;
  HaarEnergies e;
  e.axes = {axisA, axisB};
  e.levels = levels;
  e.residual = c.residual;
  haarAlongAxis(c.integral, {side, side}, 0);
  haarAlongAxis(c.integral, {side, side}, 1);
  e.mean = c.integral[0];
  e.energy = blockEnergies(c.integral, levels, levels);
  return e;
}

HaarEnergies haarEnergies(const PlaneFactor& factor, int axisA, int axisB, int levels, const DeepLevels& deep) {
  if (!deep.enabled()) return haarEnergies(factor, axisA, axisB, levels);
  if (deep.levels <= levels || deep.levels > 26)
    throw InputError("owen variance: deep energies go past the square's " + std::to_string(levels) + " levels, to at most 26, not " +
                     std::to_string(deep.levels));
  if (deep.strip < 0 || deep.strip > levels)
    throw InputError("owen variance: a deep strip is 0.." + std::to_string(levels) + " levels wide (the square's), not " +
                     std::to_string(deep.strip));
  if (deep.levels + deep.strip > 24)
    throw InputError("owen variance: a deep strip of 2^" + std::to_string(deep.levels) + " x 2^" + std::to_string(deep.strip) +
                     " cells (" + std::to_string(deep.levels) + " levels, " + std::to_string(deep.strip) +
                     " wide) is more than 2^24 cells: a 2D factor's deep energies need levels + strip <= 24");
  const HaarEnergies square = haarEnergies(factor, axisA, axisB, levels);
  const std::vector<double> alongA = stripEnergies(factor, deep.levels, deep.strip);
  const PlaneFactor swapped{[&factor](double b, double a) { return factor.value(a, b); }};
  const std::vector<double> alongB = stripEnergies(swapped, deep.levels, deep.strip);
  const std::size_t L = std::size_t(deep.levels) + 1, S = std::size_t(levels) + 1, W = std::size_t(deep.strip) + 1;
  HaarEnergies e;
  e.axes = {axisA, axisB};
  e.levels = deep.levels;
  e.mean = square.mean;
  e.energy.assign(L * L, 0.0);
  e.known.assign(L * L, 0);
  CompensatedSum stripOnly;  // known now, above the square: taken out of the square's residual
  for (std::size_t ka = 0; ka < L; ++ka)
    for (std::size_t kb = 0; kb < L; ++kb) {
      double value = 0;
      if (ka < S && kb < S) {
        value = square.energy[ka * S + kb];
      } else if (kb < W) {
        value = alongA[ka * W + kb];
        stripOnly.add(value);
      } else if (ka < W) {
        value = alongB[kb * W + ka];
        stripOnly.add(value);
      } else {
        continue;
      }
      e.energy[ka * L + kb] = value;
      e.known[ka * L + kb] = 1;
    }
  // The two quadratures differ by their errors at edges; a residual cannot be negative.
  e.residual = std::max(0.0, square.residual - stripOnly.value());
  return e;
}

HaarEnergies haarEnergies(const Integrand& factor, const std::vector<int>& axes, int levels, const DeepLevels& deep) {
  if (!deep.enabled()) return haarEnergies(factor, axes, levels);
  if (factor.dims() == 1 && axes.size() == 1) return haarEnergies(factor, axes, deep.levels);
  if (factor.dims() != int(axes.size()) || axes.size() != 2) return haarEnergies(factor, axes, levels);  // its error
  return haarEnergies(integrandPlaneFactor(factor), axes[0], axes[1], levels, deep);
}

void checkIntegrandFactor(const Integrand& factor, const std::vector<int>& axes) {
  if (factor.dims() != int(axes.size()) || axes.empty() || axes.size() > 2)
    throw InputError("factor " + factor.describe() + " is " + std::to_string(factor.dims()) + "-dimensional, read on " +
                     std::to_string(axes.size()) + " axes (a factor reads 1 or 2)");
}

AxisFactor integrandAxisFactor(const Integrand& factor) {
  return AxisFactor{[&factor](double x) { return factor.eval(&x); }, {}};
}

PlaneFactor integrandPlaneFactor(const Integrand& factor) {
  return PlaneFactor{[&factor](double a, double b) {
    const double x[2] = {a, b};
    return factor.eval(x);
  }};
}

HaarEnergies haarEnergies(const Integrand& factor, const std::vector<int>& axes, int levels) {
  checkIntegrandFactor(factor, axes);
  if (axes.size() == 1) return haarEnergies(integrandAxisFactor(factor), axes[0], levels);
  return haarEnergies(integrandPlaneFactor(factor), axes[0], axes[1], levels);
}

ProductEnergies productEnergies(const std::vector<HaarEnergies>& energies, int d) {
  if (energies.empty()) throw InputError("owenScrambledVariance: no factors");
  const int levels = energies[0].levels;
  std::vector<int> owner(d, -1);  // the factor that reads each axis
  for (std::size_t f = 0; f < energies.size(); ++f) {
    if (energies[f].levels != levels)
      throw InputError("owenScrambledVariance: the factors' energies have different levels");
    for (int axis : energies[f].axes) {
      if (axis < 0 || axis >= d || owner[axis] >= 0)
        throw InputError("owenScrambledVariance: the factors' axes are not a partition of 0.." +
                                    std::to_string(d - 1) + " (axis " + std::to_string(axis) + ")");
      owner[axis] = int(f);
    }
  }
  for (int j = 0; j < d; ++j)
    if (owner[j] < 0) throw InputError("owenScrambledVariance: no factor reads axis " + std::to_string(j));
  ProductEnergies p;
  p.dims = d;
  p.levels = levels;
  const std::size_t L1 = std::size_t(levels) + 1;
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= L1;
  p.energy.assign(total, 0.0);
  std::vector<int> k(d, 0);
  for (std::size_t at = 0; at < total; ++at) {
    std::size_t rest = at;
    for (int j = d - 1; j >= 0; --j) {
      k[j] = int(rest % L1);
      rest /= L1;
    }
    double product = 1;
    bool known = true;
    for (const HaarEnergies& e : energies) {
      std::size_t index = 0;
      for (int axis : e.axes) index = index * L1 + std::size_t(k[axis]);
      product *= e.energy[index];
      known = known && e.isKnown(index);
    }
    p.energy[at] = known ? product : 0.0;
    if (!known) {
      if (p.known.empty()) p.known.assign(total, 1);
      p.known[at] = 0;
    }
  }
  // Where a factor's energy is not known (above `levels`, or off its deep strips) Gamma = 1:
  // sum_f (prod_{g<f} K_g) residual_f (prod_{g>f} ||g||^2), K_g the known part of ||g||^2,
  // every factor >= 0.
  CompensatedSum above;
  for (std::size_t f = 0; f < energies.size(); ++f) {
    double term = energies[f].residual;
    for (std::size_t g = 0; g < f; ++g) term *= energies[g].projectedSquaredNorm();
    for (std::size_t g = f + 1; g < energies.size(); ++g) term *= energies[g].projectedSquaredNorm() + energies[g].residual;
    above.add(term);
  }
  p.aboveLevels = above.value();
  return p;
}

ProductEnergies truncatedProductEnergies(const ProductEnergies& f, int levels) {
  if (levels < 1 || levels > f.levels)
    throw InputError("truncatedProductEnergies: " + std::to_string(levels) + " levels from energies to " + std::to_string(f.levels));
  if (levels == f.levels) return f;
  const std::size_t from = std::size_t(f.levels) + 1, to = std::size_t(levels) + 1;
  std::size_t total = 1;
  for (int j = 0; j < f.dims; ++j) total *= to;
  ProductEnergies t;
  t.dims = f.dims;
  t.levels = levels;
  t.energy.assign(total, 0.0);
  if (!f.known.empty()) t.known.assign(total, 1);
  CompensatedSum moved;
  moved.add(f.aboveLevels);
  for (std::size_t at = 0; at < f.energy.size(); ++at) {
    std::size_t rest = at, inner = 0, scale = 1;
    bool inside = true;
    for (int j = f.dims - 1; j >= 0; --j) {
      const std::size_t k = rest % from;
      rest /= from;
      inside = inside && k < to;
      inner += k * scale;
      scale *= to;
    }
    if (!inside) {
      moved.add(f.energy[at]);
      continue;
    }
    t.energy[inner] = f.energy[at];
    if (!f.known.empty()) t.known[inner] = f.known[at];
  }
  t.aboveLevels = moved.value();
  return t;
}

double ProductEnergies::varianceOfF() const {
  CompensatedSum s;
  for (std::size_t at = 1; at < energy.size(); ++at) s.add(energy[at]);
  s.add(aboveLevels);
  return s.value();
}

namespace {

void checkSizes(const std::vector<int64_t>& scaledGains, const ProductEnergies& f) {
  if (scaledGains.size() != f.energy.size())
    throw InputError("owenScrambledVariance: " + std::to_string(scaledGains.size()) + " gains for " +
                     std::to_string(f.energy.size()) + " energies (levels differ)");
}

// The energies at an unknown k count at gain 1 in aboveLevels, so a gain other than 1 there would
// be silently wrong: refuse it, naming k.
void checkUnknownGain(const std::vector<int64_t>& scaledGains, std::size_t points, const ProductEnergies& f,
                      std::size_t at) {
  if (f.known.empty() || f.known[at] || scaledGains[at] == int64_t(points)) return;
  std::string k;
  std::size_t rest = at;
  for (int j = 0; j < f.dims; ++j) {
    k = std::to_string(rest % std::size_t(f.levels + 1)) + (j ? "," : "") + k;
    rest /= std::size_t(f.levels + 1);
  }
  throw InputError("owenScrambledVariance: the gain at levels (" + k + ") is " +
                   std::to_string(double(scaledGains[at]) / double(points)) +
                   ", not 1, where the energies are not known: this set's pairs share more digits than the deep "
                   "strips cover (widen them)");
}

// The deepest shared digits of h must be below the energies' levels, or the gains above them
// would be taken as 1.
void checkLevelsReach(const SharedDigitHistogram& h, const ProductEnergies& product) {
  if (product.dims != h.dims())
    throw InputError("owenScrambledVariance: " + std::to_string(product.dims) + "-dimensional energies for a " +
                     std::to_string(h.dims()) + "-dimensional set");
  for (int j = 0; j < h.dims(); ++j)
    if (product.levels < h.deepestSharedDigits(j) + 1)
      throw InputError("owenScrambledVariance: axis " + std::to_string(j) + " has distinct points sharing " +
                                  std::to_string(h.deepestSharedDigits(j)) + " digits; energies to " +
                                  std::to_string(product.levels) + " levels do not reach past them (need " +
                                  std::to_string(h.deepestSharedDigits(j) + 1) + ")");
}

}  // namespace

double owenScrambledVariance(const std::vector<int64_t>& scaledGains, std::size_t points, const ProductEnergies& f) {
  checkSizes(scaledGains, f);
  const double n = double(points);
  CompensatedSum sum;
  for (std::size_t at = 1; at < scaledGains.size(); ++at) {  // at = 0 is k = 0, the constant
    checkUnknownGain(scaledGains, points, f, at);
    if (scaledGains[at] != 0) sum.add(double(scaledGains[at]) / n * f.energy[at]);
  }
  sum.add(f.aboveLevels);
  return sum.value() / n;
}

OwenVarianceParts owenScrambledVarianceParts(const std::vector<int64_t>& scaledGains, std::size_t points,
                                             const ProductEnergies& f) {
  checkSizes(scaledGains, f);
  const double n = double(points);
  const std::size_t sums = std::size_t(f.dims * f.levels + 1);
  std::vector<std::vector<CompensatedSum>> sum(std::size_t(1) << f.dims, std::vector<CompensatedSum>(sums));
  for (std::size_t at = 1; at < scaledGains.size(); ++at) {
    checkUnknownGain(scaledGains, points, f, at);
    if (scaledGains[at] == 0) continue;
    const LevelPlace place = levelPlace(at, f.dims, f.levels);
    sum[place.mask][std::size_t(place.sum)].add(double(scaledGains[at]) / n * f.energy[at]);
  }
  OwenVarianceParts parts;
  parts.dims = f.dims;
  parts.levels = f.levels;
  parts.part.assign(sum.size(), std::vector<double>(sums, 0.0));
  for (std::size_t mask = 0; mask < sum.size(); ++mask)
    for (std::size_t s = 0; s < sums; ++s) parts.part[mask][s] = sum[mask][s].value() / n;
  parts.aboveLevels = f.aboveLevels / n;
  return parts;
}

OwenVarianceParts owenScrambledVarianceParts(const SharedDigitHistogram& h, const ProductEnergies& f) {
  checkLevelsReach(h, f);
  return owenScrambledVarianceParts(h.scaledGains(f.levels), h.points(), f);
}

double OwenVarianceParts::ofProjection(unsigned mask) const {
  CompensatedSum sum;
  for (double v : part.at(mask)) sum.add(v);
  return sum.value();
}

double OwenVarianceParts::total() const {
  CompensatedSum sum;
  for (const auto& byLevel : part)
    for (double v : byLevel) sum.add(v);
  sum.add(aboveLevels);
  return sum.value();
}

double owenScrambledVariance(const SharedDigitHistogram& h, const ProductEnergies& product) {
  checkLevelsReach(h, product);
  return owenScrambledVariance(h.scaledGains(product.levels), h.points(), product);
}

double owenScrambledVariance(const SharedDigitHistogram& h, const std::vector<HaarEnergies>& energies) {
  return owenScrambledVariance(h, productEnergies(energies, h.dims()));
}

}  // namespace anisamp
