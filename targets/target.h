// Target spectra: the paper's design principles as concrete, checkable goals.
//
// A Target has, for each projection (a pair of axes of a d-D point set), a shape giving the
// desired power T(nu) and weight W(nu) on the spectrum engine's integer frequency grid, and a
// weight lambda of the projection in the objective and the total metrics. Targets are JSON:
//   {"name": "dof-wedge", "dims": 4, "description": "...",
//    "projections": [{"axes": "xu", "lambda": 1, "shape": {"type": "wedge", ...},
//                     "low_frequency_boost": {"radius": 8, "power": 2}}, ...],
//    "tolerances": {"zero_mean": 0.1, "zone_energy": 0.1, "l2": 0.5}}
// Presets (targets/presets/*.json) are compiled into the binary and found by name.
//
// Example:
//   Target t = loadTarget("dof-wedge");
//   RenderedTarget r = renderTarget(t, 4096, 0);   // T and W for every projection
//   for (const auto& w : realizabilityWarnings(t, r, 4096)) std::cerr << w << "\n";
#pragma once
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "targets/joint_shape.h"
#include "targets/shape.h"

namespace anisamp {

// Low-frequency emphasis of a projection's weights: W(nu) *= 1 + (radius / |nu|)^power for
// nu != 0, radius in integer frequencies (not sqrt(N) units: an integrand's spectrum sits at
// fixed frequencies whatever N is). Why: the variance is sum P_f P_S and integrand spectra
// fall like a power of |nu| (a disk texture's like |nu|^-3), so a handful of the lowest modes
// carry most of the variance; with equal weights the least-squares objective trades them for
// the many high ones. JSON: "low_frequency_boost": {"radius": 8, "power": 2}.
struct LowFrequencyBoost {
  double radius = 0.0;  // 0: no boost
  double power = 2.0;
  double factor(double frequencyNorm) const {
    return radius > 0 && frequencyNorm > 0 ? 1.0 + std::pow(radius / frequencyNorm, power) : 1.0;
  }
};

// A projection is two axes of the point set with a 2D shape, or three or more axes (a joint
// term, e.g. "xyuv") with a joint shape (targets/joint_shape.h) on its own, smaller grid.
struct ProjectionTargetSpec {
  std::string label;        // "xu", "xyuv", or "0,2"
  std::vector<int> axes;    // the axes of the point set, 2..4
  double lambda = 1.0;
  LowFrequencyBoost boost;
  std::shared_ptr<Shape> shape;       // two axes
  std::shared_ptr<JointShape> joint;  // three or more axes
};

struct Tolerances {
  double zeroMean = 0.1;    // mean power inside zero regions, in white-noise units
  double zoneEnergy = 0.1;  // mean power in each zero zone (band, wedge, disk)
  double l2 = 0.5;          // weighted RMS of P - T over W, white-noise units
};

struct Target {
  std::string name, description, source;  // source: the file, or "preset NAME"
  int dims = 2;
  std::vector<ProjectionTargetSpec> projections;
  Tolerances tolerances;
};

// A preset name (blue, wide-cross, dof-wedge, dof-band, ...) or a JSON file path. InputError
// naming the file and the key for malformed JSON, unknown shapes, out-of-range parameters.
Target loadTarget(const std::string& nameOrPath);
Target parseTarget(const std::string& jsonText, const std::string& source, const std::string& baseDir);
std::vector<std::string> presetNames();
// The dof-wedge preset with its XU and YV wedges moved to the slopes [smin, smax] (a scene's
// depth range), as JSON text: one design of defocus targets whatever the slopes.
std::string defocusTargetJson(double smin, double smax, const std::string& name, const std::string& description);
std::string presetJson(const std::string& name);  // empty if unknown

// T and W of one projection on the k-axis grid -R..R (first axis fastest, as DenseSpectrum).
struct RenderedProjection {
  ProjectionTargetSpec spec;
  int radius = 0;
  std::vector<double> power, weight;
  std::vector<int> zone;         // zone index per frequency, -1 outside every zone
  std::vector<Zone> zones;
  int side() const { return 2 * radius + 1; }
  int axes() const { return int(spec.axes.size()); }
};
struct RenderedTarget {
  std::vector<RenderedProjection> projections;
  std::size_t points = 0;
  // The grid radius shared by the two-axis projections (0 if there are none).
  int planeRadius() const;
};

// The grid radius that covers every constrained frequency of the two-axis projections for N
// points (>= 8); a joint projection's radius is ceil(extent N^(1/k)), at least 1 and at most
// its shape's maximumGridRadius().
int targetGridRadius(const Target& t, std::size_t n);
int jointGridRadius(const ProjectionTargetSpec& p, std::size_t n);
// radius 0: targetGridRadius(t, n). `radius` applies to the two-axis projections only.
RenderedTarget renderTarget(const Target& t, std::size_t n, int radius);

// Warnings, each saying by how much: zero-constrained frequency pairs nu, -nu near the d N
// degrees of freedom (Torquato's stealthiness ratio chi = pairs / (d N), warned above 0.5, the
// limit of disordered stealthy sets), and projections whose T does not tend to 1 at high
// frequency (outer-ring mean off by more than 0.1).
std::vector<std::string> realizabilityWarnings(const Target& t, const RenderedTarget& r, std::size_t n);

}  // namespace anisamp
