// Golden spectra: a regression test for anisotropic spectra (`anisamp check --golden`,
// `--write-golden`).
//
// A golden file holds the mean power spectra of M sets of N points on several projections (2D
// pairs such as XY, UV, XU, YV, and joint terms such as XYUV on a smaller grid), with what made
// them (source, N, M, dims, anisamp version) and the test's family-wise false-alarm rate alpha.
// A later point set is compared bin by bin, where the bins of each projection are
//   rings  radial shells of width 1,
//   cones  (2D projections) 16 angular sectors of the half-plane, each in 4 radial bands (a
//          shear or a rotation moves power between cones at the same radius, which rings miss),
//   cells  cubes of side 4 frequencies of the grid (the finest comparison: where, not only how
//          far out or which way).
// Frequencies nu and -nu carry the same power, so each bin counts one of each pair; DC is left
// out.
//
// The test (docs/check.md): for randomized sets, the periodogram at a frequency is close to an
// exponential variable with mean mu(nu) (its Fourier sum is a sum of many independent phases),
// so the mean of M sets is close to Gamma(M, mu / M). Where the sum is not circular (jittered
// sets near half their grid frequency) the periodogram varies more than an exponential does,
// so the variance per frequency is measured: a golden keeps the second moment of the power
// over its sets, the points under test give theirs, and the two are pooled (the exponential's
// mu^2 where a side has one set). A bin's mean over c frequencies is then taken as Gamma with
// the moment-matched (Satterthwaite) shape k = M (sum mu)^2 / sum var; under "the same
// sampler" the ratio of the two bin means is F(2 k_test, 2 k_golden) (Gamma(k_test) against a
// golden of unknown M, taken as exact), and each bin gets a two-sided p-value. A bin fails when p < alpha / K, K the number of bins over all projections
// (Bonferroni): the probability that a set from the golden's own sampler fails anywhere is at
// most alpha (default 0.01), up to the accuracy of the Gamma model (tested: Golden.FalseAlarm...).
// Bins whose pooled power is below kGoldenZeroPower (1e-12 of white noise) on both sides are
// equal; one side zero where the other is not fails (a lattice's exact zeros, a net's axes).
// Deterministic sets (M = 1 lattices, unscrambled nets) do not fluctuate: they pass only against
// themselves, which is what a regression check of a fixed table wants.
#pragma once
#include <string>
#include <vector>

#include "core/point_set.h"
#include "spectra/spectrum.h"

namespace anisamp {

constexpr double kGoldenZeroPower = 1e-12;
constexpr double kGoldenDefaultAlpha = 0.01;
constexpr int kGoldenCellSide = 4;
constexpr int kGoldenCones = 16;
constexpr int kGoldenConeBands = 4;

struct GoldenProjection {
  std::string label;        // "xy", "xu", "xyuv"
  std::vector<int> axes;    // axes of the point set
  int radius = 0;           // grid -R..R on every axis, first axis fastest (DenseSpectrum order)
  std::vector<double> power;
  std::vector<double> secondMoment;  // mean over the sets of P^2; empty if unknown (exponential)
};

struct GoldenSpectrum {
  int formatVersion = 1;
  std::string anisampVersion, source;
  std::size_t points = 0, sets = 0;  // sets 0: unknown, the golden is taken as exact
  int dims = 0;
  double alpha = kGoldenDefaultAlpha;
  std::vector<GoldenProjection> projections;
};

// The projections a golden holds by default: every pair of axes (xy for 2D; xy, xz, yz for 3D;
// the six pairs of 4D) and, for d = 3 or 4, the joint term of all axes.
std::vector<std::string> defaultGoldenProjections(int dims);
// Mean spectra of `points` on each projection (labels as --proj takes them: "xu", "0,2",
// "xyuv"): 2D pairs at `radius`, joint terms (three or more axes) at `jointRadius`.
GoldenSpectrum makeGolden(const PointSet& points, const std::vector<std::string>& projections, int radius,
                          int jointRadius, const std::string& source, double alpha, const SpectrumOptions& options);
// JSON, written atomically; read back with every key checked (InputError naming file and key).
void writeGolden(const std::string& path, const GoldenSpectrum& g);
GoldenSpectrum readGolden(const std::string& path);
// A spectrum image written by `anisamp spectrum -o X.exr` (its sets from the anisampSets
// attribute) as a one-projection golden of the given projection label.
GoldenSpectrum readGoldenExr(const std::string& path, const std::string& projection, int dims);

struct GoldenBin {
  std::string projection, kind, name;  // kind: ring, cone, cell; name says where
  std::size_t frequencies = 0;         // independent frequencies in the bin
  double golden = 0, measured = 0;     // bin means (white noise = 1)
  double pValue = 1;
};

struct GoldenComparison {
  double alpha = 0;
  std::size_t bins = 0;  // K: the tests made
  double threshold = 0;  // alpha / K
  std::vector<GoldenBin> failures;
  GoldenBin worst;       // the smallest p-value
  bool passed() const { return failures.empty(); }
};

// Compares `points` with the golden on each of its projections. `alpha` <= 0 uses the golden's.
GoldenComparison compareWithGolden(const GoldenSpectrum& golden, const PointSet& points, double alpha,
                                   const SpectrumOptions& options);

// Mean power and mean squared power over the sets, per frequency of the projection's grid.
struct SpectrumMoments {
  std::vector<double> mean, secondMoment;
};
SpectrumMoments spectrumMoments(const PointSet& points, const std::vector<int>& axes, int radius,
                                const SpectrumOptions& options);

// One side of a bin: its frequencies' mean powers, their second moments (empty: exponential)
// and the number of sets (0: exact, no fluctuation).
struct GoldenBinSide {
  std::vector<double> mean, secondMoment;
  std::size_t sets = 0;
};
// The two-sided p-value of one bin, measured against golden, as above. Exposed for tests.
double goldenBinPValue(const GoldenBinSide& golden, const GoldenBinSide& measured);

}  // namespace anisamp
