// Targets: shapes agree with their definitions and are symmetric, depth and slope wedges agree,
// the realizability warnings fire, bad target files name the file and key, and `anisamp check`
// passes what matches and fails white noise with the expected message.
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <iterator>
#include <sstream>

#include "core/error.h"
#include "io/image_io.h"
#include "spectra/spectrum.h"
#include "targets/metrics.h"
#include "targets/target.h"
#include "targets/target_files.h"
#include "test_util.h"

namespace anisamp {
double slopeFromDepth(double depth, double focus, double scale);
namespace {

Target fromJson(const std::string& json) { return parseTarget(json, "test.json", "."); }

Target oneShape(const std::string& shape, int dims = 2, const std::string& axes = "xy") {
  return fromJson("{\"name\": \"t\", \"dims\": " + std::to_string(dims) + ", \"projections\": [{\"axes\": \"" + axes +
                  "\", \"shape\": " + shape + "}]}");
}

double T(const RenderedProjection& p, int a, int b) {
  return p.power[std::size_t(b + p.radius) * p.side() + std::size_t(a + p.radius)];
}
double W(const RenderedProjection& p, int a, int b) {
  return p.weight[std::size_t(b + p.radius) * p.side() + std::size_t(a + p.radius)];
}

::testing::AssertionResult symmetric(const RenderedProjection& p) {
  for (int b = -p.radius; b <= p.radius; ++b)
    for (int a = -p.radius; a <= p.radius; ++a)
      if (T(p, a, b) != T(p, -a, -b) || W(p, a, b) != W(p, -a, -b))
        return ::testing::AssertionFailure() << "T or W differs at (" << a << "," << b << ") and its mirror";
  return ::testing::AssertionSuccess();
}

constexpr std::size_t kN = 1024;  // sqrt(N) = 32

TEST(TargetShapes, BlueIsZeroInsideRhoSqrtNAndOneOutside) {
  auto r = renderTarget(oneShape(R"({"type": "blue", "rho": 0.5})"), kN, 40);
  const auto& p = r.projections[0];
  EXPECT_TRUE(symmetric(p));
  for (int b = -40; b <= 40; ++b)
    for (int a = -40; a <= 40; ++a) {
      if (a == 0 && b == 0) continue;
      const bool inside = std::hypot(a, b) < 16.0;
      EXPECT_EQ(T(p, a, b), inside ? 0.0 : 1.0) << a << "," << b;
      EXPECT_EQ(W(p, a, b), inside ? 1.0 : 0.0);
    }
  EXPECT_EQ(W(p, 0, 0), 0.0);  // the DC is never constrained
}

TEST(TargetShapes, CrossIsZeroOnTheHyperbolicCrossInsideItsRadius) {
  // kappa N = 64 at N = 1024: (|a|+1)(|b|+1) <= 64, and |nu| <= 0.9 sqrt(N) = 28.8.
  auto r = renderTarget(oneShape(R"({"type": "cross", "kappa": 0.0625, "rho": 0.9})"), kN, 40);
  const auto& p = r.projections[0];
  EXPECT_TRUE(symmetric(p));
  int zeros = 0;
  for (int b = -40; b <= 40; ++b)
    for (int a = -40; a <= 40; ++a) {
      if (a == 0 && b == 0) continue;
      const bool inside = (std::abs(a) + 1) * (std::abs(b) + 1) <= 64 && std::hypot(a, b) <= 28.8;
      zeros += inside;
      EXPECT_EQ(T(p, a, b), inside ? 0.0 : 1.0) << a << "," << b;
      EXPECT_EQ(W(p, a, b), inside ? 1.0 : 0.0) << a << "," << b;
    }
  EXPECT_EQ(T(p, 28, 0), 0.0);   // far along an axis: inside (29 x 1 <= 64, radius 28 <= 28.8)
  EXPECT_EQ(T(p, 29, 0), 1.0);   // beyond the radius
  EXPECT_EQ(T(p, 7, 7), 0.0);    // 8 x 8 = 64 is the edge: (7,7) in, (8,7) out
  EXPECT_EQ(T(p, 8, 7), 1.0);
  EXPECT_EQ(W(p, 0, 0), 0.0);
  EXPECT_GT(zeros, 0);
}

TEST(TargetShapes, BandFollowsItsDirectionAndWidth) {
  auto r = renderTarget(oneShape(R"({"type": "band", "angle": 90, "width": 0.125, "rho": 1})"), kN, 40);
  const auto& p = r.projections[0];
  EXPECT_TRUE(symmetric(p));
  // Along the second axis: |a| <= 0.125 * 32 + 0.5 = 4.5, |b| <= 32.
  EXPECT_EQ(T(p, 4, 30), 0.0);
  EXPECT_EQ(T(p, 5, 30), 1.0);
  EXPECT_EQ(T(p, 0, 33), 1.0);
  EXPECT_EQ(T(p, -3, -32), 0.0);
}

TEST(TargetShapes, WedgeCoversItsSlopesOnly) {
  auto r = renderTarget(oneShape(R"({"type": "wedge", "smin": 0.25, "smax": 1.0, "rho": 1, "width_freq": 0})", 4, "xu"), kN, 40);
  const auto& p = r.projections[0];
  EXPECT_TRUE(symmetric(p));
  EXPECT_EQ(T(p, 20, 10), 0.0);   // slope 0.5
  EXPECT_EQ(T(p, -20, -10), 0.0);  // the double wedge
  EXPECT_EQ(T(p, 20, 4), 1.0);    // slope 0.2 < smin
  EXPECT_EQ(T(p, 20, 21), 1.0);   // slope 1.05 > smax
  EXPECT_EQ(T(p, 20, -10), 1.0);  // negative slope
  EXPECT_EQ(T(p, 30, 25), 1.0);   // |nu| = 39 > rho sqrt(N)
}

// The sheared-planes rule by brute force: the slopes s allowed by each pair form an interval,
// so the intersection, if not empty, contains one of the interval ends; try them all.
bool onShearedPlanes(const int* nu, double smin, double smax, double width, double radius) {
  const double r = std::sqrt(double(nu[0]) * nu[0] + double(nu[1]) * nu[1] + double(nu[2]) * nu[2] + double(nu[3]) * nu[3]);
  if (r == 0 || r > radius) return false;
  std::vector<double> candidates = {smin, smax};
  for (int pair = 0; pair < 2; ++pair)
    if (nu[pair] != 0)
      for (double w : {-width, width}) candidates.push_back((nu[pair + 2] + w) / nu[pair]);
  for (double s : candidates) {
    if (s < smin - 1e-12 || s > smax + 1e-12) continue;
    if (std::abs(nu[2] - s * nu[0]) <= width + 1e-9 && std::abs(nu[3] - s * nu[1]) <= width + 1e-9) return true;
  }
  return false;
}

TEST(TargetShapes, ShearedPlanesHoldTheDefocusPlanesOnly) {
  // N = 4096: N^(1/4) = 8, rho 1 -> radius 8.
  auto r = renderTarget(fromJson(R"({"name": "t", "dims": 4, "projections": [{"axes": "xyuv",
      "shape": {"type": "sheared_planes", "smin": 0.25, "smax": 1.0, "rho": 1.0, "width_freq": 1}}]})"), 4096, 0);
  const auto& p = r.projections[0];
  ASSERT_EQ(p.axes(), 4);
  ASSERT_EQ(p.radius, 8);
  auto Tj = [&](int a, int b, int c, int e) {
    const int nu[4] = {a, b, c, e};
    std::size_t m = 0, stride = 1;
    for (int j = 0; j < 4; ++j, stride *= p.side()) m += std::size_t(nu[j] + p.radius) * stride;
    return p.power[m];
  };
  EXPECT_EQ(Tj(4, 2, 2, 1), 0.0);    // s = 0.5 in both pairs
  EXPECT_EQ(Tj(-4, -2, -2, -1), 0.0);  // the mirror
  EXPECT_EQ(Tj(4, 0, 4, 0), 0.0);    // s = 1, the XU line of the plane
  EXPECT_EQ(Tj(4, 4, 4, -4), 1.0);   // s = 1 in one pair, -1 in the other: no single depth
  EXPECT_EQ(Tj(4, 0, -3, 0), 1.0);   // negative slope
  EXPECT_EQ(Tj(6, 0, 0, 0), 1.0);    // s = 0 (in focus) is below smin, beyond the width
  EXPECT_EQ(Tj(6, 4, 6, 4), 1.0);    // |nu| = 10.2 > 8
  std::size_t inside = 0;
  int nu[4];
  for (std::size_t m = 0; m < p.power.size(); ++m) {
    gridFrequency(m, 4, p.radius, nu);
    const bool expected = onShearedPlanes(nu, 0.25, 1.0, 1.0, 8.0);
    ASSERT_EQ(p.power[m] == 0.0, expected) << "at (" << nu[0] << "," << nu[1] << "," << nu[2] << "," << nu[3] << ")";
    ASSERT_EQ(p.zone[m] == 0, expected);
    inside += expected;
  }
  EXPECT_GT(inside, 100u);
}

TEST(TargetShapes, JointBlueIsAZeroBallInKDimensions) {
  auto r = renderTarget(fromJson(R"({"name": "t", "dims": 3, "projections": [{"axes": "xyu",
      "shape": {"type": "blue", "rho": 0.5}}]})"), 1000, 0);  // N^(1/3) = 10: ball radius 5
  const auto& p = r.projections[0];
  ASSERT_EQ(p.radius, 5);
  int nu[3];
  for (std::size_t m = 0; m < p.power.size(); ++m) {
    const double r2 = gridFrequency(m, 3, p.radius, nu);
    const double expected = r2 > 0 && std::sqrt(r2) < 5.0 ? 0.0 : 1.0;
    ASSERT_EQ(p.power[m], expected) << "at |nu|^2 = " << r2;
  }
}

TEST(TargetShapes, JointGridRadiusIsCappedWhateverN) {
  // N = 1e9 in 3 axes: rho N^(1/3) = 500, far beyond a dense 3D grid's reach.
  const std::string base = R"({"name": "t", "dims": 3, "projections": [{"axes": "xyu", "shape": {"type": "blue", "rho": 0.5)";
  EXPECT_EQ(renderTarget(fromJson(base + "}}]}"), 1000000000, 0).projections[0].radius, kJointDefaultMaxRadius);
  EXPECT_EQ(renderTarget(fromJson(base + R"(, "radius_max": 5}}]})"), 1000000000, 0).projections[0].radius, 5);
  EXPECT_THROW(fromJson(base + R"(, "radius_max": 0}}]})"), InputError);
}

TEST(TargetShapes, WedgeFromDepthsEqualsWedgeFromSlopes) {
  // F = 2, depths 1.2 .. 1.6, aperture over pixel = 0.8: s = 0.8 (F/d - 1).
  const double s1 = slopeFromDepth(1.6, 2.0, 0.8), s2 = slopeFromDepth(1.2, 2.0, 0.8);
  EXPECT_NEAR(s1, 0.2, 1e-15);
  EXPECT_NEAR(s2, 0.8 * (2.0 / 1.2 - 1.0), 1e-15);
  auto depth = renderTarget(oneShape(R"({"type": "wedge", "dmin": 1.2, "dmax": 1.6, "focus": 2, "scale": 0.8})", 4, "xu"), kN, 40);
  std::ostringstream slopes;
  slopes.precision(17);
  slopes << R"({"type": "wedge", "smin": )" << s1 << R"(, "smax": )" << s2 << "}";
  auto slope = renderTarget(oneShape(slopes.str(), 4, "xu"), kN, 40);
  EXPECT_EQ(depth.projections[0].power, slope.projections[0].power);
}

TEST(TargetShapes, JitterAndHairlineBaselinesFollowTheirClosedForms) {
  auto j = renderTarget(oneShape(R"({"type": "jitter"})"), kN, 40).projections[0];
  auto sinc = [](double x) { return std::sin(M_PI * x) / (M_PI * x); };
  EXPECT_NEAR(T(j, 5, 7), 1 - std::pow(sinc(5 / 32.0) * sinc(7 / 32.0), 2), 1e-15);
  auto h = renderTarget(oneShape(R"({"type": "hairline"})"), kN, 40).projections[0];
  EXPECT_NEAR(T(h, 9, 0), 1 - std::pow(sinc(9 / 1024.0), 2), 1e-15);
  EXPECT_EQ(T(h, 9, 1), 1.0);
  EXPECT_TRUE(symmetric(j));
  EXPECT_TRUE(symmetric(h));
}

TEST(TargetShapes, CompositionUnionMinMaxSum) {
  const std::string a = R"({"type": "band", "angle": 0, "width": 0, "width_freq": 0.5, "rho": 1})";
  const std::string b = R"({"type": "band", "angle": 90, "width": 0, "width_freq": 0.5, "rho": 1})";
  auto u = renderTarget(oneShape(R"({"type": "union", "shapes": [)" + a + "," + b + "]}"), kN, 40).projections[0];
  auto mx = renderTarget(oneShape(R"({"type": "max", "shapes": [)" + a + "," + b + "]}"), kN, 40).projections[0];
  auto sum = renderTarget(oneShape(R"({"type": "sum", "weights": [1, 3], "shapes": [)" + a + "," + b + "]}"), kN, 40).projections[0];
  EXPECT_EQ(T(u, 10, 0), 0.0);
  EXPECT_EQ(T(u, 0, 10), 0.0);
  EXPECT_EQ(T(mx, 10, 0), 1.0);
  EXPECT_EQ(T(sum, 10, 0), 0.75);  // (1*0 + 3*1) / 4
  EXPECT_EQ(u.zones.size(), 2u);
}

TEST(TargetCommand, JointTermIsWrittenAsANumpyGridIndexedByFrequency) {
  const std::string dir = test::tempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("target dof-wedge -n 4096 -o " + dir, &out)) << out;
  const RenderedTarget r = renderTarget(loadTarget("dof-wedge"), 4096, 0);
  const RenderedProjection& joint = r.projections.back();
  ASSERT_EQ(joint.spec.label, "xyuv");
  std::ifstream f(dir + "/dof-wedge-xyuv-T.npy", std::ios::binary);
  ASSERT_TRUE(f) << "no dof-wedge-xyuv-T.npy";
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t side = joint.side(), count = side * side * side * side;
  ASSERT_GT(bytes.size(), count * 8);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const std::string shape = "(" + std::to_string(side) + ", " + std::to_string(side) + ", " + std::to_string(side) + ", " +
                            std::to_string(side) + ")";
  EXPECT_NE(bytes.find(shape), std::string::npos) << "header lacks the shape " << shape;
  std::vector<double> data(count);
  std::memcpy(data.data(), bytes.data() + bytes.size() - count * 8, count * 8);
  // numpy C order with axis 0 first: A[nu_x + R][nu_y + R][nu_u + R][nu_v + R].
  const int R = joint.radius;
  std::size_t zeros = 0;
  int nu[4];
  for (std::size_t m = 0; m < joint.power.size(); ++m) {
    gridFrequency(m, 4, R, nu);
    const std::size_t c = ((std::size_t(nu[0] + R) * side + std::size_t(nu[1] + R)) * side + std::size_t(nu[2] + R)) * side +
                          std::size_t(nu[3] + R);
    ASSERT_EQ(data[c], joint.power[m]) << "at (" << nu[0] << "," << nu[1] << "," << nu[2] << "," << nu[3] << ")";
    zeros += joint.power[m] == 0.0;
  }
  EXPECT_GT(zeros, 100u);
}

// A joint term's slice through the origin holds exactly the grid's values with the other
// frequencies 0 (brute force over the grid by gridFrequency), on every axis pair.
TEST(TargetFiles, JointGridSliceHoldsTheGridWithTheOtherFrequenciesZero) {
  const RenderedTarget r = renderTarget(loadTarget("dof-wedge-joint"), 4096, 0);
  const RenderedProjection& joint = r.projections.back();
  ASSERT_EQ(joint.axes(), 4);
  const int R = joint.radius, side = joint.side();
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const std::vector<double> slice = jointGridSlice(joint.power, 4, R, a, b);
      ASSERT_EQ(slice.size(), std::size_t(side) * side);
      int nu[4];
      std::size_t seen = 0;
      for (std::size_t m = 0; m < joint.power.size(); ++m) {
        gridFrequency(m, 4, R, nu);
        bool onSlice = true;
        for (int j = 0; j < 4; ++j) onSlice = onSlice && (j == a || j == b || nu[j] == 0);
        if (!onSlice) continue;
        ++seen;
        ASSERT_EQ(slice[std::size_t(nu[b] + R) * side + std::size_t(nu[a] + R)], joint.power[m])
            << "pair " << a << "," << b << " at (" << nu[a] << "," << nu[b] << ")";
      }
      EXPECT_EQ(seen, slice.size());
    }
}

// `target` draws a joint term's slices that hold a constraint off DC, and only those; each is a
// figure (>= 768 wide). For dof-wedge-joint the sheared planes nu_u = s nu_x, nu_v = s nu_y
// (one frequency thick) cut the XU and YV slices along the double wedge, out to the grid's
// edge, and every other slice only near DC (where s nu rounds to 0 or 1).
TEST(TargetCommand, JointTermSlicesAreDrawnWhereTheyHoldAConstraint) {
  const std::string dir = test::tempDir();
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("target dof-wedge-joint -n 4096 -o " + dir, &out)) << out;
  const RenderedTarget r = renderTarget(loadTarget("dof-wedge-joint"), 4096, 0);
  const RenderedProjection& joint = r.projections.back();
  const char* letters = "xyuv";
  int drawn = 0;
  double reach[4][4] = {};  // the farthest constrained frequency of each slice
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const std::vector<double> w = jointGridSlice(joint.weight, 4, joint.radius, a, b);
      bool constrained = false;
      const int side = joint.side(), R = joint.radius;
      for (std::size_t i = 0; i < w.size(); ++i)
        if (i != w.size() / 2 && w[i] > 0) {
          constrained = true;
          reach[a][b] = std::max(reach[a][b], std::hypot(double(int(i) % side - R), double(int(i) / side - R)));
        }
      const std::string stem = dir + "/dof-wedge-joint-xyuv-slice-" + letters[a] + letters[b];
      EXPECT_EQ(constrained, test::fileExists(stem + "-T.png")) << stem;
      EXPECT_EQ(constrained, test::fileExists(stem + "-W.png")) << stem;
      if (constrained) {
        ++drawn;
        EXPECT_GE(test::pngSize(stem + "-T.png").first, 768) << stem;
      }
    }
  EXPECT_TRUE(test::fileExists(dir + "/dof-wedge-joint-xyuv-slice-xu-T.png")) << "the XU slice holds the planes";
  EXPECT_TRUE(test::fileExists(dir + "/dof-wedge-joint-xyuv-slice-yv-T.png"));
  EXPECT_GE(drawn, 2);
  // x, y, u, v = 0, 1, 2, 3: the wedge reaches farther in XU and YV than anything in XY or UV.
  EXPECT_GT(reach[0][2], 1.5 * reach[0][1]) << "XU " << reach[0][2] << " against XY " << reach[0][1];
  EXPECT_GT(reach[1][3], 1.5 * reach[2][3]) << "YV " << reach[1][3] << " against UV " << reach[2][3];
  EXPECT_NE(out.find("slices"), std::string::npos) << out;
}

TEST(TargetShapes, ImageShapeReadsBackWhatTargetWrote) {
  const std::string dir = test::tempDir();
  ASSERT_EQ(0, test::runAnisamp("target wide-cross -n 1024 -o " + dir));
  const std::string json = "{\"name\": \"img\", \"dims\": 2, \"projections\": [{\"axes\": \"xy\", \"shape\": "
                           "{\"type\": \"image\", \"power\": \"wide-cross-xy-T.exr\", \"weight\": \"wide-cross-xy-W.exr\"}}]}";
  test::writeRaw(dir + "/img.json", json);
  auto fromImage = renderTarget(loadTarget(dir + "/img.json"), kN, 0).projections[0];
  auto original = renderTarget(loadTarget("wide-cross"), kN, 0).projections[0];
  ASSERT_EQ(fromImage.radius, original.radius);
  for (std::size_t m = 0; m < original.power.size(); ++m) {
    EXPECT_FLOAT_EQ(float(fromImage.power[m]), float(original.power[m]));
    if (m != original.power.size() / 2) {
      EXPECT_FLOAT_EQ(float(fromImage.weight[m]), float(original.weight[m]));
    }
  }
}

TEST(TargetFiles, LowFrequencyBoostScalesTheWeightsByItsClosedForm) {
  const std::string shape = R"({"type": "blue", "rho": 0.5, "outside": 0.25})";
  auto plain = renderTarget(oneShape(shape), kN, 40);
  auto boosted = renderTarget(
      fromJson(R"({"name": "t", "dims": 2, "projections": [{"axes": "xy", "shape": )" + shape +
               R"(, "low_frequency_boost": {"radius": 6, "power": 3}}]})"),
      kN, 40);
  const auto &p = plain.projections[0], &b = boosted.projections[0];
  EXPECT_TRUE(symmetric(b));
  constexpr double kRelTol = 1e-12;  // the factor is computed once per frequency, no sums
  for (auto [x, y] : {std::pair{1, 0}, {1, 1}, {3, -4}, {6, 0}, {20, 15}, {-40, 2}}) {
    const double expected = W(p, x, y) * (1.0 + std::pow(6.0 / std::hypot(x, y), 3.0));
    EXPECT_NEAR(W(b, x, y), expected, kRelTol * expected) << "at (" << x << "," << y << ")";
    EXPECT_EQ(T(b, x, y), T(p, x, y)) << "the boost must leave T alone";
  }
  EXPECT_EQ(W(b, 0, 0), 0.0);  // DC stays unweighted
}

TEST(TargetFiles, DefocusTargetMovesTheWedgesAndKeepsTheDesign) {
  const Target preset = loadTarget("dof-wedge");
  const Target moved = parseTarget(defocusTargetJson(-0.5, 1.5, "scene-x", "moved"), "scene-x.json", ".");
  EXPECT_EQ(moved.name, "scene-x");
  ASSERT_EQ(moved.projections.size(), preset.projections.size());
  const RenderedTarget rp = renderTarget(preset, kN, 0), rm = renderTarget(moved, kN, 0);
  for (std::size_t i = 0; i < rp.projections.size(); ++i) {
    const auto &a = rp.projections[i], &b = rm.projections[i];
    EXPECT_EQ(a.spec.label, b.spec.label);
    EXPECT_EQ(a.spec.boost.radius, b.spec.boost.radius) << a.spec.label;
    ASSERT_EQ(a.zones.size(), b.zones.size()) << a.spec.label;
    for (std::size_t z = 0; z < a.zones.size(); ++z) {
      EXPECT_EQ(a.zones[z].wedge, b.zones[z].wedge);
      if (b.zones[z].wedge) {
        EXPECT_EQ(b.zones[z].slopeMin, -0.5) << b.spec.label;
        EXPECT_EQ(b.zones[z].slopeMax, 1.5) << b.spec.label;
      }
    }
  }
  // Slope -0.45 at |nu| ~ 0.7 sqrt(N): outside the preset's wedge and its low disk, inside the moved one.
  const int a = 20, b = -9;
  EXPECT_EQ(T(rp.projections[0], a, b), 1.0);
  EXPECT_EQ(T(rm.projections[0], a, b), 0.0);
}

TEST(TargetRealizability, WarnsWhenZerosNearTheDegreesOfFreedomAndWhenTDoesNotTendToOne) {
  Target big = oneShape(R"({"type": "blue", "rho": 1.2})");  // pi 1.44 N / 2 pairs vs 2N: chi 1.13
  auto w = realizabilityWarnings(big, renderTarget(big, kN, 0), kN);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("degrees of freedom"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("ratio"), std::string::npos);
  Target ok = loadTarget("blue");
  EXPECT_TRUE(realizabilityWarnings(ok, renderTarget(ok, kN, 0), kN).empty());
  Target low = oneShape(R"({"type": "sum", "shapes": [{"type": "blue", "rho": 0.3}, {"type": "band", "width": 10, "rho": 10, "outside": 1}]})");
  auto w2 = realizabilityWarnings(low, renderTarget(low, kN, 40), kN);
  bool found = false;
  for (const auto& s : w2) found |= s.find("does not tend to 1") != std::string::npos;
  EXPECT_TRUE(found);
  for (const auto& name : presetNames()) {
    Target t = loadTarget(name);
    EXPECT_TRUE(realizabilityWarnings(t, renderTarget(t, 4096, 0), 4096).empty()) << name;
  }
}

// sheared_planes' radius_exponent: dof-wedge-joint's XYUV radius is 0.7 N^(1/3) (the closed form
// at each N), where dof-wedge's is 0.6 N^(1/4); everything else is dof-wedge's.
TEST(TargetPresets, JointPresetGrowsItsPlaneRadiusLikeTheCubeRootOfN) {
  const Target joint = loadTarget("dof-wedge-joint"), base = loadTarget("dof-wedge");
  for (std::size_t n : {1024u, 4096u, 16384u, 65536u}) {
    const RenderedTarget a = renderTarget(joint, n, 0), b = renderTarget(base, n, 0);
    ASSERT_EQ(a.projections.size(), b.projections.size());
    for (std::size_t p = 0; p < a.projections.size(); ++p) {
      if (a.projections[p].axes() == 4) {
        EXPECT_EQ(a.projections[p].radius, int(std::ceil(0.7 * std::cbrt(double(n))))) << "N = " << n;
        EXPECT_EQ(b.projections[p].radius, int(std::ceil(0.6 * std::pow(double(n), 0.25)))) << "N = " << n;
      } else {
        EXPECT_EQ(a.projections[p].power, b.projections[p].power) << a.projections[p].spec.label << ", N = " << n;
        EXPECT_EQ(a.projections[p].weight, b.projections[p].weight) << a.projections[p].spec.label << ", N = " << n;
      }
    }
  }
}

TEST(TargetFiles, BadFilesNameTheFileAndTheKey) {
  auto expectError = [](const std::string& json, const std::string& fragment) {
    try {
      parseTarget(json, "bad.json", ".");
      ADD_FAILURE() << json << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expectError("{\"dims\": 2, \"projections\": [", "invalid JSON");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "spiral"}}]})", "unknown shape 'spiral'");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "blue", "rho": -1}}]})", "projections[0].shape.\"rho\"");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "blue", "radius": 1}}]})", "unknown key \"radius\"");
  expectError(R"({"dims": 2, "projections": [{"axes": "xu", "shape": {"type": "blue"}}]})", "projections[0].\"axes\"");
  expectError(R"({"dims": 4, "projections": [{"axes": "xu", "shape": {"type": "wedge", "smin": 1, "smax": 0.5}}]})", "\"smax\"");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "union", "shapes": []}}]})", "\"shapes\"");
  expectError(R"({"dims": 2, "colour": 1, "projections": []})", "unknown key \"colour\"");
  expectError(R"({"dims": 4, "projections": [{"axes": "xyuv", "shape": {"type": "wedge", "smin": 0}}]})",
              "unknown shape 'wedge' for 4 axes");
  expectError(R"({"dims": 4, "projections": [{"axes": "xu", "shape": {"type": "sheared_planes", "smin": 0}}]})",
              "unknown shape 'sheared_planes'");
  expectError(R"({"dims": 4, "projections": [{"axes": "xyu", "shape": {"type": "sheared_planes", "smin": 0}}]})",
              "needs four axes");
  expectError(R"({"dims": 4, "projections": [{"axes": "xyuv", "shape": {"type": "sheared_planes", "smax": 1}, "lambda": -1}]})",
              "projections[0].\"lambda\"");
  expectError(R"({"dims": 5, "projections": [{"axes": "xyuvt", "shape": {"type": "blue"}}]})", "three or four");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "blue"}, "low_frequency_boost": {"radius": -1}}]})",
              "projections[0].low_frequency_boost.\"radius\"");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "blue"}, "low_frequency_boost": {"r": 4}}]})",
              "low_frequency_boost: unknown key \"r\"");
  expectError(R"({"dims": 2, "projections": [{"axes": "xy", "shape": {"type": "blue"}, "low_frequency_boost": {"power": 0}}]})",
              "low_frequency_boost.\"power\"");
  EXPECT_THROW(loadTarget("no-such-preset"), InputError);
}

TEST(CheckCommand, PassesWhatMatchesAndFailsWhiteNoiseWithTheExpectedMessage) {
  const std::string dir = test::tempDir();
  std::string lattice;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) lattice += std::to_string(i / 32.0) + " " + std::to_string(j / 32.0) + "\n";
  test::writeRaw(dir + "/lattice.txt", lattice);
  std::string out;
  EXPECT_EQ(0, test::runAnisamp("check " + dir + "/lattice.txt --target blue", &out)) << out;
  ASSERT_EQ(0, test::runAnisamp("sample random -n 1024 -m 4 -o " + dir + "/white.npy"));
  EXPECT_EQ(1, test::runAnisamp("check " + dir + "/white.npy --target blue", &out));
  EXPECT_NE(out.find("FAIL blue projection xy: zero_mean"), std::string::npos) << out;
  EXPECT_NE(out.find("exceeds 0.1 by"), std::string::npos) << out;
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/white.npy --target blue.json", &out));
  EXPECT_EQ(2, test::runAnisamp("check " + dir + "/white.npy --target dof-wedge", &out));  // 2D set, 4D target
  EXPECT_NE(out.find("4D"), std::string::npos) << out;
}

// A spectrum image (`anisamp spectrum -o X.exr`) still serves as a one-projection golden.
TEST(CheckCommand, SpectrumImageServesAsAGolden) {
  const std::string dir = test::tempDir();
  ASSERT_EQ(0, test::runAnisamp("spectrum --sampler nrooks -n 256 -m 64 -s 1 --res 24 -o " + dir + "/golden.exr -q"));
  ASSERT_EQ(0, test::runAnisamp("sample nrooks -n 256 -m 64 -s 2 -o " + dir + "/other.npy"));
  ASSERT_EQ(0, test::runAnisamp("sample jitter -n 256 -m 64 -s 2 -o " + dir + "/jitter.npy"));
  std::string out;
  EXPECT_EQ(0, test::runAnisamp("check " + dir + "/other.npy --golden " + dir + "/golden.exr", &out)) << out;
  EXPECT_EQ(1, test::runAnisamp("check " + dir + "/jitter.npy --golden " + dir + "/golden.exr", &out)) << out;
  EXPECT_NE(out.find("FAIL golden"), std::string::npos) << out;
  EXPECT_EQ(sizeof(float), 4u);
  GrayImage g = readExr(dir + "/golden.exr");
  EXPECT_EQ(g.sets, 64);
}

TEST(EvaluateCommand, WritesTheReportWithMetricsAndBaselines) {
  const std::string dir = test::tempDir();
  ASSERT_EQ(0, test::runAnisamp("sample xuyv --xu mj --yv mj -n 256 -m 4 -o " + dir + "/x.npy"));
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/x.npy --target dof-wedge --trials 100 --baseline-sets 4 -q -o " + dir + "/ev", &out)) << out;
  std::ifstream in(dir + "/ev/report.md");
  std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("## Target dof-wedge"), std::string::npos);
  EXPECT_NE(md.find("padded (mj pairs)"), std::string::npos);
  EXPECT_NE(md.find("spectrum-xu.png"), std::string::npos);
  EXPECT_NE(md.find("radial-xu.png"), std::string::npos) << "no radial power / anisotropy figure";
  EXPECT_TRUE(test::fileExists(dir + "/ev/radial-xu.png"));
  EXPECT_TRUE(test::fileExists(dir + "/ev/spectrum-yv.exr"));
  EXPECT_TRUE(test::fileExists(dir + "/ev/report.json"));
}

TEST(EvaluateCommand, StatesAVerdictPerIntegrandAgainstTheBestBaseline) {
  // White noise against baselines that include Owen-scrambled Sobol': on the in-wedge lightfield
  // (about 10x lower for Sobol' at N = 256) random must lose, and every integrand has a verdict
  // and N x Var.
  const std::string dir = test::tempDir();
  ASSERT_EQ(0, test::runAnisamp("sample random -n 256 -d 4 -m 4 -o " + dir + "/r.npy"));
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("evaluate " + dir + "/r.npy --target dof-wedge --trials 200 --baseline-sets 4 -q -o " + dir +
                                "/ev", &out)) << out;
  std::ifstream in(dir + "/ev/report.json");
  const auto report = nlohmann::json::parse(in);
  ASSERT_TRUE(report.contains("verdicts"));
  ASSERT_GE(report["verdicts"].size(), 3u);
  bool sawInWedge = false;
  for (const auto& v : report["verdicts"]) {
    const std::string integrand = v["integrand"], verdict = v["verdict"];
    EXPECT_TRUE(verdict == "win" || verdict == "tie" || verdict == "loss") << verdict;
    if (integrand.find("lightfield") != std::string::npos && integrand.find("s=0.625") != std::string::npos) {
      sawInWedge = true;
      EXPECT_EQ(verdict, "loss") << integrand << " against " << v["best_baseline"];
      // The target's wedge (0.25..1) holds the middle slope, and the ratio's interval lies above 1.
      EXPECT_EQ(v["slopes"], "inside the wedge (its middle slope)");
      EXPECT_GT(v["ratio_ci95"][0].get<double>(), 1.0) << v.dump();
    }
  }
  EXPECT_TRUE(sawInWedge) << report["verdicts"].dump();
  for (const auto& row : report["variance"])
    EXPECT_NEAR(row["n_times_empirical"].get<double>(), 256 * row["empirical"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace anisamp
