// Golden spectra (targets/golden.h, `anisamp check --golden / --write-golden`): the test's
// false-alarm rate against its stated alpha, what it sees that rings cannot (a shear), where it
// says a 4D table differs, the p-value model at its edges, the file's round trip and its
// refusals, and the CLI's exit statuses.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "samplers/sampler.h"
#include "targets/golden.h"
#include "test_util.h"

namespace anisamp {
namespace {

SpectrumOptions exact() {
  SpectrumOptions o;
  o.method = SpectrumMethod::Direct;
  return o;
}

PointSet sets(const std::string& spec, std::size_t n, int d, std::size_t m, uint64_t seed) {
  return generatePointSet(*makeSamplerFromSpec(spec), n, d, m, seed);
}

// Under "same sampler", a test at family-wise rate alpha fails at most a fraction alpha of
// independent repetitions (Bonferroni over bins makes it conservative). Jittered sets are the
// hard case: near half their grid frequency the periodogram is not circular and fluctuates more
// than an exponential does (the measured second moments must carry it).
TEST(Golden, FalseAlarmRateStaysBelowAlphaForJitterAndRandomSets) {
  constexpr double kAlpha = 0.2;
  constexpr int kRepeats = 40;
  // Binomial(40, 0.2): P(X >= 15) < 0.01, so more failures than this mean the rate exceeds alpha.
  constexpr int kMostFailures = 14;
  for (const char* spec : {"jitter", "random"}) {
    const GoldenSpectrum golden = makeGolden(sets(spec, 256, 2, 8, 1), {"xy"}, 16, 4, spec, kAlpha, exact());
    int failures = 0;
    for (int r = 0; r < kRepeats; ++r)
      if (!compareWithGolden(golden, sets(spec, 256, 2, 8, 100 + r), 0, exact()).passed()) ++failures;
    EXPECT_LE(failures, kMostFailures) << spec << ": " << failures << " of " << kRepeats << " repetitions failed at alpha "
                                       << kAlpha;
  }
}

TEST(Golden, SeesAShearThatRingsCannotSee) {
  // N-rooks has its zero power on the axes; sheared by 0.5 the same hairline lies along slope
  // 0.5: the same radial profile, another direction.
  const GoldenSpectrum golden = makeGolden(sets("nrooks", 1024, 2, 16, 1), {"xy"}, 32, 4, "nrooks", 0.01, exact());
  const GoldenComparison same = compareWithGolden(golden, sets("nrooks", 1024, 2, 16, 2), 0, exact());
  EXPECT_TRUE(same.passed()) << "nrooks against its own golden failed in " << same.failures.size() << " bins, first "
                             << (same.failures.empty() ? "" : same.failures[0].kind + " " + same.failures[0].name);
  const GoldenComparison sheared = compareWithGolden(golden, sets("sheared:shear=0.5", 1024, 2, 16, 3), 0, exact());
  ASSERT_FALSE(sheared.passed());
  int rings = 0, directional = 0;
  for (const GoldenBin& b : sheared.failures) (b.kind == "ring" ? rings : directional)++;
  EXPECT_EQ(rings, 0) << "rings should not tell a shear apart";
  EXPECT_GT(directional, 0);
}

TEST(Golden, NamesTheProjectionsWhereA4DTableDiffers) {
  // xuyv stratifies XU and YV jointly where padded pairs them at random: the golden of padded
  // multi-jitter must pass padded sets and fail xuyv sets, naming a projection.
  const PointSet padded = sets("padded:pairs=mj", 256, 4, 8, 1);
  const GoldenSpectrum golden = makeGolden(padded, defaultGoldenProjections(4), 16, 4, "padded", 0.01, exact());
  ASSERT_EQ(golden.projections.size(), 7u);  // six pairs and xyuv
  EXPECT_EQ(golden.projections.back().label, "xyuv");
  EXPECT_TRUE(compareWithGolden(golden, sets("padded:pairs=mj", 256, 4, 8, 2), 0, exact()).passed());
  const GoldenComparison x = compareWithGolden(golden, sets("xuyv:xu=mj,yv=mj", 256, 4, 8, 2), 0, exact());
  ASSERT_FALSE(x.passed());
  bool named = false;
  for (const GoldenBin& b : x.failures) named = named || b.projection == "xu" || b.projection == "yv";
  EXPECT_TRUE(named) << "no failing bin in xu or yv";
}

TEST(Golden, PValueModelAtItsEdges) {
  auto side = [](std::vector<double> mean, std::size_t sets) {
    GoldenBinSide s;
    s.sets = sets;
    for (double m : mean) s.secondMoment.push_back(2 * m * m);  // exponential: E P^2 = 2 mu^2
    s.mean = std::move(mean);
    return s;
  };
  EXPECT_EQ(goldenBinPValue(side({0, 0, 0}, 8), side({0, 0, 0}, 8)), 1.0) << "both zero: equal";
  EXPECT_EQ(goldenBinPValue(side({0, 0, 0}, 8), side({0.5, 0.5, 0.5}, 8)), 0.0) << "zero against power: differs";
  EXPECT_NEAR(goldenBinPValue(side({1, 1, 1, 1}, 16), side({1, 1, 1, 1}, 16)), 1.0, 1e-9) << "equal means";
  // Mean of 64 frequencies x 16 sets of exponentials (shape ~1000 a side), 1.5x the golden's:
  // about nine standard deviations of the ratio out (p < 1e-12).
  EXPECT_LT(goldenBinPValue(side(std::vector<double>(64, 1.0), 16), side(std::vector<double>(64, 1.5), 16)), 1e-12);
  // A golden with unknown sets (0) is exact: Gamma(k_test) around it, symmetric in a small step.
  const double up = goldenBinPValue(side({1, 1}, 0), side({1.1, 1.1}, 64));
  EXPECT_GT(up, 0.01);
  EXPECT_LT(up, 1.0);
}

TEST(Golden, RoundTripsItsFileAndRefusesDamagedOnes) {
  const std::string dir = test::freshTempDir();
  const GoldenSpectrum g = makeGolden(sets("jitter", 64, 2, 4, 1), {"xy"}, 6, 2, "jitter -n 64", 0.05, exact());
  writeGolden(dir + "/g.json", g);
  const GoldenSpectrum r = readGolden(dir + "/g.json");
  EXPECT_EQ(r.source, "jitter -n 64");
  EXPECT_EQ(r.points, 64u);
  EXPECT_EQ(r.sets, 4u);
  EXPECT_EQ(r.alpha, 0.05);
  ASSERT_EQ(r.projections.size(), 1u);
  EXPECT_EQ(r.projections[0].power, g.projections[0].power) << "powers must round-trip exactly";
  EXPECT_EQ(r.projections[0].secondMoment, g.projections[0].secondMoment);
  std::ifstream in(dir + "/g.json");
  const nlohmann::json good = nlohmann::json::parse(in);
  auto refused = [&](const std::function<void(nlohmann::json&)>& damage, const std::string& key) {
    nlohmann::json j = good;
    damage(j);
    test::writeRaw(dir + "/bad.json", j.dump());
    try {
      readGolden(dir + "/bad.json");
      ADD_FAILURE() << "accepted a golden with a damaged " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused([](nlohmann::json& j) { j["format"] = "other"; }, "format");
  refused([](nlohmann::json& j) { j["alpha"] = 2; }, "alpha");
  refused([](nlohmann::json& j) { j["projections"][0]["power"].erase(0); }, "projections[0].power");
  refused([](nlohmann::json& j) { j["projections"][0]["power"][3] = -1; }, "projections[0].power");
  refused([](nlohmann::json& j) { j["projections"][0]["axes"] = {0, 0}; }, "projections[0].axes");
  refused([](nlohmann::json& j) { j.erase("sets"); }, "sets");
}

TEST(GoldenCli, WriteGoldenThenCheckExitsZeroOneOrTwo) {
  const std::string dir = test::freshTempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("sample nrooks -n 1024 -m 16 -s 1 -o " + dir + "/golden-sets.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("sample nrooks -n 1024 -m 16 -s 2 -o " + dir + "/same.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("sample sheared:shear=0.5 -d 2 -n 1024 -m 16 -s 3 -o " + dir + "/sheared.npy", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("check " + dir + "/golden-sets.npy --write-golden " + dir + "/g.json --source nrooks", &out))
      << out;
  EXPECT_EQ(0, test::runAnisamp("check " + dir + "/same.npy --golden " + dir + "/g.json", &out)) << out;
  EXPECT_EQ(1, test::runAnisamp("check " + dir + "/sheared.npy --golden " + dir + "/g.json", &out)) << out;
  EXPECT_NE(out.find("FAIL golden"), std::string::npos) << out;
  EXPECT_NE(out.find("cone"), std::string::npos) << out;
  EXPECT_EQ(1, test::runAnisamp("check " + dir + "/sheared.npy --golden " + dir + "/g.json --json", &out)) << out;
  EXPECT_NE(out.find("\"p_value\""), std::string::npos) << out;
  // Bad input is exit 2, never 1: a golden that is not one, a missing file, a 2D golden for 4D points.
  test::writeRaw(dir + "/not.json", "{\"format\": \"x\"}");
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/same.npy --golden " + dir + "/not.json", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/same.npy --golden " + dir + "/missing.json", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("sample padded -d 4 -n 64 -o " + dir + "/four.npy", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/four.npy --golden " + dir + "/g.json", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/same.npy --golden " + dir + "/g.json --target blue", &out)) << out;
}

}  // namespace
}  // namespace anisamp
