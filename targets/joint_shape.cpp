// Dispatch of joint shapes by "type" through the shape registry (one file per variant).
#include "targets/joint_shape.h"

#include "targets/shapes.h"

namespace anisamp {

std::unique_ptr<JointShape> parseJointShape(const nlohmann::json& j, const std::string& where, int axes) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a shape needs a string key \"type\"");
  const std::string type = j["type"].get<std::string>();
  const ShapeEntry& e = findShapeEntry(type, true, where, axes);
  JsonKeys k(j, where, &e.keys);
  return e.makeJoint(k, ShapeContext{type, "", 0, axes});
}

}  // namespace anisamp
