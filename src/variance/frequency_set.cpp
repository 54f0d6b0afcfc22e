#include "variance/frequency_set.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "core/memory_budget.h"

namespace anisamp {

int planeSlabRadius(const FrequencyRadii& r, int dims) {
  return dims <= 2 ? r.axis : std::min(r.axis, 4 * r.plane);
}

std::string describe(const FrequencyRadii& r, int dims) {
  std::ostringstream os;
  os << "axes to " << r.axis;
  if (dims >= 2) os << ", planes to " << r.plane;
  if (dims >= 2 && r.slab >= 1 && planeSlabRadius(r, dims) > r.plane)
    os << " (plane slabs to " << planeSlabRadius(r, dims) << " x " << r.slab << ")";
  if (dims >= 3) {
    os << ", the rest to " << r.generic;
    if (r.slab >= 1 && r.plane > r.generic) os << " and axis slabs to " << r.plane << " x " << r.slab;
  }
  return os.str();
}

std::size_t FrequencyComponent::gridSize() const {
  // Every component is enumerated and transformed as a grid of this many frequencies: checked
  // for overflow and against the memory a grid of complex coefficients of that size needs.
  std::size_t total = 1;
  bool overflow = false;
  for (int r : radius) {
    const std::size_t side = std::size_t(2 * std::int64_t(r) + 1);
    overflow = overflow || total > std::size_t(-1) / side;
    total *= side;
  }
  if (!overflow && fitsInMemory(total, 16)) return total;  // the common case: no message to build
  std::string sides;
  for (int r : radius) sides += (sides.empty() ? "" : " x ") + std::to_string(2 * std::int64_t(r) + 1);
  if (overflow) throw InputError("a frequency grid of " + sides + " is too large to address");
  requireMemory(total, 16, "a frequency grid of " + sides);  // throws, naming the need and the limit
  return total;
}

std::vector<int> FrequencyComponent::modes() const {
  std::vector<int> m;
  for (int r : radius) m.push_back(2 * r + 1);
  return m;
}

int FrequencyComponent::member(std::size_t m, int dims, int* nu) const {
  for (int j = 0; j < dims; ++j) nu[j] = 0;
  int nonZero = 0, norm = 0;
  for (std::size_t g = 0; g < axes.size(); ++g) {
    const std::size_t side = std::size_t(2 * radius[g] + 1);
    const int v = int(m % side) - radius[g];
    m /= side;
    nu[axes[g]] = v;
    if (v != 0) ++nonZero;
    norm = std::max(norm, std::abs(v));
  }
  bool in = false;
  switch (kind) {
    case Kind::Subspace: in = nonZero == int(axes.size()); break;
    case Kind::Generic: in = nonZero >= 3; break;
    case Kind::Slab:
      in = nonZero >= std::min<int>(3, int(axes.size())) && std::abs(nu[axes[longAxis]]) > innerRadius;
      break;
  }
  return in ? norm : 0;
}

bool FrequencyComponent::outer(const int* nu) const {
  if (kind == Kind::Slab) {
    const int v = std::abs(nu[axes[longAxis]]);
    return 2 * (v - innerRadius) > radius[longAxis] - innerRadius;
  }
  int norm = 0;
  for (int a : axes) norm = std::max(norm, std::abs(nu[a]));
  return 2 * norm > radius[0];
}

std::vector<FrequencyComponent> frequencyComponents(int dims, const FrequencyRadii& radii) {
  if (dims < 1 || dims > 8) throw InputError("variance: " + std::to_string(dims) + "D points (1 to 8 supported)");
  using Kind = FrequencyComponent::Kind;
  std::vector<FrequencyComponent> out;
  for (int a = 0; a < dims; ++a) out.push_back({Kind::Subspace, 1u << a, {a}, {radii.axis}});
  for (int a = 0; a < dims; ++a)
    for (int b = a + 1; b < dims; ++b)
      out.push_back({Kind::Subspace, (1u << a) | (1u << b), {a, b}, {radii.plane, radii.plane}});
  // Plane slabs: both entries non-zero, one beyond the plane's radius out to the axes' radius,
  // the other <= slab. A product integrand (an axis-aligned box: P_f ~ 1/(nu_a^2 nu_b^2)) keeps
  // as much energy there as on its axes, where nets are still far below white noise.
  const int planeSlabLong = planeSlabRadius(radii, dims);
  if (dims >= 2 && planeSlabLong > radii.plane && radii.slab >= 1)
    for (int a = 0; a < dims; ++a)
      for (int b = a + 1; b < dims; ++b)
        for (int g = 0; g < 2; ++g) {
          FrequencyComponent s{Kind::Slab, (1u << a) | (1u << b), {a, b}, {radii.slab, radii.slab}};
          s.longAxis = g;
          s.innerRadius = radii.plane;
          s.radius[g] = planeSlabLong;
          out.push_back(s);
        }
  if (dims >= 3) {
    FrequencyComponent g{Kind::Generic, (1u << dims) - 1, {}, {}};
    for (int a = 0; a < dims; ++a) {
      g.axes.push_back(a);
      g.radius.push_back(radii.generic);
    }
    out.push_back(g);
    const int slab = std::min(radii.slab, radii.generic);
    if (radii.plane > radii.generic && slab >= 1)
      for (int j = 0; j < dims; ++j) {
        FrequencyComponent s = g;
        s.kind = Kind::Slab;
        s.longAxis = j;
        s.innerRadius = radii.generic;
        for (int a = 0; a < dims; ++a) s.radius[a] = a == j ? radii.plane : slab;
        out.push_back(s);
      }
  }
  return out;
}

}  // namespace anisamp
