#include "optimizers/objective.h"

#include <cmath>

#include "core/error.h"
#include "spectra/direct.h"
#include "spectra/spectrum.h"

namespace anisamp {

SpectralObjective::SpectralObjective(const Target& target, std::size_t n, const NufftOptions& nufft,
                                     ObjectiveMethod method)
    : rendered_(renderTarget(target, n, 0)), n_(n), d_(target.dims), nufft_(nufft), method_(method) {
  validateNufftOptions(nufft_);
  nufft_.pointsHint = n;  // every transform is of these n points: the auto upsampling's model
  for (const auto& p : rendered_.projections) {
    std::vector<int> active, nus;
    int nu[4];
    for (std::size_t m = 0; m < p.weight.size(); ++m)
      if (p.weight[m] > 0) {
        active.push_back(int(m));
        gridFrequency(m, p.axes(), p.radius, nu);
        nus.insert(nus.end(), nu, nu + p.axes());
      }
    activeModes_.push_back(active);
    activeNu_.push_back(nus);
    power_.emplace_back(p.power.size(), 0.0);
  }
  setTolerance(nufft_.eps);
}

SpectralObjective::~SpectralObjective() = default;

void SpectralObjective::addPrefixTerm(const Target& target, std::size_t m, double weight) {
  if (m < 1 || m >= n_) throw InputError("a prefix term needs 1 <= m < N (m = " + std::to_string(m) + ")");
  if (!(weight > 0 && std::isfinite(weight))) throw InputError("a prefix term's weight must be positive");
  PrefixTerm t{std::make_unique<SpectralObjective>(target, m, nufft_, method_), weight, {}};
  t.gradient.resize(m * std::size_t(d_));
  prefixes_.push_back(std::move(t));
}

void SpectralObjective::setTolerance(double eps) {
  for (auto& t : prefixes_) t.objective->setTolerance(eps);
  nufft_.eps = eps;
  validateNufftOptions(nufft_);
  plans_.clear();
  if (method_ == ObjectiveMethod::Nufft)
    for (const auto& p : rendered_.projections)
      plans_.push_back(std::make_unique<NufftPlan>(p.axes(), std::vector<int>(p.axes(), p.side()), nufft_));
}

void SpectralObjective::evaluateProjection(std::size_t pi, const double* x, double* cost, double* gradient) {
  const RenderedProjection& p = rendered_.projections[pi];
  const int k = p.axes();
  const std::size_t modes = p.power.size();
  std::vector<double>& coords = coords_;
  coords.resize(std::size_t(k) * n_);
  for (std::size_t i = 0; i < n_; ++i)
    for (int j = 0; j < k; ++j) coords[k * i + j] = x[i * d_ + p.spec.axes[j]];
  std::vector<Complex>& F = sums_;
  F.resize(modes);
  if (method_ == ObjectiveMethod::Nufft) {
    plans_[pi]->setPoints(coords.data(), n_);
    plans_[pi]->type1(static_cast<const double*>(nullptr), F.data());
  } else {
    directDenseSums(coords.data(), n_, k, std::vector<int>(k, p.side()), F.data());
  }
  const double invN = 1.0 / double(n_), lambda = p.spec.lambda;
  std::vector<double>& P = power_[pi];
  double sum = 0, c = 0;  // compensated, fixed order: deterministic
  std::vector<double>& r = residual_;
  r.assign(modes, 0.0);
  for (int m : activeModes_[pi]) {
    P[m] = std::norm(F[m]) * invN;
    const double diff = P[m] - p.power[m];
    const double term = p.weight[m] * diff * diff;
    const double t = sum + term;
    c += std::abs(sum) >= term ? (sum - t) + term : (term - t) + sum;
    sum = t;
    r[m] = p.weight[m] * diff;
  }
  *cost += lambda * (sum + c);
  if (!gradient) return;
  const double scale = -8.0 * M_PI * invN * lambda;
  // h = r F is Hermitian (r and the active set are symmetric, F(-nu) = conj F(nu)), so each
  // S_a = sum_nu nu_a h(nu) exp(+2 pi i nu . x) is purely imaginary and two axes share one
  // type-2 transform: sum (nu_a + i nu_b) h exp(...) = -Im S_b + i Im S_a.
  const std::vector<int>& active = activeModes_[pi];
  const int* nus = activeNu_[pi].data();
  for (int axis = 0; axis < k; axis += 2) {
    const bool pair = axis + 1 < k;
    std::vector<Complex>& g = weighted_;
    g.assign(modes, 0.0);
    for (std::size_t a = 0; a < active.size(); ++a) {
      const int* nu = nus + a * k;
      const int m = active[a];
      g[m] = Complex(double(nu[axis]), pair ? double(nu[axis + 1]) : 0.0) * (r[m] * F[m]);
    }
    std::vector<Complex>& out = atPoints_;
    out.resize(n_);
    if (method_ == ObjectiveMethod::Nufft) {
      plans_[pi]->type2(g.data(), out.data());
    } else {
      // sum_nu g(nu) exp(+2 pi i nu . x_i) over the active modes, exact.
      for (std::size_t i = 0; i < n_; ++i) {
        double sr = 0, si = 0;
        for (std::size_t a = 0; a < active.size(); ++a) {
          const double ph = 2.0 * M_PI * reducedPhase(nus + a * k, &coords[k * i], k);
          const Complex e(std::cos(ph), std::sin(ph));
          const Complex v = g[active[a]] * e;
          sr += v.real();
          si += v.imag();
        }
        out[i] = Complex(sr, si);
      }
    }
    const int first = p.spec.axes[axis];
    for (std::size_t i = 0; i < n_; ++i) gradient[i * d_ + first] += scale * out[i].imag();
    if (pair) {
      const int second = p.spec.axes[axis + 1];
      for (std::size_t i = 0; i < n_; ++i) gradient[i * d_ + second] -= scale * out[i].real();
    }
  }
}

bool SpectralObjective::evaluate(const double* x, double* cost, double* gradient) {
  *cost = 0.0;
  if (gradient) std::fill(gradient, gradient + n_ * d_, 0.0);
  for (std::size_t p = 0; p < rendered_.projections.size(); ++p) evaluateProjection(p, x, cost, gradient);
  for (auto& t : prefixes_) {
    // The first m points are a table of their own (points are stored point-major).
    double c = 0;
    if (!t.objective->evaluate(x, &c, gradient ? t.gradient.data() : nullptr)) return false;
    *cost += t.weight * c;
    if (gradient)
      for (std::size_t i = 0; i < t.gradient.size(); ++i) gradient[i] += t.weight * t.gradient[i];
  }
  if (!std::isfinite(*cost)) return false;
  if (gradient)
    for (std::size_t i = 0; i < n_ * std::size_t(d_); ++i)
      if (!std::isfinite(gradient[i])) return false;
  return true;
}

}  // namespace anisamp
