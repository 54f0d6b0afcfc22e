// The integrand registry: one line per integrand of this layer; higher layers add theirs with
// registerIntegrand() (the scenes layer: scene and pixel, scenes/pixel_integrand.h).
#include <mutex>

#include "integrands/analytic.h"

namespace anisamp {

namespace {

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}

std::vector<IntegrandEntry>& mutableRegistry() {
  const ParamDecl d12{"d", "1..2", "2", "dimension"}, cx{"cx", "X", "0.5", "centre x"}, cy{"cy", "Y", "0.5", "centre y (d=2)"};
  static std::vector<IntegrandEntry> entries = {
      {"step", "1, 2", "half-plane indicator [x cos(theta) + y sin(theta) < c]",
       {{"theta", "degrees", "0", "normal direction"}, {"c", "C", "0.5", "offset along the normal"}, d12},
       createStep},
      {"box", "1, 2", "rectangle indicator (rotated), clipped to the square",
       {cx, cy, {"w", "[0,2]", "0.25", "width"}, {"h", "[0,2]", "0.25", "height"},
        {"angle", "degrees", "0", "rotation"}, {"a", "[0,1]", "0.25", "left end (d=1)"},
        {"b", "[0,1]", "0.75", "right end (d=1)"}, d12},
       createBox},
      {"disk", "1, 2", "disk indicator on the torus (Bessel J1 coefficients)",
       {cx, cy, {"r", "(0,0.5]", "0.3", "radius"}, d12}, createDisk},
      {"gauss", "1, 2", "periodized Gaussian, anisotropic and rotated",
       {{"sigma", "[1e-3,0.25]", "0.1", "isotropic width (or sx, sy)"}, {"sx", "[1e-3,0.25]", "0.1", "width along x"},
        {"sy", "[1e-3,0.25]", "sx", "width along y"}, {"angle", "degrees", "0", "rotation (d=2)"}, cx, cy, d12},
       createGauss},
      {"lightfield", "2, 4", "defocused textured plane g(x + s u)",
       {{"tex", "INTEGRAND", "step", "2D (d=4) or 1D (d=2) texture"}, {"tex.*", "V", "", "a key of the texture"},
        {"s", "slope", "0.5", "slope of x against u"}, {"t", "slope", "s", "slope of y against v (d=4)"},
        {"d", "2|4", "2", "dimension: 2 (x, u) or 4 (x, y, u, v)"}},
       createLightfield},
      {"occluder", "2, 4", "masked front card at s1 over a background at s2 (double wedge)",
       {{"mask", "INDICATOR", "box", "front card's mask"}, {"mask.*", "V", "", "a key of the mask"},
        {"front", "value", "0", "front card's value"}, {"s1", "slope", "0.8", "front card's slope"},
        {"s2", "slope", "0.2", "background's slope"}, {"bg", "INDICATOR", "step", "background texture"},
        {"bg.*", "V", "", "a key of the background"}, {"d", "2|4", "2", "dimension"},
        {"grid", "0..8192", "0", "coefficient table size (0: automatic)"},
        {"super", "0..64", "0", "supersampling of the table (0: automatic)"}},
       createOccluder},
      {"embed", "2-5", "a lower-dimensional integrand g read on some axes (XY-only, UV-only)",
       {{"axes", "letters of xyuvt", "xy", "the axes g reads"}, {"d", "2..5", "4", "dimension"},
        {"g", "INTEGRAND", "disk", "the embedded integrand"}, {"g.*", "V", "", "a key of g"}},
       createEmbed},
      {"cosine", "any", "c + a cos(2 pi k.x): one frequency pair",
       {{"k", "k1;k2;...", "1;0", "integer frequency (its length is the dimension)"}, {"a", "A", "1", "amplitude"},
        {"c", "C", "0", "constant"}},
       createCosine},
  };
  return entries;
}

}  // namespace

const std::vector<IntegrandEntry>& integrandRegistry() { return mutableRegistry(); }

void registerIntegrand(const IntegrandEntry& entry) {
  std::lock_guard<std::mutex> lock(registryMutex());
  for (auto& e : mutableRegistry())
    if (e.name == entry.name) {
      e = entry;  // registering again replaces (idempotent for the same entry)
      return;
    }
  mutableRegistry().push_back(entry);
}

}  // namespace anisamp
