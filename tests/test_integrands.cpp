// Integrands: closed forms against independent references (row-exact quadrature), against the
// numeric-coefficient path (whose accuracy is stated here), Parseval, symmetry, and the
// near-singular points of the closed forms.
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "integrands/analytic.h"
#include "integrands/numeric_coefficients.h"
#include "test_util.h"

namespace anisamp {
double besselJ1Ratio(double z);
namespace {

using boost::math::quadrature::gauss_kronrod;

// int_a^b exp(-2 pi i k x) dx
Complex segment(double a, double b, double k) {
  if (b <= a) return 0.0;
  if (k == 0) return b - a;
  return (std::exp(Complex(0, -2 * M_PI * k * a)) - std::exp(Complex(0, -2 * M_PI * k * b))) /
         Complex(0, 2 * M_PI * k);
}

// Reference for indicators whose rows are one x-interval [lo(y), hi(y)]: exact in x, adaptive
// Gauss-Kronrod in y.
template <typename Row>
Complex rowReference(int nu0, int nu1, double y0, double y1, Row row) {
  auto part = [&](bool imag) {
    return gauss_kronrod<double, 61>::integrate(
        [&](double y) {
          auto [lo, hi] = row(y);
          Complex v = segment(lo, hi, nu0) * std::exp(Complex(0, -2 * M_PI * nu1 * y));
          return imag ? v.imag() : v.real();
        },
        y0, y1, 12, 1e-12);
  };
  return Complex(part(false), part(true));
}

// Tolerance of the closed forms against the row-exact quadrature.
constexpr double kClosedFormTolerance = 1e-9;

TEST(IntegrandClosedForms, DiskMatchesRowExactQuadrature) {
  auto f = makeIntegrand("disk:cx=0.5,cy=0.45,r=0.3");
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {3, 4}, {-7, 2}, {20, -13}}) {
    int nu[2] = {a, b};
    Complex ref = rowReference(a, b, 0.15, 0.75, [](double y) {
      const double w = std::sqrt(std::max(0.0, 0.09 - (y - 0.45) * (y - 0.45)));
      return std::pair<double, double>{0.5 - w, 0.5 + w};
    });
    EXPECT_LT(std::abs(f->coefficient(nu) - ref), kClosedFormTolerance) << a << "," << b;
  }
}

TEST(IntegrandClosedForms, RotatedStepMatchesRowExactQuadrature) {
  auto f = makeIntegrand("step:theta=30,c=0.6");
  const double ct = std::cos(M_PI / 6), st = std::sin(M_PI / 6);
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {0, 1}, {5, -3}, {-11, 17}}) {
    int nu[2] = {a, b};
    Complex ref = rowReference(a, b, 0.0, 1.0, [&](double y) {
      return std::pair<double, double>{0.0, std::clamp((0.6 - y * st) / ct, 0.0, 1.0)};
    });
    EXPECT_LT(std::abs(f->coefficient(nu) - ref), kClosedFormTolerance) << a << "," << b;
  }
}

TEST(IntegrandClosedForms, RotatedBoxMatchesRowExactQuadrature) {
  // A 45-degree square: rows are intervals.
  auto f = makeIntegrand("box:cx=0.5,cy=0.5,w=0.2,h=0.2,angle=45");
  const double half = 0.2 * std::sqrt(2.0);
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 0}, {2, 1}, {-6, 9}}) {
    int nu[2] = {a, b};
    Complex ref = rowReference(a, b, 0.5 - half, 0.5 + half, [&](double y) {
      const double w = half - std::abs(y - 0.5);
      return std::pair<double, double>{0.5 - w, 0.5 + w};
    });
    EXPECT_LT(std::abs(f->coefficient(nu) - ref), kClosedFormTolerance) << a << "," << b;
  }
}

// Stated accuracy of the numeric path (numeric_coefficients.h) at its defaults G = 1024, S = 4,
// for |nu_j| <= 32: absolute error below 1/(G S) for unit jumps (an edge parallel to the grid is
// misplaced by up to half a sub-cell in every row, coherently: 1.2e-4 measured), 1e-7 for smooth
// integrands (midpoint rule within cells).
constexpr double kNumericDiscontinuousTolerance = 1.0 / (1024 * 4);
constexpr double kNumericSmoothTolerance = 1e-7;

TEST(NumericCoefficients, AgreeWithEveryClosedFormWithinTheStatedAccuracy) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"step:theta=0,c=0.37", kNumericDiscontinuousTolerance},
      {"step:theta=30,c=0.6", kNumericDiscontinuousTolerance},
      {"box:cx=0.4,cy=0.55,w=0.2,h=0.1,angle=20", kNumericDiscontinuousTolerance},
      {"disk:r=0.3", kNumericDiscontinuousTolerance},
      {"disk:cx=0.9,cy=0.1,r=0.2", kNumericDiscontinuousTolerance},
      {"gauss:sx=0.08,sy=0.05,angle=30", kNumericSmoothTolerance},
      {"lightfield:tex=step,tex.c=0.3,s=0.7", kNumericDiscontinuousTolerance},
      {"lightfield:tex=gauss,tex.sigma=0.1,s=-1.3", kNumericDiscontinuousTolerance},
  };
  for (const auto& [spec, tol] : cases) {
    auto f = makeIntegrand(spec);
    NumericCoefficients table(*f, {});
    double worst = 0;
    for (int a = -32; a <= 32; ++a)
      for (int b = -32; b <= 32; ++b) {
        int nu[2] = {a, b};
        worst = std::max(worst, std::abs(table.at(nu) - f->coefficient(nu)));
      }
    EXPECT_LT(worst, tol) << spec;
  }
}

TEST(IntegrandClosedForms, DcIsTheIntegralAndCoefficientsAreHermitian) {
  for (const char* spec : {"step:theta=10,c=0.5", "box", "disk:r=0.25", "gauss:sigma=0.07",
                           "lightfield:tex=box,s=0.3", "lightfield:d=4,tex=disk,s=0.6,t=-0.2",
                           "cosine:k=2;-3,a=0.5,c=1"}) {
    auto f = makeIntegrand(spec);
    std::vector<int> zero(f->dims(), 0);
    EXPECT_NEAR(f->coefficient(zero.data()).real(), f->integral(), 1e-14) << spec;
    Rng rng(3);
    for (int i = 0; i < 20; ++i) {
      std::vector<int> nu(f->dims()), neg(f->dims());
      for (int j = 0; j < f->dims(); ++j) {
        nu[j] = int(rng.below(41)) - 20;
        neg[j] = -nu[j];
      }
      EXPECT_LT(std::abs(f->coefficient(neg.data()) - std::conj(f->coefficient(nu.data()))), 1e-14)
          << spec;
    }
  }
}

TEST(IntegrandClosedForms, ParsevalSumsApproachTheIntegralOfTheSquare) {
  auto g = makeIntegrand("gauss:sigma=0.05");
  double sum = 0;
  for (int a = -80; a <= 80; ++a)
    for (int b = -80; b <= 80; ++b) {
      int nu[2] = {a, b};
      sum += std::norm(g->coefficient(nu));
    }
  EXPECT_NEAR(sum, g->integralOfSquare(), 1e-13);
  // And the Gaussian's point values are its Fourier series (inversion) at random points.
  Rng rng(9);
  for (int i = 0; i < 5; ++i) {
    double x[2] = {rng.uniform(), rng.uniform()};
    Complex s = 0;
    for (int a = -60; a <= 60; ++a)
      for (int b = -60; b <= 60; ++b) {
        int nu[2] = {a, b};
        s += g->coefficient(nu) * std::exp(Complex(0, 2 * M_PI * (a * x[0] + b * x[1])));
      }
    EXPECT_NEAR(s.real(), g->eval(x), 1e-12);
  }
  // A discontinuous integrand: partial sums stay below int f^2 and close in on it.
  auto d = makeIntegrand("disk:r=0.3");
  double partial = 0, previous = 0;
  for (int r = 0; r <= 64; ++r) {
    for (int a = -r; a <= r; ++a)
      for (int b = -r; b <= r; ++b)
        if (std::max(std::abs(a), std::abs(b)) == r) {
          int nu[2] = {a, b};
          partial += std::norm(d->coefficient(nu));
        }
    EXPECT_GE(partial, previous);
    previous = partial;
  }
  EXPECT_LT(partial, d->integralOfSquare());
  EXPECT_GT(partial, 0.995 * d->integralOfSquare());
}

TEST(IntegrandHardCases, UnitIntervalTransformIsSmoothThroughZeroAndExactAtIntegers) {
  for (double w : {1e-300, 1e-16, 1e-12, 1e-8}) {
    EXPECT_NEAR(std::abs(unitIntervalTransform(w)), 1.0, 1e-15) << w;
  }
  // Across the switch from series to sin(pi w)/(pi w) at 1e-4.
  const double below = 1e-4 * (1 - 1e-12), above = 1e-4 * (1 + 1e-12);
  EXPECT_LT(std::abs(unitIntervalTransform(below) - unitIntervalTransform(above)), 1e-15);
  EXPECT_EQ(unitIntervalTransform(3.0), Complex(0.0));
  EXPECT_EQ(unitIntervalTransform(-1e6), Complex(0.0));
}

TEST(IntegrandHardCases, DiskRadialFactorAtZeroAndTinySupport) {
  EXPECT_DOUBLE_EQ(besselJ1Ratio(0.0), 1.0);
  EXPECT_LT(std::abs(besselJ1Ratio(1e-3 * (1 - 1e-12)) - besselJ1Ratio(1e-3 * (1 + 1e-12))), 1e-15);
  auto tiny = makeIntegrand("disk:r=0.001");
  int one[2] = {1, 0}, far[2] = {30, 40};
  const double area = M_PI * 1e-6;
  EXPECT_NEAR(tiny->integral(), area, 1e-20);
  EXPECT_NEAR(std::abs(tiny->coefficient(one)), area, area * 1e-4);  // 2 pi r |nu| = 6e-3
  // At |nu| = 50 the closed form matches the row-exact quadrature.
  Complex ref = rowReference(30, 40, 0.499, 0.501, [](double y) {
    const double w = std::sqrt(std::max(0.0, 1e-6 - (y - 0.5) * (y - 0.5)));
    return std::pair<double, double>{0.5 - w, 0.5 + w};
  });
  EXPECT_LT(std::abs(tiny->coefficient(far) - ref), 1e-15);
}

TEST(IntegrandHardCases, LightfieldInFocusAndAtSteepSlopes) {
  auto focus = makeIntegrand("lightfield:tex=step,tex.c=0.3,s=0");
  auto tex = makeIntegrand("step:d=1,c=0.3");
  for (int a = -10; a <= 10; ++a) {
    int nu[2] = {a, 0}, off[2] = {a, 3}, t[1] = {a};
    EXPECT_LT(std::abs(focus->coefficient(nu) - tex->coefficient(t)), 1e-15);
    EXPECT_EQ(focus->coefficient(off), Complex(0.0));  // in focus: nothing off the x axis
  }
  // |s| >= 50: the energy of column nu_x sits around nu_u = s nu_x, and sums to |g^(nu_x)|^2.
  for (double s : {50.3, -73.9}) {
    auto steep = makeIntegrand("lightfield:tex=step,tex.c=0.3,s=" + std::to_string(s));
    const int nx = 7;
    int t[1] = {nx};
    const double col = std::norm(tex->coefficient(t));
    double sum = 0;
    const int centre = int(std::lround(s * nx));
    for (int u = centre - 20000; u <= centre + 20000; ++u) {
      int nu[2] = {nx, u};
      Complex c = steep->coefficient(nu);
      ASSERT_TRUE(std::isfinite(c.real()) && std::isfinite(c.imag()));
      sum += std::norm(c);
    }
    EXPECT_NEAR(sum / col, 1.0, 2e-5) << "s=" << s;
  }
}

TEST(IntegrandOccluder, IntegralsMatchBruteForceQuadrature) {
  auto f = makeIntegrand("occluder:mask=box,mask.a=0.3,mask.b=0.6,front=0.25,s1=0.9,s2=0.1,bg=step,bg.c=0.45,grid=256,super=2");
  const int G = 2048;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j) {
      double x[2] = {(i + 0.5) / G, (j + 0.5) / G};
      const double v = f->eval(x);
      sum += v;
      sum2 += v * v;
    }
  EXPECT_NEAR(f->integral(), sum / (double(G) * G), 2e-4);
  EXPECT_NEAR(f->integralOfSquare(), sum2 / (double(G) * G), 2e-4);
  int zero[2] = {0, 0};
  EXPECT_NEAR(f->coefficient(zero).real(), f->integral(), 1e-3);
  EXPECT_FALSE(f->closedForm());
}

TEST(IntegrandSpecs, BadSpecsNameTheProblem) {
  auto expectError = [](const std::string& spec, const std::string& fragment) {
    try {
      makeIntegrand(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectError("disc:r=0.3", "unknown integrand 'disc'");
  expectError("disk:radius=0.3", "'radius'");
  expectError("disk:r=0.7", "key 'r'");
  expectError("step:theta=abc", "key 'theta'");
  expectError("lightfield:tex=gauss,tex.sigma=2", "key 'sigma'");
  expectError("occluder:bg=gauss", "indicator");
  const std::string dir = test::tempDir();
  test::writeRaw(dir + "/good.json", "{\"integrand\": \"disk\", \"r\": 0.2, \"cx\": 0.3}");
  auto f = makeIntegrand(dir + "/good.json");
  EXPECT_NEAR(f->integral(), M_PI * 0.04, 1e-15);
  test::writeRaw(dir + "/bad.json", "{\"integrand\": \"disk\", \"rr\": 0.2}");
  expectError(dir + "/bad.json", "'rr'");
  test::writeRaw(dir + "/broken.json", "{\"integrand\": ");
  expectError(dir + "/broken.json", "invalid JSON");
}

}  // namespace
}  // namespace anisamp
