// Shapes of target spectra on one 2D projection: a desired power T(nu) >= 0 and a weight
// W(nu) >= 0 saying where it matters, with T(nu) = T(-nu). Radii and widths are given in units
// of sqrt(N) (the inverse of the mean point spacing of N points in a 2D projection), so a
// target scales with N. Shapes compose (min, max, weighted sum) and may name zones (the
// regions whose energy the metrics report: a band, a wedge, a zero disk).
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace anisamp {

struct ShapeValue {
  double power = 1.0;   // T
  double weight = 0.0;  // W
};

// A named region of the projection's frequency plane.
struct Zone {
  std::string name;     // e.g. "wedge s=[0.2,0.8]"
  bool zero = false;    // the target wants (near) zero power there
  bool wedge = false;   // a double wedge of slopes [slopeMin, slopeMax]
  double slopeMin = 0, slopeMax = 0;
};

class Shape {
 public:
  virtual ~Shape() = default;
  virtual std::string kind() const = 0;
  // (a, b): frequency along the projection's first and second axis; unit = sqrt(N).
  virtual ShapeValue at(double a, double b, double unit) const = 0;
  // The zones this shape defines and, for `zoneOf`, which zone (index into zones(), or -1) a
  // frequency falls in.
  virtual std::vector<Zone> zones() const { return {}; }
  virtual int zoneOf(double a, double b, double unit) const { return -1; }
  // Largest radius (in sqrt(N) units) where the shape constrains anything.
  virtual double extent() const = 0;
  // Smallest grid radius in integer frequencies the shape needs regardless of N (images).
  virtual int minimumGridRadius() const { return 0; }
};

// Builds a shape from its JSON object; `where` ("targets/presets/dof-wedge.json:
// projections[1].shape") prefixes errors, which name the key; `baseDir` resolves image paths.
// Compositions nest at most kMaxShapeNesting deep (a deeper file is an InputError, never a stack
// overflow).
constexpr int kMaxShapeNesting = 32;
std::unique_ptr<Shape> parseShape(const nlohmann::json& j, const std::string& where,
                                  const std::string& baseDir, int depth = 0);

}  // namespace anisamp
