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
  static std::vector<IntegrandEntry> entries = {
      {"step", "1, 2", "half-plane indicator [x cos(theta) + y sin(theta) < c]", "theta=0 c=0.5 d=2", createStep},
      {"box", "1, 2", "rectangle indicator (rotated), clipped to the square", "cx cy=0.5 w h=0.25 angle=0 | d=1: a=0.25 b=0.75", createBox},
      {"disk", "1, 2", "disk indicator on the torus (Bessel J1 coefficients)", "cx cy=0.5 r=0.3 d=2", createDisk},
      {"gauss", "1, 2", "periodized Gaussian, anisotropic and rotated", "sigma=0.1 | sx sy angle; cx cy=0.5 d=2", createGauss},
      {"lightfield", "2, 4", "defocused textured plane g(x + s u)", "tex=step tex.KEY s=0.5 t=s d=2", createLightfield},
      {"occluder", "2, 4", "masked front card at s1 over a background at s2 (double wedge)",
       "mask=box mask.KEY front=0 s1=0.8 s2=0.2 bg=step bg.KEY d=2 grid super", createOccluder},
      {"embed", "2-5", "a lower-dimensional integrand g read on some axes (XY-only, UV-only)",
       "axes=xy d=4 g=disk g.KEY", createEmbed},
      {"cosine", "any", "c + a cos(2 pi k.x): one frequency pair", "k=1;0 a=1 c=0", createCosine},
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
