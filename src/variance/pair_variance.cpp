#include "variance/pair_variance.h"

#include <omp.h>

#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/compensated_sum.h"
#include "core/error.h"

namespace anisamp {

namespace {

constexpr std::size_t kRowsPerBlock = 16;   // the fixed partition of rows
constexpr std::size_t kColumnsPerCall = 512;  // deltas per autocovariance batch


// Batch evaluator of C_f: out[i] = C_f(deltas[i d .. i d + d)).
using AutocovarianceBatch = std::function<void(std::size_t, const double*, double*)>;

double pairSum(const double* x, std::size_t n, int d, const AutocovarianceBatch& autocovariance) {
  if (n == 0) throw InputError("pairs: no points");
  const std::size_t blocks = (n + kRowsPerBlock - 1) / kRowsPerBlock;
  std::vector<double> blockSums(blocks, 0.0), blockCorrections(blocks, 0.0);
  std::exception_ptr failure;
#pragma omp parallel
  {
    std::vector<double> deltas(kColumnsPerCall * d), values(kColumnsPerCall);
#pragma omp for schedule(dynamic, 1)
    for (std::size_t b = 0; b < blocks; ++b) {
      try {
        CompensatedSum acc;
        const std::size_t end = std::min(n, (b + 1) * kRowsPerBlock);
        for (std::size_t j = b * kRowsPerBlock; j < end; ++j) {
          const double* xj = x + j * d;
          for (std::size_t k0 = j + 1; k0 < n; k0 += kColumnsPerCall) {
            const std::size_t count = std::min(kColumnsPerCall, n - k0);
            for (std::size_t i = 0; i < count; ++i)
              for (int a = 0; a < d; ++a) deltas[i * d + a] = xj[a] - x[(k0 + i) * d + a];
            autocovariance(count, deltas.data(), values.data());
            // Pairwise in-chunk sum (short, so plain rounding is ~1e-16 of the chunk).
            double chunk = 0;
            for (std::size_t i = 0; i < count; ++i) chunk += values[i];
            acc.add(chunk);
          }
        }
        blockSums[b] = acc.sum;
        blockCorrections[b] = acc.c;
      } catch (...) {
#pragma omp critical
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  CompensatedSum total;
  for (std::size_t b = 0; b < blocks; ++b) {
    total.add(blockSums[b]);
    total.add(blockCorrections[b]);
  }
  std::vector<double> zero(d, 0.0);
  double c0 = 0;
  autocovariance(1, zero.data(), &c0);
  const double N = double(n);
  return (N * c0 + 2.0 * total.value()) / (N * N);
}

}  // namespace

double pairVarianceOfSet(const double* x, std::size_t n, int d, const Integrand& f) {
  if (!f.hasAutocovariance())
    throw InputError("pairs: integrand " + f.describe() + " has no closed-form autocovariance");
  return pairSum(x, n, d, [&f](std::size_t c, const double* in, double* out) { f.autocovariance(c, in, out); });
}

double pairVarianceOfSet(const double* x, std::size_t n, int d, const GridAutocovariance& table) {
  return pairSum(x, n, d, [&table](std::size_t c, const double* in, double* out) { table.evaluate(c, in, out); });
}

PairVariance pairVariance(const PointSet& sets, const Integrand& f, const PairVarianceOptions& options,
                          const std::function<void(double)>& progress) {
  const int d = int(sets.dims());
  if (f.dims() != d)
    throw InputError("pairs: the points are " + std::to_string(d) + "D but the integrand " + f.describe() +
                     " is " + std::to_string(f.dims()) + "D");
  PairVariance out;
  std::unique_ptr<GridAutocovariance> table;
  if (!f.hasAutocovariance()) {
    table = std::make_unique<GridAutocovariance>(f, options.grid);
    out.autocovariance = table->describe();
    out.resolutionError = table->unresolvedEnergy() / double(std::max<std::size_t>(1, sets.points()));
  }
  out.sets = sets.sets();
  out.points = sets.points();
  out.pairs = out.points * (out.points - 1) / 2;
  std::vector<double> v(sets.sets());
  for (std::size_t s = 0; s < sets.sets(); ++s) {
    v[s] = table ? pairVarianceOfSet(sets.set(s), sets.points(), d, *table)
                 : pairVarianceOfSet(sets.set(s), sets.points(), d, f);
    if (progress) progress(double(s + 1) / double(sets.sets()));
  }
  out.perSet = v;
  CompensatedSum sum;
  for (double x : v) sum.add(x);
  out.variance = sum.value() / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - out.variance) * (x - out.variance);
    out.standardError = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
  }
  if (table && out.resolutionError > 0.01 * std::abs(out.variance)) {
    std::ostringstream os;
    os.precision(3);
    os << "the grid table's resolution error estimate " << out.resolutionError << " is "
       << out.resolutionError / std::abs(out.variance) << " of the value (" << table->describe()
       << "); a finer --pairs-grid lowers it";
    out.warning = os.str();
  }
  return out;
}

VarianceDifference exactMinusPairs(const std::vector<double>& exactPerSet, const PairVariance& pairs) {
  if (exactPerSet.size() != pairs.perSet.size() || exactPerSet.empty())
    throw InternalError("exactMinusPairs: the two methods saw different sets");
  const std::size_t m = exactPerSet.size();
  std::vector<double> d(m);
  CompensatedSum sum;
  for (std::size_t s = 0; s < m; ++s) {
    d[s] = exactPerSet[s] - pairs.perSet[s];
    sum.add(d[s]);
  }
  VarianceDifference out;
  out.mean = sum.value() / double(m);
  if (m > 1) {
    double ss = 0;
    for (double x : d) ss += (x - out.mean) * (x - out.mean);
    out.standardError = std::sqrt(ss / double(m - 1) / double(m));
  }
  return out;
}

}  // namespace anisamp
