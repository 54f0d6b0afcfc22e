// The shape registry: one entry per shape type with the keys it reads (declared once here, so
// `target --list-shapes`, unknown-key errors and the factories' reads agree).
#include "targets/joint_shape.h"
#include "targets/shapes.h"

namespace anisamp {

namespace {

ParamDecls with(ParamDecls a, const ParamDecls& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const std::vector<ShapeEntry>& shapeRegistry() {
  const ParamDecls weights = {{"inside", "[0,1e12]", "1", "weight of the power inside the shape"},
                              {"outside", "[0,1e12]", "0", "weight of the power outside it"}};
  // readSlopeRange: slopes directly, or a depth range through the thin-lens shear.
  const ParamDecls slopes = {{"smin", "slope", "0", "smallest defocus slope"},
                             {"smax", "slope", "smin", "largest defocus slope"},
                             {"dmin", "depth", "1", "nearest depth (instead of smin, smax)"},
                             {"dmax", "depth", "dmin", "farthest depth"},
                             {"focus", "depth", "1", "focus distance F"},
                             {"scale", "ratio", "1", "aperture size over pixel footprint"}};
  const ParamDecl rho1{"rho", "[0,10]", "1", "radius of the constrained region, in units of sqrt(N)"};
  static const std::vector<ShapeEntry> entries = {
      {"blue", "blue noise: zero power inside a disk of radius rho, optional peak at its edge",
       with({{"rho", "[0,10]", "0.7", "zero-region radius, in units of sqrt(N)"},
             {"peak", "[0,100]", "0", "height of the ring at the edge"},
             {"peak_width", "[1e-3,10]", "0.1", "width of the ring"}},
            weights),
       makeBlueShape},
      {"jitter", "the power spectrum of jittered sampling (closed form)",
       {rho1, {"weight", "[0,1e12]", "1", "weight"}}, makeJitterShape},
      {"hairline", "N-rooks: zero power on the axes", {rho1, {"weight", "[0,1e12]", "1", "weight"}}, makeHairlineShape},
      {"cross", "a (0,m,2)-net's zero region: (|a|+1)(|b|+1) <= kappa N inside rho",
       with({{"kappa", "[0,1]", "0.0625", "size of the hyperbolic cross over N"}, rho1}, weights), makeCrossShape},
      {"band", "a zero band through the origin at an angle",
       with({{"angle", "degrees", "0", "direction of the band"}, {"width", "[0,10]", "0.05", "half-width"},
             {"width_freq", "[0,1e6]", "0.5", "half-width in frequencies"}, rho1},
            weights),
       makeBandShape},
      {"wedge", "a double wedge of slopes in an XU or YV projection (defocus)",
       with(with(slopes, {rho1, {"width_freq", "[0,1e6]", "0.5", "half-width in frequencies"}}), weights), makeWedgeShape},
      {"image", "power (and weight) read from EXR images of side 2R+1",
       {{"power", "FILE.exr", "", "the target power, required"}, {"weight", "FILE.exr", "", "per-frequency weights"}},
       makeImageShape},
      {"min", "pointwise minimum of shapes", {{"shapes", "[SHAPE...]", "", "the shapes"}}, makeComposedShape},
      {"union", "the same as min", {{"shapes", "[SHAPE...]", "", "the shapes"}}, makeComposedShape},
      {"max", "pointwise maximum of shapes", {{"shapes", "[SHAPE...]", "", "the shapes"}}, makeComposedShape},
      {"sum", "weighted sum of shapes",
       {{"shapes", "[SHAPE...]", "", "the shapes"}, {"weights", "[w...]", "", "one weight per shape (all 1)"}},
       makeComposedShape},
      {"sheared_planes", "joint xyuv: zero power on the planes a defocus slope's integrand lives on",
       with(with(slopes, {{"rho", "[0,10]", "0.6", "radius of the planes' zero region, in units of N^e"},
                          {"radius_exponent", "[0,1]", "0.25", "the exponent e"},
                          {"radius_max", "1..64", std::to_string(kJointDefaultMaxRadius), "largest radius"},
                          {"width_freq", "[0,1e6]", "1", "thickness of the planes in frequencies"}}),
            weights),
       nullptr, makeShearedPlanesShape},
      {"blue", "joint: zero power inside a ball",
       with({{"rho", "[0,10]", "0.5", "ball radius"},
             {"radius_max", "1..64", std::to_string(kJointDefaultMaxRadius), "largest radius"}},
            weights),
       nullptr, makeJointBlueShape},
  };
  return entries;
}

const ShapeEntry& findShapeEntry(const std::string& type, bool joint, const std::string& where, int axes) {
  std::string names;
  for (const auto& e : shapeRegistry()) {
    if ((e.makeJoint != nullptr) != joint) continue;
    if (e.type == type) return e;
    names += (names.empty() ? "" : ", ") + e.type;
  }
  if (joint)
    throw InputError(where + ".\"type\": unknown shape '" + type + "' for " + std::to_string(axes) + " axes (" + names +
                     "; the 2D shapes need a two-axis projection)");
  throw InputError(where + ".\"type\": unknown shape '" + type + "' (" + names + ")");
}

}  // namespace anisamp
