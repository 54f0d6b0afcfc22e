// `anisamp spectrum` end to end: image conventions, profiles, lists, slices, dense d-D output
// and the errors for bad input (status 2).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/image_io.h"
#include "io/point_io.h"
#include "spectra/profiles.h"
#include "spectra/spectrum.h"
#include "test_util.h"

namespace anisamp {
namespace {

using test::runAnisamp;
using test::tempDir;
using test::writeRaw;

// Power of an 8-point set on the line x = y (k/8, k/8): 8 where nu_x + nu_y = 0 mod 8, else 0.
std::string diagonalSet() {
  std::string s;
  for (int k = 0; k < 8; ++k) s += std::to_string(k / 8.0) + " " + std::to_string(k / 8.0) + "\n";
  return s;
}

TEST(SpectrumCli, ImageHasDcAtCentreFirstAxisHorizontalSecondAxisUp) {
  const std::string dir = tempDir();
  writeRaw(dir + "/diag.txt", diagonalSet());
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/diag.txt --res 10 --method direct -o " + dir +
                          "/diag.exr --png " + dir + "/diag.png -q"));
  GrayImage img = readExr(dir + "/diag.exr");
  ASSERT_EQ(img.width, 21);
  ASSERT_EQ(img.height, 21);
  const int R = 10;
  auto pixel = [&](int nu0, int nu1) { return img.at(nu0 + R, R - nu1); };
  EXPECT_FLOAT_EQ(pixel(0, 0), 8.0f);   // P(0) = N at the centre
  EXPECT_NEAR(pixel(1, -1), 8.0, 1e-5);  // nu_x + nu_y = 0: bright
  EXPECT_NEAR(pixel(1, 1), 0.0, 1e-5);   // nu_x + nu_y = 2: dark
  EXPECT_NEAR(pixel(5, 3), 8.0, 1e-5);
  EXPECT_NEAR(pixel(3, 4), 0.0, 1e-5);
  EXPECT_TRUE(test::fileExists(dir + "/diag.png"));
}

// --png is a figure (axes, colour bar: at least 768 pixels wide, not one pixel per frequency),
// in dB by default or linear; a joint (k > 2) projection and an unknown scale are bad input.
TEST(SpectrumCli, PngIsAFigureWithAxesInDecibelsOrLinear) {
  const std::string dir = tempDir();
  std::string out;
  ASSERT_EQ(0, runAnisamp("sample jitter -n 256 -m 4 -o " + dir + "/j.npy", &out)) << out;
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/j.npy --res 16 --png " + dir + "/db.png -q", &out)) << out;
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/j.npy --res 16 --png " + dir + "/lin.png --png-scale linear -q", &out))
      << out;
  for (const char* f : {"/db.png", "/lin.png"}) {
    const auto [w, h] = test::pngSize(dir + f);
    EXPECT_GE(w, 768) << f;
    EXPECT_GT(h, 300) << f;
  }
  EXPECT_NE(test::readFile(dir + "/db.png"), test::readFile(dir + "/lin.png")) << "the two scales drew the same image";
  // --radial with a .png: the radial power and anisotropy figure (two panels).
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/j.npy --res 16 --radial " + dir + "/radial.png -q", &out)) << out;
  EXPECT_GE(test::pngSize(dir + "/radial.png").first, 768);
  EXPECT_GT(test::pngSize(dir + "/radial.png").second, 800) << "two panels";
  // --profiles with a .png: the cone profiles figure (one curve per cone, legends in full).
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/j.npy --res 16 --cones 8 --profiles " + dir + "/cones.png -q", &out))
      << out;
  EXPECT_GE(test::pngSize(dir + "/cones.png").first, 768);
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/j.npy --res 16 --png " + dir + "/x.png --png-scale log -q", &out)) << out;
  ASSERT_EQ(0, runAnisamp("sample padded -d 4 -n 64 -o " + dir + "/p4.npy", &out)) << out;
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/p4.npy --proj xyu --res 4 --png " + dir + "/y.png -q", &out)) << out;
}

// Figures go wherever the user points them: a directory with underscores, spaces and a quote
// in its name (gnuplot's enhanced-text escaping once turned "a_b" into "a\\_b" in the output
// path, and gnuplot then wrote the PNG to standard output), and nothing binary on the terminal.
TEST(SpectrumCli, FiguresLandInDirectoriesWithUnderscoresSpacesAndQuotes) {
  const std::string dir = tempDir() + "/my_figures dir's";
  std::filesystem::create_directories(dir);
  std::string out;
  ASSERT_EQ(0, runAnisamp("sample jitter -n 256 -o '" + tempDir() + "/j.npy'", &out)) << out;
  ASSERT_EQ(0, runAnisamp("spectrum '" + tempDir() + "/j.npy' --res 16 -q --png \"" + dir + "/sp_ec.png\" --radial \"" +
                              dir + "/rad_ial.png\"",
                          &out))
      << out;
  EXPECT_GE(test::pngSize(dir + "/sp_ec.png").first, 768);
  EXPECT_GE(test::pngSize(dir + "/rad_ial.png").first, 768);
  EXPECT_EQ(out.find("PNG"), std::string::npos) << "image bytes on the terminal";
}

// The wisdom file escape hatch: a first run writes it, a second run imports it (FFTW's threads
// are initialized before the import; they were not, and the second run refused its own file),
// gives the same spectrum, and a file that is not FFTW wisdom is an input error naming it.
TEST(SpectrumCli, WisdomFileIsReusedByASecondRunAndAForeignFileIsRefused) {
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(0, runAnisamp("sample random -n 2000 -o " + dir + "/r.npy"));
  const std::string base = "spectrum " + dir + "/r.npy --res 40 --method nufft --eps 1e-6 -q --wisdom " + dir + "/w.txt";
  std::string out;
  ASSERT_EQ(0, runAnisamp(base + " -o " + dir + "/a.exr", &out)) << out;
  ASSERT_TRUE(test::fileExists(dir + "/w.txt"));
  const std::string wisdom = test::readFile(dir + "/w.txt");
  EXPECT_NE(wisdom.find("fftw_wisdom"), std::string::npos) << wisdom.substr(0, 200);
  ASSERT_EQ(0, runAnisamp(base + " -o " + dir + "/b.exr", &out)) << out;
  const GrayImage a = readExr(dir + "/a.exr"), b = readExr(dir + "/b.exr");
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  // FFTW_MEASURE may pick another algorithm than the first run's: the same values up to double
  // rounding, which the EXR's float storage can turn into one float ulp (6e-8 relative).
  constexpr double kPlanRounding = 1e-6;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) EXPECT_NEAR(a.pixels[i], b.pixels[i], kPlanRounding * (1 + a.pixels[i]));
  writeRaw(dir + "/foreign.txt", "this is not wisdom\n");
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/r.npy --res 40 --method nufft -q --wisdom " + dir + "/foreign.txt -o " +
                          dir + "/c.exr", &out));
  EXPECT_NE(out.find("foreign.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("not an FFTW wisdom file"), std::string::npos) << out;
  EXPECT_FALSE(test::fileExists(dir + "/c.exr"));
}

TEST(SpectrumCli, ProfilesListAndSliceAgreeWithTheGrid) {
  const std::string dir = tempDir();
  ASSERT_EQ(0, runAnisamp("sample nrooks -n 256 -m 4 -s 3 -o " + dir + "/nr.npy"));
  writeRaw(dir + "/freqs.txt", "# nu_x nu_y\n3 0\n0 -7\n12 5\n");
  ASSERT_EQ(0, runAnisamp("spectrum " + dir + "/nr.npy --res 16 -o " + dir + "/nr.exr --radial " +
                          dir + "/nr_radial.csv --cones 6 --profiles " + dir +
                          "/nr_cones.json --slice 1,0 --slice-out " + dir + "/nr_slice.csv --freqs " +
                          dir + "/freqs.txt --freqs-out " + dir + "/nr_freqs.csv -q"));
  GrayImage img = readExr(dir + "/nr.exr");
  PointSet ps = readPointSet(dir + "/nr.npy");
  std::vector<double> exact = computeSpectrumAt(ps, {3, 0, 0, -7, 12, 5});
  std::ifstream f(dir + "/nr_freqs.csv");
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header, "nu0,nu1,power");
  for (int i = 0; i < 3; ++i) {
    std::getline(f, line);
    double v = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_NEAR(v, exact[i], 1e-12 * std::max(1.0, exact[i]));
  }
  EXPECT_NEAR(img.at(16 + 3, 16), exact[0], 1e-5 * std::max(1.0, exact[0]));
  EXPECT_NEAR(img.at(16 + 12, 16 - 5), exact[2], 1e-5 * std::max(1.0, exact[2]));
  std::ifstream sl(dir + "/nr_slice.csv");
  std::getline(sl, header);
  EXPECT_EQ(header, "t,nu_a,nu_b,power");
  for (int t = 0; t <= 16; ++t) {
    std::getline(sl, line);
    double v = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_NEAR(v, img.at(16 + t, 16), 1e-5 * std::max(1.0, v)) << "t=" << t;
  }
  std::ifstream rad(dir + "/nr_radial.csv");
  std::getline(rad, header);
  EXPECT_EQ(header, "radius,count,mean_power,variance,anisotropy_db");
  std::size_t total = 0;
  while (std::getline(rad, line)) total += std::stoul(line.substr(line.find(',') + 1));
  std::size_t inside = 0;  // non-DC frequencies with |nu| < 16.5 and |nu| <= 16
  for (int a = -16; a <= 16; ++a)
    for (int b = -16; b <= 16; ++b)
      if ((a || b) && a * a + b * b <= 256) ++inside;
  EXPECT_EQ(total, inside);
}

TEST(SpectrumCli, DenseThreeDimensionalGridAsNpy) {
  const std::string dir = tempDir();
  ASSERT_EQ(0, runAnisamp("spectrum --sampler random -n 100 -d 3 -s 4 --axes all --res 3 -o " +
                          dir + "/r3.npy -q"));
  ASSERT_EQ(0, runAnisamp("sample random -n 100 -d 3 -s 4 -o " + dir + "/r3pts.bin"));
  PointSet ps = readPointSet(dir + "/r3pts.bin");
  std::ifstream in(dir + "/r3.npy", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 128u);
  EXPECT_NE(bytes.find("'shape': (7, 7, 7)"), std::string::npos);
  const std::size_t header = bytes.size() - 343 * 8;
  auto value = [&](int a, int b, int c) {
    double v;
    std::memcpy(&v, &bytes[header + 8 * (((a + 3) * 7 + (b + 3)) * 7 + (c + 3))], 8);
    return v;
  };
  auto exact = computeSpectrumAt(ps, {1, -2, 3, -3, 0, 2, 0, 0, 0});
  EXPECT_NEAR(value(1, -2, 3), exact[0], 1e-5);
  EXPECT_NEAR(value(-3, 0, 2), exact[1], 1e-5);
  EXPECT_NEAR(value(0, 0, 0), 100.0, 1e-9);
}

TEST(SpectrumCli, BadInputGivesStatus2WithAMessage) {
  const std::string dir = tempDir();
  writeRaw(dir + "/two.txt", "0.1 0.2\n0.3 0.4\n");
  std::string out;
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/two.txt --proj xu", &out));
  EXPECT_NE(out.find("axis 'u'"), std::string::npos) << out;
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/two.txt --eps 1e-14", &out));
  EXPECT_NE(out.find("[1e-12, 1e-2]"), std::string::npos) << out;
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/two.txt --method fast", &out));
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/missing.txt", &out));
  EXPECT_NE(out.find("missing.txt"), std::string::npos) << out;
  EXPECT_EQ(2, runAnisamp("spectrum --sampler padded -n 16 -d 4 --axes all --res 300", &out));
  EXPECT_NE(out.find("GiB"), std::string::npos) << out;
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/two.txt -o " + dir + "/x.png", &out));
  writeRaw(dir + "/badfreqs.txt", "1 2 3\n");
  EXPECT_EQ(2, runAnisamp("spectrum " + dir + "/two.txt --freqs " + dir + "/badfreqs.txt --freqs-out " + dir + "/o.csv", &out));
  EXPECT_NE(out.find("badfreqs.txt:1"), std::string::npos) << out;
  EXPECT_FALSE(test::fileExists(dir + "/o.csv"));
}

DenseSpectrum syntheticSpectrum(int R, double (*f)(int, int)) {
  DenseSpectrum s;
  s.axes = {0, 1};
  s.radius = R;
  s.power.resize(std::size_t(s.side()) * s.side());
  for (int a = -R; a <= R; ++a)
    for (int b = -R; b <= R; ++b) {
      int nu[2] = {a, b};
      s.power[s.index(nu)] = f(a, b);
    }
  return s;
}

TEST(SpectrumProfiles, RadialMeanOfAKnownSpectrumAndZeroAnisotropyForConstant) {
  auto s = syntheticSpectrum(20, [](int a, int b) { return double(a * a + b * b); });
  for (const Shell& sh : radialProfile(s)) {
    // Shell i holds i-1/2 <= |nu| < i+1/2: its mean of |nu|^2 lies in that range squared.
    EXPECT_GE(sh.mean, (sh.radius - 0.5) * (sh.radius - 0.5));
    EXPECT_LT(sh.mean, (sh.radius + 0.5) * (sh.radius + 0.5));
  }
  auto flat = syntheticSpectrum(10, [](int, int) { return 1.0; });
  for (const Shell& sh : radialProfile(flat)) {
    EXPECT_DOUBLE_EQ(sh.mean, 1.0);
    EXPECT_TRUE(std::isnan(sh.anisotropyDb)) << sh.anisotropyDb;  // undefined, not a -300 dB sentinel
  }
  const std::string csv = radialCsv(radialProfile(flat));
  EXPECT_EQ(csv.find("-300"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\n"), std::string::npos) << csv;  // the empty anisotropy field
}

TEST(SpectrumProfiles, ConesSeparateTheAxes) {
  // Power only on the first axis: with 4 cones it lands in cone 0, never in cone 2 (second axis).
  auto s = syntheticSpectrum(12, [](int a, int b) { return b == 0 ? 1.0 : 0.0; });
  auto cones = coneProfiles(s, 4);
  ASSERT_EQ(cones.size(), 4u);
  EXPECT_DOUBLE_EQ(cones[0].angle, 0.0);
  EXPECT_DOUBLE_EQ(cones[2].angle, M_PI / 2);
  for (const Shell& sh : cones[0].shells) EXPECT_GT(sh.mean, 0.0);
  for (int c = 1; c < 4; ++c)
    for (const Shell& sh : cones[c].shells) EXPECT_EQ(sh.mean, 0.0) << "cone " << c;
}

}  // namespace
}  // namespace anisamp
