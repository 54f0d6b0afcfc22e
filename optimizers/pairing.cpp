#include "optimizers/pairing.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "spectra/nufft.h"
#include "spectra/spectrum.h"

namespace anisamp {

namespace {

constexpr std::size_t kChunk = 1024;  // modes per partial sum (pairwise-ish: less rounding than one running sum)
constexpr int kNeighbourRanks = 32;  // local partners: within +-32 ranks in XY Morton order

bool pairsXyWithUv(const std::vector<int>& axes) {
  bool xy = false, uv = false;
  for (int a : axes) (a < 2 ? xy : uv) = true;
  return xy && uv;
}

uint32_t spreadBits(uint32_t v) {  // 16 bits -> even bits of 32
  v &= 0xffff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

}  // namespace

PairingSearch::PairingSearch(const RenderedTarget& target) {
  for (const RenderedProjection& p : target.projections) {
    if (!pairsXyWithUv(p.spec.axes)) continue;
    const int k = p.axes();
    Term term{p.spec.axes, p.radius, target_.size(), 0};
    std::vector<int> nu(k);
    for (std::size_t m = 0; m < p.weight.size(); ++m) {
      if (!(p.weight[m] > 0)) continue;
      gridFrequency(m, k, p.radius, nu.data());
      // One of each pair nu, -nu (F(-nu) = conj F(nu): the same change of loss); nu = 0 never
      // changes under a swap.
      int first = 0;
      for (int j = 0; j < k && first == 0; ++j) first = nu[j];
      if (first <= 0) continue;
      int f[4] = {0, 0, 0, 0};
      for (int j = 0; j < k; ++j) f[p.spec.axes[j]] = nu[j];
      for (int a = 0; a < 4; ++a) {
        freq_.push_back(f[a]);
        radius_[a] = std::max(radius_[a], std::abs(f[a]));
      }
      target_.push_back(p.power[m]);
      weight_.push_back(2.0 * p.spec.lambda * p.weight[m]);
    }
    term.end = target_.size();
    terms_.push_back(term);
  }
  if (target.projections.empty() || freq_.empty())
    throw InputError("pairing search: the target has no term that pairs x or y with u or v (xu, yv, xyuv, ...)");
  for (const RenderedProjection& p : target.projections)
    for (int a : p.spec.axes)
      if (a > 3) throw InputError("pairing search: the target must be 4D (x, y, u, v)");
  const std::size_t modes = target_.size();
  sums_.assign(modes, 0.0);
  delta_.assign(modes, 0.0);
  chunkDelta_.assign((modes + kChunk - 1) / kChunk, 0.0);
  std::size_t tableSize = 0;
  for (int a = 0; a < 4; ++a) tableSize += 2 * std::size_t(2 * radius_[a] + 1);
  table_.assign(tableSize, 0.0);
}

double PairingSearch::reset(const double* x, std::size_t n) {
  n_ = n;
  // F of every term on its grid by one type-1 NUFFT at 1e-12 (deterministic on any thread
  // count), read at the term's active modes.
  for (const Term& term : terms_) {
    const int k = int(term.axes.size()), side = 2 * term.radius + 1;
    NufftOptions o;
    o.eps = 1e-12;
    o.planning = FftPlanning::Estimate;
    NufftPlan plan(k, std::vector<int>(k, side), o);
    std::vector<double> coords(n * k);
    for (std::size_t i = 0; i < n; ++i)
      for (int j = 0; j < k; ++j) coords[i * k + j] = x[i * 4 + term.axes[j]];
    plan.setPoints(coords.data(), n);
    std::vector<Complex> grid(plan.modeCount());
    plan.type1(static_cast<const double*>(nullptr), grid.data());
    for (std::size_t m = term.begin; m < term.end; ++m) {
      std::size_t index = 0, stride = 1;
      for (int j = 0; j < k; ++j) {
        index += std::size_t(freq_[4 * m + term.axes[j]] + term.radius) * stride;
        stride *= std::size_t(side);
      }
      sums_[m] = grid[index];
    }
  }
  const double invN = 1.0 / double(n);
  double sum = 0;
  for (std::size_t m = 0; m < target_.size(); ++m) {
    const double diff = std::norm(sums_[m]) * invN - target_[m];
    sum += weight_[m] * diff * diff;
  }
  loss_ = sum;
  // Partners: points in XY Morton order (XY never changes).
  morton_.resize(n);
  rankOf_.resize(n);
  std::vector<uint32_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const uint32_t qx = uint32_t(std::min(65535.0, wrap01(x[4 * i]) * 65536.0));
    const uint32_t qy = uint32_t(std::min(65535.0, wrap01(x[4 * i + 1]) * 65536.0));
    key[i] = spreadBits(qx) | (spreadBits(qy) << 1);
    morton_[i] = uint32_t(i);
  }
  std::stable_sort(morton_.begin(), morton_.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  for (std::size_t r = 0; r < n; ++r) rankOf_[morton_[r]] = uint32_t(r);
  return loss_;
}

void PairingSearch::phases(double c, int radius, std::complex<double>* out) const {
  // exp(-2 pi i m c) for m = -R..R: a recurrence re-anchored by sincos every 16 steps.
  out[radius] = 1.0;
  const double t = wrap01(c);
  for (int m = 1; m <= radius; ++m) {
    std::complex<double> e;
    if (m % 16 == 1) {
      const double ph = -2.0 * M_PI * std::fmod(double(m) * t, 1.0);
      e = std::complex<double>(std::cos(ph), std::sin(ph));
    } else {
      const double ph = -2.0 * M_PI * t;
      e = out[radius + m - 1] * std::complex<double>(std::cos(ph), std::sin(ph));
    }
    out[radius + m] = e;
    out[radius - m] = std::conj(e);
  }
}

double PairingSearch::proposalDelta(const double* x, std::size_t i, std::size_t j) {
  // Tables: for slot s (0: point i, 1: point j) and axis a, phases of that point's coordinate.
  std::complex<double>* base[2][4];
  std::size_t offset = 0;
  for (int a = 0; a < 4; ++a)
    for (int s = 0; s < 2; ++s) {
      base[s][a] = table_.data() + offset + radius_[a];  // indexed by nu directly
      phases(x[4 * (s == 0 ? i : j) + a], radius_[a], table_.data() + offset);
      offset += std::size_t(2 * radius_[a] + 1);
    }
  const std::size_t modes = target_.size(), chunks = chunkDelta_.size();
  const double invN = 1.0 / double(n_);
  auto chunk = [&](std::size_t c) {
    double sum = 0;
    const std::size_t end = std::min(modes, (c + 1) * kChunk);
    for (std::size_t m = c * kChunk; m < end; ++m) {
      const int* f = &freq_[4 * m];
      const std::complex<double> ai = base[0][0][f[0]] * base[0][1][f[1]], aj = base[1][0][f[0]] * base[1][1][f[1]];
      const std::complex<double> bi = base[0][2][f[2]] * base[0][3][f[3]], bj = base[1][2][f[2]] * base[1][3][f[3]];
      const std::complex<double> d = (ai - aj) * (bj - bi);
      delta_[m] = d;
      const double before = std::norm(sums_[m]) * invN - target_[m];
      const double after = std::norm(sums_[m] + d) * invN - target_[m];
      sum += weight_[m] * (after * after - before * before);
    }
    chunkDelta_[c] = sum;
  };
  for (std::size_t c = 0; c < chunks; ++c) chunk(c);
  double total = 0;
  for (double v : chunkDelta_) total += v;
  return total;
}

std::size_t PairingSearch::run(double* x, int sweeps, uint64_t seed, int firstSweep) {
  if (n_ < 2) return 0;
  std::size_t kept = 0;
  const std::size_t modes = target_.size();
  for (int s = 0; s < sweeps; ++s) {
    Rng rng(deriveSeed(seed, uint64_t(firstSweep + s)));
    for (std::size_t t = 0; t < n_; ++t) {
      const std::size_t i = rng.below(uint32_t(n_));
      std::size_t j;
      if (rng.below(4) == 0) {
        j = rng.below(uint32_t(n_));
      } else {
        const long r = long(rankOf_[i]) + long(rng.below(2 * kNeighbourRanks)) - kNeighbourRanks;
        const long clamped = std::clamp(r >= long(rankOf_[i]) ? r + 1 : r, 0L, long(n_) - 1);
        j = morton_[std::size_t(clamped)];
      }
      if (i == j) continue;
      const double d = proposalDelta(x, i, j);
      if (!(d < 0)) continue;
      for (std::size_t m = 0; m < modes; ++m) sums_[m] += delta_[m];
      loss_ += d;
      std::swap(x[4 * i + 2], x[4 * j + 2]);
      std::swap(x[4 * i + 3], x[4 * j + 3]);
      ++kept;
    }
  }
  return kept;
}

}  // namespace anisamp
