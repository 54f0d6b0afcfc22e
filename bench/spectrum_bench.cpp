// What accuracy costs in time for power spectra: for N points (white noise, 2D) and a dense
// grid -R..R, the direct sum's time and the nufft's time at eps 1e-3 .. 1e-12 with its measured
// error against direct. Where N * M is too large for a full direct run, direct is timed on K
// random rows of the grid and scaled to all rows, and the error is measured on those rows.
//
// Error columns: rel_l2 = ||F_nufft - F_direct||_2 / ||F_direct||_2 over the checked rows;
// max_dP = max |P_nufft - P_direct| in power units (white noise = 1).
//
// Usage: spectrum_bench [--quick] [--threads T] [-o table.md]
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

#include "bench_util.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "spectra/direct.h"
#include "spectra/nufft.h"

using namespace anisamp;

int main(int argc, char** argv) {
  bool quick = false;
  std::string out;
  bench::parseCommonArgs(argc, argv, out, quick);
  const std::vector<std::size_t> ns = quick ? std::vector<std::size_t>{1000, 100000}
                                            : std::vector<std::size_t>{1000, 10000, 100000, 1000000};
  const std::vector<int> radii = quick ? std::vector<int>{64, 256} : std::vector<int>{64, 256, 512};
  const std::vector<double> epsList = {1e-3, 1e-6, 1e-9, 1e-12};
  std::ostringstream md;
  md << "Machine: " << bench::machineLine() << ", " << omp_get_max_threads() << " threads\n\n";
  md << "| N | R | direct s | direct pairs/s/core | eps | w | nufft s | first-use s | speedup | rel_l2 | max_dP | checked |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::cout << md.str();
  std::cout.flush();
  std::string rows;
  for (std::size_t n : ns) {
    Rng rng(n);
    std::vector<double> pts(2 * n);
    for (auto& v : pts) v = rng.uniform();
    for (int R : radii) {
      const int side = 2 * R + 1;
      const double pairs = double(n) * side * side;
      // Direct: full grid when affordable, else K rows (each row = one nu_1, all nu_0).
      const bool full = pairs <= 8e9;
      const int K = full ? side : std::max(4, int(2e9 / (double(n) * side)));
      std::vector<std::size_t> rowIds;
      if (full) {
        for (int r = 0; r < side; ++r) rowIds.push_back(std::size_t(r));
      } else {
        for (int r = 0; r < K; ++r) rowIds.push_back(rng.below(uint32_t(side)));
        std::sort(rowIds.begin(), rowIds.end());
        rowIds.erase(std::unique(rowIds.begin(), rowIds.end()), rowIds.end());
      }
      std::vector<Complex> ref(std::size_t(side) * side);
      double tDirect;
      if (full) {
        tDirect = bench::seconds([&] { directDenseSums(pts.data(), n, 2, {side, side}, ref.data()); });
      } else {
        // The same recurrence on the sampled rows, scaled to the half grid that a full run
        // computes (the other half follows from F(-nu) = conj F(nu)).
        tDirect = bench::seconds([&] { directDenseRows(pts.data(), n, 2, {side, side}, rowIds, ref.data()); });
        tDirect *= double(side / 2 + 1) / double(rowIds.size());
      }
      const double rate = pairs / tDirect / omp_get_max_threads();
      for (double eps : epsList) {
        NufftOptions o;
        o.eps = eps;
        o.planning = FftPlanning::Measure;
        std::vector<Complex> f(std::size_t(side) * side);
        // First use: a new plan (kernel, grids) + sort + transform. FFTW planning happens once
        // per size in the process and is excluded by the warm-up call.
        auto fresh = [&] {
          NufftPlan plan(2, {side, side}, o);
          plan.setPoints(pts.data(), n);
          plan.type1(static_cast<const double*>(nullptr), f.data());
        };
        fresh();
        const double tFirst = bench::medianSeconds(3, fresh);
        // Steady state (every further realization, every optimizer step): sort + transform.
        NufftPlan plan(2, {side, side}, o);
        auto reuse = [&] {
          plan.setPoints(pts.data(), n);
          plan.type1(static_cast<const double*>(nullptr), f.data());
        };
        reuse();
        const double tNufft = bench::medianSeconds(3, reuse);
        double num = 0, den = 0, maxdP = 0;
        for (int r : rowIds)
          for (int c = 0; c < side; ++c) {
            const std::size_t m = std::size_t(r) * side + c;
            num += std::norm(f[m] - ref[m]);
            den += std::norm(ref[m]);
            maxdP = std::max(maxdP, std::abs(std::norm(f[m]) - std::norm(ref[m])) / double(n));
          }
        std::ostringstream row;
        row.precision(3);
        row << "| " << n << " | " << R << " | " << tDirect << (full ? "" : " (est.)") << " | "
            << rate << " | " << eps << " | " << plan.kernel().width << " | " << tNufft << " | "
            << tFirst << " | " << tDirect / tNufft << " | "
            << std::sqrt(num / den) << " | " << maxdP << " | "
            << (full ? std::string("all") : std::to_string(rowIds.size()) + " rows") << " |\n";
        std::cout << row.str();
        std::cout.flush();
        rows += row.str();
      }
    }
  }
  if (!out.empty()) writeFileAtomically(out, md.str() + rows);
  return 0;
}
