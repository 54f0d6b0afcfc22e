// The integrand of one pixel of a scene, over exactly the dimensions its declared effects give
// (scene.h), as an Integrand that `variance` and `converge` accept:
//   --integrand scene:FILE,px=X,py=Y
// Its coefficients come from a numeric table (integrands/numeric_coefficients.h: G cells per
// axis, S^d midpoint samples per cell; defaults 256 x 4 in 2D, 32 x 2 in 4D, 12 x 2 in 5D), and
// its integral and integral of the square are the means of f and f^2 over the same (G S)^d
// midpoint samples: for piecewise-constant radiance their error is bounded by the measure of the
// cells that edges cross, about (number of edges) / (G S) per unit jump.
#pragma once
#include <memory>

#include "core/params.h"
#include "integrands/integrand.h"
#include "scenes/scene.h"
#include "variance/owen_variance.h"

namespace anisamp {

// Registers `scene` and `pixel` with the integrand registry (integrands/integrand.h), once; the
// CLI, the evaluation layer and the tests call it before reading specs.
void registerSceneIntegrands();

std::unique_ptr<Integrand> createSceneIntegrand(const ParamSet& p);
// `pixel:s=...,lens=...,tex=...`: a one-pixel scene given by its spec (pixel_spec_integrand.cpp).
std::unique_ptr<Integrand> createPixelSpecIntegrand(const ParamSet& p);
// A `pixel:` spec through a square lens whose texture is a product of a function of the card's
// x and one of its y (checker, gauss): f = offset + scale g(x, u) h(y, v), card coordinates
// (x + s (u - 1/2), y + s (v - 1/2)). An occluder stays such a product when its mask is a step
// whose edge runs along a card axis (angle 0, 90, 180 or 270) and its front card's radiance is
// the constant `offset` (gauss: low, the default front 0; checker: (low + high) / 2): the mask,
// read at (x + s1 (u - 1/2)) or (y + s1 (v - 1/2)), then zeroes g or h where it covers. Its
// Owen-scrambled variance is scale^2 times that of g h (variance/owen_variance.h: exact, no
// trials). InputError naming what is not separable otherwise.
struct SeparablePixel {
  double offset = 0, scale = 1;
  PlaneFactor xu, yv;
};
SeparablePixel separablePixel(const std::string& spec);

// `label`, if not empty, is what describe() returns (default: the scene source and the pixel).
std::unique_ptr<Integrand> makePixelIntegrand(std::shared_ptr<const Scene> scene, int px, int py, int grid = 0,
                                              int supersample = 0, std::string label = "");

}  // namespace anisamp
