#include "variance/grid_autocovariance.h"

#include <cmath>
#include <sstream>

#include "core/compensated_sum.h"
#include "core/error.h"
#include "integrands/numeric_coefficients.h"
#include "spectra/fft.h"

namespace anisamp {

namespace {
int defaultGrid(int d) { return d == 1 ? 65536 : d == 2 ? 2048 : d == 3 ? 128 : 48; }
int defaultSupersample(int d) { return d == 1 ? 4 : 2; }
}  // namespace

GridAutocovariance::GridAutocovariance(const Integrand& f, const GridAutocovarianceOptions& o)
    : dims_(f.dims()) {
  const int d = dims_;
  if (d < 1 || d > 4)
    throw InputError("pairs: no autocovariance table beyond 4D (integrand " + f.describe() +
                     " is " + std::to_string(d) + "D); use --method exact or empirical");
  grid_ = o.grid ? o.grid : defaultGrid(d);
  super_ = o.supersample ? o.supersample : defaultSupersample(d);
  if (grid_ < 8 || grid_ % 2) throw InputError("pairs-grid: the pairs table needs an even number of lags >= 8", "pairs-grid");
  if (super_ < 1) throw InputError("pairs: supersampling must be >= 1");
  std::size_t cells = 1, subs = 1;
  for (int j = 0; j < d; ++j) {
    cells *= std::size_t(grid_);
    subs *= std::size_t(super_);
  }
  if (double(cells) * double(subs) > 4e9)
    throw InputError("pairs: a grid of " + std::to_string(grid_) + "^" + std::to_string(d) +
                     " cells with " + std::to_string(super_) + "^" + std::to_string(d) +
                     " samples each is too large");
  const std::vector<double> averages = cellAverages(f, grid_, super_);
  FftBuffer<Complex> a(cells), spectrum(cells);
  for (std::size_t c = 0; c < cells; ++c) a[c] = averages[c];
  std::vector<int> shape(d, grid_);
  fftForwardComplex(shape, a.data(), spectrum.data(), FftPlanning::Estimate);
  // |a^|^2 without the mean (k = 0): the autocovariance, not the autocorrelation.
  // The cell averages saw f through the S-point midpoint filter of one cell,
  //   D(k) = sin(pi k / G) / (S sin(pi k / (G S)))  per axis (sinc(pi k / G) as S grows):
  // divide it out of the power so that the lags hold the autocovariance of f band-limited to
  // G/2, not of f blurred by a cell; without it the pair sum comes out low by the blurred-away
  // energy over N (2.2 % measured on the 2D occluder at N = 4096, 0.6 % with it).
  // Accuracy estimate (header): the power in the outer band (some |k_j| > G/4: aliasing), plus
  // the power the multilinear interpolation moves from each k to its images k + l G (its
  // filter prod sinc^2(pi k_j / G) keeps the rest; the images together get exactly what it
  // drops, since sum_l sinc^2(pi (x + l)) = 1).
  spectrum[0] = 0.0;
  CompensatedSum displaced;
  for (std::size_t k = 1; k < cells; ++k) {
    double filter = 1.0, interpolation = 1.0;
    bool inOuterBand = false;
    std::size_t rest = k;
    for (int j = d - 1; j >= 0; --j) {
      int kj = int(rest % std::size_t(grid_));
      rest /= std::size_t(grid_);
      if (kj > grid_ / 2) kj -= grid_;
      const double w = M_PI * double(kj) / grid_;
      filter *= kj == 0 ? 1.0 : std::sin(w) / (super_ * std::sin(w / super_));
      interpolation *= sincPi(double(kj) / grid_) * sincPi(double(kj) / grid_);
      inOuterBand = inOuterBand || 4 * std::abs(kj) > grid_;
    }
    const double power = std::norm(spectrum[k]) / (filter * filter);
    spectrum[k] = power;
    displaced.add(inOuterBand ? power : power * (1.0 - interpolation));
  }
  fftBackwardComplex(shape, spectrum.data(), a.data(), FftPlanning::Estimate);
  const double scale = 1.0 / (double(cells) * double(cells));
  table_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) table_[c] = a[c].real() * scale;
  unresolved_ = displaced.value() / (double(cells) * double(cells));
}

void GridAutocovariance::evaluate(std::size_t count, const double* deltas, double* out) const {
  const int d = dims_;
  const std::size_t G = std::size_t(grid_);
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t lo[4], hi[4];
    double w[4];
    for (int j = 0; j < d; ++j) {
      double t = deltas[i * d + j];
      t = (t - std::floor(t)) * grid_;
      std::size_t k = std::size_t(t);
      if (k >= G) k = G - 1;  // t rounded up to G
      w[j] = t - double(k);
      lo[j] = k;
      hi[j] = k + 1 == G ? 0 : k + 1;
    }
    double value = 0;
    for (unsigned corner = 0; corner < (1u << d); ++corner) {
      std::size_t idx = 0;
      double weight = 1;
      for (int j = 0; j < d; ++j) {
        const bool up = corner >> j & 1u;
        idx = idx * G + (up ? hi[j] : lo[j]);
        weight *= up ? w[j] : 1.0 - w[j];
      }
      value += weight * table_[idx];
    }
    out[i] = value;
  }
}

std::string GridAutocovariance::describe() const {
  std::ostringstream os;
  os << "grid table " << grid_ << "^" << dims_ << " lags, " << super_ << "^" << dims_
     << " samples per cell, multilinear";
  return os.str();
}

}  // namespace anisamp
