// The shape variants (one file each) and their factories; shape.cpp dispatches by "type".
#pragma once
#include <cmath>
#include <sstream>

#include "targets/shape.h"
#include "targets/shape_util.h"

namespace anisamp {

std::unique_ptr<Shape> makeBlueShape(ShapeKeys& k);
std::unique_ptr<Shape> makeJitterShape(ShapeKeys& k);
std::unique_ptr<Shape> makeHairlineShape(ShapeKeys& k);
std::unique_ptr<Shape> makeCrossShape(ShapeKeys& k);
std::unique_ptr<Shape> makeBandShape(ShapeKeys& k);
std::unique_ptr<Shape> makeWedgeShape(ShapeKeys& k);
std::unique_ptr<Shape> makeImageShape(ShapeKeys& k, const std::string& baseDir);
std::unique_ptr<Shape> makeComposedShape(ShapeKeys& k, const std::string& op, const std::string& baseDir, int depth);

class JointShape;
std::unique_ptr<JointShape> makeShearedPlanesShape(ShapeKeys& k, int axes);
std::unique_ptr<JointShape> makeJointBlueShape(ShapeKeys& k, int axes);

// A range of defocus slopes, given directly (`smin`, `smax`) or from a depth range with the
// thin-lens shear s = scale (F / d - 1) (docs/theory.md, sections 5 and 6): `dmin`, `dmax`,
// `focus` F and `scale` = aperture size over pixel footprint. Shared by the shapes of defocus.
struct SlopeRange {
  double min = 0, max = 0;
};
SlopeRange readSlopeRange(ShapeKeys& k);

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
