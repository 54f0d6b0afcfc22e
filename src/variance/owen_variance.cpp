#include "variance/owen_variance.h"

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/compensated_sum.h"
#include "core/error.h"

namespace anisamp {

namespace {

constexpr int kCells = SharedDigitHistogram::kAllDigits + 1;

// Coordinates of set 0 as 32-bit binary fractions, point-major.
std::vector<uint32_t> binaryDigits(const PointSet& points) {
  const std::size_t n = points.points();
  const int d = int(points.dims());
  std::vector<uint32_t> digits(n * std::size_t(d));
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) digits[i * d + j] = uint32_t(uint64_t(points.at(0, i, j) * 4294967296.0));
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

std::size_t SharedDigitHistogram::cell(const std::vector<int>& c) const {
  std::size_t at = 0;
  for (int j = 0; j < dims_; ++j) at = at * kCells + std::size_t(c[j]);
  return at;
}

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

std::vector<int64_t> SharedDigitHistogram::scaledGains(int levels) const {
  if (levels < 0 || levels > kAllDigits) throw std::invalid_argument("owen gains: levels outside 0..32");
  // Transform one axis at a time: out[k] = sum_c w_k(c) in[c] = (sum_{c >= k} in[c]) - in[k-1].
  std::vector<int64_t> current = counts_;
  std::vector<std::size_t> sizes(dims_, kCells);
  for (int axis = 0; axis < dims_; ++axis) {
    std::size_t outer = 1, inner = 1;
    for (int j = 0; j < axis; ++j) outer *= sizes[j];
    for (int j = axis + 1; j < dims_; ++j) inner *= sizes[j];
    const std::size_t from = sizes[axis], to = std::size_t(levels) + 1;
    std::vector<int64_t> next(outer * to * inner);
    std::vector<int64_t> suffix(from + 1);
    for (std::size_t o = 0; o < outer; ++o)
      for (std::size_t i = 0; i < inner; ++i) {
        suffix[from] = 0;
        for (std::size_t c = from; c-- > 0;) suffix[c] = suffix[c + 1] + current[(o * from + c) * inner + i];
        for (std::size_t k = 0; k < to; ++k)
          next[(o * to + k) * inner + i] = suffix[k] - (k > 0 ? current[(o * from + k - 1) * inner + i] : 0);
      }
    current.swap(next);
    sizes[axis] = to;
  }
  return current;
}

std::vector<GainProfile> gainProfiles(const SharedDigitHistogram& h, int maxLevelSum) {
  const int d = h.dims();
  if (maxLevelSum < 1 || maxLevelSum > SharedDigitHistogram::kAllDigits)
    throw std::invalid_argument("gainProfiles: level sum outside 1..32");
  const std::vector<int64_t> gains = h.scaledGains(maxLevelSum);
  std::vector<GainProfile> profiles(std::size_t(1) << d);
  for (int mask = 1; mask < (1 << d); ++mask) {
    for (int j = 0; j < d; ++j)
      if (mask >> j & 1) profiles[mask].axes.push_back(j);
    profiles[mask].maxGain.assign(std::size_t(maxLevelSum) + 1, 0.0);
    profiles[mask].meanGain.assign(std::size_t(maxLevelSum) + 1, 0.0);
  }
  std::vector<std::vector<int64_t>> members(std::size_t(1) << d, std::vector<int64_t>(std::size_t(maxLevelSum) + 1, 0));
  std::vector<int> lowestNonzero(std::size_t(1) << d, maxLevelSum + 1);
  const double n = double(h.points());
  for (std::size_t at = 0; at < gains.size(); ++at) {
    std::size_t rest = at;
    int mask = 0, sum = 0;
    for (int j = d - 1; j >= 0; --j) {
      const int k = int(rest % std::size_t(maxLevelSum + 1));
      rest /= std::size_t(maxLevelSum + 1);
      if (k > 0) mask |= 1 << j;
      sum += k;
    }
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
  double s = mean * mean;
  for (std::size_t k = 1; k < detail.size(); ++k) s += detail[k];
  return s;
}

HaarEnergies haarEnergies(const AxisFactor& factor, int levels) {
  if (levels < 0 || levels > 26) throw std::invalid_argument("haarEnergies: levels outside 0..26");
  using Gauss = boost::math::quadrature::gauss<double, 16>;
  const std::size_t boxes = std::size_t(1) << levels;
  const double h = 1.0 / double(boxes);
  std::vector<double> breaks = factor.breakpoints;
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> integral(boxes);
  CompensatedSum residual;
  for (std::size_t b = 0; b < boxes; ++b) {
    const double lo = double(b) * h, hi = double(b + 1) * h;
    const double centre = factor.value(lo + 0.5 * h);
    // Pieces of the box between breakpoints: the quadrature is exact on each polynomial piece.
    std::vector<double> ends{lo};
    for (auto it = std::upper_bound(breaks.begin(), breaks.end(), lo); it != breaks.end() && *it < hi; ++it)
      ends.push_back(*it);
    ends.push_back(hi);
    double offset = 0, squared = 0;  // integrals of g - centre and (g - centre)^2
    for (std::size_t p = 0; p + 1 < ends.size(); ++p) {
      offset += Gauss::integrate([&](double x) { return factor.value(x) - centre; }, ends[p], ends[p + 1]);
      squared += Gauss::integrate([&](double x) { const double e = factor.value(x) - centre; return e * e; },
                                  ends[p], ends[p + 1]);
    }
    integral[b] = centre * h + offset;
    residual.add(std::max(0.0, squared - offset * offset / h));
  }
  HaarEnergies e;
  e.detail.assign(std::size_t(levels) + 1, 0.0);
  e.residual = residual.value();
  // Level k's detail on an interval B of length 2^-(k-1) with halves L, R: (I_L - I_R)^2 / |B|.
  for (int k = levels; k >= 1; --k) {
    const std::size_t parents = std::size_t(1) << (k - 1);
    CompensatedSum detail;
    for (std::size_t b = 0; b < parents; ++b) {
      const double d = integral[2 * b] - integral[2 * b + 1];
      detail.add(d * d * double(parents));
      integral[b] = integral[2 * b] + integral[2 * b + 1];
    }
    e.detail[k] = detail.value();
  }
  e.mean = integral[0];
  return e;
}

double owenScrambledVariance(const SharedDigitHistogram& h, const std::vector<HaarEnergies>& energies) {
  const int d = h.dims();
  if (int(energies.size()) != d)
    throw std::invalid_argument("owenScrambledVariance: " + std::to_string(energies.size()) + " factors for " +
                                std::to_string(d) + " axes");
  const int levels = int(energies[0].detail.size()) - 1;
  for (int j = 0; j < d; ++j) {
    if (int(energies[j].detail.size()) - 1 != levels)
      throw std::invalid_argument("owenScrambledVariance: the factors' energies have different levels");
    if (levels < h.deepestSharedDigits(j) + 1)
      throw std::invalid_argument("owenScrambledVariance: axis " + std::to_string(j) + " has distinct points sharing " +
                                  std::to_string(h.deepestSharedDigits(j)) + " digits; energies to " +
                                  std::to_string(levels) + " levels do not reach past them (need " +
                                  std::to_string(h.deepestSharedDigits(j) + 1) + ")");
  }
  const std::vector<int64_t> gains = h.scaledGains(levels);
  const double n = double(h.points());
  CompensatedSum sum;
  std::vector<int> k(d, 0);
  for (std::size_t at = 0; at < gains.size(); ++at) {
    std::size_t rest = at;
    double product = 1;
    bool constant = true;
    for (int j = d - 1; j >= 0; --j) {
      k[j] = int(rest % std::size_t(levels + 1));
      rest /= std::size_t(levels + 1);
      product *= k[j] == 0 ? energies[j].mean * energies[j].mean : energies[j].detail[k[j]];
      constant = constant && k[j] == 0;
    }
    if (!constant && gains[at] != 0) sum.add(double(gains[at]) / n * product);
  }
  // Above `levels` on any axis Gamma = 1: sum_j (prod_{i<j} ||P_levels g_i||^2) residual_j
  // (prod_{i>j} ||g_i||^2), every factor >= 0.
  for (int j = 0; j < d; ++j) {
    double term = energies[j].residual;
    for (int i = 0; i < j; ++i) term *= energies[i].projectedSquaredNorm();
    for (int i = j + 1; i < d; ++i) term *= energies[i].projectedSquaredNorm() + energies[i].residual;
    sum.add(term);
  }
  return sum.value() / n;
}

}  // namespace anisamp
