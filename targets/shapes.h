// The shape variants (one file each) and their factories; shape_registry.cpp lists them with
// their declared keys, and parseShape / parseJointShape dispatch by "type" through it.
#pragma once
#include <cmath>
#include <sstream>

#include "targets/shape.h"
#include "core/error.h"
#include "io/json_keys.h"

namespace anisamp {

// What a factory needs besides the shape's own keys.
struct ShapeContext {
  std::string type;     // the "type" (composed shapes: min, union, max, sum)
  std::string baseDir;  // where relative image paths start
  int depth = 0;        // nesting depth of compositions
  int axes = 2;         // axes of the projection (joint shapes)
};

std::unique_ptr<Shape> makeBlueShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeJitterShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeHairlineShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeCrossShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeBandShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeWedgeShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeImageShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<Shape> makeComposedShape(JsonKeys& k, const ShapeContext& c);

class JointShape;
std::unique_ptr<JointShape> makeShearedPlanesShape(JsonKeys& k, const ShapeContext& c);
std::unique_ptr<JointShape> makeJointBlueShape(JsonKeys& k, const ShapeContext& c);

// One shape type: for the projections of two axes (`make`) or joint over more (`makeJoint`).
struct ShapeEntry {
  std::string type;
  std::string summary;
  ParamDecls keys;
  std::unique_ptr<Shape> (*make)(JsonKeys&, const ShapeContext&) = nullptr;
  std::unique_ptr<JointShape> (*makeJoint)(JsonKeys&, const ShapeContext&) = nullptr;
};
// Every shape type, 2D ones first (`target --list-shapes`).
const std::vector<ShapeEntry>& shapeRegistry();
// The entry of `type` of the wanted kind (joint or not); InputError naming the known ones.
const ShapeEntry& findShapeEntry(const std::string& type, bool joint, const std::string& where, int axes);

// A range of defocus slopes, given directly (`smin`, `smax`) or from a depth range with the
// thin-lens shear s = scale (F / d - 1) (docs/theory.md, sections 5 and 6): `dmin`, `dmax`,
// `focus` F and `scale` = aperture size over pixel footprint. Shared by the shapes of defocus.
struct SlopeRange {
  double min = 0, max = 0;
};
SlopeRange readSlopeRange(JsonKeys& k);

inline std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// sin(pi x) / (pi x) with the limit 1 at 0.
inline double sincPiShape(double x) {
  return std::abs(x) < 1e-8 ? 1.0 : std::sin(M_PI * x) / (M_PI * x);
}

}  // namespace anisamp
