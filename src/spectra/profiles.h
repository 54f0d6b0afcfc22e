// Profiles of dense spectra and their images.
//
// Radial shells: shell i holds the frequencies with (i - 1/2) w <= |nu| < (i + 1/2) w (w the
// shell width in integer-frequency units, default 1), for shells that lie inside the grid
// (|nu| <= R); the DC term is left out. Anisotropy of a shell, in dB, is 10 log10(variance /
// mean^2) of the power over its frequencies (Lagae & Dutre 2008: a single white-noise
// periodogram gives 0 dB, an average of M independent ones -10 log10 M).
// Directional cones (2D grids): K cones over the half circle, cone c centred on the angle
// c pi / K (cone 0 holds the first axis; for even K, cone K/2 holds the second), covering
// [(c - 1/2) pi / K, (c + 1/2) pi / K) mod pi, because P(nu) = P(-nu); the cones of the
// anisotropic variance formula.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "spectra/spectrum.h"

namespace anisamp {

struct Shell {
  double radius = 0;      // centre radius i w
  std::size_t count = 0;  // frequencies in the shell
  double mean = 0, variance = 0;
  // 10 log10(variance / mean^2); NaN where it is undefined (no variation, or zero mean): an empty
  // field in CSV, null in JSON (a -300 dB sentinel would plot as data).
  double anisotropyDb = 0;
};

std::vector<Shell> radialProfile(const DenseSpectrum& spec, double shellWidth = 1.0);
// A figure of radial profiles (psa-style): mean power against radius (log scale; white noise is
// 1) and anisotropy in dB against radius, one curve per labelled profile (gnuplot).
void plotRadialProfiles(const std::string& pngPath, const std::string& title,
                        const std::vector<std::pair<std::string, std::vector<Shell>>>& profiles);

struct ConeProfile {
  int cone = 0;
  double angle = 0;  // centre angle, radians in [0, pi)
  std::vector<Shell> shells;
};
// InputError unless the spectrum is 2D and cones >= 1.
std::vector<ConeProfile> coneProfiles(const DenseSpectrum& spec, int cones, double shellWidth = 1.0);
// A figure of cone profiles: mean power against radius in each cone (log scale), one curve per
// cone labelled by its centre angle in degrees (gnuplot).
void plotConeProfiles(const std::string& pngPath, const std::string& title, const std::vector<ConeProfile>& cones);

// Exact power along the integer direction (p, q) of the projection `axes` of `points`:
// frequencies t (p, q) / gcd(p, q) for t = 0..length.
struct SlicePoint {
  int t = 0;
  std::vector<int> nu;
  double power = 0;
};
std::vector<SlicePoint> exactSlice(const PointSet& points, const std::vector<int>& axes, int p,
                                   int q, int length);

// The EXR image of a 2D spectrum (exact values, see io/image_io.h for the layout).
GrayImage spectrumImage(const DenseSpectrum& spec);
// CSV (header row) and JSON renderings.
std::string radialCsv(const std::vector<Shell>& shells);
std::string conesCsv(const std::vector<ConeProfile>& cones);
// The same as JSON arrays (what `spectrum --radial X.json`, `--profiles X.json` and `--json` write;
// an undefined anisotropy is null).
nlohmann::json radialJson(const std::vector<Shell>& shells);
nlohmann::json conesJson(const std::vector<ConeProfile>& cones);
std::string sliceCsv(const std::vector<SlicePoint>& slice);

}  // namespace anisamp
