// cosine: f(x) = c + a cos(2 pi k . x), a single frequency pair +-k with f^(+-k) = a/2: the
// integrand of closed-form checks (Var = a^2 E[P_S(k)] / (2 N)) and of tiny variances
// (c = 1, a = 1e-8). Keys: k (frequency vector, ';' separated, e.g. "3;0"), a (1), c (0); its
// length sets the dimension.
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "integrands/analytic.h"

namespace anisamp {

namespace {
class Cosine final : public Integrand {
 public:
  Cosine(std::vector<int> k, double a, double c) : k_(std::move(k)), a_(a), c_(c) {}
  std::string describe() const override {
    std::ostringstream os;
    os << "cosine:k=";
    for (std::size_t j = 0; j < k_.size(); ++j) os << (j ? ";" : "") << k_[j];
    os << ",a=" << a_ << ",c=" << c_;
    return os.str();
  }
  int dims() const override { return int(k_.size()); }
  double eval(const double* x) const override {
    double ph = 0;
    for (std::size_t j = 0; j < k_.size(); ++j) {
      const double p = k_[j] * x[j];
      ph += p - std::floor(p);
    }
    return c_ + a_ * std::cos(2 * M_PI * ph);
  }
  double integral() const override { return zero() ? c_ + a_ : c_; }
  double integralOfSquare() const override {
    return zero() ? (c_ + a_) * (c_ + a_) : c_ * c_ + a_ * a_ / 2;
  }
  double spectralEnergy() const override { return zero() ? 0.0 : a_ * a_ / 2; }
  bool closedForm() const override { return true; }
  Complex coefficient(const int* nu) const override {
    bool plus = true, minus = true, dc = true;
    for (std::size_t j = 0; j < k_.size(); ++j) {
      plus &= nu[j] == k_[j];
      minus &= nu[j] == -k_[j];
      dc &= nu[j] == 0;
    }
    if (zero()) return dc ? c_ + a_ : 0.0;
    return dc ? c_ : (plus || minus ? a_ / 2 : 0.0);
  }
  bool energyOnSupport(unsigned axes) const override {
    unsigned mask = 0;
    for (std::size_t j = 0; j < k_.size(); ++j)
      if (k_[j]) mask |= 1u << j;
    return axes == mask;
  }
  bool hasAutocovariance() const override { return true; }
  // (a^2 / 2) cos(2 pi k . delta), the phase reduced mod 1 term by term as in eval(): no
  // cancellation against the mean, so tiny ripples on a large c keep their digits.
  void autocovariance(std::size_t count, const double* deltas, double* out) const override {
    const std::size_t d = k_.size();
    for (std::size_t i = 0; i < count; ++i) {
      if (zero()) {
        out[i] = 0.0;
        continue;
      }
      double ph = 0;
      for (std::size_t j = 0; j < d; ++j) {
        const double p = k_[j] * deltas[i * d + j];
        ph += p - std::floor(p);
      }
      out[i] = 0.5 * a_ * a_ * std::cos(2 * M_PI * ph);
    }
  }

 private:
  bool zero() const {
    for (int v : k_)
      if (v) return false;
    return true;
  }
  std::vector<int> k_;
  double a_, c_;
};
}  // namespace

std::unique_ptr<Integrand> createCosine(const ParamSet& p) {
  std::vector<double> kd = p.getDoubles("k", {1, 0});
  std::vector<int> k;
  for (double v : kd) {
    if (v != std::round(v) || std::abs(v) > 1e9)
      throw InputError(p.context() + ": key 'k' must hold integers");
    k.push_back(int(v));
  }
  if (k.size() > 8) throw InputError(p.context() + ": key 'k' has more than 8 components");
  return std::make_unique<Cosine>(k, p.getDouble("a", 1.0, -1e12, 1e12), p.getDouble("c", 0.0, -1e12, 1e12));
}

}  // namespace anisamp
