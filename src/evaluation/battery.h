// The evaluation battery: the question a renderer developer asks of a designed sample table --
// is it better than what my renderer already uses? -- asked on the integrands a defocus pixel
// holds, against the samplers renderers ship, by empirical variance with 95 % intervals.
//
// Integrands (defocusBattery), in groups that each get a verdict:
//   wedge-periodic    lightfields at slopes inside the wedge [smin, smax] (edges, smooth)
//   wedge-pixel       non-periodic pixels (pixel box x square lens, no wrapping) in the wedge:
//                     checkerboard, disk edge, smooth blob, oblique step
//   wedge-pixel-disk  the same through a disk aperture (concentric map)
//   occluder          a front edge over a textured back plane: periodic and pixel, both lenses
//   outside-wedge     slopes below smin and far above smax
//   in-focus          pixels at s = 0: the texture depends on x, y alone
//   xy-only, uv-only  periodic integrands of x, y alone and of u, v alone (embed)
// In 2D: periodic edges, smooth, and non-periodic in-focus pixels.
//
// Randomization, as renderers do it: a fixed table (the pattern; PMJ02, of which renderers ship
// a few precomputed tables) is Cranley-Patterson rotated per trial, set (t div K) mod M with K
// the alignments below (every set meets every alignment); a sampler whose
// realizations are cheap gets a fresh one per trial with its own randomization (Owen-scrambled
// Sobol': a new scramble, no rotation; a rotation would cost it up to 2.4x on smooth pixels).
// An entrant with `footprintWarp` maps each trial's points onto the pixel's sheared footprint
// (samplers/footprint_warp.h) at the integrand's warp slope: what a renderer with a per-pixel
// depth oracle does; it applies to the pixel integrands only.
//
// Alignments, as a renderer's pixels see a texture: an image's pixels meet a texture at every
// offset, and Owen-scrambled nets' variance depends on where edges sit against the dyadic grid
// (edges at multiples of 1/5 cost them 1.1-1.2x per axis over the average), while a rotated
// table's CP shift moves the pixel's content against the table anyway. So with K alignments
// (BatteryOptions::alignments) trial t sees alignment t mod K: the integrand translated by
// batteryAlignmentOffset(t mod K, K) in x and y (batteryAlignmentOf: the card's textures and
// masks for pixel integrands, the points' x and y on the torus for periodic ones, nothing for
// lens-only ones), and each variance is pooled within alignments (summarizeEstimates with
// groups): the mean over the K alignments of each one's variance. K = 1: every integrand as
// its spec reads (untranslated), the battery before alignments, bit for bit.
//
// Trials are independent and seeded per (entrant, trial): results are bit-identical on any
// thread count.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "variance/variance.h"

namespace anisamp {

struct BatteryIntegrand {
  std::string group;
  std::string spec;
  // The footprint warp's slope (x, u) and (y, v) for pixel integrands: the single card's slope,
  // or an occluder's back card (the depth that carries the texture's variation, which the depth
  // oracle picks for such pixels: scenes/oracle.h); NaN where no warp applies.
  double warpSlope;
};

struct BatteryGroup {
  std::string name, description;
  std::string wedge;  // where its slopes lie against the target's wedge, in words
};

// How an integrand is translated for an alignment: Card, a pixel: spec's texture and mask move
// on their card (keys tex.dx, tex.dy, mask.dx, mask.dy; the pixel box and the lens stay); Torus,
// a periodic integrand's x and y are shifted mod 1 (the same texture translate on the torus);
// None, an integrand of u and v alone (embed:axes=uv: the lens aperture is the same in every
// pixel).
enum class BatteryAlignment { Card, Torus, None };
BatteryAlignment batteryAlignmentOf(const std::string& spec);
// Alignment k of K: (0, 0) when K = 1; else point k of the R2 sequence (Roberts 2018, the
// plastic number's powers) scaled into [0, 1/8)^2: translations under an eighth of the pixel,
// which keep each feature where it is in the pixel and spread its edges over every position
// against the dyadic grids of levels 3 and finer (the levels a net's residual variance lives on
// at N >= 64).
std::pair<double, double> batteryAlignmentOffset(std::size_t k, std::size_t K);
// The spec of a Card integrand translated by (dx, dy) (its texture, and its mask if it has one).
std::string alignedPixelSpec(const std::string& spec, double dx, double dy);

// The groups in report order, and the integrands for d = 2 or 4 with the wedge's slopes.
const std::vector<BatteryGroup>& batteryGroups(int d);
std::vector<BatteryIntegrand> defocusBattery(int d, double slopeMin = 0.25, double slopeMax = 1.0);

// One row of the battery: a fixed table (sets) or a sampler.
struct BatteryEntrant {
  std::string label;
  // Names the entrant's random stream (trial t's shift or realization comes from the seed, this
  // name and t); empty: the label. A report names its pattern "pattern" so that the same table
  // gives the same numbers under any file name.
  std::string stream;
  const PointSet* sets = nullptr;        // fixed table: CP rotation per trial, set (t div K) mod M
  std::shared_ptr<const Sampler> sampler;  // else: a fresh realization per trial
  bool rotate = true;                    // CP-rotate the sampler's realization (false for the
                                         // digitally randomized: Sampler::randomizedDigitally())
  bool footprintWarp = false;            // warp onto the pixel footprint at the integrand's slope
  bool baseline = true;                  // false: the pattern being judged (not a competitor)
  bool shipped = false;                  // what production renderers ship (PMJ02, Owen-Sobol')
};

// A sampler as an entrant: a fresh realization of `spec` per trial, CP-rotated unless the
// sampler randomizes itself digitally (Sampler::randomizedDigitally); checked for n points in d.
BatteryEntrant samplerEntrant(const std::string& label, const std::string& spec, std::size_t n, int d);

// What renderers ship and what this project builds from the classics, at N (d = 2 or 4):
// random, padded multi-jitter, xuyv (multi-jitter), PMJ02 (padded in 4D; the tables `pmj02`,
// rotated, which must outlive the result) and Owen-scrambled Sobol' (a fresh scramble per trial).
std::vector<BatteryEntrant> rendererBaselines(std::size_t n, int d, const PointSet& pmj02);
// The PMJ02 tables: `sets` realizations of pmj02 (2D) or padded:pairs=pmj02 (4D).
PointSet pmj02Tables(std::size_t n, int d, std::size_t sets, uint64_t seed);

struct BatteryOptions {
  std::size_t trials = 400;
  std::size_t alignments = 8;  // K: trial t sees alignment t mod K (1: untranslated); trials >= 2 K
  uint64_t seed = 1;
  std::function<void(double)> progress;  // fraction done, from the calling thread
};

struct BatteryRow {
  std::string label;
  bool baseline = true, footprintWarp = false;
  std::vector<EmpiricalVariance> empirical;  // per integrand; trials == 0: not applicable
};

struct BatteryVerdict {
  std::string integrand, group, bestBaseline;
  Verdict verdict;
  double ratio;            // pattern / best baseline (empirical variance)
  VarianceRatio interval;  // the ratio with its 95 % interval (variance.h)
};

struct BatteryGroupSummary {
  std::string group;
  int wins = 0, ties = 0, losses = 0;
  double geometricMeanRatio = 0;  // of pattern / best baseline over the group
  // The group's best and worst integrands for the pattern (lowest and highest ratio), with
  // their intervals, and the baseline that was best most often (ties: the first to appear).
  BatteryVerdict lowest, highest;
  std::string usualBestBaseline;
};

struct BatteryResult {
  std::size_t points = 0;
  std::vector<BatteryIntegrand> integrands;
  std::vector<std::string> descriptions;  // each integrand's canonical spec
  std::vector<BatteryRow> rows;
  // For each judged row (baseline == false): its verdicts against the best baseline of the same
  // kind (warped rows against warped baselines), per integrand and per group.
  struct Judgement {
    std::string label;
    std::vector<BatteryVerdict> verdicts;
    std::vector<BatteryGroupSummary> groups;
  };
  std::vector<Judgement> judgements;
};

// Runs every entrant on every integrand with n points per trial (every fixed table must hold n
// points of the integrands' dimension). The same trial's points serve every integrand.
BatteryResult runBattery(const std::vector<BatteryIntegrand>& integrands, const std::vector<BatteryEntrant>& entrants,
                         std::size_t n, int d, const BatteryOptions& options);

}  // namespace anisamp
