// Matching metrics between point sets and a target: one definition used by the optimizer's
// stopping rule, `anisamp check` and `anisamp evaluate`. P is the expected spectrum (mean
// periodogram over the sets), in white-noise units (white noise = 1).
//   l2          sqrt( sum W (P - T)^2 / sum W ): the weighted RMS error;
//   zero_mean   mean of P over the zero region (T < 0.05, W > 0), and zero_max its maximum;
//   zone energy mean of P in each named zone (wedge, band, zero disk): energy relative to white
//               noise;
// per projection, and in total: l2 pooled over projections with weights lambda, zero_mean
// pooled over all zero frequencies, zero_max the largest.
#pragma once
#include <string>
#include <vector>

#include "core/point_set.h"
#include "spectra/spectrum.h"
#include "targets/target.h"

namespace anisamp {

struct ZoneEnergy {
  std::string name;
  bool zero = false;
  std::size_t count = 0;
  double meanPower = 0;
};

struct ProjectionMetrics {
  std::string label;
  std::vector<int> axes;
  double l2 = 0, zeroMean = 0, zeroMax = 0;
  std::size_t zeroCount = 0;
  std::vector<ZoneEnergy> zones;
};

struct MatchReport {
  std::vector<ProjectionMetrics> projections;
  double l2 = 0, zeroMean = 0, zeroMax = 0;
  int radius = 0;
};

// Metrics of given expected spectra (one per rendered projection, same grid).
MatchReport matchMetrics(const RenderedTarget& target, const std::vector<DenseSpectrum>& spectra);
// Computes the spectra of `points` on the target's grid, then the metrics.
MatchReport matchPointSet(const Target& target, const PointSet& points, const SpectrumOptions& options,
                          std::vector<DenseSpectrum>* spectraOut = nullptr);

struct CheckFailure {
  std::string projection, metric;
  double value = 0, tolerance = 0;
};
std::vector<CheckFailure> checkAgainst(const MatchReport& r, const Tolerances& tol);

}  // namespace anisamp
