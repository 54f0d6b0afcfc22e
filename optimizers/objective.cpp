#include "optimizers/objective.h"

#include <cmath>

#include "core/error.h"
#include "spectra/direct.h"

namespace anisamp {

SpectralObjective::SpectralObjective(const Target& target, std::size_t n, const NufftOptions& nufft,
                                     ObjectiveMethod method)
    : rendered_(renderTarget(target, n, 0)), n_(n), d_(target.dims), nufft_(nufft), method_(method) {
  validateNufftOptions(nufft_);
  for (const auto& p : rendered_.projections) {
    std::vector<int> active;
    for (std::size_t m = 0; m < p.weight.size(); ++m)
      if (p.weight[m] > 0) active.push_back(int(m));
    activeModes_.push_back(active);
    power_.emplace_back(p.power.size(), 0.0);
  }
  setTolerance(nufft_.eps);
}

SpectralObjective::~SpectralObjective() = default;

void SpectralObjective::setTolerance(double eps) {
  nufft_.eps = eps;
  validateNufftOptions(nufft_);
  plans_.clear();
  if (method_ == ObjectiveMethod::Nufft)
    for (const auto& p : rendered_.projections)
      plans_.push_back(std::make_unique<NufftPlan>(2, std::vector<int>{p.side(), p.side()}, nufft_));
}

void SpectralObjective::evaluateProjection(std::size_t pi, const double* x, double* cost, double* gradient) {
  const RenderedProjection& p = rendered_.projections[pi];
  const int side = p.side(), R = p.radius;
  const std::size_t modes = std::size_t(side) * side;
  std::vector<double>& coords = coords_;
  coords.resize(2 * n_);
  for (std::size_t k = 0; k < n_; ++k) {
    coords[2 * k] = x[k * d_ + p.spec.axes[0]];
    coords[2 * k + 1] = x[k * d_ + p.spec.axes[1]];
  }
  std::vector<Complex>& F = sums_;
  F.resize(modes);
  if (method_ == ObjectiveMethod::Nufft) {
    plans_[pi]->setPoints(coords.data(), n_);
    plans_[pi]->type1(static_cast<const double*>(nullptr), F.data());
  } else {
    directDenseSums(coords.data(), n_, 2, {side, side}, F.data());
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
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<Complex>& g = weighted_;
    g.assign(modes, 0.0);
    for (int m : activeModes_[pi]) {
      const int nu = axis == 0 ? (m % side) - R : (m / side) - R;
      g[m] = double(nu) * r[m] * F[m];
    }
    std::vector<Complex>& out = atPoints_;
    out.resize(n_);
    if (method_ == ObjectiveMethod::Nufft) {
      plans_[pi]->type2(g.data(), out.data());
    } else {
      // sum_nu g(nu) exp(+2 pi i nu . x_k) over the active modes, exact.
      for (std::size_t k = 0; k < n_; ++k) {
        double sr = 0, si = 0;
        for (int m : activeModes_[pi]) {
          const int nu[2] = {(m % side) - R, (m / side) - R};
          const double ph = 2.0 * M_PI * reducedPhase(nu, &coords[2 * k], 2);
          const Complex e(std::cos(ph), std::sin(ph));
          const Complex v = g[m] * e;
          sr += v.real();
          si += v.imag();
        }
        out[k] = Complex(sr, si);
      }
    }
    const int coord = p.spec.axes[axis];
    for (std::size_t k = 0; k < n_; ++k) gradient[k * d_ + coord] += scale * out[k].imag();
  }
}

bool SpectralObjective::evaluate(const double* x, double* cost, double* gradient) {
  *cost = 0.0;
  if (gradient) std::fill(gradient, gradient + n_ * d_, 0.0);
  for (std::size_t p = 0; p < rendered_.projections.size(); ++p) evaluateProjection(p, x, cost, gradient);
  if (!std::isfinite(*cost)) return false;
  if (gradient)
    for (std::size_t i = 0; i < n_ * std::size_t(d_); ++i)
      if (!std::isfinite(gradient[i])) return false;
  return true;
}

}  // namespace anisamp
