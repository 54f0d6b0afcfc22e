// Product integrands whose Owen-scrambled variance is exact (variance/owen_variance.h), and the
// panel of them that stands for the evaluation battery's groups (battery.h) when nets are
// compared or designed without trials.
//
// A product integrand is given as factor specs: "AXES=INTEGRAND" (a 1D or 2D integrand of the
// registry read on AXES: letters x y u v t or indices "0,2"), or one "pixel:..." spec, a
// battery-style pixel that is a product (square lens, checker or gauss texture, at most an
// occluder with a straight axis-aligned edge: scenes/pixel_integrand.h separablePixel), which
// stands for its XU and YV factors.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "variance/digital_shift_variance.h"
#include "variance/owen_variance.h"

namespace anisamp {

struct ProductIntegrand {
  std::vector<std::string> labels;   // one per spec given
  std::vector<HaarEnergies> factors;  // their axes partition 0..d-1 (checked where the variance is taken)
  double scale2 = 1;                  // Var f = scale2 * Var(prod of factors): a pixel's (high - low)^2 / 4 or so
  // The product's energies with scale2 folded in: owenScrambledVariance of it is Var of the estimate.
  ProductEnergies energies(int d) const;
};

// The factors' energies to `levels` per axis (2D factors: levels <= 13), and with `deep`
// enabled the 2D factors' deep strips past them (owen_variance.h DeepLevels; 1D factors then
// go to deep.levels): what a net of 2^m points, m > 13, needs for an exact variance. A pixel
// spec must be the only spec (it covers all four axes). InputError naming the spec on any bad
// one. progress(fraction, spec) before each factor (may be empty).
ProductIntegrand productIntegrand(const std::vector<std::string>& specs, int d, int levels,
                                  const std::function<void(double, const std::string&)>& progress = {},
                                  const DeepLevels& deep = {});

// The same specs as dyadic autocorrelation tables (variance/digital_shift_variance.h), to
// `levels` per axis (0: 20 for 1D factors, 11 for 2D; 2D at most 13): the product's variance
// under a random digital shift of fixed sets. A 2D factor at 13 levels is 2^26 cells (0.5 GB, a
// minute of integration); a texture read twice (xu=T, yv=T) is integrated once. InputError
// naming the spec on a bad one, and when the factors' axes do not partition 0..d-1.
DyadicProduct dyadicProduct(const std::vector<std::string>& specs, int d, int levels = 0,
                            const std::function<void(double, const std::string&)>& progress = {});

// The labels productIntegrand gives, the specs checked the same way, without the energies.
std::vector<std::string> productIntegrandLabels(const std::vector<std::string>& specs, int d);

// productIntegrand(specs, d, levels, {}, deep).energies(d), kept in `cacheDir` (created if
// missing; empty: no cache) under a name from the specs, d, levels and deep: the 13-level
// energies of a 2D factor take tens of seconds, a cached copy milliseconds. A cache file
// records its specs and is refused (recomputed and rewritten) when they differ; writes are
// atomic.
ProductEnergies cachedProductEnergies(const std::vector<std::string>& specs, int d, int levels, const std::string& cacheDir,
                                      const DeepLevels& deep = {},
                                      const std::function<void(double, const std::string&)>& progress = {});

// The deep strips (owen_variance.h DeepLevels) past a 13-level square that make a product's
// variance exact for nets of 2^m points: none for m <= 13; for m = 14..16 one computation to
// 16 levels, 5 wide, that truncatedProductEnergies cuts to m (the energies' cache then holds
// one entry for the three sizes); past 16, to m levels, m - 11 wide. Width 5 at m = 16 (m - 11
// in general) covers projections up to (2,m,2)-nets: Sobol's XU and YV are (1,m,2), dofnet's
// (0,m,2), and the variance refuses any set whose pairs reach further.
DeepLevels deepLevelsForNet(int m);
// cachedProductEnergies(specs, d, min(m, 13), cacheDir, deepLevelsForNet(m)) to m levels.
ProductEnergies netProductEnergies(const std::vector<std::string>& specs, int d, int m, const std::string& cacheDir,
                                   const std::function<void(double, const std::string&)>& progress = {});

struct ExactPanelTerm {
  std::string group;   // the battery group it stands for (battery.h): wedge-periodic, wedge-pixel, ...
  std::string label;
  std::vector<std::string> specs;  // for productIntegrand
  bool inWedge() const;            // the groups a designed table must win (wedge-periodic, wedge-pixel, occluder)
};

// Sheared periodic lightfields made separable (a 1D texture per pair) inside the wedge (s = 0.25
// to 1), outside it (2.5) and in focus, an XY-only and a UV-only integrand, and the battery's
// own product pixels that are defocused (checker at s = 0.625, 1, 2.5; blob at 0.625, 0.0625).
const std::vector<ExactPanelTerm>& exactDefocusPanel();

// The battery's occluders (a front card at s1 = 1 over the back card at s = 0.25) made products
// (separablePixel): a straight edge along a card axis, the front's radiance the texture's rest
// level: checker with the edge in XU, blob with the edge in XU and in YV. Group "occluder", in
// the wedge. Not in exactDefocusPanel, which the shipped tables were designed on; a design adds
// them on request (DofNetDesignRequest::occluders).
const std::vector<ExactPanelTerm>& exactOccluderTerms();

}  // namespace anisamp
