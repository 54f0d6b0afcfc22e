#include "scenes/render.h"

#include <omp.h>

#include <memory>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/randomization.h"
#include "samplers/sampler.h"
#include "variance/variance.h"

namespace anisamp {

RenderResult renderScene(const Scene& scene, const RenderOptions& o) {
  const int W = scene.camera().width, H = scene.camera().height, d = scene.dims();
  if (o.spp < 1) throw InputError("spp must be at least 1", "spp");
  if (o.oracleShear && !scene.has(Effect::Defocus))
    throw InputError("shear oracle: the scene declares no defocus, there is nothing to shear", "shear");
  if (o.oracleShear && !scene.has(Effect::Pixel))
    throw InputError("shear oracle: the scene declares no pixel effect, there is no footprint to shear onto", "shear");
  if (!(o.slopeError > -1 && o.slopeError < 1e6))
    throw InputError("slope-error must be a finite relative error above -1, got " + std::to_string(o.slopeError), "slope-error");
  auto sampler = makeSamplerFromSpec(o.sampler);
  sampler->validate(o.spp, d);
  std::vector<PixelOracle> oracle;
  if (o.oracleShear) oracle = runOracle(scene);
  RenderResult r;
  r.width = W;
  r.height = H;
  r.mean.assign(std::size_t(W) * H, 0.0);
  r.variance.assign(std::size_t(W) * H, 0.0);
  std::size_t done = 0;
#pragma omp parallel
  {
    std::vector<double> pts(o.spp * d);
    std::vector<double> est(o.trials);
#pragma omp for schedule(dynamic, 8)
    for (int p = 0; p < W * H; ++p) {
      const int px = p % W, py = p / W;
      const bool shear = o.oracleShear && oracle[p].kind != PixelClass::None;
      const double slope = shear ? oracle[p].shearSlope * (1 + o.slopeError) : 0.0;
      for (std::size_t t = 0; t < o.trials; ++t) {
        const uint64_t seed = deriveSeed(deriveSeed(o.seed, uint64_t(p)), t);
        sampler->generate(o.spp, d, seed, pts.data());
        if (o.cranleyPatterson) cranleyPattersonShift(pts.data(), o.spp, d, deriveSeed(seed, 0xc9));
        if (shear) applyShear(pts.data(), o.spp, d, slope, slope, o.wrap);
        double sum = 0;
        for (std::size_t k = 0; k < o.spp; ++k) sum += scene.radiance(px, py, &pts[k * d]);
        est[t] = sum / double(o.spp);
      }
      const double mean = compensatedSum(est) / double(o.trials);
      double ss = 0;
      for (double e : est) ss += (e - mean) * (e - mean);
      r.mean[p] = mean;
      r.variance[p] = o.trials > 1 ? ss / double(o.trials - 1) : 0.0;
      if (o.progress && omp_get_thread_num() == 0) {
        std::size_t finished;
#pragma omp atomic capture
        finished = ++done;
        o.progress(double(finished) / double(W * H));
      } else {
#pragma omp atomic
        ++done;
      }
    }
  }
  return r;
}

}  // namespace anisamp

namespace anisamp {

GrayImage sceneImage(const std::vector<double>& values, int width, int height) {
  if (values.size() != std::size_t(width) * std::size_t(height))
    throw InternalError("sceneImage: " + std::to_string(values.size()) + " values for " + std::to_string(width) +
                           " x " + std::to_string(height) + " pixels");
  GrayImage img;
  img.width = width;
  img.height = height;
  img.pixels.resize(values.size());
  for (int y = 0; y < height; ++y)  // scene row 0 is the bottom of the screen: flip for images
    for (int x = 0; x < width; ++x) img.at(x, height - 1 - y) = float(values[std::size_t(y) * width + x]);
  return img;
}

}  // namespace anisamp
