#include "variance/variance.h"

#include <omp.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "integrands/numeric_coefficients.h"
#include "samplers/randomization.h"

namespace anisamp {

std::string toString(VarianceRandomization r) {
  switch (r) {
    case VarianceRandomization::CranleyPatterson: return "cp";
    case VarianceRandomization::BaseCranleyPatterson: return "base-cp";
    case VarianceRandomization::None: return "none";
  }
  return "cp";
}

VarianceRandomization parseVarianceRandomization(const std::string& s) {
  if (s == "cp") return VarianceRandomization::CranleyPatterson;
  if (s == "base-cp") return VarianceRandomization::BaseCranleyPatterson;
  if (s == "none") return VarianceRandomization::None;
  throw InputError("--randomize: '" + s + "' is not one of cp, base-cp, none");
}

double compensatedSum(const std::vector<double>& v) {
  double sum = 0, c = 0;
  for (double x : v) {
    const double t = sum + x;
    c += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  return sum + c;
}

int chooseVarianceRadius(std::size_t n, int d, const SpectralVarianceOptions& o) {
  if (o.radius > 0) return o.radius;
  const int cap = d <= 2 ? o.maxRadius2D : o.maxRadius4D;
  const int k = int(std::ceil(8.0 * std::pow(double(n), 1.0 / d)));
  return std::min(cap, std::max(d <= 2 ? 32 : 8, k));
}

namespace {

// Visits the K-grid: m (first axis fastest), nu, |nu|.
template <typename F>
void forEachGridFrequency(int d, int radius, F&& f) {
  const int side = 2 * radius + 1;
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= std::size_t(side);
#pragma omp parallel for schedule(static)
  for (std::size_t m = 0; m < total; ++m) {
    int nu[8];
    const double r2 = gridFrequency(m, d, radius, nu);
    f(m, nu, std::sqrt(r2));
  }
}

}  // namespace

std::vector<SpectralInputs> prepareSpectralInputs(const PointSet& sets,
                                                  const std::vector<const Integrand*>& integrands,
                                                  int radius, const SpectrumOptions& spectrum) {
  const int d = int(sets.dims());
  const int side = 2 * radius + 1;
  std::size_t total = 1;
  for (int j = 0; j < d; ++j) total *= std::size_t(side);
  std::vector<SpectralInputs> all(integrands.size());
  for (std::size_t i = 0; i < integrands.size(); ++i) {
    const Integrand& f = *integrands[i];
    if (f.dims() != d)
      throw InputError("variance: the points are " + std::to_string(d) + "D but the integrand " +
                       f.describe() + " is " + std::to_string(f.dims()) + "D");
    SpectralInputs& in = all[i];
    in.dims = d;
    in.radius = radius;
    in.points = sets.points();
    in.sets = sets.sets();
    in.integrandPower.assign(total, 0.0);
    forEachGridFrequency(d, radius, [&](std::size_t m, const int* nu, double r) {
      if (r > 0) in.integrandPower[m] = std::norm(f.coefficient(nu));
    });
    in.sigma2 = f.spectralEnergy();
    in.tail = std::max(0.0, in.sigma2 - compensatedSum(in.integrandPower));
    in.samplingPower.assign(total, 0.0);
  }
  const std::size_t n = sets.points();
  SpectrumMethod method = spectrum.method;
  if (method == SpectrumMethod::Auto) method = chooseMethod(n, d, total, spectrum.nufft.eps);
  std::unique_ptr<NufftPlan> plan;
  if (method == SpectrumMethod::Nufft)
    plan = std::make_unique<NufftPlan>(d, std::vector<int>(d, side), spectrum.nufft);
  std::vector<Complex> sums(total);
  std::vector<double> power(total), term(total);
  for (std::size_t s = 0; s < sets.sets(); ++s) {
    if (plan) {
      plan->setPoints(sets.set(s), n);
      plan->type1(static_cast<const double*>(nullptr), sums.data());
    } else {
      fourierSumsDense(sets.set(s), n, d, radius, method, spectrum.nufft, sums.data());
    }
#pragma omp parallel for schedule(static)
    for (std::size_t m = 0; m < total; ++m) power[m] = std::norm(sums[m]) / double(n);
    for (SpectralInputs& in : all) {
      in.method = toString(method);
#pragma omp parallel for schedule(static)
      for (std::size_t m = 0; m < total; ++m) {
        in.samplingPower[m] += power[m] / double(sets.sets());
        term[m] = in.integrandPower[m] * (power[m] - 1.0);
      }
      in.perSetCorrection.push_back(compensatedSum(term));
    }
    if (spectrum.progress) spectrum.progress(double(s + 1) / double(sets.sets()));
  }
  return all;
}

SpectralInputs prepareSpectralInputs(const PointSet& sets, const Integrand& f, int radius,
                                     const SpectrumOptions& spectrum) {
  return std::move(prepareSpectralInputs(sets, std::vector<const Integrand*>{&f}, radius, spectrum)[0]);
}

namespace {
// The deviation |E[P_S] - 1| on the outermost shell K - 1 < |nu| <= K, weighted by P_f: where
// the integrand has its energy is where the truncated tail matters (for an edge along an axis,
// the axis), so an anisotropic sampler's slow directions are not averaged away.
double outerShellDeviation(const SpectralInputs& in) {
  double weighted = 0, weights = 0, plain = 0;
  std::size_t count = 0;
  int nu[8];
  for (std::size_t m = 0; m < in.samplingPower.size(); ++m) {
    const double r2 = gridFrequency(m, in.dims, in.radius, nu);
    const double r = std::sqrt(r2);
    if (r > in.radius - 1 && r <= in.radius) {
      const double dev = std::abs(in.samplingPower[m] - 1.0);
      weighted += in.integrandPower[m] * dev;
      weights += in.integrandPower[m];
      plain += dev;
      ++count;
    }
  }
  if (weights > 0) return weighted / weights;
  return count ? plain / double(count) : 1.0;
}
}  // namespace

SpectralVariance exactVariance(const SpectralInputs& in) {
  SpectralVariance v;
  v.radius = in.radius;
  v.tailEnergy = in.tail;
  v.frequencies = in.integrandPower.size();
  const double M = double(in.perSetCorrection.size());
  const double mean = compensatedSum(in.perSetCorrection) / M;
  double ss = 0;
  for (double c : in.perSetCorrection) ss += (c - mean) * (c - mean);
  const double N = double(in.points);
  v.variance = (in.sigma2 + mean) / N;
  v.standardError = M > 1 ? std::sqrt(ss / (M - 1) / M) / N : 0.0;
  v.truncationBound = in.tail * outerShellDeviation(in) / N;
  return v;
}

SpectralVariance conesVariance(const SpectralInputs& in, int cones, double shellWidth) {
  if (cones < 1) throw InputError("--cones must be at least 1");
  if (!(shellWidth > 0)) throw InputError("--shell-width must be positive");
  const int d = in.dims;
  const int shells = int(std::floor(in.radius * std::sqrt(double(d)) / shellWidth + 0.5)) + 1;
  std::size_t coneCount = 1;
  if (d == 2) coneCount = cones;
  else if (d == 3) coneCount = std::size_t(cones) * cones;
  else if (d == 4) coneCount = std::size_t(cones) * cones * cones;
  const std::size_t bins = coneCount * std::size_t(shells);
  std::vector<double> sumS(bins, 0.0), sumF(bins, 0.0);
  std::vector<std::size_t> count(bins, 0);
  auto sector = [](double angle, double range, int k) {
    int i = int(std::floor(angle / range * k));
    return std::clamp(i, 0, k - 1);
  };
  for (std::size_t m = 0; m < in.integrandPower.size(); ++m) {
    int nu[8];
    const double r2 = gridFrequency(m, d, in.radius, nu);
    if (r2 == 0) continue;
    const double r = std::sqrt(r2);
    std::size_t cone = 0;
    if (d == 2) {
      const double width = M_PI / cones;
      double theta = std::fmod(std::atan2(double(nu[1]), double(nu[0])) + 0.5 * width + 2 * M_PI, M_PI);
      cone = std::size_t(sector(theta, M_PI, cones));
    } else if (d == 3) {
      double x = nu[0], y = nu[1], z = nu[2];
      if (z < 0 || (z == 0 && (y < 0 || (y == 0 && x < 0)))) { x = -x; y = -y; z = -z; }
      const double az = std::fmod(std::atan2(y, x) + 2 * M_PI, 2 * M_PI);
      const double polar = std::acos(std::clamp(z / r, -1.0, 1.0));
      cone = std::size_t(sector(az, 2 * M_PI, cones)) * cones + sector(polar, M_PI / 2 + 1e-12, cones);
    } else if (d == 4) {
      // (x, y, u, v) = dims 0..3: pairs (x, u) = (0, 2) and (y, v) = (1, 3).
      double a0 = nu[0], a1 = nu[2], b0 = nu[1], b1 = nu[3];
      if (a1 < 0 || (a1 == 0 && (a0 < 0 || (a0 == 0 && (b1 < 0 || (b1 == 0 && b0 < 0)))))) {
        a0 = -a0; a1 = -a1; b0 = -b0; b1 = -b1;  // fold nu ~ -nu
      }
      const double alpha = std::fmod(std::atan2(a1, a0) + 2 * M_PI, 2 * M_PI);  // in [0, pi]
      const double beta = std::fmod(std::atan2(b1, b0) + 2 * M_PI, 2 * M_PI);
      const double chi = std::atan2(std::hypot(b0, b1), std::hypot(a0, a1));
      cone = (std::size_t(sector(alpha, M_PI + 1e-12, cones)) * cones + sector(beta, 2 * M_PI, cones)) * cones +
             sector(chi, M_PI / 2 + 1e-12, cones);
    }
    const int shell = std::min(shells - 1, int(std::floor(r / shellWidth + 0.5)));
    const std::size_t b = cone * shells + shell;
    sumS[b] += in.samplingPower[m];
    sumF[b] += in.integrandPower[m];
    count[b]++;
  }
  std::vector<double> contrib;
  contrib.reserve(bins);
  for (std::size_t b = 0; b < bins; ++b)
    if (count[b]) contrib.push_back(sumS[b] * sumF[b] / double(count[b]));  // count mS mF
  SpectralVariance v;
  v.radius = in.radius;
  v.tailEnergy = in.tail;
  v.frequencies = in.integrandPower.size();
  v.cones = int(coneCount);
  v.variance = (compensatedSum(contrib) + in.tail) / double(in.points);
  v.truncationBound = in.tail * outerShellDeviation(in) / double(in.points);
  return v;
}

namespace {

EmpiricalVariance summarize(const std::vector<double>& estimates) {
  EmpiricalVariance e;
  e.trials = estimates.size();
  const double T = double(e.trials);
  e.mean = compensatedSum(estimates) / T;
  std::vector<double> dev(estimates.size());
  for (std::size_t t = 0; t < estimates.size(); ++t) dev[t] = (estimates[t] - e.mean) * (estimates[t] - e.mean);
  // Second pass on the deviations removes the rounding of the mean (Chan, Golub & LeVeque).
  double correction = 0;
  for (double x : estimates) correction += x - e.mean;
  const double ss = compensatedSum(dev) - correction * correction / T;
  e.variance = std::max(0.0, ss / (T - 1.0));
  if (e.trials >= 2) {
    boost::math::chi_squared chi(T - 1.0);
    e.ciLow = (T - 1.0) * e.variance / boost::math::quantile(chi, 0.975);
    e.ciHigh = (T - 1.0) * e.variance / boost::math::quantile(chi, 0.025);
  }
  return e;
}

// (1/N) sum f(x_k), compensated.
double estimate(const Integrand& f, const double* pts, std::size_t n, int d) {
  double sum = 0, c = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = f.eval(pts + k * d);
    const double t = sum + x;
    c += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  return (sum + c) / double(n);
}

}  // namespace

EmpiricalVariance empiricalVariance(const Sampler& sampler, std::size_t n, int d,
                                    const Integrand& f, std::size_t trials, uint64_t seed,
                                    VarianceRandomization randomization) {
  if (trials < 2) throw InputError("--trials must be at least 2");
  if (f.dims() != d)
    throw InputError("variance: the sampler makes " + std::to_string(d) + "D points but " +
                     f.describe() + " is " + std::to_string(f.dims()) + "D");
  sampler.validate(n, d);
  std::vector<double> estimates(trials);
  std::exception_ptr failure;
#pragma omp parallel
  {
    std::vector<double> pts(n * d);
#pragma omp for schedule(dynamic, 4)
    for (std::size_t t = 0; t < trials; ++t) {
      try {
        const uint64_t s = deriveSeed(seed, t);
        sampler.generate(n, d, s, pts.data());
        if (randomization == VarianceRandomization::CranleyPatterson)
          cranleyPattersonShift(pts.data(), n, d, deriveSeed(s, 0x5eed));
        estimates[t] = estimate(f, pts.data(), n, d);
      } catch (...) {
#pragma omp critical
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  return summarize(estimates);
}

EmpiricalVariance empiricalVarianceOfSets(const PointSet& sets, const Integrand& f,
                                          std::size_t trials, uint64_t seed,
                                          VarianceRandomization randomization) {
  if (trials < 2) throw InputError("--trials must be at least 2");
  const int d = int(sets.dims());
  const std::size_t n = sets.points();
  std::vector<double> estimates(trials);
#pragma omp parallel
  {
    std::vector<double> pts(n * d);
#pragma omp for schedule(dynamic, 4)
    for (std::size_t t = 0; t < trials; ++t) {
      const double* src = sets.set(t % sets.sets());
      std::copy(src, src + n * d, pts.begin());
      if (randomization != VarianceRandomization::None)
        cranleyPattersonShift(pts.data(), n, d, deriveSeed(seed, t));
      estimates[t] = estimate(f, pts.data(), n, d);
    }
  }
  return summarize(estimates);
}

namespace {
class ShearPullBack final : public Integrand {
 public:
  ShearPullBack(const Integrand& f, double s, double t) : f_(f), s_(s), t_(t) {}
  std::string describe() const override {
    return "pullback(" + f_.describe() + ", shear=" + std::to_string(s_) + "," + std::to_string(t_) + ")";
  }
  int dims() const override { return f_.dims(); }
  double eval(const double* a) const override {
    double x[4] = {a[0], a[1], 0, 0};
    if (dims() == 2) {
      x[0] = wrap01(a[0] - s_ * a[1]);
    } else {
      x[0] = wrap01(a[0] - s_ * a[2]);
      x[1] = wrap01(a[1] - t_ * a[3]);
      x[2] = a[2];
      x[3] = a[3];
    }
    return f_.eval(x);
  }
  double integral() const override { return f_.integral(); }
  double integralOfSquare() const override { return f_.integralOfSquare(); }
  double spectralEnergy() const override { return f_.spectralEnergy(); }
  bool closedForm() const override { return false; }
  Complex coefficient(const int* nu) const override { return table().at(nu); }
  int coefficientRadius() const override { return table().radius(); }

 private:
  const NumericCoefficients& table() const {
    std::call_once(once_, [&] { table_ = std::make_unique<NumericCoefficients>(*this, NumericCoefficientOptions{}); });
    return *table_;
  }
  const Integrand& f_;
  double s_, t_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<NumericCoefficients> table_;
};
}  // namespace

std::unique_ptr<Integrand> pullBackThroughShear(const Integrand& f, double s, double t) {
  if (f.dims() != 2 && f.dims() != 4)
    throw InputError("base-cp: the shear acts on 2D (x,u) or 4D (x,y,u,v) integrands");
  return std::make_unique<ShearPullBack>(f, s, t);
}

SlopeFit fitLogLogSlope(const std::vector<double>& n, const std::vector<double>& variance) {
  SlopeFit fit;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] > 0 && variance[i] > 0) {
      x.push_back(std::log(n[i]));
      y.push_back(std::log(variance[i]));
    }
  fit.points = x.size();
  if (x.size() < 2) return fit;
  // Centre first: a stable fit whatever the magnitudes (12 decades of variance included).
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(x.size());
  my /= double(x.size());
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  if (x.size() > 2) {
    double rss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - (fit.intercept + fit.slope * x[i]);
      rss += r * r;
    }
    fit.standardError = std::sqrt(rss / double(x.size() - 2) / sxx);
  }
  return fit;
}

}  // namespace anisamp
