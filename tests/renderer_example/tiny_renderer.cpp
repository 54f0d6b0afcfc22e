// A tiny renderer that uses sample tables the way a production renderer does: tables compiled
// in as pbrt-style fixed-point headers (`anisamp sample|optimize -o T.h --header-type uint32`),
// M sets of N 4D points (x, y, u, v). Each pixel of the stock scene (scenes/dof-occluder.json:
// an occluder, an in-focus card and a defocused wall, N samples per pixel over pixel and lens)
// takes one of the M sets, chosen by a hash of the pixel, and rotates it by its own
// Cranley-Patterson shift (also from the pixel's hash), so neighbouring pixels do not share
// errors. The scene's radiance comes from anisamp's scene library, standing in for the
// renderer's shading. The reference image uses 8192 Owen-scrambled Sobol' samples per pixel
// (its own RMSE, about 0.001, is a twentieth of the tables').
//
// Each table is also rendered with the depth oracle's footprint shear, as a renderer with a
// depth pass would use it: per pixel, the oracle's slope (anisamp::oracleAt) and, after the
// pixel's shift, anisamp::applyFootprintWarp on the table's (x, u) and (y, v) pairs
// (src/samplers/footprint_warp.h): the same table, no rejection, no weights.
//
// Prints the RMSE and mean error of each image against the reference, and exits 1 when an image
// is biased (mean error beyond 4 standard errors of the per-pixel errors), the designed table's
// RMSE is above padded PMJ02's (measured: 16 % below it; an RMSE over 1536 pixels moves by about
// 3 % between seeds) or random's, or the footprint shear does not lower the RMSE of the
// Owen-scrambled Sobol' and PMJ02 tables (measured in the output); 2 on a bad argument.
// Usage: tiny_renderer SCENE.json
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/rng.h"
#include "samplers/footprint_warp.h"
#include "scenes/oracle.h"
#include "scenes/render.h"
#include "scenes/scene.h"
#include "table_designed.h"
#include "table_pmj02.h"
#include "table_random.h"
#include "table_sobol.h"

namespace {

// `slopes`: per pixel, the oracle's shear slope (empty: no shear).
template <typename Table>
std::vector<double> render(const anisamp::Scene& scene, const Table& table, int sets, int points,
                           const std::vector<double>& slopes = {}) {
  const int w = scene.camera().width, h = scene.camera().height;
  std::vector<double> image(std::size_t(w) * h);
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      const uint64_t pixelHash = anisamp::mix64(uint64_t(py) * 1000003u + uint64_t(px));
      const int set = int(pixelHash % uint64_t(sets));
      anisamp::Rng rng(pixelHash, 1);
      double shift[4];
      for (double& s : shift) s = rng.uniform();
      double sum = 0;
      for (int k = 0; k < points; ++k) {
        double s[4];
        for (int j = 0; j < 4; ++j) {
          const double v = table[set][k][j] * 0x1p-32 + shift[j];  // exact decoding, then the shift
          s[j] = v >= 1.0 ? v - 1.0 : v;
        }
        if (!slopes.empty()) {
          const double slope = slopes[std::size_t(py) * w + px];
          anisamp::applyFootprintWarp(s, 1, 4, slope, slope);
        }
        sum += scene.radiance(px, py, s);
      }
      image[std::size_t(py) * w + px] = sum / points;
    }
  return image;
}

struct Error {
  double rmse, mean, meanStandardError;
};

Error compare(const std::vector<double>& image, const std::vector<double>& reference) {
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const double e = image[i] - reference[i];
    sum += e;
    sum2 += e * e;
  }
  const double n = double(image.size()), mean = sum / n;
  return {std::sqrt(sum2 / n), mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tiny_renderer SCENE.json\n");
    return 2;
  }
  try {
    const anisamp::Scene scene = anisamp::Scene::load(argv[1]);
    if (scene.dims() != 4) {
      std::fprintf(stderr, "%s: the tables are 4D (x, y, u, v); the scene has %d dimensions\n", argv[1], scene.dims());
      return 2;
    }
    anisamp::RenderOptions ro;
    ro.sampler = "sobol:randomize=owen";
    ro.spp = 8192;
    const std::vector<double> reference = anisamp::renderScene(scene, ro).mean;
    std::vector<double> slopes;
    for (const anisamp::PixelOracle& o : anisamp::runOracle(scene)) slopes.push_back(o.shearSlope);
    using namespace anisamp_table;
    struct Row {
      const char* name;
      std::vector<double> image;
    };
    const Row rows[] = {
        {"random", render(scene, kRandom, kRandomSets, kRandomPoints)},
        {"padded PMJ02 (pbrt-v4)", render(scene, kPmj02, kPmj02Sets, kPmj02Points)},
        {"Owen-scrambled Sobol' (pbrt-v4, Mitsuba 3, Cycles)", render(scene, kSobol, kSobolSets, kSobolPoints)},
        {"designed (anisamp optimize, dof-wedge)", render(scene, kDesigned, kDesignedSets, kDesignedPoints)},
        {"random, footprint oracle shear", render(scene, kRandom, kRandomSets, kRandomPoints, slopes)},
        {"padded PMJ02, footprint oracle shear", render(scene, kPmj02, kPmj02Sets, kPmj02Points, slopes)},
        {"Owen-scrambled Sobol', footprint oracle shear", render(scene, kSobol, kSobolSets, kSobolPoints, slopes)},
        {"designed, footprint oracle shear", render(scene, kDesigned, kDesignedSets, kDesignedPoints, slopes)},
    };
    std::printf("%s: %d x %d pixels, %d samples per pixel from %d-set tables\n", argv[1], scene.camera().width,
                scene.camera().height, kDesignedPoints, kDesignedSets);
    std::printf("| table | RMSE | mean error (+- std. error) |\n|---|---|---|\n");
    int status = 0;
    std::vector<Error> errors;
    for (const Row& r : rows) {
      const Error e = compare(r.image, reference);
      errors.push_back(e);
      std::printf("| %s | %.4g | %+.2g (+- %.2g) |\n", r.name, e.rmse, e.mean, e.meanStandardError);
      const double kBiasSigmas = 4;  // a mean error this far from 0 is bias, not noise
      if (std::abs(e.mean) > kBiasSigmas * e.meanStandardError) {
        std::printf("FAIL: %s is biased\n", r.name);
        status = 1;
      }
    }
    for (int baseline : {0, 1})
      if (errors[3].rmse > errors[baseline].rmse) {
        std::printf("FAIL: the designed table's RMSE is above %s's\n", rows[baseline].name);
        status = 1;
      }
    for (int table : {1, 2})
      if (errors[table + 4].rmse >= errors[table].rmse) {
        std::printf("FAIL: the footprint oracle shear does not lower %s's RMSE\n", rows[table].name);
        status = 1;
      }
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tiny_renderer: %s\n", e.what());
    return 2;
  }
}
