#include "optimizers/start_selection.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "spectra/spectrum.h"

namespace anisamp {

double lowFrequencyScore(const PointSet& points, std::size_t s, const std::vector<std::vector<int>>& pairs) {
  const std::size_t n = points.points(), d = points.dims();
  double score = 0;
  for (const std::vector<int>& axes : pairs) {
    if (axes.size() != 2 || axes[0] < 0 || axes[1] < 0 || std::size_t(axes[0]) >= d || std::size_t(axes[1]) >= d)
      throw InputError("start selection: a pair of axes of " + std::to_string(d) + "D points");
    PointSet one(1, n, 2);
    for (std::size_t i = 0; i < n; ++i) {
      one.at(0, i, 0) = points.at(s, i, axes[0]);
      one.at(0, i, 1) = points.at(s, i, axes[1]);
    }
    SpectrumOptions o;
    o.method = SpectrumMethod::Direct;  // a 17 x 17 grid: exact sums are cheap and deterministic
    const DenseSpectrum spec = computeDenseSpectrum(one, {0, 1}, kStartScoreRadius, o);
    int nu[2];
    for (std::size_t m = 0; m < spec.power.size(); ++m) {
      const double r2 = gridFrequency(m, 2, kStartScoreRadius, nu);
      if (r2 == 0 || r2 > double(kStartScoreRadius) * kStartScoreRadius) continue;
      score += spec.power[m] / (r2 * r2);
    }
  }
  return score;
}

PointSet bestStarts(const Sampler& sampler, std::size_t n, int d, std::size_t first, std::size_t count, uint64_t seed,
                    int candidates, const std::vector<std::vector<int>>& pairs) {
  if (candidates < 1 || candidates > 1024) throw InputError("start selection: 1 to 1024 candidates per set");
  if (candidates == 1) return generatePointSetRange(sampler, n, d, first, count, seed);
  PointSet out(count, n, std::size_t(d));
  for (std::size_t k = 0; k < count; ++k) {
    const PointSet pool = generatePointSetRange(sampler, n, d, (first + k) * candidates, candidates, seed);
    std::size_t best = 0;
    double bestScore = INFINITY;
    for (std::size_t c = 0; c < pool.sets(); ++c) {
      const double score = lowFrequencyScore(pool, c, pairs);
      if (score < bestScore) {  // the first of equal scores: deterministic
        bestScore = score;
        best = c;
      }
    }
    std::copy(pool.set(best), pool.set(best) + n * d, out.set(k));
  }
  return out;
}

}  // namespace anisamp
