// poisson: Poisson-disk sampling by dart throwing on the torus (toroidal distances), d = 1..4.
// The minimum distance between points is radius x d_max(N, d), where d_max is the largest
// minimum distance N points can have, from the densest lattice packing: 1/N (1D),
// sqrt(2 / (sqrt(3) N)) (hexagonal, 2D), (sqrt(2)/N)^(1/3) (FCC, 3D), (2/N)^(1/4) (D4, 4D).
// Default radius 0.75: random sequential adsorption jams near 0.78 in 2D, so dart throwing can
// only reach values somewhat below that; a radius it cannot reach ends with an InputError after
// a bounded number of throws, never a hang: 2000 N + 10^6 in all, and as soon as the points
// still missing, thrown at the acceptance rate of the last 10^5 throws, would need more than
// what is left of that budget (the rate only falls as the set fills: the prediction is
// optimistic, so a run it stops could not have finished).
// A uniform grid of cells no smaller than the minimum distance makes each candidate test look at
// 3^d cells, so N = 65536 in 2D takes a fraction of a second.
#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "samplers/samplers.h"

namespace anisamp {

double poissonMaxMinDistance(std::size_t n, int d) {
  const double N = double(n);
  switch (d) {
    case 1: return 1.0 / N;
    case 2: return std::sqrt(2.0 / (std::sqrt(3.0) * N));
    case 3: return std::cbrt(std::sqrt(2.0) / N);
    default: return std::pow(2.0 / N, 0.25);
  }
}

namespace {

class PoissonSampler final : public Sampler {
 public:
  explicit PoissonSampler(double radius) : radius_(radius) {}
  std::string name() const override { return "poisson"; }
  DimensionRange dimensions() const override { return {1, 4}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const double dmin = radius_ * poissonMaxMinDistance(n, d);
    const double dmin2 = dmin * dmin;
    // Cells per axis: side >= dmin, so every conflicting point is in a neighbouring cell; no more
    // cells than about two per point (a small radius with few points once allocated 2^24 cells:
    // 400 MB and seconds for 16 points), since larger cells only hold more points each. The
    // points placed do not depend on the grid: every conflict is found, whatever the cell size.
    std::size_t g = std::max<std::size_t>(1, std::size_t(std::floor(1.0 / dmin)));
    const double maxCells = std::min(double(std::size_t(1) << 24), std::max(2.0 * double(n), 1.0));
    while (g > 1 && std::pow(double(g), d) > maxCells) --g;
    std::size_t cells = 1;
    for (int j = 0; j < d; ++j) cells *= g;
    std::vector<std::vector<uint32_t>> grid(cells);
    // The neighbours of a cell, on the torus; with one cell per axis that cell is all of it. (Two
    // cells per axis need the neighbour too: it was skipped, and points closer than dmin in
    // adjacent cells were accepted.)
    const int reach = g >= 2 ? 1 : 0;
    Rng rng(seed);
    std::size_t placed = 0;
    const uint64_t maxAttempts = 2000ull * n + 1000000ull;
    constexpr uint64_t kWindow = 100000;
    uint64_t attempts = 0, placedAtWindowStart = 0;
    std::vector<double> c(d);
    std::vector<long> cell(d);
    while (placed < n) {
      ++attempts;
      bool hopeless = attempts > maxAttempts;
      if (attempts % kWindow == 0) {
        const double rate = double(placed - placedAtWindowStart) / double(kWindow);
        hopeless = hopeless || double(n - placed) > rate * double(maxAttempts - attempts);
        placedAtWindowStart = placed;
      }
      if (hopeless) {
        std::ostringstream os;
        os << "sampler poisson: placed only " << placed << " of " << n << " points at radius "
           << radius_ << " (minimum distance " << dmin << ") after " << attempts << " throws";
        if (attempts > maxAttempts) os << ", all that are allowed";
        else os << ", too few for the rest in the " << maxAttempts << " allowed at the current rate";
        os << "; dart throwing cannot reach this radius, use a smaller radius (key radius, default 0.75)";
        throw InputError(os.str());
      }
      for (int j = 0; j < d; ++j) {
        c[j] = rng.uniform();
        cell[j] = std::min<long>(long(g) - 1, long(c[j] * g));
      }
      if (!conflicts(c, cell, d, g, reach, grid, out, dmin2)) {
        std::size_t idx = 0;
        for (int j = 0; j < d; ++j) idx = idx * g + std::size_t(cell[j]);
        grid[idx].push_back(uint32_t(placed));
        for (int j = 0; j < d; ++j) out[placed * d + j] = c[j];
        ++placed;
      }
    }
  }

 private:
  static bool conflicts(const std::vector<double>& c, const std::vector<long>& cell, int d,
                        std::size_t g, int reach, const std::vector<std::vector<uint32_t>>& grid,
                        const double* pts, double dmin2) {
    const int span = 2 * reach + 1;
    int total = 1;
    for (int j = 0; j < d; ++j) total *= span;
    for (int o = 0; o < total; ++o) {
      int rest = o;
      std::size_t idx = 0;
      for (int j = 0; j < d; ++j) {
        long cj = cell[j] + (rest % span) - reach;
        rest /= span;
        cj = (cj % long(g) + long(g)) % long(g);
        idx = idx * g + std::size_t(cj);
      }
      for (uint32_t p : grid[idx]) {
        double dist2 = 0;
        for (int j = 0; j < d; ++j) {
          double t = torusDelta(pts[p * d + j], c[j]);
          dist2 += t * t;
        }
        if (dist2 < dmin2) return true;
      }
    }
    return false;
  }
  double radius_;
};
}  // namespace

std::unique_ptr<Sampler> createPoissonSampler(const ParamSet& p) {
  return std::make_unique<PoissonSampler>(p.getDouble("radius", 0.75, 1e-6, 1.0));
}

}  // namespace anisamp
