// The evaluation battery and its integrands: the concentric disk lens is area-preserving and
// stays inside the aperture, `pixel` specs build the one-pixel scenes they name (and refuse the
// combinations that mean nothing), `embed` reads a lower-dimensional integrand on its axes with
// exact coefficients, the battery covers every group with integrands of the right dimension, its
// trials are unbiased and bit-identical on any thread count, its verdicts rank a white-noise
// pattern below the baselines, the footprint warp applies to pixel integrands only (and turns a
// one-depth smooth pixel into a 2D integral), and `evaluate` writes the battery's group verdicts.
#include <omp.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "evaluation/exact_panel.h"
#include "scenes/scene.h"
#include "evaluation/battery.h"
#include "test_util.h"
#include "variance/owen_variance.h"

#include <boost/math/distributions/chi_squared.hpp>

namespace anisamp {
namespace {

// A jittered grid of G^2 cells (one uniform point per cell) through the concentric map, counted
// in R rings of equal area times S sectors: an area-preserving map gives every bin G^2 / (R S)
// points, up to the cells that bin boundaries cut, each in or out at random: a standard deviation
// of about sqrt(P G / 8) points for a bin of perimeter P <= 1.2 (unit disk), 0.03 % of the count
// at G = 1500; the tolerance is 10 of those. (Midpoints would round whole columns of cells the
// same way at each ring boundary: a 1/G bias, 1 % here.) A map that is not area-preserving (a
// polar map without the square root) is off by 10 % and more in the inner rings.
TEST(ConcentricDisk, AreaPreservingIntoTheUnitDisk) {
  constexpr int G = 1500, R = 6, S = 8;
  constexpr double kBinTolerance = 0.003;
  Rng rng(11);
  std::vector<int> bins(R * S, 0);
  double worstRadius = 0;
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j) {
      double x, y;
      concentricDisk((i + rng.uniform()) / G, (j + rng.uniform()) / G, x, y);
      const double r2 = x * x + y * y;
      worstRadius = std::max(worstRadius, r2);
      const int ring = std::min(R - 1, int(r2 * R));  // equal-area rings: r^2 in [k/R, (k+1)/R)
      double phi = std::atan2(y, x);
      if (phi < 0) phi += 2 * M_PI;
      const int sector = std::min(S - 1, int(phi / (2 * M_PI) * S));
      ++bins[ring * S + sector];
    }
  EXPECT_LE(worstRadius, 1.0 + 1e-12);
  const double expected = double(G) * G / (R * S);
  for (int b = 0; b < R * S; ++b)
    EXPECT_NEAR(bins[b] / expected, 1.0, kBinTolerance) << "ring " << b / S << " sector " << b % S;
  // The centre and the corners map where the construction says: centre to 0, corners to the
  // diagonals of the unit circle.
  double x, y;
  concentricDisk(0.5, 0.5, x, y);
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(y, 0.0);
  concentricDisk(1.0, 1.0, x, y);
  EXPECT_NEAR(x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(y, std::sqrt(0.5), 1e-15);
}

// A disk texture of radius just above s/2 centred on the pixel point sees every lens position of
// a disk lens (diameter 1, so card offsets up to s/2) and misses the square lens's corners.
TEST(PixelSpec, DiskLensSamplesOnlyInsideTheAperture) {
  const double s = 0.8;
  const std::string tex = ",tex=disk,tex.cx=0.5,tex.cy=0.5,tex.r=" + std::to_string(s / 2 + 1e-9);
  auto disk = makeIntegrand("pixel:s=0.8,lens=disk" + tex);
  auto square = makeIntegrand("pixel:s=0.8,lens=square" + tex);
  int squareMisses = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double p[4] = {0.5, 0.5, (i + 0.5) / 20, (j + 0.5) / 20};
      EXPECT_EQ(disk->eval(p), 1.0) << "lens sample " << p[2] << ", " << p[3];
      squareMisses += square->eval(p) == 0.0;
    }
  EXPECT_GT(squareMisses, 0);
  // The one-card pixel reads its texture at (x, y) + s (u - 1/2, v - 1/2) with the square lens.
  auto checker = makeIntegrand("pixel:s=0.3,tex=checker,tex.scale=5");
  Rng rng(4);
  for (int k = 0; k < 200; ++k) {
    double p[4];
    for (double& c : p) c = rng.uniform();
    const double cx = p[0] + 0.3 * (p[2] - 0.5), cy = p[1] + 0.3 * (p[3] - 0.5);
    const double expected = (int64_t(std::floor(cx * 5)) + int64_t(std::floor(cy * 5))) % 2 == 0 ? 0.0 : 1.0;
    EXPECT_EQ(checker->eval(p), expected);
  }
}

TEST(PixelSpec, GaussTextureIsTheStatedBlob) {
  auto f = makeIntegrand("pixel:d=2,tex=gauss,tex.sigma=0.1,tex.low=0.2,tex.high=0.7");
  const double centre[2] = {0.5, 0.5}, oneSigma[2] = {0.6, 0.5};
  EXPECT_NEAR(f->eval(centre), 0.7, 1e-15);
  EXPECT_NEAR(f->eval(oneSigma), 0.2 + 0.5 * std::exp(-0.5), 1e-12);
}

TEST(PixelSpec, OccluderPixelShowsTheFrontCardWhereItsMaskCovers) {
  // Front card (slope 1, constant 0) masked by x < 0.5 over a white back card (slope 0.25).
  auto f = makeIntegrand("pixel:s=0.25,tex=constant,tex.value=1,mask=step,mask.offset=0.5,s1=1");
  const double covered[4] = {0.2, 0.5, 0.5, 0.5}, open[4] = {0.8, 0.5, 0.5, 0.5};
  EXPECT_EQ(f->eval(covered), 0.0);
  EXPECT_EQ(f->eval(open), 1.0);
  // The lens moves the front edge by s1 (u - 1/2): at x = 0.6 the lens edge u = 0 puts it at 0.1.
  const double shifted[4] = {0.6, 0.5, 0.0, 0.5};
  EXPECT_EQ(f->eval(shifted), 0.0);
}

TEST(PixelSpec, MeaninglessCombinationsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"pixel:d=2,s=0.5", "'s'"},
      {"pixel:d=3", "'d'"},
      {"pixel:d=2,lens=disk", "'lens'"},
      {"pixel:s=0.5,s1=1", "'s1'"},
      {"pixel:s=0.5,mask=step,s1=0.2", "'s1'"},
      {"pixel:s=0.5,tex=checker,tex.scale=abc", "tex.scale"},
      {"pixel:s=0.5,tex=marble", "marble"},
      {"pixel:s=0.5,tex=checker,tex.radius=3", "radius"},
      {"pixel:s=-2", "'s'"},
      {"pixel:lens=round", "round"},
  };
  for (const auto& [spec, needle] : cases) {
    try {
      makeIntegrand(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << spec << ": " << e.what();
    }
  }
}

TEST(Embed, CoefficientsAreTheEmbeddedIntegrandsOnItsAxesAndZeroOffThem) {
  auto g = makeIntegrand("gauss:sx=0.08,sy=0.12,angle=25");
  auto f = makeIntegrand("embed:axes=vx,d=4,g=gauss,g.sx=0.08,g.sy=0.12,g.angle=25");
  EXPECT_EQ(f->dims(), 4);
  EXPECT_TRUE(f->closedForm());
  EXPECT_DOUBLE_EQ(f->integral(), g->integral());
  EXPECT_DOUBLE_EQ(f->spectralEnergy(), g->spectralEnergy());
  for (int a = -6; a <= 6; ++a)
    for (int b = -6; b <= 6; ++b) {
      const int nuG[2] = {a, b};          // g reads (v, x): its first axis is v
      const int nuF[4] = {b, 0, 0, a};    // so f^(x = b, v = a) = g^(a, b)
      EXPECT_EQ(f->coefficient(nuF), g->coefficient(nuG)) << a << ", " << b;
      const int off[4] = {b, 1, 0, a};    // any energy on y is zero
      EXPECT_EQ(f->coefficient(off), Complex(0.0));
    }
  const double x[4] = {0.3, 0.9, 0.1, 0.7}, y[2] = {0.7, 0.3};
  EXPECT_EQ(f->eval(x), g->eval(y));
  // Energy only on subsets of {x, v}: masks are bits over (x, y, u, v).
  EXPECT_TRUE(f->energyOnSupport(0b1001));
  EXPECT_TRUE(f->energyOnSupport(0b0001));
  EXPECT_FALSE(f->energyOnSupport(0b0011));
  EXPECT_FALSE(f->energyOnSupport(0b0100));
  // Its autocovariance is g's on the embedded lags.
  ASSERT_TRUE(f->hasAutocovariance());
  const double lagF[4] = {0.05, 0.4, 0.3, -0.1}, lagG[2] = {-0.1, 0.05};
  double cf, cg;
  f->autocovariance(1, lagF, &cf);
  g->autocovariance(1, lagG, &cg);
  EXPECT_EQ(cf, cg);
  for (const char* bad : {"embed:axes=xyuv", "embed:axes=xx", "embed:axes=t,d=4", "embed:axes=uv,g=gauss,g.d=1"})
    EXPECT_THROW(makeIntegrand(bad), InputError) << bad;
}

TEST(Battery, CoversEveryGroupWithIntegrandsOfItsDimension) {
  for (int d : {2, 4}) {
    const auto battery = defocusBattery(d, 0.25, 1.0);
    for (const auto& g : batteryGroups(d)) {
      int count = 0;
      for (const auto& b : battery) count += b.group == g.name;
      EXPECT_GE(count, 2) << "group " << g.name << " in " << d << "D";
    }
    for (const auto& b : battery) {
      auto f = makeIntegrand(b.spec);
      EXPECT_EQ(f->dims(), d) << b.spec;
      // The warp applies to the non-periodic pixels of a defocused card, at that card's slope.
      EXPECT_EQ(!std::isnan(b.warpSlope), d == 4 && b.spec.rfind("pixel:", 0) == 0 && b.group != "in-focus") << b.spec;
    }
  }
  EXPECT_THROW(defocusBattery(3), InputError);
}

TEST(Battery, DigitallyRandomizedSamplersAreNotRotated) {
  // A rotation on top of an Owen scramble would lose the net on non-periodic pixels (2.4x on a
  // smooth pixel at N = 4096): the battery asks the sampler.
  EXPECT_TRUE(makeSamplerFromSpec("sobol:randomize=owen")->randomizedDigitally());
  EXPECT_TRUE(makeSamplerFromSpec("sobol:randomize=xor")->randomizedDigitally());
  EXPECT_TRUE(makeSamplerFromSpec("dofnet")->randomizedDigitally());  // Owen, or the chosen scramble XORed, by default
  EXPECT_TRUE(makeSamplerFromSpec("halton:randomize=perm")->randomizedDigitally());
  EXPECT_FALSE(makeSamplerFromSpec("sobol:randomize=cp")->randomizedDigitally());
  EXPECT_FALSE(makeSamplerFromSpec("sobol")->randomizedDigitally());
  EXPECT_FALSE(makeSamplerFromSpec("random")->randomizedDigitally());
  const PointSet pmj = pmj02Tables(64, 4, 1, 1);
  for (const auto& e : rendererBaselines(64, 4, pmj)) {
    EXPECT_EQ(e.rotate, e.label != "sobol (owen)") << e.label;
    EXPECT_EQ(e.sets != nullptr, e.label == "padded (pmj02 tables)") << e.label;
  }
}

std::vector<BatteryIntegrand> periodicPart(int d) {
  std::vector<BatteryIntegrand> out;
  for (const auto& b : defocusBattery(d))
    if (b.spec.rfind("pixel:", 0) != 0) out.push_back(b);
  return out;
}

TEST(Battery, TrialsAreUnbiasedAndBitIdenticalOnAnyThreadCount) {
  const std::size_t n = 256;
  const PointSet pmj = pmj02Tables(n, 4, 2, 5);
  const auto entrants = rendererBaselines(n, 4, pmj);
  const auto integrands = periodicPart(4);
  BatteryOptions o;
  o.trials = 64;
  o.seed = 9;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const BatteryResult one = runBattery(integrands, entrants, n, 4, o);
  omp_set_num_threads(std::max(2, threads));
  const BatteryResult many = runBattery(integrands, entrants, n, 4, o);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.rows.size(), entrants.size());
  for (std::size_t r = 0; r < one.rows.size(); ++r)
    for (std::size_t i = 0; i < integrands.size(); ++i) {
      EXPECT_EQ(one.rows[r].empirical[i].variance, many.rows[r].empirical[i].variance) << one.rows[r].label;
      EXPECT_EQ(one.rows[r].empirical[i].mean, many.rows[r].empirical[i].mean);
      // Unbiased: the mean of the trials is the closed-form integral within 5 standard errors.
      auto f = makeIntegrand(integrands[i].spec);
      const double se = std::sqrt(one.rows[r].empirical[i].variance / double(o.trials));
      constexpr double kStandardErrors = 5.0, kFloor = 1e-12;
      EXPECT_NEAR(one.rows[r].empirical[i].mean, f->integral(), kStandardErrors * se + kFloor)
          << one.rows[r].label << " on " << integrands[i].spec;
    }
}

TEST(Battery, WhiteNoiseLosesToTheBestBaselineInEveryGroupAndNeverWins) {
  const std::size_t n = 1024;
  const PointSet random = generatePointSet(*makeSampler("random"), n, 4, 4, 3);
  const PointSet pmj = pmj02Tables(n, 4, 4, 5);
  std::vector<BatteryEntrant> entrants;
  BatteryEntrant pattern;
  pattern.label = "white noise";
  pattern.sets = &random;
  pattern.baseline = false;
  entrants.push_back(pattern);
  for (const auto& b : rendererBaselines(n, 4, pmj))
    if (b.label != "random") entrants.push_back(b);
  BatteryOptions o;
  o.trials = 100;
  const BatteryResult r = runBattery(defocusBattery(4), entrants, n, 4, o);
  ASSERT_EQ(r.judgements.size(), 1u);
  ASSERT_EQ(r.judgements[0].groups.size(), batteryGroups(4).size());
  for (const auto& g : r.judgements[0].groups) {
    EXPECT_EQ(g.wins, 0) << g.group;
    EXPECT_GT(g.losses, 0) << g.group;
    EXPECT_GT(g.geometricMeanRatio, 2.0) << g.group;  // white noise is N^-1; every baseline beats it
  }
  // (Single integrands may tie below 1: at N = 1024 a checkerboard seen through a disk lens at
  // s = 1 is as hard for every sampler as for white noise.)
}

TEST(Battery, FootprintWarpAppliesToPixelsOnlyAndMakesAOneDepthSmoothPixelTwoDimensional) {
  // A smooth one-depth pixel warped at its own slope depends on the base set's XY alone (the 4D
  // integral becomes 2D): Owen-scrambled Sobol''s XY projection then integrates the blob far
  // better than the unwarped 4D set does.
  const std::size_t n = 1024;
  const std::vector<BatteryIntegrand> integrands = {
      {"wedge-pixel", "pixel:s=0.625,tex=gauss,tex.sigma=0.15", 0.625},
      {"wedge-periodic", "lightfield:d=4,tex=gauss,tex.sigma=0.1,s=0.625", std::nan("")}};
  BatteryEntrant owen;
  owen.label = "owen";
  owen.sampler = makeSamplerFromSpec("sobol:randomize=owen");
  owen.rotate = false;
  BatteryEntrant warped = owen;
  warped.label = "owen + warp";
  warped.footprintWarp = true;
  BatteryOptions o;
  o.trials = 100;
  o.alignments = 1;  // the pixel's own integral below is the untranslated one's
  const BatteryResult r = runBattery(integrands, {owen, warped}, n, 4, o);
  EXPECT_EQ(r.rows[1].empirical[1].trials, 0u);  // no warp for the periodic lightfield
  constexpr double kWarpGain = 10.0;
  EXPECT_LT(r.rows[1].empirical[0].variance * kWarpGain, r.rows[0].empirical[0].variance)
      << "warped " << r.rows[1].empirical[0].variance << " unwarped " << r.rows[0].empirical[0].variance;
  // Unbiased after the warp: the pixel's integral (numeric table) within 5 standard errors and the
  // table's own accuracy.
  auto f = makeIntegrand(integrands[0].spec);
  const double se = std::sqrt(r.rows[1].empirical[0].variance / 100.0);
  constexpr double kTableAccuracy = 1e-4;
  EXPECT_NEAR(r.rows[1].empirical[0].mean, f->integral(), 5 * se + kTableAccuracy);
}

TEST(Battery, ExactZeroVariancesGiveTiesAndInfiniteRatios) {
  // A 4x4 checkerboard in focus is integrated exactly by every (0,m,2)-net in XY at N = 256 (each
  // checker cell is a union of elementary intervals); white noise then loses with ratio infinity.
  const std::size_t n = 256;
  const std::vector<BatteryIntegrand> integrands = {{"in-focus", "pixel:s=0,tex=checker,tex.scale=4", std::nan("")}};
  BatteryEntrant owen;
  owen.label = "owen";
  owen.sampler = makeSamplerFromSpec("sobol:randomize=owen");
  owen.rotate = false;
  BatteryEntrant judgedOwen = owen, judgedRandom;
  judgedOwen.label = "judged owen";
  judgedOwen.baseline = false;
  judgedRandom.label = "judged random";
  judgedRandom.sampler = makeSamplerFromSpec("random");
  judgedRandom.baseline = false;
  BatteryOptions o;
  o.trials = 20;
  o.alignments = 1;  // the checkerboard as its spec reads: aligned with the net's intervals
  const BatteryResult r = runBattery(integrands, {owen, judgedOwen, judgedRandom}, n, 4, o);
  EXPECT_EQ(r.rows[0].empirical[0].variance, 0.0);
  ASSERT_EQ(r.judgements.size(), 2u);
  EXPECT_EQ(r.judgements[0].verdicts[0].verdict, Verdict::Tie);
  EXPECT_EQ(r.judgements[0].verdicts[0].ratio, 1.0);
  EXPECT_EQ(r.judgements[1].verdicts[0].verdict, Verdict::Loss);
  EXPECT_TRUE(std::isinf(r.judgements[1].groups[0].geometricMeanRatio));
}

TEST(Battery, PooledVarianceIsTheMeanOfTheAlignmentsVariancesWithTrialsMinusGroupsDegreesOfFreedom) {
  // Trial t in group t mod 2: group 0 holds {0, 2, 4} (variance 4), group 1 {10, 16, 22}
  // (variance 36): pooled (2 * 4 + 2 * 36) / (6 - 2) = 20, where the plain sample variance of
  // all six (which counts the groups' different means as noise) is 374 / 5 = 74.8.
  const std::vector<double> estimates = {0, 10, 2, 16, 4, 22};
  constexpr double kTolerance = 1e-12;
  const EmpiricalVariance plain = summarizeEstimates(estimates);
  const EmpiricalVariance pooled = summarizeEstimates(estimates, 2);
  EXPECT_NEAR(plain.variance, 74.8, kTolerance);
  EXPECT_NEAR(pooled.variance, 20.0, kTolerance);
  EXPECT_NEAR(pooled.mean, 9.0, kTolerance);
  EXPECT_EQ(pooled.degreesOfFreedom(), 4.0);
  boost::math::chi_squared chi(4.0);
  EXPECT_NEAR(pooled.ciLow, 4 * 20.0 / boost::math::quantile(chi, 0.975), kTolerance);
  EXPECT_NEAR(pooled.ciHigh, 4 * 20.0 / boost::math::quantile(chi, 0.025), kTolerance);
  EXPECT_THROW(summarizeEstimates(estimates, 4), InputError);  // a group of one trial has no variance
}

TEST(Battery, AlignmentsAreSmallDistinctTranslationsOfTheCardOrTheTorusAndNoneOfTheLens) {
  EXPECT_EQ(batteryAlignmentOffset(0, 1), std::make_pair(0.0, 0.0));
  std::set<std::pair<double, double>> seen;
  for (std::size_t k = 0; k < 8; ++k) {
    const auto o = batteryAlignmentOffset(k, 8);
    EXPECT_GE(o.first, 0.0);
    EXPECT_LT(o.first, 0.125);
    EXPECT_GE(o.second, 0.0);
    EXPECT_LT(o.second, 0.125);
    seen.insert(o);
  }
  EXPECT_EQ(seen.size(), 8u);
  EXPECT_EQ(batteryAlignmentOf("pixel:s=0.5,tex=checker"), BatteryAlignment::Card);
  EXPECT_EQ(batteryAlignmentOf("lightfield:d=4,tex=disk,s=0.5"), BatteryAlignment::Torus);
  EXPECT_EQ(batteryAlignmentOf("embed:axes=xy,g=disk"), BatteryAlignment::Torus);
  EXPECT_EQ(batteryAlignmentOf("embed:axes=uv,g=disk"), BatteryAlignment::None);
  // Every integrand of the 4D battery maps to one of them, and every card one takes the keys.
  for (const auto& b : defocusBattery(4)) {
    if (batteryAlignmentOf(b.spec) == BatteryAlignment::Card) {
      EXPECT_NO_THROW(makeIntegrand(alignedPixelSpec(b.spec, 0.1, 0.05))) << b.spec;
    }
  }
  EXPECT_EQ(alignedPixelSpec("pixel:s=0.5,tex=gauss", 0.1, 0.05), "pixel:s=0.5,tex=gauss,tex.dx=0.1,tex.dy=0.05");
  EXPECT_EQ(alignedPixelSpec("pixel:s=0.25,tex=gauss,mask=step,s1=1", 0.1, 0.05),
            "pixel:s=0.25,tex=gauss,mask=step,s1=1,tex.dx=0.1,tex.dy=0.05,mask.dx=0.1,mask.dy=0.05");
  EXPECT_THROW(alignedPixelSpec("pixel:s=0.5,tex=gauss,tex.dx=0.2", 0.1, 0.05), InputError);  // the battery owns them
  EXPECT_THROW(alignedPixelSpec("lightfield:d=4,tex=disk", 0.1, 0.05), InputError);
  BatteryOptions o;
  o.trials = 10;  // fewer than 2 per alignment
  BatteryEntrant owen;
  owen.label = "owen";
  owen.sampler = makeSamplerFromSpec("sobol:randomize=owen");
  owen.rotate = false;
  EXPECT_THROW(runBattery({{"in-focus", "pixel:s=0,tex=checker", std::nan("")}}, {owen}, 64, 4, o), InputError);
}

TEST(Battery, AlignedOwenVarianceIsTheExactMeanOverTheTranslatedCheckerboards) {
  // The in-focus checkerboard at the battery's 8 alignments: Owen-scrambled Sobol''s pooled
  // trial variance against the mean of the 8 translated pixels' exact Owen-scrambled variances
  // (exact_panel.h productIntegrand, the separable form's energies), within kSigmas standard errors of a pooled
  // variance (sqrt(2 / (T - K)) of it). The untranslated checkerboard has its edges at k / 5,
  // which costs a net 1.05-1.2x over the average alignment: the two exact values differ.
  const std::size_t n = 256, K = 8, trials = 8 * 800;
  constexpr double kSigmas = 4.0;
  const std::string spec = "pixel:s=0,tex=checker,tex.scale=5";
  const PointSet net = generatePointSet(*makeSamplerFromSpec("sobol:randomize=none"), n, 4, 1, 1);
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(net);
  auto exact = [&](const std::string& s) { return owenScrambledVariance(h, productIntegrand({s}, 4, 9).energies(4)); };
  double mean = 0;
  for (std::size_t k = 0; k < K; ++k) {
    const auto [dx, dy] = batteryAlignmentOffset(k, K);
    mean += exact(alignedPixelSpec(spec, dx, dy)) / double(K);
  }
  BatteryEntrant owen;
  owen.label = "owen";
  owen.sampler = makeSamplerFromSpec("sobol:randomize=owen");
  owen.rotate = false;
  BatteryOptions o;
  o.trials = trials;
  o.alignments = K;
  const BatteryResult r = runBattery({{"in-focus", spec, std::nan("")}}, {owen}, n, 4, o);
  const EmpiricalVariance& e = r.rows[0].empirical[0];
  EXPECT_EQ(e.groups, K);
  const double se = mean * std::sqrt(2.0 / e.degreesOfFreedom());
  EXPECT_NEAR(e.variance, mean, kSigmas * se) << "pooled " << e.variance << ", exact mean " << mean;
  const double untranslated = exact(spec);
  EXPECT_GT(std::abs(untranslated - mean), 0.03 * mean) << "untranslated " << untranslated << ", mean " << mean;
  std::cout << "pooled " << e.variance << " +- " << se << ", exact mean over alignments " << mean << ", untranslated "
            << untranslated << "\n";
}

TEST(EvaluateCommand, WritesTheBatteryWithAVerdictPerGroup) {
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(0, test::runAnisamp("sample sobol --randomize owen -n 256 -d 4 -m 2 -o " + dir + "/s.npy"));
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/s.npy --trials 20 --battery-trials 40 --baseline-sets 2 -q -o " +
                                dir + "/ev", &out)) << out;
  const auto report = nlohmann::json::parse(test::readFile(dir + "/ev/report.json"));
  ASSERT_TRUE(report.contains("battery")) << report.dump().substr(0, 400);
  const auto& battery = report["battery"];
  EXPECT_EQ(battery["trials"], 40);
  // The alignments it used, with their offsets (what scripts/alignment_study.py reads).
  ASSERT_EQ(battery["alignment_offsets"].size(), battery["alignments"].get<std::size_t>());
  for (std::size_t k = 0; k < battery["alignment_offsets"].size(); ++k) {
    const auto o = batteryAlignmentOffset(k, battery["alignments"].get<std::size_t>());
    EXPECT_EQ(battery["alignment_offsets"][k][0].get<double>(), o.first);
    EXPECT_EQ(battery["alignment_offsets"][k][1].get<double>(), o.second);
  }
  // Judged: the pattern, and the pattern with the footprint warp.
  ASSERT_EQ(battery["judgements"].size(), 2u);
  for (const auto& j : battery["judgements"]) {
    std::set<std::string> groups;
    for (const auto& g : j["groups"]) {
      groups.insert(g["group"].get<std::string>());
      EXPECT_EQ(g["wins"].get<int>() + g["ties"].get<int>() + g["losses"].get<int>() > 0, true);
    }
    if (j["label"].get<std::string>().find("+ warp") == std::string::npos) {
      EXPECT_EQ(groups.size(), batteryGroups(4).size());
    }
    // Each group's best and worst integrand bracket its geometric mean, each ratio inside its
    // own 95 % interval.
    for (const auto& g : j["groups"]) {
      const double lo = g["lowest"]["ratio"], hi = g["highest"]["ratio"], mean = g["geometric_mean_ratio"];
      EXPECT_LE(lo, mean * (1 + 1e-12)) << g.dump();
      EXPECT_GE(hi, mean * (1 - 1e-12)) << g.dump();
      for (const char* end : {"lowest", "highest"}) {
        EXPECT_LE(g[end]["ratio_ci95"][0].get<double>(), g[end]["ratio"].get<double>()) << g.dump();
        EXPECT_GE(g[end]["ratio_ci95"][1].get<double>(), g[end]["ratio"].get<double>()) << g.dump();
      }
      EXPECT_FALSE(g["usual_best_baseline"].get<std::string>().empty());
    }
  }
  for (const auto& row : battery["rows"])
    for (const auto& x : row["results"])
      EXPECT_NEAR(x["n_times_empirical"].get<double>(), 256 * x["empirical"].get<double>(), 1e-12);
  const std::string md = test::readFile(dir + "/ev/report.md");
  EXPECT_NE(md.find("### Battery verdicts"), std::string::npos);
  // The page opens with its verdict: before the evidence, one row per group saying where the
  // group's slopes lie against the wedge.
  const std::size_t verdict = md.find("## Verdict\n"), spectra = md.find("## Spectra");
  ASSERT_NE(verdict, std::string::npos);
  ASSERT_LT(verdict, spectra);
  const std::string page = md.substr(verdict, spectra - verdict);
  for (const auto& g : batteryGroups(4))
    EXPECT_NE(page.find("| " + g.name + " | " + g.wedge + " |"), std::string::npos) << g.name << " in\n" << page;
  EXPECT_NE(page.find("| no target given |"), std::string::npos) << "no wedge to place the integrands in\n" << page;
  EXPECT_NE(md.find("sobol (owen) + warp"), std::string::npos);
  // The same table under another file name gives the same numbers (the pattern's stream is named
  // by its role, not its label).
  ASSERT_EQ(0, test::runAnisamp("convert " + dir + "/s.npy -o " + dir + "/renamed.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/renamed.npy --trials 20 --battery-trials 40 --baseline-sets 2 -q -o " +
                                dir + "/ev-renamed", &out)) << out;
  const auto renamed = nlohmann::json::parse(test::readFile(dir + "/ev-renamed/report.json"))["battery"];
  ASSERT_EQ(renamed["rows"].size(), battery["rows"].size());
  for (std::size_t r = 0; r < battery["rows"].size(); ++r)
    EXPECT_EQ(renamed["rows"][r]["results"], battery["rows"][r]["results"]) << battery["rows"][r]["label"];
  // No battery with 0 trials; a single trial is refused.
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/s.npy --trials 20 --battery-trials 0 --baseline-sets 2 -q -o " +
                                dir + "/ev0", &out)) << out;
  EXPECT_FALSE(nlohmann::json::parse(test::readFile(dir + "/ev0/report.json")).contains("battery"));
  EXPECT_EQ(2, test::runAnisamp("evaluate " + dir + "/s.npy --battery-trials 1 -q -o " + dir + "/ev1", &out)) << out;
}

TEST(EvaluateCommand, JudgedSamplersGetTheirOwnVerdictsBesideThePattern) {
  // `--judge random` beside an Owen-scrambled table: white noise gets its own verdicts (and a
  // warped row), and loses to the best baseline in every group, as in
  // Battery.WhiteNoiseLosesToTheBestBaselineInEveryGroupAndNeverWins.
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(0, test::runAnisamp("sample sobol --randomize owen -n 256 -d 4 -m 2 -o " + dir + "/s.npy"));
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/s.npy --judge random --trials 20 --battery-trials 40 --baseline-sets 2 "
                                "-q -o " + dir + "/ev", &out)) << out;
  const auto battery = nlohmann::json::parse(test::readFile(dir + "/ev/report.json"))["battery"];
  std::set<std::string> labels;
  for (const auto& j : battery["judgements"]) labels.insert(j["label"].get<std::string>());
  EXPECT_EQ(labels, (std::set<std::string>{dir + "/s.npy", dir + "/s.npy + warp", "random", "random + warp"}));
  constexpr double kWhiteNoiseRatio = 2.0;  // white noise is N^-1; every baseline beats it (3.2x and up here)
  for (const auto& j : battery["judgements"])
    if (j["label"] == "random")
      for (const auto& g : j["groups"]) {
        EXPECT_EQ(g["wins"].get<int>(), 0) << g.dump();
        EXPECT_GT(g["geometric_mean_ratio"].get<double>(), kWhiteNoiseRatio) << g.dump();
      }
  EXPECT_EQ(2, test::runAnisamp("evaluate " + dir + "/s.npy --judge nosuch --battery-trials 4 -q -o " + dir + "/ev2", &out));
  EXPECT_NE(out.find("nosuch"), std::string::npos) << out;
}

}  // namespace
}  // namespace anisamp
