// The depth oracle: for each pixel, the depths seen through the lens over the pixel footprint
// (a 4 x 4 grid of pixel positions times a 4 x 4 grid of lens positions, or just the declared
// axes), their minimum and maximum, the defocus slopes s = (F/d - 1) A W they give in the
// pixel's sample coordinates, and the class: `none` (background only), `line` (one depth: the
// pixel's XU and YV spectra are lines of slope s), `wedge` (several: a double wedge between
// s_min and s_max). This is what chooses each pixel's shear (render --shear oracle) and a
// scene's target (scene FILE target).
//
// The shear of a wedge pixel: one slope can align the footprint warp with one depth only, so
// the oracle picks the depth that carries most of the radiance's variation over the footprint
// (on the same grid): each depth scores the squared deviations of its samples from its own
// mean (its texture), and the variation between depths (the occluding edge, whose position
// moves with the nearest depth) scores for the nearest depth. Measured on the stock scene's
// occluder pixel (docs/scenes.md): the background wall's slope, not the wedge's middle, is what
// turns the rate from -1.0 to -1.5.
#pragma once
#include <vector>

#include "scenes/scene.h"

namespace anisamp {

enum class PixelClass { None = 0, Line = 1, Wedge = 2 };

struct PixelOracle {
  double depthMin = 0, depthMax = 0;  // 0: background
  double slopeMin = 0, slopeMax = 0;  // in sample coordinates
  PixelClass kind = PixelClass::None;
  // The shear for sheared sampling: the line's slope, or the slope of the wedge's dominant
  // depth (above).
  double shearSlope = 0;
  double shearDepth = 0;
};

std::vector<PixelOracle> runOracle(const Scene& scene);  // row-major, height x width
PixelOracle oracleAt(const Scene& scene, int px, int py);

}  // namespace anisamp
