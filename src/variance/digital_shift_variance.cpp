#include "variance/digital_shift_variance.h"

#include <cmath>
#include <string>

#include "core/compensated_sum.h"
#include "core/error.h"
#include "samplers/randomization.h"
#include "variance/owen_variance.h"

namespace anisamp {

namespace {

// In place, unnormalized: x_k <- sum_c x_c (-1)^popcount(k & c), length a power of two. A 2D
// table with index (a << L) | b transforms as one line: XOR of indices is XOR per axis.
void walshHadamard(std::vector<double>& x) {
  const std::size_t n = x.size();
  for (std::size_t half = 1; half < n; half *= 2) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t block = 0; block < std::ptrdiff_t(n / (2 * half)); ++block) {
      double* p = x.data() + std::size_t(block) * 2 * half;
      for (std::size_t i = 0; i < half; ++i) {
        const double a = p[i], b = p[i + half];
        p[i] = a + b;
        p[i + half] = a - b;
      }
    }
  }
}

}  // namespace

std::vector<int> axesOfEnergy(const Integrand& f) {
  const int d = f.dims();
  if (d < 1 || d > 8) throw InputError("digital-shift variance: " + f.describe() + " has " + std::to_string(d) + " dimensions (1..8)");
  unsigned used = 0;
  for (unsigned mask = 1; mask < (1u << d); ++mask)
    if (f.energyOnSupport(mask)) used |= mask;
  std::vector<int> axes;
  for (int j = 0; j < d; ++j)
    if (used & (1u << j)) axes.push_back(j);
  if (axes.empty()) axes.push_back(0);  // a constant: any one axis (its table is 0)
  return axes;
}

DyadicAutocorrelation dyadicAutocorrelation(const Integrand& f, int levels) {
  DyadicAutocorrelation c;
  c.axes = axesOfEnergy(f);
  if (c.axes.size() > 2)
    throw InputError("digital-shift variance: " + f.describe() + " depends on " + std::to_string(c.axes.size()) +
                     " axes; its dyadic autocorrelation is tabulated on one or two (a 2D integrand, or an embed of one)");
  const bool plane = c.axes.size() == 2;
  c.levels = levels > 0 ? levels : plane ? kDigitalShiftLevels2D : kDigitalShiftLevels1D;
  if (c.levels > (plane ? kPlaneSquareLevels : 26))
    throw InputError("digital-shift variance: " + std::to_string(c.levels) + " levels per axis is more than the " +
                     std::to_string(plane ? kPlaneSquareLevels : 26) + " a " + (plane ? "2D" : "1D") + " table takes");
  // f read on its axes; it is constant along the others, which sit at 0.5.
  const int d = f.dims();
  const std::vector<int> axes = c.axes;
  CellIntegrals cells;
  if (plane) {
    cells = cellIntegrals(PlaneFactor{[&f, d, axes](double a, double b) {
                            double x[8];
                            for (int j = 0; j < d; ++j) x[j] = 0.5;
                            x[axes[0]] = a;
                            x[axes[1]] = b;
                            return f.eval(x);
                          }},
                          c.levels);
  } else {
    cells = cellIntegrals(AxisFactor{[&f, d, axes](double a) {
                            double x[8];
                            for (int j = 0; j < d; ++j) x[j] = 0.5;
                            x[axes[0]] = a;
                            return f.eval(x);
                          },
                                     {}},
                          c.levels);
  }
  c.residual = cells.residual;
  // Cell means g_c; Walsh coefficients G = WHT(g) / M; C - mean^2 = WHT(G^2 without G_0): the
  // mean's square taken out before the pairs are summed, so tiny variances do not cancel
  // against it.
  std::vector<double>& g = cells.integral;
  const double M = double(g.size());
  for (double& v : g) v *= M;
  walshHadamard(g);
  c.mean = g[0] / M;
  for (double& v : g) v = (v / M) * (v / M);
  g[0] = 0;
  walshHadamard(g);
  c.table = std::move(g);
  return c;
}

DigitalShiftVariance digitalShiftVariance(const PointSet& sets, const DyadicAutocorrelation& c) {
  const std::size_t n = sets.points(), d = sets.dims();
  if (n == 0) throw InputError("digital-shift variance: no points");
  if (n > kMaxDigitalShiftPoints)
    throw InputError("digital-shift variance: " + std::to_string(n) + " points is more than the pair sum takes (" +
                     std::to_string(kMaxDigitalShiftPoints) + ")");
  for (int a : c.axes)
    if (a < 0 || std::size_t(a) >= d)
      throw InputError("digital-shift variance: the integrand reads axis " + std::to_string(a) + " of " + std::to_string(d) + "D points");
  const int L = c.levels, shift = 32 - L;
  const bool plane = c.axes.size() == 2;
  DigitalShiftVariance out;
  out.levels = L;
  out.resolution = c.residual / double(n);
  if (n > (std::size_t(1) << (L - 1)))
    out.warning = std::to_string(n) + " points on a table of 2^" + std::to_string(L) +
                  " cells per axis: the part past the table is an estimate, not exact (a net of N points needs "
                  "2^L > N, --xor-levels)";
  std::vector<uint32_t> cell(n);
  std::vector<double> rows(n);
  for (std::size_t s = 0; s < sets.sets(); ++s) {
    const double* p = sets.set(s);
    // Each point's cell index on the table's axes: the top L digits per axis, first axis high.
    for (std::size_t i = 0; i < n; ++i) {
      uint32_t index = binaryDigits32(p[i * d + std::size_t(c.axes[0])]) >> shift;
      if (plane) index = (index << L) | (binaryDigits32(p[i * d + std::size_t(c.axes[1])]) >> shift);
      cell[i] = index;
    }
    // sum_{i,i'} C(x_i XOR x_i') = n C(0) + 2 sum_{i < i'}; one compensated sum per row, the
    // rows added in order.
#pragma omp parallel for schedule(dynamic, 16)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      CompensatedSum row;
      const uint32_t ci = cell[std::size_t(i)];
      for (std::size_t j = std::size_t(i) + 1; j < n; ++j) row.add(c.table[ci ^ cell[j]]);
      rows[std::size_t(i)] = row.value();
    }
    CompensatedSum total;
    for (double r : rows) total.add(2.0 * r);
    total.add(double(n) * c.table[0]);
    out.perSet.push_back(total.value() / (double(n) * double(n)) + out.resolution);
  }
  CompensatedSum mean;
  for (double v : out.perSet) mean.add(v);
  out.variance = mean.value() / double(out.perSet.size());
  if (out.perSet.size() > 1) {
    CompensatedSum squares;
    for (double v : out.perSet) squares.add((v - out.variance) * (v - out.variance));
    out.standardError = std::sqrt(squares.value() / double(out.perSet.size() - 1) / double(out.perSet.size()));
  }
  return out;
}

}  // namespace anisamp
