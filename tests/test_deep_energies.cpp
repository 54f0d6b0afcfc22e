// Deep energies (variance/owen_variance.h DeepLevels): a 2D factor's Haar energies past its
// square grid on two strips, which make the Owen-scrambled variance of nets larger than 2^13
// points exact. Checked against the full square where both fit, against the outer product of
// exact 1D energies for a separable factor with an axis-aligned edge out to 16 levels, and by
// the variance's refusal where a net weighs an unknown level differently from 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "integrands/integrand.h"
#include "samplers/dofnet.h"
#include "samplers/sampler.h"
#include "scenes/pixel_integrand.h"
#include "variance/owen_variance.h"

namespace anisamp {
namespace {

SharedDigitHistogram netOf(const std::string& spec, std::size_t n) {
  return SharedDigitHistogram::ofDigitalNet(generatePointSet(*makeSamplerFromSpec(spec + ":randomize=none"), n, 4, 1, 1));
}

struct NamedFactor {
  std::string name;
  PlaneFactor factor;
};

// Slanted edges (a checker seen through a defocused lens), axis-aligned ones (a box texture in
// focus), a smooth factor, and a disk (an edge of every slope).
std::vector<NamedFactor> hardFactors() {
  const SeparablePixel checker = separablePixel("pixel:s=0.625,tex=checker,tex.scale=5");
  return {{"checker pixel xu s=0.625", checker.xu},
          {"box in focus", PlaneFactor{[](double x, double) { return x >= 0.3 && x < 0.7 ? 1.0 : 0.0; }}},
          {"gauss s=0.25", PlaneFactor{[](double x, double u) {
             const double z = x + 0.25 * (u - 0.5) - 0.5;
             return std::exp(-z * z / (2 * 0.12 * 0.12));
           }}},
          {"disk r=0.3", PlaneFactor{[](double a, double b) {
             return (a - 0.5) * (a - 0.5) + (b - 0.5) * (b - 0.5) < 0.09 ? 1.0 : 0.0;
           }}}};
}

TEST(DeepEnergies, StripsKnowTheirLevelsAndTheEnergyAddsUp) {
  // Square 8 with strips to 11 levels, 3 wide: known exactly on the square and the strips, and
  // the known energy plus the residual is the square's ||g||^2 (the strips move energy out of
  // the residual; kResidualShare allows for the two quadratures' differences at edges).
  const double kRoundoff = 1e-12, kResidualShare = 0.05;
  const int square = 8;
  const DeepLevels deep{11, 3};
  for (const NamedFactor& f : hardFactors()) {
    const HaarEnergies coarse = haarEnergies(f.factor, 0, 2, square);
    const HaarEnergies strips = haarEnergies(f.factor, 0, 2, square, deep);
    ASSERT_EQ(strips.levels, deep.levels);
    ASSERT_EQ(strips.energy.size(), std::size_t(12 * 12));
    for (std::size_t at = 0; at < strips.energy.size(); ++at) {
      const int ka = int(at) / 12, kb = int(at) % 12;
      const bool inSquare = ka <= square && kb <= square, inStrip = kb <= deep.strip || ka <= deep.strip;
      EXPECT_EQ(strips.isKnown(at), inSquare || inStrip) << f.name << " (" << ka << ", " << kb << ")";
      if (inSquare) {
        EXPECT_EQ(strips.energy[at], coarse.energy[std::size_t(ka) * (square + 1) + kb]) << f.name;
      }
      if (!strips.isKnown(at)) {
        EXPECT_EQ(strips.energy[at], 0.0) << f.name;
      }
    }
    const double norm = coarse.projectedSquaredNorm() + coarse.residual;
    const double total = strips.projectedSquaredNorm() + strips.residual;
    EXPECT_GE(total, norm * (1 - kRoundoff)) << f.name;
    EXPECT_LE(total - norm, kResidualShare * coarse.residual + kRoundoff * norm) << f.name << ": the energy adds up";
    EXPECT_LE(strips.residual, coarse.residual) << f.name;
  }
}

TEST(DeepEnergies, SmoothFactorsStripsEqualTheFullSquaresEntries) {
  // A smooth factor has no edge cells: the strips' entries (cells 2^-10 by 2^-4, refined) are
  // the full 10-level square's to quadrature accuracy, kRelative or kFloor of ||g||^2.
  const double kRelative = 1e-8, kFloor = 1e-15;
  const int full = 10, square = 6;
  const DeepLevels deep{full, 4};
  const PlaneFactor gauss = hardFactors()[2].factor;
  const HaarEnergies reference = haarEnergies(gauss, 0, 2, full);
  const HaarEnergies strips = haarEnergies(gauss, 0, 2, square, deep);
  const double norm = reference.projectedSquaredNorm() + reference.residual;
  int compared = 0;
  for (std::size_t at = 0; at < reference.energy.size(); ++at) {
    const int ka = int(at) / (full + 1), kb = int(at) % (full + 1);
    if (!strips.isKnown(at) || (ka <= square && kb <= square)) continue;
    EXPECT_NEAR(strips.energy[at], reference.energy[at], kRelative * reference.energy[at] + kFloor * norm)
        << "levels (" << ka << ", " << kb << ")";
    ++compared;
  }
  EXPECT_EQ(compared, 2 * (full - square) * (deep.strip + 1));
}

TEST(DeepEnergies, AxisAlignedEdgeOutTo16LevelsMatchesTheExactAxisFactors) {
  // g(a, b) = box(a) wave(b): its energies are the outer product of the 1D ones, which the 1D
  // quadrature has exactly (it splits at the box's breakpoints). The strips reach 16 levels
  // along a; at an edge inside a cell the 4 x 4 rule errs as the square grid's finest cells do
  // (6.6 % at the two finest levels, measured), within kRelative; entries whose exact energy is
  // below kFloor of ||g||^2 (the symmetric box's and cosine's vanishing levels) against kFloor.
  const double kRelative = 0.1, kFloor = 1e-12;
  const AxisFactor box{[](double a) { return a >= 0.3 && a < 0.7 ? 1.0 : 0.0; }, {0.3, 0.7}};
  const AxisFactor wave{[](double b) { return 1 + 0.5 * std::cos(6.283185307179586 * b); }, {}};
  const int square = 6;
  const DeepLevels deep{16, 3};
  const HaarEnergies ea = haarEnergies(box, 0, deep.levels), eb = haarEnergies(wave, 2, deep.levels);
  const HaarEnergies plane =
      haarEnergies(PlaneFactor{[&](double a, double b) { return box.value(a) * wave.value(b); }}, 0, 2, square, deep);
  const double norm = (ea.projectedSquaredNorm() + ea.residual) * (eb.projectedSquaredNorm() + eb.residual);
  double worst = 0;
  for (int ka = square + 1; ka <= deep.levels; ++ka)
    for (int kb = 0; kb <= deep.strip; ++kb) {
      const double want = ea[ka] * eb[kb], got = plane.energy[std::size_t(ka) * 17 + kb];
      EXPECT_NEAR(got, want, kRelative * want + kFloor * norm) << "levels (" << ka << ", " << kb << ")";
      if (want > kFloor * norm) worst = std::max(worst, std::abs(got / want - 1));
    }
  std::cout << "worst relative error of a strip entry: " << worst << "\n";
}

TEST(DeepEnergies, NetVarianceFromStripsEqualsTheFullSquaresAndTheApproximationDoesNot) {
  // N = 1024 (m = 10): the variance from a 7-level square with strips to 10 levels, 5 wide,
  // against the 10-level square's exact variance, for Sobol' and dofnet: within kEdges on
  // checker pixels (the quadratures differ at edge cells), kSmooth on the near-focus blob. The
  // approximation that stops at 7 levels (the rest at gain 1) is off the blob by more than
  // kApproximationOff: the strips carry what the variance needs.
  const double kEdges = 0.005, kSmooth = 1e-9, kApproximationOff = 0.1;
  const int square = 7;
  const DeepLevels deep{10, 5};
  for (const char* spec : {"pixel:s=0.625,tex=checker,tex.scale=5", "pixel:s=1,tex=checker,tex.scale=5",
                           "pixel:s=0.0625,tex=gauss,tex.sigma=0.15"}) {
    const bool smooth = std::string(spec).find("gauss") != std::string::npos;
    const SeparablePixel p = separablePixel(spec);
    const std::vector<HaarEnergies> full{haarEnergies(p.xu, 0, 2, 10), haarEnergies(p.yv, 1, 3, 10)};
    const std::vector<HaarEnergies> strips{haarEnergies(p.xu, 0, 2, square, deep), haarEnergies(p.yv, 1, 3, square, deep)};
    const std::vector<HaarEnergies> truncated{haarEnergies(p.xu, 0, 2, square), haarEnergies(p.yv, 1, 3, square)};
    for (const char* net : {"sobol", "dofnet"}) {
      const SharedDigitHistogram h = netOf(net, 1024);
      const double exact = owenScrambledVariance(h, full), deepVariance = owenScrambledVariance(h, strips);
      const double approximate = owenScrambledVariance(h.scaledGains(square), h.points(), productEnergies(truncated, 4));
      EXPECT_NEAR(deepVariance, exact, (smooth ? kSmooth : kEdges) * exact) << spec << " " << net;
      if (smooth) {
        EXPECT_GT(std::abs(approximate / exact - 1), kApproximationOff) << spec << " " << net;
      }
      std::cout << spec << " " << net << ": 10-level square " << exact << ", strips " << deepVariance << " ("
                << deepVariance / exact - 1 << "), 7 levels at gain 1 above " << approximate / exact - 1 << "\n";
    }
  }
}

TEST(DeepEnergies, TruncatedEnergiesGiveASmallerNetTheSameVariance) {
  // Energies to 10 levels (square 7, strips 5 wide) cut to 9: for a net of 2^9 points every
  // level-10 k has gain 1, so the variance from the cut energies and 9-level gains is the one
  // from all 10 levels, to kRoundoff; the cut keeps the known flags and moves the rest above.
  const double kRoundoff = 1e-12;
  const SeparablePixel p = separablePixel("pixel:s=0.625,tex=checker,tex.scale=5");
  const ProductEnergies all =
      productEnergies({haarEnergies(p.xu, 0, 2, 7, DeepLevels{10, 5}), haarEnergies(p.yv, 1, 3, 7, DeepLevels{10, 5})}, 4);
  const ProductEnergies cut = truncatedProductEnergies(all, 9);
  ASSERT_EQ(cut.levels, 9);
  ASSERT_EQ(cut.energy.size(), std::size_t(10 * 10 * 10 * 10));
  ASSERT_EQ(cut.known.size(), cut.energy.size());
  EXPECT_NEAR(cut.varianceOfF(), all.varianceOfF(), kRoundoff * all.varianceOfF());
  for (const char* net : {"sobol", "dofnet"}) {
    const SharedDigitHistogram h = netOf(net, 512);
    const double fromAll = owenScrambledVariance(h.scaledGains(10), h.points(), all);
    EXPECT_NEAR(owenScrambledVariance(h, cut), fromAll, kRoundoff * fromAll) << net;
  }
  EXPECT_THROW(truncatedProductEnergies(all, 11), InputError);
  EXPECT_THROW(truncatedProductEnergies(all, 0), InputError);
}

TEST(DeepEnergies, UnknownLevelsWhereTheNetsGainIsNotOneAreRefused) {
  // Strips 0 wide leave (k_x, k_u) with k_x, k_u >= 1 past the square unknown; Sobol's and
  // dofnet's XU pairs share digits there (a (t,10,2)-net's pairs share up to 9 + t), so their
  // gains are not 1 and the variance must refuse, naming the levels; 5 wide covers them.
  const DeepLevels narrow{10, 0}, wide{10, 5};
  const SeparablePixel p = separablePixel("pixel:s=0.625,tex=checker,tex.scale=5");
  for (const char* net : {"sobol", "dofnet"}) {
    const SharedDigitHistogram h = netOf(net, 1024);
    try {
      owenScrambledVariance(h, {haarEnergies(p.xu, 0, 2, 7, narrow), haarEnergies(p.yv, 1, 3, 7, narrow)});
      ADD_FAILURE() << net << ": unknown levels with gains other than 1 were accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("widen"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(owenScrambledVariance(h, {haarEnergies(p.xu, 0, 2, 7, wide), haarEnergies(p.yv, 1, 3, 7, wide)})) << net;
  }
  const PlaneFactor one{[](double, double) { return 1.0; }};
  EXPECT_THROW(haarEnergies(one, 0, 2, 7, DeepLevels{7, 2}), InputError) << "deep levels must pass the square";
  EXPECT_THROW(haarEnergies(one, 0, 2, 7, DeepLevels{12, 8}), InputError) << "a strip is at most the square wide";
  EXPECT_THROW(haarEnergies(one, 0, 2, 13, DeepLevels{22, 3}), InputError) << "2^25 strip cells";
}

}  // namespace
}  // namespace anisamp
