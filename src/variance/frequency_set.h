// The frequency sets the spectral variance sums over (variance.h), shaped by where samplers
// depart from white noise and where integrands hold their energy, instead of one box.
//
// Z^d minus the origin is split into disjoint components:
//   - for every axis, the axis line (one non-zero entry), to radius `axis`;
//   - for every pair of axes, the coordinate plane without its axes, to radius `plane`, and its
//     two plane slabs: both entries non-zero, one beyond `plane` out to `axis` (in 2D; 4 `plane`
//     beyond, for cost), the other within `slab` (lines next to an axis, where a product
//     integrand keeps as much energy as on it);
//   - for d >= 3, the generic box: three or more non-zero entries, |nu|_inf <= `generic`;
//   - for d >= 3 and every axis j, the slab along j: three or more non-zero entries with
//     generic < |nu_j| <= `plane` and every other |nu_i| <= `slab` (lines parallel to an axis
//     through the low frequencies of the others).
// Why: the stratification of every sampler here lives in low-dimensional projections (N-rooks
// on the axes to |nu| ~ N, jitter, multi-jitter, padded and xuyv in the planes to ~ sqrt(N),
// nets in all of them), and a component's spectrum is the spectrum of the set's projection onto
// its axes, so it costs a transform of that dimension, not a d-dimensional grid. The slabs hold
// what a defocused texture keeps off the planes: its low image frequencies times the lens box's
// slow sinc tail along u or v, where a 4D net's spectrum is still far below 1.
//
// Each component is held as its dense grid (per-axis radius, first axis fastest, the layout of
// spectra/spectrum.h); grid points that are not members carry no weight. Integrands say which
// supports hold energy (Integrand::energyOnSupport), so an axis-aligned step costs one line.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace anisamp {

struct FrequencyRadii {
  int axis = 0, plane = 0, generic = 0;  // max-norm radius of each kind of component
  int slab = 2;                          // the short radius of the slabs (d >= 3)
};
std::string describe(const FrequencyRadii& r, int dims);
// The long radius of the plane slabs.
int planeSlabRadius(const FrequencyRadii& r, int dims);

struct FrequencyComponent {
  enum class Kind { Subspace, Generic, Slab };
  Kind kind = Kind::Subspace;
  unsigned mask = 0;         // Subspace: the non-zero axes (bit j = axis j); else all axes
  std::vector<int> axes;     // grid axes, ascending
  std::vector<int> radius;   // per grid axis
  int longAxis = -1;         // Slab: the grid axis that is long (members: every grid axis
                             // non-zero for plane slabs, three or more for the d-D ones)
  int innerRadius = 0;       // Slab: members have |nu_long| > innerRadius
  std::size_t gridSize() const;
  std::vector<int> modes() const;  // 2 radius + 1 per grid axis
  // Whether grid index m is a member; fills nu[0..dims) (zeros off the component's axes) and
  // returns its max-norm |nu|_inf for members, 0 for others.
  int member(std::size_t m, int dims, int* nu) const;
  // For members: whether nu lies in the outer half of the component (where the remainder
  // bound measures the deviation of E[P_S] from 1).
  bool outer(const int* nu) const;
  bool sameAs(const FrequencyComponent& o) const { return kind == o.kind && mask == o.mask && longAxis == o.longAxis; }
};

// Every component of Z^d (d <= 8) with the radii for its kind.
std::vector<FrequencyComponent> frequencyComponents(int dims, const FrequencyRadii& radii);

}  // namespace anisamp
