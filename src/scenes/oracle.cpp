#include "scenes/oracle.h"

#include <algorithm>

namespace anisamp {

PixelOracle oracleAt(const Scene& scene, int px, int py) {
  const int d = scene.dims();
  const int per = 4;  // positions per axis
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= per;
  double lo = 1e300, hi = 0;
  bool any = false;
  std::vector<double> s(d);
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t rest = k;
    for (int j = 0; j < d; ++j) {
      s[j] = (double(rest % per) + 0.5) / per;
      rest /= per;
    }
    double depth = 0;
    scene.radiance(px, py, s.data(), &depth);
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
