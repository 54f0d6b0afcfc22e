// A scene's defocus target: the dof-wedge design (targets/presets) with its XU/YV wedges spanning
// the pixel slopes of the scene's card depths, named after the scene file.
#pragma once
#include <string>

#include "scenes/scene.h"

namespace anisamp {

struct SceneTarget {
  double slopeMin = 0, slopeMax = 0;  // the wedges' slope range (Scene::pixelSlope of the cards)
  std::string name;                   // "scene-STEM", STEM the file name without directory and extension
  std::string json;                   // the target file's text
};

// InputError unless the scene declares the pixel and defocus effects (a 4D x, y, u, v target).
SceneTarget sceneDefocusTarget(const Scene& scene, const std::string& sceneFile);

}  // namespace anisamp
