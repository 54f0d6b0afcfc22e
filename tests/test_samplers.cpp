// Every sampler: count, range, determinism by seed (and across thread counts), and its
// defining property checked exactly.
#include <omp.h>

#include <cstring>
#include <functional>
#include <numeric>
#include <set>

#include "core/error.h"
#include "core/torus.h"
#include "core/rng.h"
#include "samplers/digital_net.h"
#include "samplers/dofnet.h"
#include "samplers/footprint_warp.h"
#include "samplers/samplers.h"
#include "samplers/strata.h"
#include "test_util.h"

namespace anisamp {
double poissonMaxMinDistance(std::size_t n, int d);
namespace {

using test::oneInEachCell;

PointSet make(const std::string& name, std::size_t n, int d, std::size_t sets, uint64_t seed,
              const std::string& params = "") {
  auto s = makeSampler(name, ParamSet::parse(params, "sampler " + name));
  return generatePointSet(*s, n, d, sets, seed);
}

struct Case {
  std::string name, params;
  std::size_t n;
  int d;
  bool stochastic;
};

const std::vector<Case> kConformance = {
    {"random", "", 100, 3, true},        {"jitter", "", 64, 2, true},
    {"jitter", "", 27, 3, true},         {"nrooks", "", 50, 5, true},
    {"mj", "", 60, 2, true},             {"cmj", "", 60, 2, true},
    {"poisson", "", 200, 2, true},       {"poisson", "", 100, 3, true},
    {"ccvt", "capacity=16", 64, 2, true}, {"halton", "", 100, 5, false},
    {"halton", "randomize=owen", 100, 5, true}, {"sobol", "", 128, 6, false},
    {"sobol", "randomize=owen", 128, 6, true},  {"sobol", "randomize=xor", 128, 6, true},
    {"padded", "", 64, 4, true},         {"padded", "pairs=mj", 60, 6, true},
    {"xuyv", "", 64, 4, true},           {"sheared", "shear=0.5;0.25", 64, 4, true},
    {"sheared", "shear=0.7", 64, 2, true},
    {"sheared", "shear=-1.2;0.4,wrap=footprint,base=padded", 64, 4, true},
    {"sheared", "shear=2.5,wrap=footprint", 64, 2, true},
    {"pmj02", "", 100, 2, true},
    {"dofnet", "", 256, 4, true},        {"dofnet", "randomize=owen-cp", 256, 4, true},
    {"dofseq", "", 100, 4, true},
    {"dofseq", "randomize=none", 64, 4, false},
};

TEST(SamplerConformance, CountRangeAndDeterminism) {
  for (const auto& c : kConformance) {
    SCOPED_TRACE(c.name + " " + c.params);
    PointSet a = make(c.name, c.n, c.d, 3, 11, c.params);
    ASSERT_EQ(a.sets(), 3u);
    ASSERT_EQ(a.points(), c.n);
    ASSERT_EQ(a.dims(), std::size_t(c.d));
    for (double v : a.data()) ASSERT_TRUE(v >= 0.0 && v < 1.0) << v;
    PointSet b = make(c.name, c.n, c.d, 3, 11, c.params);
    EXPECT_EQ(0, std::memcmp(a.data().data(), b.data().data(), a.data().size() * 8))
        << "same seed, different points";
    PointSet other = make(c.name, c.n, c.d, 3, 12, c.params);
    if (c.stochastic) {
      EXPECT_NE(0, std::memcmp(a.data().data(), other.data().data(), a.data().size() * 8))
          << "a different seed gave the same points";
      EXPECT_NE(0, std::memcmp(a.set(0), a.set(1), c.n * c.d * 8))
          << "two realizations of one batch are identical";
    } else {
      EXPECT_EQ(0, std::memcmp(a.data().data(), other.data().data(), a.data().size() * 8))
          << "a deterministic construction depends on the seed";
    }
  }
}

TEST(SamplerConformance, BitIdenticalOnAnyThreadCount) {
  for (const auto& c : kConformance) {
    SCOPED_TRACE(c.name);
    omp_set_num_threads(1);
    PointSet one = make(c.name, c.n, c.d, 5, 3, c.params);
    omp_set_num_threads(4);
    PointSet four = make(c.name, c.n, c.d, 5, 3, c.params);
    EXPECT_EQ(0, std::memcmp(one.data().data(), four.data().data(), one.data().size() * 8));
  }
}

TEST(SamplerRegistry, RejectsUnknownNamesKeysAndInvalidSizes) {
  EXPECT_THROW(makeSampler("nosuch"), InputError);
  EXPECT_THROW(makeSampler("jitter", ParamSet::parse("radius=0.5", "x")), InputError);
  EXPECT_THROW(makeSampler("halton", ParamSet::parse("randomize=xor", "x")), InputError);
  EXPECT_THROW(makeSampler("sheared", ParamSet::parse("", "x")), InputError);
  try {
    make("jitter", 10, 2, 1, 1);
    FAIL() << "jitter accepted N = 10 in 2D";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("9 (3^2) or 16 (4^2)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make("mj", 16, 3, 1, 1), InputError);
  EXPECT_THROW(make("padded", 16, 3, 1, 1), InputError);
}

TEST(Jitter, OnePointPerCell) {
  for (int d : {1, 2, 3, 4}) {
    long m = 4;
    std::size_t n = 1;
    for (int j = 0; j < d; ++j) n *= m;
    PointSet ps = make("jitter", n, d, 2, 5);
    std::vector<int> axes(d);
    std::iota(axes.begin(), axes.end(), 0);
    for (std::size_t s = 0; s < 2; ++s)
      EXPECT_TRUE(oneInEachCell(ps, s, axes, std::vector<long>(d, m)));
  }
}

TEST(NRooks, OnePointPerStratumInEveryDimension) {
  for (std::size_t n : {1u, 7u, 64u, 1000u}) {
    PointSet ps = make("nrooks", n, 4, 2, 9);
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(oneInEachCell(ps, 1, {j}, {long(n)})) << "axis " << j;
  }
}

void expectMultiJittered(const std::string& name) {
  for (std::size_t n : {1u, 12u, 64u, 97u, 100u, 1024u}) {
    SCOPED_TRACE(name + " N=" + std::to_string(n));
    auto [cols, rows] = nearSquareFactors(n);
    PointSet ps = make(name, n, 2, 3, 21);
    for (std::size_t s = 0; s < 3; ++s) {
      EXPECT_TRUE(oneInEachCell(ps, s, {0, 1}, std::vector<long>{long(cols), long(rows)}));
      EXPECT_TRUE(oneInEachCell(ps, s, {0}, {long(n)}));
      EXPECT_TRUE(oneInEachCell(ps, s, {1}, {long(n)}));
    }
  }
}

TEST(MultiJitter, JitteredAndNRooks) { expectMultiJittered("mj"); }
TEST(CorrelatedMultiJitter, JitteredAndNRooks) { expectMultiJittered("cmj"); }

TEST(CorrelatedMultiJitter, SampleIsComputedOnItsOwnAndShuffleIsCorrelated) {
  // Revisiting sample s of pattern p gives the same value, independent of other samples.
  auto a = cmjSample(5, 8, 8, 1234), b = cmjSample(5, 8, 8, 1234);
  EXPECT_EQ(a, b);
  // Correlated: the x substratum depends only on the row, so points in one row, read in column
  // order, have equal substratum offsets.
  std::vector<int> sub(8);
  for (uint32_t row = 0; row < 8; ++row) {
    int first = -1;
    for (uint32_t col = 0; col < 8; ++col) {
      auto p = cmjSample(row * 8 + col, 8, 8, 99);
      int stratum = int(std::floor(p[0] * 64)) - int(col) * 8;
      if (first < 0) first = stratum;
      EXPECT_EQ(stratum, first) << "row " << row << " col " << col;
    }
  }
}

TEST(Sobol, UnscrambledPointsEqualThePublishedSequence) {
  // First eight points of the Joe-Kuo Sobol' sequence in three dimensions, as published
  // (Joe & Kuo's generator, also scipy.stats.qmc.Sobol(scramble=False)).
  const double published[8][3] = {{0, 0, 0},          {0.5, 0.5, 0.5},      {0.75, 0.25, 0.25},
                                   {0.25, 0.75, 0.75}, {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125},
                                   {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  PointSet ps = make("sobol", 8, 3, 1, 1);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(ps.at(0, k, j), published[k][j]) << k << "," << j;
}

// Every elementary interval of volume 2^-m of dims (a, b) holds exactly one of 2^m points.
::testing::AssertionResult isZeroMTwoNet(const PointSet& ps, std::size_t s, int m, int a, int b) {
  for (int i = 0; i <= m; ++i) {
    auto r = oneInEachCell(ps, s, {a, b}, {1L << i, 1L << (m - i)});
    if (!r) return r << " (interval 2^-" << i << " x 2^-" << (m - i) << ")";
  }
  return ::testing::AssertionSuccess();
}

TEST(Sobol, FirstTwoDimensionsAreZeroMTwoNetsForEveryMUpTo12) {
  for (const char* rnd : {"none", "owen", "xor"})
    for (int m = 0; m <= 12; ++m) {
      PointSet ps = make("sobol", std::size_t(1) << m, 2, 2, 77, std::string("randomize=") + rnd);
      for (std::size_t s = 0; s < 2; ++s)
        EXPECT_TRUE(isZeroMTwoNet(ps, s, m, 0, 1)) << rnd << " m=" << m;
    }
}

using test::isNet;

TEST(DofNet, XyUvXuYvAreZeroMTwoNetsAndTheWholeSetHasTAtMostTwo) {
  // The defining properties, counted point by point: the four projections a depth-of-field
  // pixel needs are (0,m,2)-nets, the other two (1,m,2)-nets, and the 4D set a (2,m,4)-net (so
  // not the degenerate reuse of two matrices, whose 4D t is m - 1), for every m to 12, unscrambled
  // and Owen-scrambled.
  for (const char* rnd : {"none", "owen", "auto"})  // auto: the chosen scramble XORed at m = 8..11
    for (int m = 1; m <= 12; ++m) {
      PointSet ps = make("dofnet", std::size_t(1) << m, 4, 1, 3, std::string("randomize=") + rnd);
      const std::string what = std::string(rnd) + " m=" + std::to_string(m);
      for (auto [a, b] : {std::pair{0, 1}, {2, 3}, {0, 2}, {1, 3}})
        EXPECT_TRUE(isNet(ps, 0, m, 0, {a, b})) << what << " dims " << a << b;
      for (auto [a, b] : {std::pair{0, 3}, {1, 2}}) EXPECT_TRUE(isNet(ps, 0, m, std::min(m, 1), {a, b})) << what;
      EXPECT_TRUE(isNet(ps, 0, m, std::min(m, 2), {0, 1, 2, 3})) << what;
    }
  // At the sizes renderers use the defocus projections stay nets (2^16 points).
  PointSet big = make("dofnet", 65536, 4, 1, 3, "randomize=owen");
  for (auto [a, b] : {std::pair{0, 1}, {2, 3}, {0, 2}, {1, 3}}) EXPECT_TRUE(isNet(big, 0, 16, 0, {a, b})) << a << b;
}

// matrices=auto (the default) is the designed table where one exists (tests/test_net_design.cpp
// checks those), else the seed chosen for each m: the same points as naming that seed, a
// different net where the choice is not the fallback seed, and any other text is refused by key.
TEST(DofNet, AutoMatricesIsTheSeedChosenForEachMWithoutADesignedTable) {
  int checked = 0;
  for (int m : {5, 6, 7, 8, 9, 11, 13, 14, 15, 16, 17}) {  // the designed tables cover 2^8..2^16
    if (designedDofNetMatrices(m)) continue;
    ++checked;
    const std::size_t n = std::size_t(1) << m;
    const PointSet chosen = make("dofnet", n, 4, 2, 5, "matrices=" + std::to_string(defaultMatrixSeed(m)));
    EXPECT_TRUE(make("dofnet", n, 4, 2, 5).data() == chosen.data()) << "m=" << m;
    EXPECT_TRUE(make("dofnet", n, 4, 2, 5, "matrices=auto").data() == chosen.data()) << "m=" << m;
    if (defaultMatrixSeed(m) != kFallbackMatrixSeed) {
      EXPECT_FALSE(make("dofnet", n, 4, 2, 5, "matrices=" + std::to_string(kFallbackMatrixSeed)).data() == chosen.data())
          << "m=" << m << ": the chosen seed's net equals the fallback's";
    }
  }
  EXPECT_GT(checked, 0) << "every size has a designed table: nothing left to check here";
  EXPECT_EQ(defaultMatrixSeed(14), kFallbackMatrixSeed) << "matrices=seeded at the main job's size is the validated seed";
  try {
    makeSamplerFromSpec("dofnet:matrices=three");
    ADD_FAILURE() << "matrices=three was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "matrices") << e.what();
  }
}

// randomize=auto (the default): at each m with a chosen scramble, owen-xor with that scramble (the
// same points, bit for bit, realization by realization), one fixed table XORed per realization;
// at every other m, and with matrices the scramble was not chosen on, Owen afresh.
TEST(DofNet, AutoRandomizeIsTheChosenScrambleXoredWhereOneExistsElseOwen) {
  const std::vector<int> sizes = chosenDofNetScrambleSizes();
  ASSERT_FALSE(sizes.empty()) << "dofnet ships no chosen scramble";
  for (int m : sizes) {
    const std::size_t n = std::size_t(1) << m;
    uint64_t seed = 0;
    ASSERT_TRUE(chosenDofNetScramble(m, seed));
    const PointSet chosen = make("dofnet", n, 4, 3, 5, "randomize=owen-xor,scramble=" + std::to_string(seed));
    EXPECT_TRUE(make("dofnet", n, 4, 3, 5).data() == chosen.data()) << "m=" << m;
    EXPECT_TRUE(make("dofnet", n, 4, 3, 5, "randomize=owen-xor,scramble=chosen").data() == chosen.data()) << "m=" << m;
    EXPECT_FALSE(make("dofnet", n, 4, 3, 5, "randomize=owen").data() == chosen.data()) << "m=" << m;
    EXPECT_TRUE(make("dofnet", n, 4, 3, 5, "matrices=3").data() == make("dofnet", n, 4, 3, 5, "matrices=3,randomize=owen").data())
        << "m=" << m << ": a scramble chosen on the designed matrices is not used with others";
  }
  for (int m : {6, 7, 11, 12}) {
    if (std::find(sizes.begin(), sizes.end(), m) != sizes.end()) continue;
    const std::size_t n = std::size_t(1) << m;
    EXPECT_TRUE(make("dofnet", n, 4, 3, 5).data() == make("dofnet", n, 4, 3, 5, "randomize=owen").data()) << "m=" << m;
    try {
      make("dofnet", n, 4, 1, 5, "randomize=owen-xor,scramble=chosen");
      ADD_FAILURE() << "scramble=chosen accepted at m=" << m;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "scramble") << e.what();
    }
  }
  try {
    makeSamplerFromSpec("dofnet:scramble=7");
    ADD_FAILURE() << "randomize=auto took a scramble";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scramble") << e.what();
  }
}

TEST(DofNet, SobolXyKeepsSobolsXyAndEveryOtherNetProperty) {
  // xy=sobol: the XY projection is Sobol's own first 2^m points (the same multiset, exactly),
  // and the rest of dofnet's contract holds, counted point by point, for every m to 12 and at
  // 2^16.
  for (int m = 1; m <= 12; ++m) {
    const std::size_t n = std::size_t(1) << m;
    PointSet ps = make("dofnet", n, 4, 1, 3, "xy=sobol,randomize=none");
    PointSet sobol = make("sobol", n, 2, 1, 3, "randomize=none");
    std::multiset<std::pair<double, double>> a, b;
    for (std::size_t i = 0; i < n; ++i) {
      a.insert({ps.at(0, i, 0), ps.at(0, i, 1)});
      b.insert({sobol.at(0, i, 0), sobol.at(0, i, 1)});
    }
    EXPECT_EQ(a, b) << "m=" << m << ": XY is not Sobol's";
    for (auto [x, y] : {std::pair{0, 1}, {2, 3}, {0, 2}, {1, 3}}) EXPECT_TRUE(isNet(ps, 0, m, 0, {x, y})) << m << x << y;
    for (auto [x, y] : {std::pair{0, 3}, {1, 2}}) EXPECT_TRUE(isNet(ps, 0, m, std::min(m, 1), {x, y})) << m;
    EXPECT_TRUE(isNet(ps, 0, m, std::min(m, 2), {0, 1, 2, 3})) << m;
  }
  PointSet big = make("dofnet", 65536, 4, 1, 3, "xy=sobol,randomize=owen");
  for (auto [a, b] : {std::pair{0, 1}, {2, 3}, {0, 2}, {1, 3}}) EXPECT_TRUE(isNet(big, 0, 16, 0, {a, b})) << a << b;
  // The fixed matrices are Sobol's pair at every size the sampler takes, by the rank criterion.
  for (int m = 1; m <= 20; ++m) {
    const GeneratorMatrices& rows = dofNetMatrices(m, 1, true);
    EXPECT_EQ(rows[0], sobolGeneratorRows(0, m));
    EXPECT_EQ(rows[1], sobolGeneratorRows(1, m));
    // Closed forms: van der Corput (row r picks index bit r) and Pascal mod 2 (row r, column c:
    // binomial(c, r) odd iff r's bits are a subset of c's, Lucas).
    for (int r = 0; r < m; ++r) {
      uint32_t pascal = 0;
      for (int c = 0; c < m; ++c)
        if ((unsigned(c) & unsigned(r)) == unsigned(r)) pascal |= 1u << c;
      EXPECT_EQ(rows[0][std::size_t(r)], 1u << r) << "m=" << m << " row " << r;
      EXPECT_EQ(rows[1][std::size_t(r)], pascal) << "m=" << m << " row " << r;
    }
    for (const std::vector<int>& pair : {std::vector<int>{0, 1}, {2, 3}, {0, 2}, {1, 3}})
      EXPECT_EQ(digitalNetTValue(rows, pair, m), 0) << "m=" << m;
    EXPECT_LE(digitalNetTValue(rows, {0, 1, 2, 3}, m), 2) << "m=" << m;
  }
}

TEST(DigitalNet, RankTValueAgreesWithCountingOnRandomMatrices) {
  // digitalNetTValue (the rank criterion) against isNet (counting) on unsearched matrices.
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 3 + trial % 6;
    GeneratorMatrices rows(3, std::vector<uint32_t>(m));
    for (auto& c : rows)
      for (auto& r : c) r = rng.next32() & ((1u << m) - 1u);
    PointSet ps(1, std::size_t(1) << m, 3);
    for (std::size_t i = 0; i < ps.points(); ++i)
      for (int j = 0; j < 3; ++j) ps.at(0, i, j) = digitalNetCoordinate(rows, j, uint32_t(i)) * 0x1p-32;
    for (const std::vector<int>& dims : {std::vector<int>{0, 1}, std::vector<int>{0, 1, 2}}) {
      const int t = digitalNetTValue(rows, dims, m);
      EXPECT_TRUE(isNet(ps, 0, m, t, dims)) << "trial " << trial << " t " << t;
      if (t > 0) {
        EXPECT_FALSE(isNet(ps, 0, m, t - 1, dims)) << "trial " << trial << " t " << t << " is not the smallest";
      }
    }
  }
}

TEST(DofNet, MatricesDependOnlyOnTheMatrixSeed) {
  EXPECT_EQ(dofNetMatrices(10, 1), dofNetMatrices(10, 1));
  EXPECT_NE(dofNetMatrices(10, 1), dofNetMatrices(10, 2));
  PointSet a = make("dofnet", 1024, 4, 2, 5, "randomize=none");
  PointSet b = make("dofnet", 1024, 4, 2, 9, "randomize=none");
  for (std::size_t k = 0; k < 4096; ++k) ASSERT_EQ(a.set(1)[k], b.set(0)[k]) << "unscrambled: no seed dependence";
  EXPECT_THROW(make("dofnet", 1024, 2, 1, 1, ""), InputError);
}

TEST(Pmj02, EveryPowerOfTwoPrefixIsAZeroMTwoNet) {
  // The defining property (Christensen et al. 2018): each prefix of 2^m points of one sequence
  // is a (0,m,2)-net, checked exactly for every m up to 12 on one 4096-point sequence.
  PointSet full = make("pmj02", 4096, 2, 2, 5, "");
  for (std::size_t s = 0; s < 2; ++s)
    for (int m = 0; m <= 12; ++m) {
      PointSet prefix(1, std::size_t(1) << m, 2);
      for (std::size_t k = 0; k < prefix.points(); ++k)
        for (int j = 0; j < 2; ++j) prefix.at(0, k, j) = full.at(s, k, j);
      EXPECT_TRUE(isZeroMTwoNet(prefix, 0, m, 0, 1)) << "set " << s << " prefix 2^" << m;
    }
}

TEST(Pmj02, PowersOfFourArePlainJitterAndOtherNAreAPrefix) {
  PointSet full = make("pmj02", 1024, 2, 1, 9, "");
  for (long k : {1, 2, 4, 8, 16, 32}) {
    PointSet prefix(1, std::size_t(k * k), 2);
    for (std::size_t p = 0; p < prefix.points(); ++p)
      for (int j = 0; j < 2; ++j) prefix.at(0, p, j) = full.at(0, p, j);
    EXPECT_TRUE(test::oneInEachCell(prefix, 0, {0, 1}, {k, k})) << k << "x" << k;
  }
  PointSet part = make("pmj02", 700, 2, 1, 9, "");
  for (std::size_t p = 0; p < 700; ++p)
    for (int j = 0; j < 2; ++j) ASSERT_EQ(part.at(0, p, j), full.at(0, p, j)) << "N = 700 is the prefix";
}

TEST(Sobol, OwenScrambleIsABijectionPerLevel) {
  // Nested scrambling maps each dyadic interval onto a dyadic interval of the same level:
  // the 1D projection of 2^m scrambled points still has one point per 2^-m interval.
  PointSet ps = make("sobol", 1024, 8, 1, 3, "randomize=owen");
  for (int j = 0; j < 8; ++j) EXPECT_TRUE(oneInEachCell(ps, 0, {j}, {1024})) << "dim " << j;
}

TEST(Randomization, OwenCpIsTheOwenScrambledSetShiftedByOneVectorMod1) {
  // owen-cp = the same seed's Owen-scrambled set, then one Cranley-Patterson shift: every point's
  // difference (mod 1) from its Owen-scrambled twin is one vector, and the set keeps its nets
  // (each shifted dyadic box, mod 1, holds its share: undo the shift and count).
  constexpr double kTol = 1e-12;
  for (const char* name : {"sobol", "dofnet"}) {
    PointSet owen = make(name, 256, 4, 1, 5, "randomize=owen");
    PointSet both = make(name, 256, 4, 1, 5, "randomize=owen-cp");
    for (int j = 0; j < 4; ++j) {
      const double shift = wrap01(both.at(0, 0, j) - owen.at(0, 0, j));
      EXPECT_GT(shift, kTol) << name << " dim " << j << ": no shift";
      for (std::size_t p = 0; p < 256; ++p) {
        const double diff = wrap01(both.at(0, p, j) - owen.at(0, p, j) - shift + 0.5) - 0.5;
        ASSERT_LT(std::abs(diff), kTol) << name << " dim " << j << " point " << p << ": not one shift";
      }
    }
  }
  PointSet both = make("dofnet", 256, 4, 1, 5, "randomize=owen-cp");
  PointSet owen = make("dofnet", 256, 4, 1, 5, "randomize=owen");
  EXPECT_TRUE(oneInEachCell(owen, 0, {0, 2}, {16, 16})) << "the twin's XU is a net";
  std::vector<double> shift(4);
  for (int j = 0; j < 4; ++j) shift[j] = wrap01(both.at(0, 0, j) - owen.at(0, 0, j));
  for (std::size_t p = 0; p < 256; ++p)
    for (int j = 0; j < 4; ++j) both.at(0, p, j) = wrap01(both.at(0, p, j) - shift[j]);
  for (const std::vector<int>& axes : {std::vector<int>{0, 1}, {2, 3}, {0, 2}, {1, 3}})
    for (int k = 0; k <= 8; ++k)
      EXPECT_TRUE(oneInEachCell(both, 0, axes, {1 << k, 1 << (8 - k)}))
          << "unshifted owen-cp: axes " << axes[0] << axes[1] << ", boxes 2^" << k << " x 2^" << 8 - k;
}

TEST(Randomization, OwenXorIsOneFixedScrambleXoredByOneWordPerAxis) {
  // owen-xor with scramble S = the Owen-scrambled set of realization seed S, every coordinate's
  // 32 digits XORed with one word per axis and realization; realizations differ in that word only.
  for (const char* name : {"sobol", "dofnet", "dofseq"}) {
    const uint64_t scramble = 1234;
    auto owen = makeSampler(name, ParamSet::parse("randomize=owen", "sampler"));
    auto fixed = makeSampler(name, ParamSet::parse("randomize=owen-xor,scramble=1234", "sampler"));
    std::vector<double> base(256 * 4), a(256 * 4), b(256 * 4);
    owen->generate(256, 4, scramble, base.data());
    fixed->generate(256, 4, 5, a.data());
    fixed->generate(256, 4, 6, b.data());
    auto digits = [](double x) { return uint32_t(uint64_t(x * 4294967296.0)); };
    for (int j = 0; j < 4; ++j) {
      const uint32_t wordA = digits(a[j]) ^ digits(base[j]), wordB = digits(b[j]) ^ digits(base[j]);
      EXPECT_NE(wordA, wordB) << name << " dim " << j << ": two realizations, one shift";
      for (std::size_t p = 0; p < 256; ++p) {
        ASSERT_EQ(digits(a[p * 4 + j]) ^ digits(base[p * 4 + j]), wordA) << name << " dim " << j << " point " << p;
        ASSERT_EQ(digits(b[p * 4 + j]) ^ digits(base[p * 4 + j]), wordB) << name << " dim " << j << " point " << p;
      }
    }
    EXPECT_TRUE(fixed->randomizedDigitally()) << name << ": the battery must not rotate it again";
  }
  // Its key: scramble=1 by default, refused without owen-xor, a whole number of 64 bits.
  auto plain = makeSampler("dofnet", ParamSet::parse("randomize=owen-xor", "sampler dofnet"));
  auto one = makeSampler("dofnet", ParamSet::parse("randomize=owen-xor,scramble=1", "sampler dofnet"));
  std::vector<double> a(64 * 4), b(64 * 4);
  plain->generate(64, 4, 9, a.data());
  one->generate(64, 4, 9, b.data());
  EXPECT_EQ(a, b) << "the default scramble is 1";
  EXPECT_NO_THROW(makeSampler("sobol", ParamSet::parse("randomize=owen-xor,scramble=18446744073709551615", "sampler sobol")));
  for (const char* bad : {"randomize=owen,scramble=3", "randomize=owen-xor,scramble=-3", "randomize=owen-xor,scramble=1.5"}) {
    try {
      makeSampler("sobol", ParamSet::parse(bad, "sampler sobol"));
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("scramble"), std::string::npos) << bad << ": " << e.what();
    }
  }
}

// Independent reference: digit expansion with exact rational arithmetic in long double.
long double referenceRadicalInverse(uint64_t i, uint32_t b) {
  long double v = 0, f = 1.0L / b;
  for (; i; i /= b, f /= b) v += (i % b) * f;
  return v;
}

TEST(Halton, RadicalInversesMatchTheDigitExpansion) {
  EXPECT_EQ(radicalInverse(1, 2), 0.5);
  EXPECT_EQ(radicalInverse(6, 2), 0.375);          // 110b -> 0.011b
  EXPECT_DOUBLE_EQ(radicalInverse(5, 3), 7.0 / 9);  // 12 in base 3 -> 0.21
  PointSet ps = make("halton", 500, 6, 1, 1);
  for (int k = 0; k < 500; ++k)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(ps.at(0, k, j), double(referenceRadicalInverse(k, nthPrime(j))), 1e-15);
}

TEST(Halton, ScrambledPrefixesStayStratifiedPerDimension) {
  // The first b^k points have one point in each interval of length b^-k in the dimension of
  // base b, with or without digit permutations (a CP shift moves the intervals, so it is left
  // out here).
  for (const char* rnd : {"none", "perm", "owen"}) {
    PointSet ps = make("halton", 256, 3, 1, 8, std::string("randomize=") + rnd);
    const std::size_t prefix[3] = {256, 243, 125};  // 2^8, 3^5, 5^3
    for (int j = 0; j < 3; ++j) {
      PointSet first(1, prefix[j], 3);
      std::copy(ps.set(0), ps.set(0) + prefix[j] * 3, first.set(0));
      EXPECT_TRUE(oneInEachCell(first, 0, {j}, {long(prefix[j])}, 1e-9) << " " << rnd << " dim " << j);
    }
  }
}

TEST(Padded, EachPairKeepsItsSamplersStratification) {
  PointSet ps = make("padded", 64, 4, 2, 4);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_TRUE(oneInEachCell(ps, s, {0, 1}, {8, 8}));
    EXPECT_TRUE(oneInEachCell(ps, s, {2, 3}, {8, 8}));
  }
  PointSet mixed = make("padded", 64, 6, 1, 4, "pairs=jitter+mj+nrooks");
  EXPECT_TRUE(oneInEachCell(mixed, 0, {0, 1}, {8, 8}));
  EXPECT_TRUE(oneInEachCell(mixed, 0, {2}, {64}));
  EXPECT_TRUE(oneInEachCell(mixed, 0, {3}, {64}));
  EXPECT_TRUE(oneInEachCell(mixed, 0, {4}, {64}));
  // The cross projection XU is not stratified: the pairs are joined at random.
  auto counts = test::cellCounts(ps, 0, {0, 2}, {8, 8});
  EXPECT_NE(*std::max_element(counts.begin(), counts.end()), 1);
}

TEST(Xuyv, XuAndYvProjectionsAreStratified) {
  PointSet ps = make("xuyv", 256, 4, 2, 4, "xu=jitter,yv=mj");
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_TRUE(oneInEachCell(ps, s, {0, 2}, {16, 16}));
    EXPECT_TRUE(oneInEachCell(ps, s, {1}, {256}));
    EXPECT_TRUE(oneInEachCell(ps, s, {3}, {256}));
    EXPECT_TRUE(oneInEachCell(ps, s, {1, 3}, {16, 16}));
  }
}

TEST(Sheared, IsABijectionOfTheTorusBackToAStratifiedBase) {
  const double s = 0.37, t = -1.25;
  PointSet ps = make("sheared", 100, 4, 2, 6, "shear=0.37;-1.25");
  for (std::size_t m = 0; m < 2; ++m) {
    PointSet base(1, 100, 4);
    for (std::size_t k = 0; k < 100; ++k) {
      base.at(0, k, 0) = wrap01(ps.at(m, k, 0) + s * ps.at(m, k, 2));
      base.at(0, k, 1) = wrap01(ps.at(m, k, 1) + t * ps.at(m, k, 3));
      base.at(0, k, 2) = ps.at(m, k, 2);
      base.at(0, k, 3) = ps.at(m, k, 3);
    }
    // The base is N-rooks (CP-shifted, which keeps one point per stratum of a shifted grid:
    // count per stratum after undoing nothing is not exact, so test with randomize=none too).
    for (int j = 0; j < 4; ++j) {
      auto c = test::cellCounts(base, 0, {j}, {100});
      EXPECT_LE(*std::max_element(c.begin(), c.end()), 2) << "axis " << j;
    }
  }
  PointSet plain = make("sheared", 100, 4, 1, 6, "shear=0.37;-1.25,randomize=none");
  PointSet base(1, 100, 4);
  for (std::size_t k = 0; k < 100; ++k) {
    base.at(0, k, 0) = wrap01(plain.at(0, k, 0) + s * plain.at(0, k, 2));
    base.at(0, k, 1) = wrap01(plain.at(0, k, 1) + t * plain.at(0, k, 3));
    base.at(0, k, 2) = plain.at(0, k, 2);
    base.at(0, k, 3) = plain.at(0, k, 3);
  }
  for (int j = 0; j < 4; ++j) EXPECT_TRUE(oneInEachCell(base, 0, {j}, {100})) << "axis " << j;
  // Randomization acts on the base: base.randomize reaches the base sampler.
  PointSet owen = make("sheared", 64, 4, 1, 6, "shear=0.5,base=sobol,base.randomize=owen");
  for (double v : owen.data()) EXPECT_TRUE(v >= 0 && v < 1);
}

// The footprint warp (footprint_warp.h) at its hard cases: slopes at and around the identity
// threshold, exactly 1 (ramps meet, no plateau), very steep, and base points on the square's
// edges and corners. Every output is finite and inside [0,1)^2.
TEST(FootprintWarp, StaysInTheUnitSquareAtHardSlopesAndEdges) {
  const double below1 = std::nextafter(1.0, 0.0);
  const std::vector<double> coords = {0.0, 1e-300, 1e-17, 0.25, 0.5, 0.75, 1 - 1e-16, below1};
  for (double s : {0.0, 1e-300, 1e-13, 0.999e-12, 1.001e-12, 1e-8, 0.5, 1.0, std::nextafter(1.0, 0.0),
                   std::nextafter(1.0, 2.0), 3.0, 1e6}) {
    for (double sign : {1.0, -1.0})
      for (double a : coords)
        for (double b : coords) {
          double x = -1, u = -1;
          footprintWarp(a, b, sign * s, x, u);
          ASSERT_TRUE(std::isfinite(x) && std::isfinite(u)) << "s " << sign * s << " a " << a << " b " << b;
          ASSERT_TRUE(x >= 0 && x < 1 && u >= 0 && u < 1)
              << "s " << sign * s << " a " << a << " b " << b << " -> (" << x << ", " << u << ")";
        }
  }
  // Below the threshold the warp is the identity; just above it, within the ramp's width.
  double x, u;
  footprintWarp(0.3, 0.7, 0.5e-12, x, u);
  EXPECT_EQ(x, 0.3);
  EXPECT_EQ(u, 0.7);
  footprintWarp(0.3, 0.7, 2e-12, x, u);
  EXPECT_NEAR(x, 0.3, 1e-11);
}

// Measure preservation: uniform base points map to uniform points of the unit square. A
// chi-square test over 16 x 16 cells with 10^6 points: 255 degrees of freedom, mean 255, sd 22.6;
// the threshold kChiSquareMax = 400 is exceeded with probability below 1e-9 by a correct warp,
// and a wrong density (say u uniform over the whole lens, or z uniform) gives values in the
// thousands.
TEST(FootprintWarp, UniformBasePointsStayUniform) {
  constexpr double kChiSquareMax = 400;
  constexpr int kCells = 16;
  constexpr std::size_t kPoints = 1000000;
  for (double s : {0.3, 1.0, 2.5, -1.7, 40.0}) {
    Rng rng(deriveSeed(77, uint64_t(s * 1000 + 1e5)));
    std::vector<double> count(kCells * kCells, 0.0);
    for (std::size_t k = 0; k < kPoints; ++k) {
      double x, u;
      footprintWarp(rng.uniform(), rng.uniform(), s, x, u);
      count[std::size_t(x * kCells) * kCells + std::size_t(u * kCells)] += 1;
    }
    const double expected = double(kPoints) / (kCells * kCells);
    double chi2 = 0;
    for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, kChiSquareMax) << "slope " << s;
  }
}

// Alignment: for fixed a, every b lands on the same card coordinate x + s (u - 1/2) (so a
// one-depth pixel depends on a alone), and that coordinate increases with a; b = 0 and b = 1 are
// the footprint's box edges (x or u on the boundary of the square).
TEST(FootprintWarp, LinesOfConstantAAreLinesOfConstantCardCoordinate) {
  constexpr double kTolerance = 1e-12;
  for (double s : {0.4, 1.0, 2.7, -0.9, -3.3}) {
    double previous = -1e9;
    for (int i = 0; i < 200; ++i) {
      const double a = (i + 0.5) / 200;
      double x0, u0;
      footprintWarp(a, 0.0, s, x0, u0);
      const double card = x0 + s * (u0 - 0.5);
      EXPECT_GT(card, previous) << "slope " << s << " a " << a;
      previous = card;
      const bool onBox = x0 < kTolerance || x0 > 1 - kTolerance || u0 < kTolerance || u0 > 1 - kTolerance;
      EXPECT_TRUE(onBox) << "slope " << s << " a " << a << ": b = 0 gives (" << x0 << ", " << u0 << ")";
      for (double b : {0.1, 0.5, 0.9, std::nextafter(1.0, 0.0)}) {
        double x, u;
        footprintWarp(a, b, s, x, u);
        EXPECT_NEAR(x + s * (u - 0.5), card, kTolerance) << "slope " << s << " a " << a << " b " << b;
      }
    }
  }
}

// Unbiased: the footprint-sheared estimator of a box-filtered one-depth pixel (a step in the
// card coordinate, f = [x + s (u - 1/2) > c]) has mean equal to the closed-form area, within
// 4 standard errors of T trials; with a base set stratified along a its variance is far below
// random's (the step is along a: of the 64 strata of the CP-shifted N-rooks base, one holds the
// step and one straddles a = 0 = 1, where the card coordinate jumps from its minimum to its
// maximum; each adds at most 1/4 per point: Var <= 2 / (4 N^2)).
TEST(FootprintWarp, FootprintShearedEstimatorIsUnbiasedAndAligned) {
  const double s = -1.3, c = 0.35;
  // Area of {x + s (u - 1/2) > c} in the unit square: integral over u of clamp(1 - c + s (u - 1/2), 0, 1).
  double area = 0;
  const int kQuad = 200000;  // the integrand is piecewise linear in u: midpoint error ~ 1e-11
  for (int i = 0; i < kQuad; ++i) {
    const double u = (i + 0.5) / kQuad;
    area += std::min(1.0, std::max(0.0, 1 - c + s * (u - 0.5))) / kQuad;
  }
  auto sampler = makeSamplerFromSpec("sheared:shear=" + std::to_string(s) + ",wrap=footprint,base=nrooks");
  auto random = makeSamplerFromSpec("sheared:shear=" + std::to_string(s) + ",wrap=footprint,base=random");
  const std::size_t n = 64, trials = 4000;
  auto stats = [&](const Sampler& smp) {
    std::vector<double> pts(n * 2);
    double sum = 0, sumSq = 0;
    for (std::size_t t = 0; t < trials; ++t) {
      smp.generate(n, 2, deriveSeed(5, t), pts.data());
      double e = 0;
      for (std::size_t k = 0; k < n; ++k) e += (pts[2 * k] + s * (pts[2 * k + 1] - 0.5) > c) ? 1.0 : 0.0;
      e /= double(n);
      sum += e;
      sumSq += e * e;
    }
    const double mean = sum / trials, var = (sumSq - trials * mean * mean) / (trials - 1);
    return std::make_pair(mean, var);
  };
  const auto [mean, var] = stats(*sampler);
  const auto [meanRandom, varRandom] = stats(*random);
  EXPECT_NEAR(mean, area, 4 * std::sqrt(var / trials) + 1e-9) << "variance " << var;
  EXPECT_NEAR(meanRandom, area, 4 * std::sqrt(varRandom / trials)) << "variance " << varRandom;
  // Random's variance is ~ A (1 - A) / N; the bound holds up to the sampling error of T trials.
  EXPECT_LT(var, 2.0 / (4.0 * n * n) * 1.1) << "random " << varRandom;
  EXPECT_GT(varRandom, 10 * var);
}

// At the usual sizes, and at the hard cases of the background grid: a few points (two or three
// cells per axis, where a neighbouring cell was once skipped) and a tiny radius (a grid capped by
// the point count rather than by the radius).
TEST(Poisson, MinimumToroidalDistanceHolds) {
  struct Case {
    int d;
    std::size_t n;
    double radius;
  };
  std::vector<Case> cases;
  for (int d : {1, 2, 3, 4}) cases.push_back({d, std::size_t(d == 1 ? 50 : 300), 0.7});
  for (int d : {2, 3, 4})
    for (std::size_t n : {3u, 4u, 6u, 9u, 16u}) cases.push_back({d, n, 0.6});
  for (int d : {2, 4}) cases.push_back({d, 16, 0.014});
  for (const Case& c : cases) {
    const int d = c.d;
    const std::size_t n = c.n;
    for (uint64_t seed = 1; seed <= (n < 20 ? 40u : 1u); ++seed) {
    PointSet ps = make("poisson", n, d, 1, 12 + seed, "radius=" + std::to_string(c.radius));
    const double dmin = c.radius * poissonMaxMinDistance(n, d);
    double closest = 1e9;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        double s = 0;
        for (int j = 0; j < d; ++j) {
          double t = torusDelta(ps.at(0, a, j), ps.at(0, b, j));
          s += t * t;
        }
        closest = std::min(closest, std::sqrt(s));
      }
    EXPECT_GE(closest, dmin) << "d=" << d << " n=" << n << " radius=" << c.radius << " seed=" << 12 + seed;
    }
  }
}

TEST(Poisson, UnattainableRadiusIsAClearErrorNotAHang) {
  // 2D, and 4D with many points, where the whole throw budget (2000 N + 10^6) took minutes
  // before the acceptance-rate prediction stopped it once the set had jammed.
  for (auto [n, d] : {std::pair<std::size_t, int>{500, 2}, {20000, 4}}) {
    try {
      make("poisson", n, d, 1, 1, "radius=0.99");
      FAIL() << "radius 0.99 was reached by dart throwing, d = " << d;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot reach this radius"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("too few for the rest"), std::string::npos)
          << "d = " << d << ": stopped by the whole budget, not by the prediction: " << e.what();
    }
  }
}

TEST(Ccvt, CapacitiesAreEqualAndTheAssignmentIsStable) {
  CcvtOptions o;
  o.capacity = 24;
  o.neighbours = 1000;  // all pairs, so stability can be checked exhaustively
  o.maxIterations = 500;
  CcvtResult r = runCcvt(20, 5, o);
  ASSERT_TRUE(r.converged) << "after " << r.iterations << " rounds";
  std::vector<int> count(20, 0);
  for (uint32_t a : r.assignment) count[a]++;
  for (int c : count) EXPECT_EQ(c, 24);
  auto d2 = [&](std::size_t p, std::size_t s) {
    double dx = torusDelta(r.points[2 * p], r.sites[2 * s]);
    double dy = torusDelta(r.points[2 * p + 1], r.sites[2 * s + 1]);
    return dx * dx + dy * dy;
  };
  const std::size_t total = r.assignment.size();
  for (std::size_t p = 0; p < total; ++p)
    for (std::size_t q = 0; q < total; ++q) {
      std::size_t a = r.assignment[p], b = r.assignment[q];
      if (a == b) continue;
      double gain = d2(p, a) + d2(q, b) - d2(p, b) - d2(q, a);
      ASSERT_LE(gain, 1e-12) << "swapping points " << p << " and " << q << " lowers the energy";
    }
}

}  // namespace
}  // namespace anisamp
