// The spectrum-matching objective and its analytic gradient (docs/theory.md,
// section 6):
//   L(X) = sum_p lambda_p sum_nu W_p(nu) (P_p(nu) - T_p(nu))^2,   P = |F|^2 / N,
//   F(nu) = sum_k exp(-2 pi i nu . x_k) over the projection's coordinates (two, or three or
//   four for a joint term such as the sheared planes of xyuv),
//   dL/dx_{j,a} = -(8 pi / N) sum_p lambda_p Im( sum_nu nu_a W (P - T) F(nu) exp(+2 pi i nu . x_j) )
// (a the projection axis of coordinate x_{j,a}): one type-1 NUFFT for F and one type-2 NUFFT
// per two projection axes for the gradient (the sums of two axes are packed into the real and
// imaginary parts of one transform), O(N w^k + M log M) per evaluation. The same objective is
// also evaluated by direct sums (O(N M)), for small problems and for the tests; both are checked
// against finite differences. Points are taken mod 1: L is periodic.
//
// Not thread-safe (NUFFT plans and buffers are reused); one objective per thread.
#pragma once
#include <memory>
#include <vector>

#include "spectra/nufft.h"
#include "targets/target.h"

namespace anisamp {

enum class ObjectiveMethod { Nufft, Direct };

class SpectralObjective {
 public:
  // `target` rendered for n points of dimension d (= target.dims).
  SpectralObjective(const Target& target, std::size_t n, const NufftOptions& nufft, ObjectiveMethod method);
  ~SpectralObjective();

  std::size_t points() const { return n_; }
  int dims() const { return d_; }
  // L(x) and, if gradient is not null, dL/dx (n x d). Returns false if L is not finite.
  bool evaluate(const double* x, double* cost, double* gradient);
  // Progressive (nested) tables: adds the loss of the first m points against the target rendered
  // for m points (its own radii and zero regions), with weight `weight`, so that the table can be
  // cut at m and still match. Its gradient touches the first m points only.
  void addPrefixTerm(const Target& target, std::size_t m, double weight = 1.0);
  std::size_t prefixTerms() const { return prefixes_.size(); }
  // Changes the NUFFT tolerance (new plans), of the prefix terms too.
  void setTolerance(double eps);
  double tolerance() const { return nufft_.eps; }
  const RenderedTarget& rendered() const { return rendered_; }
  // Power spectra of the last evaluation, per projection.
  const std::vector<std::vector<double>>& lastPower() const { return power_; }

 private:
  void evaluateProjection(std::size_t p, const double* x, double* cost, double* gradient);
  RenderedTarget rendered_;
  std::size_t n_;
  int d_;
  NufftOptions nufft_;
  ObjectiveMethod method_;
  std::vector<std::unique_ptr<NufftPlan>> plans_;
  std::vector<std::vector<double>> power_;
  std::vector<std::vector<int>> activeModes_;  // per projection: grid indices with W > 0
  std::vector<std::vector<int>> activeNu_;     // their frequency vectors, k per mode, decoded once
  struct PrefixTerm {
    std::unique_ptr<SpectralObjective> objective;
    double weight;
    std::vector<double> gradient;
  };
  std::vector<PrefixTerm> prefixes_;
  // Work buffers reused by every evaluation (the hot path of an optimization).
  std::vector<double> coords_, residual_;
  std::vector<Complex> sums_, weighted_, atPoints_;
};

}  // namespace anisamp
