// Pairing search: shaping a 4D table's defocus spectra without touching its XY and UV
// projections. A 4D point is a pixel position (x, y) paired with a lens position (u, v); the
// search changes only which lens position goes with which pixel position, by swapping the (u, v)
// of two points, and keeps a swap when it lowers the spectral objective. The XY and UV point
// sets stay exactly those of the start, so a start whose XY and UV are nets (dofnet: both
// (0,m,2)-nets) keeps their in-focus, pixel-only and lens-only quality at every N, where the
// free optimizer leaves a power floor that does not fall with N (docs/battery.md); the pairing
// alone shapes XU, YV and the joint XYUV term, where a defocused texture's energy lies.
//
// The objective is SpectralObjective's (optimizers/objective.h) restricted to the terms a swap
// changes: the target's projections with an axis in {x, y} and one in {u, v}. It is kept
// incrementally: the Fourier sums F(nu) of those terms' active modes (W > 0; one of each pair
// nu, -nu) are held, a swap of points i and j changes each by
//   dF = (A_i - A_j) (B_j - B_i),  A = exp(-2 pi i nu_xy . (x, y)),  B = exp(-2 pi i nu_uv . (u, v)),
// so a proposal costs O(active modes), not a transform (about 0.7 N modes for dof-wedge, 1.5 N
// with an XYUV radius of 0.7 N^(1/3)). Proposals are serial (a parallel sum per proposal costs
// more in fork and join than it saves, and oversubscribed it stalls); the sums of the exact
// restart in reset() use the NUFFT's threads, which are deterministic, so the table is the same
// on any thread count. One sweep makes N proposals: a point chosen at random and a partner among its 64
// nearest neighbours in XY Morton order (a local move) or, one time in four, anywhere.
// Proposals are greedy (kept only if the loss falls), each sweep's from its own seed stream
// (set, sweep), so a run resumed at a sweep boundary is the uninterrupted run.
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "targets/target.h"

namespace anisamp {

class PairingSearch {
 public:
  // The terms of `target` (rendered for N points) that pair XY with UV; InputError unless the
  // target is 4D and has at least one such term.
  explicit PairingSearch(const RenderedTarget& target);

  // Loss of the pairing terms at x (N x 4, row-major), computed from scratch; also resets the
  // incremental state to x.
  double reset(const double* x, std::size_t n);
  // `sweeps` sweeps of N proposals from the state of the last reset()/run(), swapping (u, v)
  // rows of x in place; sweep k draws from deriveSeed(seed, firstSweep + k). Returns the number
  // of swaps kept. loss() is then the incremental loss.
  std::size_t run(double* x, int sweeps, uint64_t seed, int firstSweep);
  double loss() const { return loss_; }
  std::size_t modes() const { return freq_.size() / 4; }

 private:
  double proposalDelta(const double* x, std::size_t i, std::size_t j);
  void phases(double c, int radius, std::complex<double>* out) const;  // exp(-2 pi i m c), m = -R..R

  struct Term {                   // one projection of the target that pairs XY with UV
    std::vector<int> axes;       // its axes of the point set
    int radius = 0;              // its grid radius
    std::size_t begin = 0, end = 0;  // its modes
  };
  std::vector<Term> terms_;
  std::vector<int> freq_;        // 4 per mode: nu_x, nu_y, nu_u, nu_v (0 where not in the term)
  std::vector<double> target_, weight_;  // T and lambda W (twice: nu and -nu) per mode
  std::vector<std::complex<double>> sums_, delta_;  // F per mode; dF of the last proposal
  std::vector<double> chunkDelta_;
  std::vector<uint32_t> morton_;  // point indices in XY Morton order
  std::vector<uint32_t> rankOf_;
  int radius_[4] = {0, 0, 0, 0};
  std::vector<std::complex<double>> table_;  // phases of the proposal's 4 points x 4 axes
  std::size_t n_ = 0;
  double loss_ = 0;
};

}  // namespace anisamp
