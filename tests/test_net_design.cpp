// Generator matrices designed by exact variance (optimizers/net_design.h, evaluation/
// dofnet_design.h) and the tables dofnet ships (samplers/dofnet.h): the designer's fast gains
// against the histogram's, its score against its closed form, its walk against its contract
// (never worse than its start, always within the requirements, deterministic on any thread
// count), and every shipped table against the requirements (t-values exactly, by rank and by
// counting points in boxes) and against the criteria it was designed for. Nested tables: the
// (0,2)-sequence characterization that dofseq rests on, by exhaustion; the shipped tables
// against one-step extension; dofseq's prefixes, its Sobol' form and its design.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "evaluation/battery.h"
#include "evaluation/dofnet_design.h"
#include "evaluation/exact_panel.h"
#include "optimizers/net_design.h"
#include "core/rng.h"
#include "evaluation/dofseq_design.h"
#include "io/atomic_file.h"
#include "samplers/dofnet.h"
#include "samplers/dofseq.h"
#include "samplers/net_extension.h"
#include "samplers/sampler.h"
#include "samplers/samplers.h"
#include "test_util.h"
#include "variance/digital_shift_variance.h"
#include "variance/owen_variance.h"

namespace anisamp {
namespace {

PointSet netPoints(const GeneratorMatrices& rows, int m) {
  PointSet ps(1, std::size_t(1) << m, rows.size());
  for (std::size_t i = 0; i < ps.points(); ++i)
    for (std::size_t j = 0; j < rows.size(); ++j) ps.at(0, i, j) = digitalNetCoordinate(rows, int(j), uint32_t(i)) * 0x1p-32;
  return ps;
}

GeneratorMatrices sobolMatrices(int m) {
  GeneratorMatrices rows;
  for (int j = 0; j < 4; ++j) rows.push_back(sobolGeneratorRows(j, m));
  return rows;
}

// Two small product terms on 4D: a sheared texture pair in XU x YV (improve) and an in-focus
// pair (guard), energies to `levels`.
std::vector<NetDesignTerm> smallPanel(int m, int levels) {
  std::vector<NetDesignTerm> terms;
  const std::vector<int64_t> sobol = netScaledGains(sobolMatrices(m), m, levels);
  for (const auto& [label, s, improve] :
       {std::tuple{"gauss s=0.625", "0.625", true}, std::tuple{"gauss s=0", "0", false}}) {
    NetDesignTerm t;
    t.label = label;
    t.improve = improve;
    const std::string tex = std::string("lightfield:tex=gauss,tex.sigma=0.12,s=") + s;
    t.energies = productIntegrand({"xu=" + tex, "yv=" + tex}, 4, levels).energies(4);
    t.baselineVariance = owenScrambledVariance(sobol, std::size_t(1) << m, t.energies);
    terms.push_back(t);
  }
  return terms;
}

TEST(NetGains, FromTheMatricesEqualTheHistogramsGainsExactly) {
  for (int m : {5, 9}) {
    for (const GeneratorMatrices& rows : {sobolMatrices(m), dofNetMatrices(m, 2), dofNetMatrices(m, 4, true)}) {
      const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(netPoints(rows, m));
      for (int levels : {m, m + 3}) EXPECT_EQ(netScaledGains(rows, m, levels), h.scaledGains(levels)) << "m=" << m;
    }
  }
}

TEST(NetGains, ProductEnergiesGiveTheFactorsVariance) {
  const int m = 8;
  const ProductIntegrand p = productIntegrand({"pixel:s=0.625,tex=checker,tex.scale=5"}, 4, m);
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(netPoints(dofNetMatrices(m, 3), m));
  const double viaFactors = p.scale2 * owenScrambledVariance(h, p.factors);
  const double viaProduct = owenScrambledVariance(netScaledGains(dofNetMatrices(m, 3), m, m), std::size_t(1) << m, p.energies(4));
  constexpr double kRelative = 1e-13;  // the same terms summed in the same order, times scale2
  EXPECT_NEAR(viaProduct / viaFactors, 1.0, kRelative) << viaProduct << " against " << viaFactors;
}

TEST(NetGains, CachedEnergiesAreTheComputedOnesAndABadCacheIsRecomputed) {
  const std::string dir = test::freshTempDir();
  const std::vector<std::string> specs = {"pixel:s=0.625,tex=gauss,tex.sigma=0.15"};
  const ProductEnergies computed = productIntegrand(specs, 4, 6).energies(4);
  const ProductEnergies first = cachedProductEnergies(specs, 4, 6, dir), second = cachedProductEnergies(specs, 4, 6, dir);
  EXPECT_EQ(first.energy, computed.energy);
  EXPECT_EQ(second.energy, computed.energy) << "read back from the cache";
  EXPECT_EQ(second.aboveLevels, computed.aboveLevels);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    test::writeRaw(entry.path().string(), "anisamp product energies 1\ntruncated");
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(cachedProductEnergies(specs, 4, 6, dir).energy, computed.energy) << "a truncated cache is recomputed";
  EXPECT_EQ(cachedProductEnergies(specs, 4, 5, dir).levels, 5) << "another level is another entry";
  // Deep energies keep their known flags through the cache (another entry again).
  const DeepLevels deep{8, 3};
  const ProductEnergies deepComputed = productIntegrand(specs, 4, 5, {}, deep).energies(4);
  ASSERT_FALSE(deepComputed.known.empty());
  cachedProductEnergies(specs, 4, 5, dir, deep);
  const ProductEnergies deepRead = cachedProductEnergies(specs, 4, 5, dir, deep);
  EXPECT_EQ(deepRead.levels, 8);
  EXPECT_EQ(deepRead.energy, deepComputed.energy);
  EXPECT_EQ(deepRead.known, deepComputed.known);
  EXPECT_EQ(deepRead.aboveLevels, deepComputed.aboveLevels);
}

TEST(NetGains, SingularMatricesOrTooFewLevelsAreRefused) {
  GeneratorMatrices rows = dofNetMatrices(6, 1);
  EXPECT_THROW(netScaledGains(rows, 6, 0), InputError);
  // Fewer levels than m: the gains up to them are the full histogram's.
  const std::vector<int64_t> coarse = netScaledGains(rows, 6, 4);
  const SharedDigitHistogram h = SharedDigitHistogram::ofDigitalNet(netPoints(rows, 6));
  EXPECT_EQ(coarse, h.scaledGains(4));
  rows[2][3] = rows[2][1];  // u's matrix loses a row's rank
  EXPECT_THROW(netScaledGains(rows, 6, 6), InputError);
}

TEST(NetDesign, RequirementsAreTheTValuesByRank) {
  for (int m : {4, 10}) {
    const DigitalNetRequirements req = dofNetRequirements(m, false);
    GeneratorMatrices rows = dofNetMatrices(m, 5);
    EXPECT_TRUE(meetsRequirements(rows, req, m));
    EXPECT_TRUE(meetsRequirements(dofNetMatrices(m, 5, true), req, m)) << "an xy=sobol net meets the free requirements";
    EXPECT_FALSE(meetsRequirements(sobolMatrices(m), req, m)) << "Sobol's XU is not a (0,m,2)-net";
    EXPECT_FALSE(meetsRequirements(rows, dofNetRequirements(m, true), m)) << "x, y are not Sobol's";
    rows[2][0] = rows[0][0];  // XU's first digits coincide: t = 0 fails at k = (1, 1)
    EXPECT_FALSE(meetsRequirements(rows, req, m));
    EXPECT_GT(digitalNetTValue(rows, {0, 2}, m), 0);
  }
}

TEST(NetDesign, ScoreIsTheSmoothMaximumOfTheCriteriaInClosedForm) {
  // Terms whose baseline is the scored net itself: every ratio 1, z = 0 for the improve terms
  // and log(1 / guardLimit) for the guards, so the score is (1/a) log(k + g guardLimit^-a).
  const int m = 7;
  std::vector<NetDesignTerm> terms = smallPanel(m, m);
  const GeneratorMatrices rows = dofNetMatrices(m, 3);
  const std::vector<int64_t> gains = netScaledGains(rows, m, m);
  for (NetDesignTerm& t : terms) t.baselineVariance = owenScrambledVariance(gains, std::size_t(1) << m, t.energies);
  NetDesignOptions o;
  const NetDesignScore s = scoreNetDesign(rows, m, terms, o);
  const double closedForm = std::log(1.0 + std::pow(o.guardLimit, -o.sharpness)) / o.sharpness;
  constexpr double kTolerance = 1e-12;
  EXPECT_NEAR(s.score, closedForm, kTolerance);
  for (double r : s.ratios) EXPECT_NEAR(r, 1.0, kTolerance);
  EXPECT_FALSE(s.meetsCriteria) << "a ratio of 1 does not beat the baseline";
  // A lower improve limit L moves the improve term's z to log(1 / L); the criteria stay "beat
  // the baseline", so a 1 % win still meets them while the score rises.
  NetDesignOptions lowered = o;
  lowered.improveLimit = 0.8;
  const double loweredClosedForm =
      std::log(std::pow(lowered.improveLimit, -o.sharpness) + std::pow(o.guardLimit, -o.sharpness)) / o.sharpness;
  EXPECT_NEAR(scoreNetDesign(rows, m, terms, lowered).score, loweredClosedForm, kTolerance);
  terms[0].baselineVariance *= 1.01;  // now the improve term wins by 1 %, the guard ties
  EXPECT_TRUE(scoreNetDesign(rows, m, terms, o).meetsCriteria);
  EXPECT_TRUE(scoreNetDesign(rows, m, terms, lowered).meetsCriteria) << "the limit shapes the score, not the criteria";
  lowered.improveLimit = 0;
  EXPECT_THROW(scoreNetDesign(rows, m, terms, lowered), InputError);
  // A term's own limit acts as the improve limit does, on that term alone.
  terms[0].baselineVariance /= 1.01;  // back to a tie
  std::vector<NetDesignTerm> own = terms;
  own[0].limit = 0.8;
  EXPECT_NEAR(scoreNetDesign(rows, m, own, o).score, loweredClosedForm, kTolerance);
  own[0].limit = -1;
  EXPECT_THROW(scoreNetDesign(rows, m, own, o), InputError);
}

// dofnet's seeded nets 1..count as walk starts, labelled "seed S".
std::vector<NetDesignStart> seededStarts(int m, int count) {
  std::vector<NetDesignStart> starts;
  for (int seed = 1; seed <= count; ++seed) starts.push_back({"seed " + std::to_string(seed), dofNetMatrices(m, seed)});
  return starts;
}

TEST(NetDesign, WalkIsNeverWorseThanItsStartKeepsTheRequirementsAndIsDeterministic) {
  const int m = 7;
  const std::vector<NetDesignTerm> terms = smallPanel(m, m);
  const DigitalNetRequirements req = dofNetRequirements(m, false);
  std::vector<NetDesignStart> starts = seededStarts(m, 3);
  NetDesignOptions o;
  o.iterations = 600;
  o.restarts = 3;
  const NetDesignResult a = designNet(m, req, starts, terms, o);
  ASSERT_EQ(a.startScores.size(), starts.size());
  for (const NetDesignScore& s : a.startScores) EXPECT_LE(a.score.score, s.score) << "worse than a start";
  EXPECT_LE(a.score.score, a.startScore.score);
  EXPECT_GT(a.valid, 0);
  EXPECT_TRUE(meetsRequirements(a.rows, req, m));
  EXPECT_EQ(scoreNetDesign(a.rows, m, terms, o).score, a.score.score) << "the reported score is the design's";
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const NetDesignResult b = designNet(m, req, starts, terms, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.rows, b.rows) << "one thread and " << threads << " give different designs";
  EXPECT_EQ(a.restart, b.restart);
  // A start that breaks the requirements is refused by name.
  starts.push_back({"sobol", sobolMatrices(m)});
  try {
    designNet(m, req, starts, terms, o);
    ADD_FAILURE() << "a start outside the requirements was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sobol"), std::string::npos) << e.what();
  }
}

// The start a walk's result says it began from.
const NetDesignStart& startOf(const std::vector<NetDesignStart>& starts, const NetDesignResult& result) {
  const auto it = std::find_if(starts.begin(), starts.end(), [&](const NetDesignStart& s) { return s.label == result.start; });
  if (it == starts.end()) throw std::runtime_error("no start labelled " + result.start);
  return *it;
}

// Rank over GF(2) of rows given as bit masks (Gaussian elimination on copies).
int gf2Rank(std::vector<uint32_t> rows) {
  int rank = 0;
  for (int bit = 31; bit >= 0; --bit) {
    const uint32_t b = 1u << bit;
    auto pivot = std::find_if(rows.begin() + rank, rows.end(), [&](uint32_t r) { return (r & b) != 0; });
    if (pivot == rows.end()) continue;
    std::iter_swap(rows.begin() + rank, pivot);
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (int(i) != rank && (rows[i] & b)) rows[i] ^= rows[std::size_t(rank)];
    ++rank;
  }
  return rank;
}

// Whether rows r..m-1 of two invertible matrices span the same space (their union has rank m - r).
bool sameLowerSpan(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, int r, int m) {
  std::vector<uint32_t> both(a.begin() + r, a.begin() + m);
  both.insert(both.end(), b.begin() + r, b.begin() + m);
  return gf2Rank(both) == m - r;
}

TEST(NetDesign, RowAddMovesKeepEverySpanOfLowerRowsAndTheWalksContract) {
  // Adding row s > r to row r keeps the span of rows r..m-1 for every r, so a walk of row adds
  // alone ends at matrices whose lower spans are its start's: what sets the strata of the coarse
  // levels (the top rows' spans) moves, but only by such adds. A flip or a redraw breaks this.
  const int m = 7;
  const std::vector<NetDesignTerm> terms = smallPanel(m, m);
  const DigitalNetRequirements req = dofNetRequirements(m, false);
  std::vector<NetDesignStart> starts = seededStarts(m, 3);
  NetDesignOptions o;
  o.iterations = 2000;
  o.restarts = 3;
  o.rowAddShare = 1;
  const NetDesignResult a = designNet(m, req, starts, terms, o);
  EXPECT_GT(a.valid, 0);
  ASSERT_GT(a.improvements, 0) << "no row-add walk improved on its start: the invariant below would hold trivially";
  EXPECT_TRUE(meetsRequirements(a.rows, req, m));
  for (const NetDesignScore& s : a.startScores) EXPECT_LE(a.score.score, s.score) << "worse than a start";
  const NetDesignStart& from = startOf(starts, a);
  bool moved = false;
  for (std::size_t j = 0; j < a.rows.size(); ++j) {
    moved = moved || a.rows[j] != from.rows[j];
    for (int r = 0; r < m; ++r)
      EXPECT_TRUE(sameLowerSpan(from.rows[j], a.rows[j], r, m))
          << "dimension " << j << ": rows " << r << ".." << m - 1 << " span another space than the start's";
  }
  EXPECT_TRUE(moved) << "the improving walk returned its start's matrices";
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const NetDesignResult b = designNet(m, req, starts, terms, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.rows, b.rows) << "one thread and " << threads << " give different designs";
  // With flips and redraws too the lower spans move (the control that the check above can fail).
  o.rowAddShare = 0;
  const NetDesignResult c = designNet(m, req, starts, terms, o);
  const NetDesignStart& cFrom = startOf(starts, c);
  int changedSpans = 0;
  for (std::size_t j = 0; j < c.rows.size(); ++j)
    for (int r = 1; r < m; ++r) changedSpans += !sameLowerSpan(cFrom.rows[j], c.rows[j], r, m);
  EXPECT_GT(changedSpans, 0) << "flips and redraws kept every lower span too";
  o.rowAddShare = 1.5;
  EXPECT_THROW(designNet(m, req, starts, terms, o), InputError);
}

TEST(NetDesign, EveryZeroMTwoXyNetHasSobolsVarianceOnXyOnlyIntegrands) {
  // An Owen-scrambled net's gains are set by how many pairs of its points share each
  // elementary box. In a base-2 (0,m,2)-net a box of 2^-a by 2^-b holds exactly 2^(m-a-b)
  // points when a + b <= m and at most one when a + b > m, so every such net has the same pair
  // counts, the same gains and, freshly scrambled, the same variance on anything that reads x
  // and y alone (the battery's in-focus square-lens and XY-only integrands): a walk cannot lose
  // or win there. A pair with t >= 1 (dofnet's XV or YU, where one is) differs (the control
  // that this can fail).
  const int m = 9, levels = 9;
  const std::size_t n = std::size_t(1) << m;
  const ProductEnergies disk =
      productIntegrand({"xy=disk:d=2,r=0.3", "uv=cosine:k=1;0,a=0,c=1"}, 4, levels).energies(4);
  const double sobol = owenScrambledVariance(netScaledGains(sobolMatrices(m), m, levels), n, disk);
  ASSERT_GT(sobol, 0);
  const double tolerance = 1e-12;  // the same integer gains give the same sum; rounding only
  int controls = 0;
  for (const auto& [label, rows] : {std::pair{std::string("designed"), *designedDofNetMatrices(m)},
                                   std::pair{std::string("seed 3"), dofNetMatrices(m, 3)},
                                   std::pair{std::string("seed 11"), dofNetMatrices(m, 11)}}) {
    const double v = owenScrambledVariance(netScaledGains(rows, m, levels), n, disk);
    EXPECT_NEAR(v / sobol, 1.0, tolerance) << "dofnet " << label << ": its XY (0,m,2)-net has another variance than Sobol's";
    for (const auto& [a, b] : {std::pair{0, 3}, std::pair{1, 2}}) {
      if (digitalNetTValue(rows, {a, b}, m) == 0) continue;
      GeneratorMatrices pair = rows;
      pair[0] = rows[std::size_t(a)];
      pair[1] = rows[std::size_t(b)];
      const double vPair = owenScrambledVariance(netScaledGains(pair, m, levels), n, disk);
      EXPECT_GT(std::abs(vPair / sobol - 1.0), 1e-3) << "dofnet " << label << ": axes " << a << ", " << b
                                                     << " (t >= 1) as XY have Sobol's variance too";
      ++controls;
    }
  }
  EXPECT_GT(controls, 0) << "no XV or YU pair with t >= 1 among the nets tried";
}

TEST(NetDesign, ChosenScrambleMeetsTheRuleItWasChosenByOnTheExactPanel) {
  // The scramble shipped for N = 256 (dofnet's default there, XORed per realization) against the
  // exact Owen-scrambled variance of the same matrices, term by term on the exact panel and its
  // occluders: the rule it was chosen by (docs/scramble-choice.md) held against the mean of 2048
  // scrambles; here, independently, against Owen's exact value, with tables of 2^9 cells per
  // axis (exact for nets of 256 points) and energies to 9 levels.
  const double kInWedgeMean = 0.8;   // chosen at 0.667 of the scrambles' mean
  const double kEachTerm = 1.15;     // the rule's 1.1 on every term, and the 2048 scrambles' mean against Owen's (within ~3 %)
  const int m = 8, levels = 9;
  const std::size_t n = std::size_t(1) << m;
  uint64_t seed = 0;
  ASSERT_TRUE(chosenDofNetScramble(m, seed));
  const PointSet table = generatePointSet(*makeSamplerFromSpec("dofnet"), n, 4, 1, 3);
  const SharedDigitHistogram h =
      SharedDigitHistogram::ofDigitalNet(generatePointSet(*makeSamplerFromSpec("dofnet:randomize=none"), n, 4, 1, 1));
  std::vector<ExactPanelTerm> terms = exactDefocusPanel();
  terms.insert(terms.end(), exactOccluderTerms().begin(), exactOccluderTerms().end());
  double logSum = 0;
  int inside = 0;
  for (const ExactPanelTerm& t : terms) {
    const double chosen = digitalShiftVariance(table, dyadicProduct(t.specs, 4, levels)).perSet[0];
    const double owen = owenScrambledVariance(h, productIntegrand(t.specs, 4, levels).energies(4));
    EXPECT_LE(chosen, kEachTerm * owen) << t.label << ": chosen " << chosen << ", Owen " << owen << " (limit " << kEachTerm << ")";
    if (t.inWedge()) {
      logSum += std::log(chosen / owen);
      ++inside;
    }
  }
  ASSERT_GT(inside, 0);
  const double mean = std::exp(logSum / inside);
  EXPECT_LT(mean, kInWedgeMean) << "in-wedge geometric mean of chosen / Owen over " << inside << " terms: " << mean;
}

TEST(NetDesign, EveryChosenScrambleIsBelowOwenOnTheSmoothTermsItWasChosenFor) {
  // Each shipped scramble (256 .. 4096; the larger ones have no other test: the panel's 2D
  // tables are 2^(2(m+1)) cells) on the two smooth terms of its rule that are products of 1D
  // factors, against the exact Owen-scrambled variance of the same matrices: the centred lens
  // Gaussian (UV) and the XY-only Gaussian averaged over the battery's 8 alignments. The rule
  // held each at most 0.75 of the 2048 scrambles' mean (the N = 2048 fallback shipped 0.81 on the
  // XY term; the mean is within 3.5 % of Owen's). The shipped ones are at 0.41-0.80 here. A
  // scramble drawn at random passes both at one m 11-15 % of the time (256 Owen realizations at
  // N = 256, 1024, 4096; a seed one digit off the 4096 one gives 1.61 and 1.27), so a wrong seed
  // fails here.
  const double kSmoothTerm = 0.85;
  const std::string one = "cosine:k=0,a=0,c=1";
  const auto gauss = [](const char* axis, double c) {
    return std::string(axis) + "=gauss:d=1,sigma=0.1,cx=" + std::to_string(c - std::floor(c));
  };
  const std::size_t kAlignments = 8;
  for (int m : chosenDofNetScrambleSizes()) {
    const std::size_t n = std::size_t(1) << m;
    const int levels = std::max(11, m + 1);  // exact for nets: 2^(L-1) >= N
    const PointSet table = generatePointSet(*makeSamplerFromSpec("dofnet"), n, 4, 1, 3);
    const SharedDigitHistogram h =
        SharedDigitHistogram::ofDigitalNet(generatePointSet(*makeSamplerFromSpec("dofnet:randomize=none"), n, 4, 1, 1));
    const auto ratio = [&](const std::vector<std::vector<std::string>>& aligned) {
      double chosen = 0, owen = 0;
      for (const auto& specs : aligned) {
        chosen += digitalShiftVariance(table, dyadicProduct(specs, 4, levels)).perSet[0];
        owen += owenScrambledVariance(h, productIntegrand(specs, 4, levels).energies(4));
      }
      return chosen / owen;
    };
    const double lens = ratio({{"x=" + one, "y=" + one, gauss("u", 0.5), gauss("v", 0.5)}});
    std::vector<std::vector<std::string>> xyAligned;
    for (std::size_t k = 0; k < kAlignments; ++k) {
      const auto [dx, dy] = batteryAlignmentOffset(k, kAlignments);
      xyAligned.push_back({gauss("x", 0.5 + dx), gauss("y", 0.5 + dy), "u=" + one, "v=" + one});
    }
    const double xy = ratio(xyAligned);
    EXPECT_LE(lens, kSmoothTerm) << "m=" << m << ": lens Gaussian, chosen / Owen " << lens << " (limit " << kSmoothTerm << ")";
    EXPECT_LE(xy, kSmoothTerm) << "m=" << m << ": XY-only Gaussian over " << kAlignments << " alignments, chosen / Owen " << xy
                               << " (limit " << kSmoothTerm << ")";
  }
}

TEST(NetDesign, ShippedTablesAreExactlyTheRequiredNets) {
  const std::vector<int> sizes = designedDofNetSizes();
  ASSERT_FALSE(sizes.empty()) << "dofnet ships no designed table";
  for (int m : sizes) {
    const GeneratorMatrices& rows = *designedDofNetMatrices(m);
    ASSERT_EQ(rows.size(), 4u);
    for (const auto& c : rows) ASSERT_EQ(int(c.size()), m);
    for (const std::vector<int>& pair : {std::vector<int>{0, 1}, {2, 3}, {0, 2}, {1, 3}})
      EXPECT_EQ(digitalNetTValue(rows, pair, m), 0) << "m=" << m;
    for (const std::vector<int>& pair : {std::vector<int>{0, 3}, {1, 2}}) EXPECT_LE(digitalNetTValue(rows, pair, m), 1) << "m=" << m;
    EXPECT_LE(digitalNetTValue(rows, {0, 1, 2, 3}, m), 2) << "m=" << m;
    // The sampler's points, Owen-scrambled, are those nets counted box by box; auto is the table.
    const std::size_t n = std::size_t(1) << m;
    const PointSet ps = generatePointSet(*makeSamplerFromSpec("dofnet:matrices=designed"), n, 4, 1, 7);
    for (auto [a, b] : {std::pair{0, 1}, {2, 3}, {0, 2}, {1, 3}}) EXPECT_TRUE(test::isNet(ps, 0, m, 0, {a, b})) << m << a << b;
    EXPECT_TRUE(test::isNet(ps, 0, m, 2, {0, 1, 2, 3})) << m;
    EXPECT_TRUE(generatePointSet(*makeSamplerFromSpec("dofnet"), n, 4, 1, 7).data() == ps.data()) << "m=" << m;
    const PointSet plain = generatePointSet(*makeSamplerFromSpec("dofnet:matrices=designed,randomize=none"), n, 4, 1, 7);
    EXPECT_TRUE(plain.data() == netPoints(rows, m).data()) << "m=" << m;
  }
}

TEST(NetDesign, ShippedTablesMeetTheCriteriaTheyWereDesignedFor) {
  // On the exact defocus panel and the occluder stand-ins against Owen-scrambled Sobol': below 1
  // in the wedge (occluders included), at most 1.2 elsewhere (the designer's criteria;
  // docs/net-design.md). Sizes up to 2^9 (the energies in about a second; 2^10 takes four times
  // as long, and the larger tables are measured in docs/net-design-tables.md).
  int checked = 0;
  for (int m : designedDofNetSizes()) {
    if (m > 9) continue;
    ++checked;
    const std::vector<int64_t> sobol = netScaledGains(sobolMatrices(m), m, m);
    const std::vector<int64_t> designed = netScaledGains(*designedDofNetMatrices(m), m, m);
    constexpr double kGuardLimit = 1.2;
    std::vector<ExactPanelTerm> terms = exactDefocusPanel();
    terms.insert(terms.end(), exactOccluderTerms().begin(), exactOccluderTerms().end());
    for (const ExactPanelTerm& t : terms) {
      const ProductEnergies e = productIntegrand(t.specs, 4, m).energies(4);
      const double ratio = owenScrambledVariance(designed, std::size_t(1) << m, e) / owenScrambledVariance(sobol, std::size_t(1) << m, e);
      if (t.inWedge()) EXPECT_LT(ratio, 1.0) << "m=" << m << " " << t.label;
      else EXPECT_LE(ratio, kGuardLimit) << "m=" << m << " " << t.label;
    }
  }
  EXPECT_GT(checked, 0) << "no shipped table small enough to check";
}

TEST(NetDesign, DesignedMatricesWithoutATableOrWithXySobolAreRefusedByKey) {
  for (const char* spec : {"dofnet:matrices=designed,xy=sobol"}) {
    try {
      makeSamplerFromSpec(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "matrices") << e.what();
    }
  }
  std::string out;
  EXPECT_EQ(test::runAnisamp("sample dofnet:matrices=designed -n 64 -d 4", &out), 2) << out;
  EXPECT_NE(out.find("no table for 64 points"), std::string::npos) << out;
}

TEST(DesignNetCli, BadSizesAreClearErrorsAndAReportHasTheMatrices) {
  std::string out;
  EXPECT_EQ(test::runAnisamp("design-net -n 1000", &out), 2);
  EXPECT_NE(out.find("not a power of two"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-net -n 2097152", &out), 2);
  EXPECT_NE(out.find("from 4 to 2^20"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --levels 14", &out), 2);
  // Fewer levels than log2 N: allowed, and the report says the design is approximate.
  const std::string approx = test::freshTempDir() + "/approx.json";
  ASSERT_EQ(test::runAnisamp("design-net -n 128 --levels 5 --iterations 50 --start-seeds 2 -q -o " + approx, &out), 0) << out;
  EXPECT_NE(out.find("approximate: energies to 5 levels"), std::string::npos) << out;
  EXPECT_TRUE(nlohmann::json::parse(test::readFile(approx))["approximate"].get<bool>());
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 200 --start-seeds 2 -q -o " + dir + "/r.json", &out), 0) << out;
  const auto j = nlohmann::json::parse(test::readFile(dir + "/r.json"));
  EXPECT_TRUE(j["extends"].is_boolean()) << "the report says whether a nested table could grow from the design";
  EXPECT_NE(out.find("extends to 128 points with dofnet's requirements"), std::string::npos) << out;
  const GeneratorMatrices rows = j["rows"].get<GeneratorMatrices>();
  EXPECT_TRUE(meetsRequirements(rows, dofNetRequirements(6, false), 6));
  EXPECT_EQ(j["terms"].size(), exactDefocusPanel().size());
  EXPECT_LE(double(j["score"]["designed"]), double(j["score"]["start"]));
  EXPECT_NE(out.find("| wedge-pixel | pixel checker s=0.625 |"), std::string::npos) << out;

  // The report is a sampler: dofnet:matrices=FILE.json gives its net, at its own size only.
  const PointSet fromFile =
      generatePointSet(*makeSamplerFromSpec("dofnet:randomize=none,matrices=" + dir + "/r.json"), 64, 4, 1, 1);
  EXPECT_TRUE(fromFile.data() == netPoints(rows, 6).data());
  EXPECT_EQ(test::runAnisamp("sample dofnet:matrices=" + dir + "/r.json -n 128 -d 4", &out), 2);
  EXPECT_NE(out.find("net of 2^6 points"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("sample dofnet:matrices=" + dir + "/missing.json -n 64 -d 4", &out), 2);
  EXPECT_NE(out.find("missing.json: cannot read"), std::string::npos) << out;
  auto broken = j;
  broken["rows"][2][0] = broken["rows"][0][0];  // XU loses its first stratum
  test::writeRaw(dir + "/broken.json", broken.dump());
  EXPECT_EQ(test::runAnisamp("sample dofnet:matrices=" + dir + "/broken.json -n 64 -d 4", &out), 2);
  EXPECT_NE(out.find("key rows does not meet dofnet's requirements"), std::string::npos) << out;
}

TEST(DesignNetCli, OccluderTermsJoinThePanelInTheWedgeAndAreScoredExactly) {
  // --occluder-terms appends the occluder stand-ins (exact products) as terms to improve; their
  // reported ratios are the exact variances of the designed rows against Sobol's, recomputed
  // here from the energies and the nets' gains.
  constexpr double kRelative = 1e-9;
  const int m = 6;
  std::string out;
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --occluder-terms --iterations 200 --start-seeds 2 -q -o " + dir + "/r.json", &out), 0)
      << out;
  const auto j = nlohmann::json::parse(test::readFile(dir + "/r.json"));
  EXPECT_TRUE(j["occluder_terms"].get<bool>());
  const auto& panel = exactDefocusPanel();
  const auto& occluders = exactOccluderTerms();
  ASSERT_EQ(j["terms"].size(), panel.size() + occluders.size());
  const GeneratorMatrices rows = j["rows"].get<GeneratorMatrices>();
  const std::vector<int64_t> designed = netScaledGains(rows, m, m), sobol = netScaledGains(sobolMatrices(m), m, m);
  for (std::size_t i = 0; i < occluders.size(); ++i) {
    const auto& term = j["terms"][panel.size() + i];
    EXPECT_EQ(term["group"], "occluder");
    EXPECT_EQ(term["label"], occluders[i].label);
    EXPECT_TRUE(term["improve"].get<bool>()) << occluders[i].label;
    const ProductEnergies e = productIntegrand(occluders[i].specs, 4, m).energies(4);
    const double ratio = owenScrambledVariance(designed, std::size_t(1) << m, e) / owenScrambledVariance(sobol, std::size_t(1) << m, e);
    EXPECT_NEAR(double(term["designed_ratio"]), ratio, kRelative * ratio) << occluders[i].label;
  }
  EXPECT_NE(out.find("| occluder | occluder blob s=0.25/1 edge in yv |"), std::string::npos) << out;
  // Without the flag the report has the panel alone and no occluder_terms key (as before it).
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 --start-seeds 2 -q -o " + dir + "/plain.json", &out), 0) << out;
  const auto plain = nlohmann::json::parse(test::readFile(dir + "/plain.json"));
  EXPECT_EQ(plain["terms"].size(), panel.size());
  EXPECT_FALSE(plain.contains("occluder_terms"));
}

TEST(DesignNetCli, StartRefinesAnEarlierDesignAndIsNeverWorseThanIt) {
  std::string out;
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 200 --start-seeds 2 -q -o " + dir + "/first.json", &out), 0) << out;
  const auto first = nlohmann::json::parse(test::readFile(dir + "/first.json"));
  // No steps: the design is its start, scored the same way (the same doubles).
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 -q --start " + dir + "/first.json -o " + dir + "/same.json", &out), 0)
      << out;
  const auto same = nlohmann::json::parse(test::readFile(dir + "/same.json"));
  EXPECT_EQ(same["rows"], first["rows"]);
  EXPECT_EQ(double(same["score"]["designed"]), double(first["score"]["designed"]));
  EXPECT_EQ(same["start"].get<std::string>(), "dofnet:matrices=" + dir + "/first.json");
  // A refining walk with another seed: never worse than the design it starts from.
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 300 --seed 2 -q --start " + dir + "/first.json -o " + dir +
                                 "/refined.json",
                             &out),
            0)
      << out;
  const auto refined = nlohmann::json::parse(test::readFile(dir + "/refined.json"));
  EXPECT_LE(double(refined["score"]["designed"]), double(first["score"]["designed"]));
  EXPECT_TRUE(meetsRequirements(refined["rows"].get<GeneratorMatrices>(), dofNetRequirements(6, false), 6));
  // A start of another size, or no file: exit 2, naming the flag.
  EXPECT_EQ(test::runAnisamp("design-net -n 128 --iterations 0 -q --start " + dir + "/first.json", &out), 2);
  EXPECT_NE(out.find("--start: " + dir + "/first.json is a design for 2^6 points, not 2^7"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 -q --start " + dir + "/missing.json", &out), 2);
  EXPECT_NE(out.find("--start: matrices=" + dir + "/missing.json: cannot read"), std::string::npos) << out;
  // --term-limit: a panel term by its label, the limit after the last colon.
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 -q --term-limit 'no such term:0.5'", &out), 2);
  EXPECT_NE(out.find("--term-limit: the panel has no term 'no such term'"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 -q --term-limit 'pixel blob s=0.625'", &out), 2);
  EXPECT_NE(out.find("expected LABEL:L"), std::string::npos) << out;
  ASSERT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 --start-seeds 1 -q --term-limit 'pixel blob s=0.625:0.5' -o " +
                                 dir + "/limited.json", &out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(test::readFile(dir + "/limited.json"))["term_limits"]["pixel blob s=0.625"].get<double>(), 0.5);
  // `designed`: the shipped table is the start, and with no steps the design is that table.
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --iterations 0 -q --start designed", &out), 2) << "no table at 64: " << out;
  EXPECT_NE(out.find("no designed table for 2^6"), std::string::npos) << out;
  ASSERT_EQ(test::runAnisamp("design-net -n 256 --iterations 0 -q --start designed -o " + dir + "/shipped.json", &out), 0) << out;
  const auto shipped = nlohmann::json::parse(test::readFile(dir + "/shipped.json"));
  EXPECT_EQ(shipped["start"], "dofnet:matrices=designed");
  EXPECT_EQ(shipped["rows"].get<GeneratorMatrices>(), *designedDofNetMatrices(8));
  EXPECT_TRUE(shipped["score"]["meets_criteria"].get<bool>()) << "the shipped 256-point table meets the criteria";
}

TEST(DesignNetCli, NetTOneWalksAmongOneMFourNetsOnAnyThreadCount) {
  // --net-t 1: the starts are searched for, and the walk keeps, a 4D t of 1 (by rank), with
  // dofnet's pair requirements; the same design on one thread as on two; a start with t = 2 is
  // refused naming --start (exit 2).
  for (int m : {6, 10}) {
    const GeneratorMatrices rows = searchDofNetMatrices(m, 3, false, 1);
    EXPECT_TRUE(meetsRequirements(rows, dofNetRequirements(m, false), m)) << "m = " << m;
    EXPECT_LE(digitalNetTValue(rows, {0, 1, 2, 3}, m), 1) << "m = " << m;
  }
  std::string out;
  const std::string dir = test::freshTempDir();
  const std::string walk = "design-net -n 64 --net-t 1 --iterations 300 --start-seeds 3 -q -o ";
  ASSERT_EQ(test::runAnisamp(walk + dir + "/one.json", &out, "OMP_NUM_THREADS=1"), 0) << out;
  ASSERT_EQ(test::runAnisamp(walk + dir + "/two.json", &out, "OMP_NUM_THREADS=2"), 0) << out;
  const auto one = nlohmann::json::parse(test::readFile(dir + "/one.json"));
  const auto two = nlohmann::json::parse(test::readFile(dir + "/two.json"));
  EXPECT_EQ(one["rows"], two["rows"]);
  EXPECT_EQ(one["start"], two["start"]);
  EXPECT_EQ(one["net_t"].get<int>(), 1);
  EXPECT_NE(one["start"].get<std::string>().find("searched for 4D t <= 1"), std::string::npos) << one["start"];
  const GeneratorMatrices designed = one["rows"].get<GeneratorMatrices>();
  EXPECT_TRUE(meetsRequirements(designed, dofNetRequirements(6, false, 1), 6));
  EXPECT_LE(digitalNetTValue(designed, {0, 1, 2, 3}, 6), 1);
  EXPECT_LE(one["score"]["designed"].get<double>(), one["score"]["start"].get<double>());
  // --row-add-share is recorded under walk (absent when 0) and the walk keeps t = 1 with it.
  EXPECT_FALSE(one["walk"].contains("row_add_share")) << one["walk"];
  ASSERT_EQ(test::runAnisamp(walk + dir + "/adds.json --row-add-share 0.5", &out), 0) << out;
  const auto adds = nlohmann::json::parse(test::readFile(dir + "/adds.json"));
  EXPECT_EQ(adds["walk"]["row_add_share"].get<double>(), 0.5);
  EXPECT_LE(digitalNetTValue(adds["rows"].get<GeneratorMatrices>(), {0, 1, 2, 3}, 6), 1);
  // A seeded dofnet net with 4D t = 2 as the start of a t = 1 walk.
  int seed = 1;
  while (seed < 64 && digitalNetTValue(dofNetMatrices(6, uint64_t(seed)), {0, 1, 2, 3}, 6) < 2) ++seed;
  ASSERT_LT(seed, 64) << "no seeded net with 4D t = 2 among seeds 1..63 at m = 6";
  writeFileAtomically(dir + "/t2.json", nlohmann::json{{"m", 6}, {"rows", dofNetMatrices(6, uint64_t(seed))}}.dump());
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --net-t 1 --iterations 0 -q --start " + dir + "/t2.json", &out), 2);
  EXPECT_NE(out.find("--start: dofnet:matrices=" + dir + "/t2.json is not a (1,m,4)-net"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-net -n 64 --net-t 3 -q", &out), 2) << out;
}

TEST(NetDesign, SeededIsTheSeedChosenForEachM) {
  for (int m : {8, 9, 12}) {
    const std::size_t n = std::size_t(1) << m;
    EXPECT_TRUE(generatePointSet(*makeSamplerFromSpec("dofnet:matrices=seeded"), n, 4, 1, 3).data() ==
                generatePointSet(*makeSamplerFromSpec("dofnet:matrices=" + std::to_string(defaultMatrixSeed(m))), n, 4, 1, 3).data())
        << "m=" << m;
  }
}

// ---- Nested tables: the one-step extension of a net (samplers/net_extension.h) and dofseq, the
// nested sequences (samplers/dofseq.h, evaluation/dofseq_design.h).

// Rows of A B over GF(2), rows as masks over columns.
std::vector<uint32_t> gf2Product(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  std::vector<uint32_t> out(a.size(), 0);
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t k = 0; k < b.size(); ++k)
      if ((a[r] >> k) & 1u) out[r] ^= b[k];
  return out;
}

TEST(NestedNets, TheZeroTwoPartnersOfVanDerCorputAreLowerTimesPascal) {
  // dofseq.h's argument: with x = I, (I, C) is a (0,2)-sequence (every prefix 2^k a
  // (0,k,2)-net) iff C = L P with L lower unitriangular, here exhaustively over all 4 x 4 C.
  constexpr int m = 4;
  const std::vector<uint32_t> pascal = sobolGeneratorRows(1, m);
  std::vector<uint32_t> identity(m);
  for (int r = 0; r < m; ++r) identity[std::size_t(r)] = 1u << r;
  int partners = 0;
  for (uint32_t bits = 0; bits < (1u << (m * m)); ++bits) {
    std::vector<uint32_t> c(m);
    for (int r = 0; r < m; ++r) c[std::size_t(r)] = (bits >> (m * r)) & 0xfu;
    bool sequence = true;
    for (int k = 1; k <= m && sequence; ++k) sequence = digitalNetTValue({identity, c}, {0, 1}, k) == 0;
    if (!sequence) continue;
    ++partners;
    // C P = L (P = P^-1): row r has bit r and none above it.
    const std::vector<uint32_t> l = gf2Product(c, pascal);
    for (int r = 0; r < m; ++r) EXPECT_EQ(l[std::size_t(r)] >> r, 1u) << "C = " << bits << ", row " << r;
  }
  EXPECT_EQ(partners, 1 << (m * (m - 1) / 2)) << "every L P is a partner, and only they";
  // P^2 = I over GF(2), which puts the end pairs of a (0,2)-path on a curve.
  const std::vector<uint32_t> big = sobolGeneratorRows(1, 20);
  const std::vector<uint32_t> square = gf2Product(big, big);
  for (int r = 0; r < 20; ++r) EXPECT_EQ(square[std::size_t(r)], 1u << r) << "row " << r;
}

TEST(NestedNets, NoShippedDofnetTableExtendsButSobolDoes) {
  const std::vector<std::pair<int, int>> four = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};  // XY, UV, XU, YV
  for (int m : designedDofNetSizes()) {
    if (m >= 16) continue;
    const GeneratorMatrices& table = *designedDofNetMatrices(m);
    EXPECT_FALSE(NetExtensionSpace(table, m + 1, dofNetRequirements(m + 1, false)).solvable())
        << "the designed table of 2^" << m << " points extends with dofnet's requirements";
    // Alone, what fails: the four zero pairs together, and the 4D t <= 2; any three pairs extend.
    DigitalNetRequirements pairsOnly;
    pairsOnly.pairT = pairsOnly.netT = m + 1;  // no condition besides the zero pairs
    pairsOnly.zeroPairs = four;
    EXPECT_FALSE(NetExtensionSpace(table, m + 1, pairsOnly).solvable()) << "all four pairs extend at m = " << m;
    for (std::size_t drop = 0; drop < four.size(); ++drop) {
      pairsOnly.zeroPairs = four;
      pairsOnly.zeroPairs.erase(pairsOnly.zeroPairs.begin() + std::ptrdiff_t(drop));
      EXPECT_TRUE(NetExtensionSpace(table, m + 1, pairsOnly).solvable()) << "three pairs (without " << drop << ") at m = " << m;
    }
    // The 4D t <= 2 alone: a (1,m,4)-net extends with any new column (the conditions on m - 1
    // rows are its own, already of full rank); the tables with a 4D t of 2 have no such slack,
    // and none of them extends.
    DigitalNetRequirements netOnly;
    netOnly.pairT = m + 1;
    netOnly.netT = 2;
    const bool oneNet = digitalNetTValue(table, {0, 1, 2, 3}, m) <= 1;
    EXPECT_EQ(NetExtensionSpace(table, m + 1, netOnly).solvable(), oneNet)
        << "4D t <= 2 alone at m = " << m << " (the table's own 4D t " << (oneNet ? "1" : "2") << ")";
  }
  // Sobol's first four dimensions are a sequence: each prefix extends to the next under what
  // every prefix meets (XY (0,2), pairs t <= 2, 4D t <= 3), and Sobol's own next column is one
  // solution, so the system must be solvable; a random solution keeps the block and meets them.
  DigitalNetRequirements req;
  req.zeroPairs = {{0, 1}};
  req.pairT = 2;
  req.netT = 3;
  for (int m = 2; m <= 16; ++m) {
    const GeneratorMatrices sobol = sobolMatrices(m - 1);
    const NetExtensionSpace space(sobol, m, req);
    ASSERT_TRUE(space.solvable()) << "Sobol' at 2^" << m - 1 << " does not extend";
    const GeneratorMatrices next = extendDigitalNet(sobol, m, req, uint64_t(m));
    EXPECT_TRUE(meetsRequirements(next, req, m)) << "m = " << m;
    const uint32_t old = (1u << (m - 1)) - 1u;
    for (int j = 0; j < 4; ++j)
      for (int r = 0; r < m - 1; ++r)
        EXPECT_EQ(next[std::size_t(j)][std::size_t(r)] & old, sobol[std::size_t(j)][std::size_t(r)] & old)
            << "the base's block changed: m = " << m << ", dim " << j << ", row " << r;
  }
}

TEST(NestedNets, DofseqInSobolsFormHasSobolsExactGains) {
  const DofSequence seq = sobolDofSequence(12);
  for (int m = 1; m <= 12; ++m)
    EXPECT_EQ(netScaledGains(dofSequenceMatrices(seq, m), m, m), netScaledGains(sobolMatrices(m), m, m)) << "m = " << m;
}

TEST(NestedNets, DofseqPrefixesAreTheSmallerNetsAndKeepTheirPairs) {
  Rng rng(5, 1);
  for (DofSequenceForm form : {DofSequenceForm::SobolXY, DofSequenceForm::DefocusPairs}) {
    DofSequence seq;
    seq.form = form;
    seq.columns.assign(std::size_t(dofSequenceMatrixCount(form)), {});
    for (auto& cols : seq.columns)
      for (int c = 0; c < 10; ++c) cols.push_back(c == 0 ? 0u : rng.next32() & ((1u << c) - 1u));
    const GeneratorMatrices full = dofSequenceMatrices(seq, 10);
    for (int k = 1; k <= 10; ++k) {
      const GeneratorMatrices rows = dofSequenceMatrices(seq, k);
      for (std::size_t i = 0; i < (std::size_t(1) << k); ++i)
        for (int j = 0; j < 4; ++j)
          ASSERT_EQ(digitalNetCoordinate(full, j, uint32_t(i)), digitalNetCoordinate(rows, j, uint32_t(i)))
              << dofSequenceFormName(form) << ": point " << i << " of the first 2^" << k;
      if (form == DofSequenceForm::SobolXY) {
        EXPECT_EQ(digitalNetTValue(rows, {0, 1}, k), 0) << "XY at 2^" << k;
      } else {
        EXPECT_EQ(digitalNetTValue(rows, {0, 2}, k), 0) << "XU at 2^" << k;
        EXPECT_EQ(digitalNetTValue(rows, {1, 3}, k), 0) << "YV at 2^" << k;
      }
    }
  }
}

TEST(NestedNets, DesignSeqNeverEndsBelowSobolAndIsDeterministic) {
  DofSeqDesignRequest request;
  request.maxLog2 = 6;
  request.beam = 2;
  const DofSeqDesignReport a = designDofSequence(request);
  ASSERT_EQ(a.prefixes.size(), 6u);
  const DofSeqPrefix& last = a.prefixes.back();
  // Sobol's own score on the same terms, in closed form: every ratio 1, so z = 0 on the improve
  // terms and log(1 / guardLimit) on the guards, and the tie term is 0.
  double sum = 0;
  for (const ExactPanelTerm& t : a.terms)
    sum += std::exp(request.score.sharpness * (t.inWedge() ? 0.0 : std::log(1.0 / request.score.guardLimit)));
  NetDesignScore sobolScore;
  sobolScore.score = std::log(sum) / request.score.sharpness;
  EXPECT_LE(last.score.score, sobolScore.score + 1e-12) << "the design ends worse than Sobol's own path";
  for (const DofSeqPrefix& p : a.prefixes) {
    for (int t : p.pairT) EXPECT_LE(t, 2) << "a pair past t = 2 at 2^" << p.m;
    EXPECT_EQ(p.pairT[0], 0) << "sobol-xy's XY at 2^" << p.m;
  }
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const DofSeqDesignReport b = designDofSequence(request);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.sequence.columns, b.sequence.columns) << "one thread and " << threads << " give different sequences";
}

TEST(NestedNets, DesignSeqCliWritesAReportTheSamplerReads) {
  std::string out;
  EXPECT_EQ(test::runAnisamp("design-seq -n 12 -q", &out), 2) << out;
  EXPECT_NE(out.find("not a power of two"), std::string::npos) << out;
  EXPECT_EQ(test::runAnisamp("design-seq -n 131072 -q", &out), 2) << out;
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(test::runAnisamp("design-seq -n 16 --beam 2 -q -o " + dir + "/r.json", &out), 0) << out;
  EXPECT_NE(out.find("| 16 |"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(test::readFile(dir + "/r.json"));
  EXPECT_EQ(j["form"], "sobol-xy");
  EXPECT_EQ(j["prefixes"].size(), 4u);
  ASSERT_EQ(test::runAnisamp("sample dofseq:columns=" + dir + "/r.json -n 16 -o " + dir + "/p.npy", &out), 0) << out;
  EXPECT_EQ(test::runAnisamp("sample dofseq:columns=" + dir + "/r.json -n 32 -o " + dir + "/p.npy", &out), 2) << out;
  EXPECT_NE(out.find("has 2^4 points"), std::string::npos) << out;
  test::writeRaw(dir + "/bad.json", R"({"form": "sobol-xy", "columns": [[0, 2], [0, 0]]})");
  EXPECT_EQ(test::runAnisamp("sample dofseq:columns=" + dir + "/bad.json -n 4 -o " + dir + "/p.npy", &out), 2) << out;
  EXPECT_NE(out.find("entry 1 has bits on or below the diagonal"), std::string::npos) << out;
  test::writeRaw(dir + "/form.json", R"({"form": "xyz", "columns": [[0]]})");
  EXPECT_EQ(test::runAnisamp("sample dofseq:columns=" + dir + "/form.json -n 2 -o " + dir + "/p.npy", &out), 2) << out;
  EXPECT_NE(out.find("key form 'xyz'"), std::string::npos) << out;
}

}  // namespace
}  // namespace anisamp
