// Dispatch of joint shapes by "type" (one file per variant).
#include "targets/joint_shape.h"

#include "targets/shapes.h"

namespace anisamp {

std::unique_ptr<JointShape> parseJointShape(const nlohmann::json& j, const std::string& where, int axes) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a shape needs a string key \"type\"");
  const std::string type = j["type"].get<std::string>();
  ShapeKeys k(j, where);
  if (type == "sheared_planes") return makeShearedPlanesShape(k, axes);
  if (type == "blue") return makeJointBlueShape(k, axes);
  throw InputError(where + ".\"type\": unknown shape '" + type + "' for " + std::to_string(axes) +
                   " axes (sheared_planes, blue; the 2D shapes need a two-axis projection)");
}

}  // namespace anisamp
