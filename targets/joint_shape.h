// Joint shapes: target spectra over k >= 3 axes at once (the whole 4D set), for what no 2D
// projection sees. A defocused texture at slope s puts its energy on the 4D planes
// nu_u = s nu_x, nu_v = s nu_y, where (nu_x, nu_y) and (nu_u, nu_v) are both non-zero: the XU
// and YV projections only hold the lines nu_y = nu_v = 0 and nu_x = nu_u = 0 of those planes,
// so only a joint term can lower the power where much of that energy lies.
//
// Frequencies are integer vectors nu[0..k) in the order of the projection's axes; radii are in
// units of N^(1/k) (the inverse mean spacing of N points in k dimensions; sqrt(N) for k = 2,
// as for 2D shapes). A joint term is meant for the low frequencies, where the variance of
// smooth integrands lies: its grid is dense in k dimensions, (2R+1)^k modes, so its radius is
// capped (key "radius_max", integer frequencies, default 16).
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "targets/shape.h"

namespace anisamp {

class JointShape {
 public:
  virtual ~JointShape() = default;
  virtual std::string kind() const = 0;
  virtual ShapeValue at(const int* nu, double unit) const = 0;
  virtual std::vector<Zone> zones() const = 0;
  virtual int zoneOf(const int* nu, double unit) const = 0;
  // Largest radius where the shape constrains anything, in integer frequencies, for
  // unit = N^(1/k).
  virtual double extent(double unit) const = 0;
  // Cap on the grid radius in integer frequencies, whatever N: the grid has (2R+1)^k modes and
  // its FFT (2 (2R+1))^k cells (16 in 4D: 1.2 million modes, 0.3 GiB of FFT grid).
  virtual int maximumGridRadius() const = 0;
};

// The JSON key of every joint shape for that cap, and its default.
constexpr int kJointDefaultMaxRadius = 16;

// Builds a joint shape for `axes` axes from its JSON object; errors name `where` and the key.
std::unique_ptr<JointShape> parseJointShape(const nlohmann::json& j, const std::string& where, int axes);

}  // namespace anisamp
