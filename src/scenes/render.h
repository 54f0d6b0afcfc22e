// Monte Carlo renders of a scene: each pixel is estimated from `spp` samples of a sampler over
// the scene's declared dimensions, seeded per pixel (deriveSeed(seed, pixel index)), randomized
// by a Cranley-Patterson shift (or by the sampler's own scrambling, randomize=false), and then,
// with an oracle shear, warped per pixel by the oracle's slope (randomize before the warp:
// every warped sample stays uniform, so each pixel's estimate is unbiased). Threads over
// pixels; the image is identical on any thread count.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "samplers/shear.h"
#include "scenes/oracle.h"
#include "scenes/scene.h"

namespace anisamp {

struct RenderOptions {
  std::string sampler = "random";  // sampler spec NAME[:KEY=V,...]
  std::size_t spp = 16;
  // Per-pixel sheared sampling with the oracle's slope (oracle.h): the footprint warp (no wrap,
  // the default of render --shear oracle) or the torus shear (for comparison).
  bool oracleShear = false;
  ShearWrap wrap = ShearWrap::Footprint;
  double slopeError = 0;           // the oracle's slopes times (1 + slopeError): its error study
  bool cranleyPatterson = true;    // false: the sampler randomizes itself (e.g. randomize=owen)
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

// Per-pixel values (scene row 0 at the bottom of the screen, as renders and the oracle store
// them) as an image (row 0 at the top, image_io.h).
GrayImage sceneImage(const std::vector<double>& values, int width, int height);

}  // namespace anisamp
