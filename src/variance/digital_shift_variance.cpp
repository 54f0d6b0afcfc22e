#include "variance/digital_shift_variance.h"

#include <algorithm>
#include <cmath>
#include <utility>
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

namespace {

int checkedLevels(int levels, bool plane, const std::string& what) {
  const int L = levels > 0 ? levels : plane ? kDigitalShiftLevels2D : kDigitalShiftLevels1D;
  if (L > (plane ? kPlaneSquareLevels : 26))
    throw InputError("digital-shift variance: " + what + ": " + std::to_string(L) + " levels per axis is more than the " +
                     std::to_string(plane ? kPlaneSquareLevels : 26) + " a " + (plane ? "2D" : "1D") + " table takes");
  return L;
}

// The table from the cell integrals: cell means g_c; Walsh coefficients G = WHT(g) / M;
// C - mean^2 = WHT(G^2 without G_0): the mean's square taken out before the pairs are summed,
// so tiny variances do not cancel against it.
DyadicAutocorrelation fromCells(CellIntegrals cells, std::vector<int> axes, int levels) {
  DyadicAutocorrelation c;
  c.axes = std::move(axes);
  c.levels = levels;
  c.residual = cells.residual;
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

}  // namespace

DyadicAutocorrelation dyadicAutocorrelation(const Integrand& f, int levels) {
  const std::vector<int> axes = axesOfEnergy(f);
  if (axes.size() > 2)
    throw InputError("digital-shift variance: " + f.describe() + " depends on " + std::to_string(axes.size()) +
                     " axes; its dyadic autocorrelation is tabulated on one or two (a 2D integrand, or an embed of one)");
  // f read on its axes; it is constant along the others, which sit at 0.5.
  const int d = f.dims();
  if (axes.size() == 2)
    return dyadicAutocorrelation(PlaneFactor{[&f, d, axes](double a, double b) {
                                   double x[8];
                                   for (int j = 0; j < d; ++j) x[j] = 0.5;
                                   x[axes[0]] = a;
                                   x[axes[1]] = b;
                                   return f.eval(x);
                                 }},
                                 axes[0], axes[1], checkedLevels(levels, true, f.describe()));
  return dyadicAutocorrelation(AxisFactor{[&f, d, axes](double a) {
                                 double x[8];
                                 for (int j = 0; j < d; ++j) x[j] = 0.5;
                                 x[axes[0]] = a;
                                 return f.eval(x);
                               },
                                          {}},
                               axes[0], checkedLevels(levels, false, f.describe()));
}

DyadicAutocorrelation dyadicAutocorrelation(const AxisFactor& g, int axis, int levels) {
  const int L = checkedLevels(levels, false, "a 1D factor");
  return fromCells(cellIntegrals(g, L), {axis}, L);
}

DyadicAutocorrelation dyadicAutocorrelation(const PlaneFactor& g, int axisA, int axisB, int levels) {
  if (axisA == axisB) throw InputError("digital-shift variance: a 2D factor read twice on axis " + std::to_string(axisA));
  const int L = checkedLevels(levels, true, "a 2D factor");
  return fromCells(cellIntegrals(g, L), {axisA, axisB}, L);
}

DyadicAutocorrelation dyadicAutocorrelation(const Integrand& factor, const std::vector<int>& axes, int levels) {
  checkIntegrandFactor(factor, axes);
  if (axes.size() == 1) return dyadicAutocorrelation(integrandAxisFactor(factor), axes[0], levels);
  return dyadicAutocorrelation(integrandPlaneFactor(factor), axes[0], axes[1], levels);
}

namespace {

// prod_k (a_k + b_k) - prod_k a_k, term by term (A <- A (a + b) + B b, B <- B a): no
// cancellation between the products when the b_k are small against the a_k.
template <typename Terms>
double productExcess(std::size_t count, Terms terms) {
  double A = 0, B = 1;
  for (std::size_t k = 0; k < count; ++k) {
    const auto [a, b] = terms(k);
    A = A * (a + b) + B * b;
    B *= a;
  }
  return A;
}

}  // namespace

double DyadicProduct::mean() const {
  double m = 1;
  for (const DyadicAutocorrelation& g : factors) m *= g.mean;
  return m;
}

double DyadicProduct::residual() const {
  // ||g||^2 = ||P_L g||^2 + residual, ||P_L g||^2 = mean^2 + C'(0).
  return productExcess(factors.size(), [this](std::size_t k) {
    const DyadicAutocorrelation& g = factors[k];
    return std::pair<double, double>{g.mean * g.mean + g.table[0], g.residual};
  });
}

DigitalShiftVariance digitalShiftVariance(const PointSet& sets, const DyadicAutocorrelation& c) {
  return digitalShiftVariance(sets, DyadicProduct{{c}, 1.0});
}

DigitalShiftVariance digitalShiftVariance(const PointSet& sets, const DyadicProduct& f) {
  const std::size_t n = sets.points(), d = sets.dims();
  if (n == 0) throw InputError("digital-shift variance: no points");
  if (f.factors.empty()) throw InputError("digital-shift variance: a product of no factors");
  if (n > kMaxDigitalShiftPoints)
    throw InputError("digital-shift variance: " + std::to_string(n) + " points is more than the pair sum takes (" +
                     std::to_string(kMaxDigitalShiftPoints) + ")");
  unsigned used = 0;
  int L = 32;
  for (const DyadicAutocorrelation& c : f.factors) {
    for (int a : c.axes) {
      if (a < 0 || std::size_t(a) >= d)
        throw InputError("digital-shift variance: the integrand reads axis " + std::to_string(a) + " of " + std::to_string(d) +
                         "D points");
      if (used & (1u << a)) throw InputError("digital-shift variance: two factors of the product read axis " + std::to_string(a));
      used |= 1u << a;
    }
    L = std::min(L, c.levels);
  }
  const std::size_t K = f.factors.size();
  DigitalShiftVariance out;
  out.levels = L;
  out.resolution = f.scale2 * f.residual() / double(n);
  if (n > (std::size_t(1) << (L - 1)))
    out.warning = std::to_string(n) + " points on a table of 2^" + std::to_string(L) +
                  " cells per axis: the part past the table is an estimate, not exact (a net of N points needs "
                  "2^L > N, --xor-levels)";
  std::vector<double> meanSquare(K);
  for (std::size_t k = 0; k < K; ++k) meanSquare[k] = f.factors[k].mean * f.factors[k].mean;
  // cell[i * K + k]: point i's cell on factor k's axes, the top L_k digits per axis, first axis high.
  std::vector<uint32_t> cell(n * K);
  std::vector<double> rows(n);
  for (std::size_t s = 0; s < sets.sets(); ++s) {
    const double* p = sets.set(s);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < K; ++k) {
        const DyadicAutocorrelation& c = f.factors[k];
        const int shift = 32 - c.levels;
        uint32_t index = 0;
        for (int a : c.axes) index = (index << c.levels) | (binaryDigits32(p[i * d + std::size_t(a)]) >> shift);
        cell[i * K + k] = index;
      }
    // The pair term prod_k (m_k^2 + C'_k) - prod_k m_k^2 at x_i XOR x_j (the header's identity).
    const auto pairTerm = [&](std::size_t i, std::size_t j) {
      return productExcess(K, [&](std::size_t k) {
        return std::pair<double, double>{meanSquare[k], f.factors[k].table[cell[i * K + k] ^ cell[j * K + k]]};
      });
    };
    // sum_{i,i'} = sum_i (i, i) + 2 sum_{i < i'}; one compensated sum per row, the rows added in order.
#pragma omp parallel for schedule(dynamic, 16)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      CompensatedSum row;
      const std::size_t a = std::size_t(i);
      if (K == 1) {
        // One factor: the term is C' itself (no products to form).
        const std::vector<double>& table = f.factors[0].table;
        const uint32_t ci = cell[a];
        for (std::size_t j = a + 1; j < n; ++j) row.add(table[ci ^ cell[j]]);
      } else {
        for (std::size_t j = a + 1; j < n; ++j) row.add(pairTerm(a, j));
      }
      rows[a] = row.value();
    }
    CompensatedSum total;
    for (double r : rows) total.add(2.0 * r);
    total.add(double(n) * pairTerm(0, 0));
    out.perSet.push_back(f.scale2 * total.value() / (double(n) * double(n)) + out.resolution);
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
