#include "scenes/oracle.h"

#include <algorithm>
#include <map>
#include <utility>

namespace anisamp {

namespace {

// The depth whose variation dominates (oracle.h); `nearest` is the nearest card depth seen.
// Depth 0 (the background) has no texture; its edges score for the nearest depth.
double dominantDepth(const std::vector<std::pair<double, double>>& seen, double nearest) {
  std::map<double, std::pair<double, std::size_t>> sums;  // depth -> (sum of radiance, count)
  double total = 0;
  for (const auto& [depth, value] : seen) {
    auto& e = sums[depth];
    e.first += value;
    e.second++;
    total += value;
  }
  const double mean = total / double(seen.size());
  std::map<double, double> score;
  for (const auto& [depth, value] : seen) {
    const double m = sums[depth].first / double(sums[depth].second);
    score[depth] += (value - m) * (value - m);
  }
  for (const auto& [depth, e] : sums) {
    const double m = e.first / double(e.second);
    score[nearest] += double(e.second) * (m - mean) * (m - mean);
  }
  double best = nearest, bestScore = -1;
  for (const auto& [depth, sc] : score)  // ascending depth: ties go to the nearer depth
    if (depth > 0 && sc > bestScore) {
      best = depth;
      bestScore = sc;
    }
  return best;
}

}  // namespace

PixelOracle oracleAt(const Scene& scene, int px, int py) {
  const int d = scene.dims();
  const int per = 4;  // positions per axis
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= per;
  double lo = 1e300, hi = 0;
  bool any = false;
  std::vector<double> s(d);
  std::vector<std::pair<double, double>> seen(total);  // (depth, radiance) per grid sample
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t rest = k;
    for (int j = 0; j < d; ++j) {
      s[j] = (double(rest % per) + 0.5) / per;
      rest /= per;
    }
    double depth = 0;
    const double value = scene.radiance(px, py, s.data(), &depth);
    seen[k] = {depth, value};
    if (depth > 0) {
      any = true;
      lo = std::min(lo, depth);
      hi = std::max(hi, depth);
    }
  }
  PixelOracle o;
  if (!any) return o;
  o.depthMin = lo;
  o.depthMax = hi;
  const double a = scene.pixelSlope(lo), b = scene.pixelSlope(hi);
  o.slopeMin = std::min(a, b);
  o.slopeMax = std::max(a, b);
  o.kind = lo == hi ? PixelClass::Line : PixelClass::Wedge;
  o.shearDepth = dominantDepth(seen, lo);
  o.shearSlope = scene.pixelSlope(o.shearDepth);
  return o;
}

std::vector<PixelOracle> runOracle(const Scene& scene) {
  const int W = scene.camera().width, H = scene.camera().height;
  std::vector<PixelOracle> out(std::size_t(W) * H);
#pragma omp parallel for schedule(dynamic, 4)
  for (int p = 0; p < W * H; ++p) out[p] = oracleAt(scene, p % W, p / W);
  return out;
}

}  // namespace anisamp
