// Monte Carlo renders of a scene: each pixel is estimated from `spp` samples of a sampler over
// the scene's declared dimensions, seeded per pixel (deriveSeed(seed, pixel index)), randomized
// by a Cranley-Patterson shift (of the base set, before the shear, when the shear is the
// oracle's). Threads over pixels; the image is identical on any thread count.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "scenes/oracle.h"
#include "scenes/scene.h"

namespace anisamp {

struct RenderOptions {
  std::string sampler = "random";  // sampler spec NAME[:KEY=V,...]
  std::size_t spp = 16;
  bool oracleShear = false;        // per-pixel sheared sampling with the oracle's slope
  std::size_t trials = 1;          // > 1: also the per-pixel variance over trials
  uint64_t seed = 1;
  std::function<void(double)> progress;
};

struct RenderResult {
  int width = 0, height = 0;
  std::vector<double> mean;      // per pixel, mean over trials
  std::vector<double> variance;  // per pixel, over trials (trials > 1)
};

RenderResult renderScene(const Scene& scene, const RenderOptions& options);

}  // namespace anisamp
