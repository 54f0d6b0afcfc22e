#include "scenes/scene_target.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "targets/target.h"

namespace anisamp {

SceneTarget sceneDefocusTarget(const Scene& scene, const std::string& sceneFile) {
  if (!scene.has(Effect::Defocus) || !scene.has(Effect::Pixel))
    throw InputError(sceneFile + ": a scene target needs the pixel and defocus effects (4D x, y, u, v)");
  SceneTarget t;
  t.slopeMin = 1e300;
  t.slopeMax = -1e300;
  for (const auto& c : scene.cards()) {
    t.slopeMin = std::min(t.slopeMin, scene.pixelSlope(c.depth));
    t.slopeMax = std::max(t.slopeMax, scene.pixelSlope(c.depth));
  }
  const std::size_t slash = sceneFile.rfind('/');
  std::string stem = sceneFile.substr(slash == std::string::npos ? 0 : slash + 1);
  stem = stem.substr(0, stem.rfind('.'));
  for (char& c : stem)  // the target's name goes into file names: letters, digits, '.', '_', '-'
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '-';
  t.name = "scene-" + stem;
  t.json = defocusTargetJson(t.slopeMin, t.slopeMax, t.name,
                             "The dof-wedge design with XU/YV wedges spanning the pixel slopes of the scene's depths");
  return t;
}

}  // namespace anisamp
