// Scenes: a thin-lens camera looking at fronto-parallel textured cards, the setting of the
// paper's depth-of-field study, simulated exactly and cheaply.
//
// Model. The camera focuses at distance F. A sample of pixel (px, py) has screen position
// X = ((px + x) / W, (py + y) / W) (x, y in [0,1) inside the pixel; one pixel = 1/W), a lens
// position U = A (u - 1/2, v - 1/2) for aperture size A (A = 0: a pinhole) with the square lens,
// or U = (A / 2) concentric(u, v) with the disk lens (a disk of diameter A; concentricDisk
// below: area-preserving, so uniform (u, v) give uniform lens positions), and a time t in the
// shutter interval. A card at depth d, moving with velocity V (screen units per unit time), is
// hit at card coordinates
//     c = X + s U - V t,   s = F / d - 1
// (the ray through the lens point U and the focal-plane point X, in coordinates where a card in
// focus maps X to itself; docs/theory.md sections 5 and 6). In the pixel's sample
// coordinates the slope of c against u is s A W: the defocus shear, scaled by aperture over
// pixel footprint. The radiance is that of the nearest card whose mask covers c (cards without
// a mask are opaque walls), or the background value. Everything is closed form per sample.
//
// Effects. A scene declares the effects it simulates: `pixel` (x, y), `defocus` (u, v),
// `motion` (t). They fix the integrand's dimension and axis order, (x, y, u, v, t) restricted to
// the declared ones: pixel alone 2D (x, y), pixel + defocus 4D, all three 5D, defocus alone 2D
// (u, v). An undeclared effect is never evaluated: the pixel centre, the lens centre and the
// shutter's start stand in for it, with no sampling and no work.
//
// JSON:
//   {"camera": {"width": 64, "height": 48, "focus": 2, "aperture": 0.02, "lens": "square",
//               "shutter": [0, 1]},
//    "effects": ["pixel", "defocus"], "background": 0,
//    "cards": [{"name": "wall", "depth": 4, "texture": {"type": "checker", "scale": 16},
//               "mask": {"type": "disk", "cx": 0.5, "cy": 0.4, "r": 0.2}, "velocity": [0.01, 0]}]}
// Textures (card coordinates): step (angle, offset, low, high), checker (scale, low, high),
// stripes (angle, period, duty, low, high), disk (cx, cy, r, low, high), gauss (cx, cy, sigma,
// low, high: a smooth blob low + (high - low) exp(-r^2 / 2 sigma^2)), noise (scale, seed:
// bilinear value noise), constant (value). Lens: "square" (default) or "disk". Masks: disk (cx, cy, r), box (x0, y0, x1, y1), step
// (angle, offset). Errors name the file and the JSON path of the bad key.
#pragma once
#include "core/params.h"
#include <memory>
#include <string>
#include <vector>

namespace anisamp {

enum class Effect { Pixel, Defocus, Motion };

// A kind of texture or mask a card takes, with its declared keys (`scene --list-textures`).
struct SceneComponentEntry {
  std::string type, summary;
  ParamDecls keys;
};
const std::vector<SceneComponentEntry>& sceneTextureKinds();
const std::vector<SceneComponentEntry>& sceneMaskKinds();

enum class TextureKind { Constant, Step, Checker, Stripes, Disk, Gauss, Noise };
enum class MaskKind { None, Disk, Box, Step };

// A card's texture: `kind` with shape parameters a..d (meaning per kind, see scene.cpp), set by
// the parser; prepare() derives what eval() reads (call it after setting the fields by hand).
struct Texture {
  TextureKind kind = TextureKind::Constant;
  double a = 0, b = 0, c = 0, d = 0;
  double low = 0, high = 1;
  // The pattern's translation on the card: eval(cx, cy) is the untranslated pattern at
  // (cx - dx, cy - dy). The same texture at another alignment to the pixel: Owen-scrambled nets'
  // variance depends on where edges sit against the dyadic grid, a rotated table's does not.
  double dx = 0, dy = 0;
  uint64_t seed = 0;
  void prepare();
  double eval(double cx, double cy) const;
  const char* name() const;

 private:
  double cosA_ = 1, sinA_ = 0, scale_ = 0;  // the step and stripes direction, 1 / (2 sigma^2)
};

struct Mask {
  MaskKind kind = MaskKind::None;  // None: opaque
  double a = 0, b = 0, c = 0, d = 0;
  double dx = 0, dy = 0;  // the mask's translation on the card, as Texture::dx
  void prepare();
  bool covers(double cx, double cy) const;
  const char* name() const;

 private:
  double cosA_ = 1, sinA_ = 0;
};

struct Card {
  std::string name;
  double depth = 1;
  Texture texture;
  Mask mask;
  double vx = 0, vy = 0;
};

enum class LensShape { Square, Disk };

struct Camera {
  int width = 64, height = 48;
  double focus = 1, aperture = 0, shutterOpen = 0, shutterClose = 1;
  LensShape lens = LensShape::Square;
};

// Shirley & Chiu's concentric map of [0,1)^2 onto the unit disk (radius 1, centre 0):
// area-preserving up to the constant pi / 4, continuous, and it keeps strata compact (a square
// ring maps to a circular ring), which is why renderers use it for lens samples.
void concentricDisk(double u, double v, double& x, double& y);

class Scene {
 public:
  static Scene load(const std::string& path);
  static Scene parse(const std::string& json, const std::string& source);

  const Camera& camera() const { return camera_; }
  const std::vector<Card>& cards() const { return cards_; }
  bool has(Effect e) const;
  // The integrand's dimension and its axis names in order, e.g. {"x","y","u","v"}.
  int dims() const { return int(axes_.size()); }
  const std::vector<std::string>& axes() const { return axes_; }
  const std::string& source() const { return source_; }

  // Radiance of pixel (px, py) at sample coordinates `s` (dims() values in [0,1)); `depth`, if
  // not null, receives the depth of the visible card (0 for the background).
  double radiance(int px, int py, const double* s, double* depth = nullptr) const;
  // Defocus slope of depth d in the pixel's sample coordinates: (F/d - 1) A W.
  double pixelSlope(double depth) const;
  // Number of texture evaluations so far (for the test that undeclared effects cost nothing).
  static std::size_t motionEvaluations();

 private:
  Camera camera_;
  std::vector<Card> cards_;  // sorted nearest first
  std::vector<Effect> effects_;
  std::vector<std::string> axes_;
  int axisX_ = -1, axisU_ = -1, axisT_ = -1;
  double background_ = 0;
  std::string source_;
};

}  // namespace anisamp
