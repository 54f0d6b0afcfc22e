// The depth oracle: for each pixel, the depths seen through the lens over the pixel footprint
// (a 4 x 4 grid of pixel positions times a 4 x 4 grid of lens positions, or just the declared
// axes), their minimum and maximum, the defocus slopes s = (F/d - 1) A W they give in the
// pixel's sample coordinates, and the class: `none` (background only), `line` (one depth: the
// pixel's XU and YV spectra are lines of slope s), `wedge` (several: a double wedge between
// s_min and s_max). This is what chooses each pixel's shear (render --shear oracle) and a
// scene's target (scene FILE target).
#pragma once
#include <vector>

#include "scenes/scene.h"

namespace anisamp {

enum class PixelClass { None = 0, Line = 1, Wedge = 2 };

struct PixelOracle {
  double depthMin = 0, depthMax = 0;  // 0: background
  double slopeMin = 0, slopeMax = 0;  // in sample coordinates
  PixelClass kind = PixelClass::None;
  // The shear for sheared sampling: the line's slope, or the wedge's middle.
  double shear() const { return 0.5 * (slopeMin + slopeMax); }
};

std::vector<PixelOracle> runOracle(const Scene& scene);  // row-major, height x width
PixelOracle oracleAt(const Scene& scene, int px, int py);

}  // namespace anisamp
