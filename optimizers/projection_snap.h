// Snapping a table's projections back onto its start's: after an optimization has shaped the
// joint structure of a 4D table (the XU, YV and XYUV spectra of defocus), its XY and UV
// projections are replaced by the start's exactly, each point taking the start's XY position
// matched to its own by a minimum-cost assignment (total squared distance on the torus), and
// likewise its UV position. Started from dofnet, the result's XY and UV are (0,m,2)-nets again
// (in-focus, pixel-only and lens-only integrands see the net), while which lens position goes
// with which pixel position follows the optimized table: its pairing carries the low-frequency
// joint structure, which a displacement of about half a point spacing keeps (docs/joint-study.md).
//
// The assignment is a minimum-cost flow (LEMON's network simplex) on the bipartite graph of each
// point's kCandidates nearest start positions (a grid search on the torus), doubled until a
// perfect assignment exists; it is optimal among those candidates, and with them the exact
// optimum whenever no point's optimal partner is farther than its candidates (a half-spacing
// move: far inside the 24 nearest). Costs are squared distances in units of the mean spacing,
// rounded to 1e-9 of a spacing squared. Deterministic (single-threaded, fixed order).
#pragma once
#include <cstdint>
#include <vector>

#include "core/point_set.h"

namespace anisamp {

constexpr int kSnapCandidates = 24;

// For each point i of `from` (n points, k coordinates each, row-major, on the torus), the index
// of the point of `to` it is assigned to: a permutation minimizing sum |from_i - to_perm(i)|^2
// (torus distances), as above. k in 1..4.
std::vector<uint32_t> torusAssignment(const double* from, const double* to, std::size_t n, int k);

struct SnapResult {
  std::size_t set = 0;
  std::vector<int> axes;
  double meanDisplacement = 0, maxDisplacement = 0;  // units of the mean spacing n^(-1/k)
};

// For every set and every group of axes (e.g. {0, 1} and {2, 3}), replaces the table's
// coordinates on those axes by the start's, matched by torusAssignment. `start` has the table's
// shape; InputError otherwise.
std::vector<SnapResult> snapProjections(PointSet& table, const PointSet& start,
                                        const std::vector<std::vector<int>>& groups);

}  // namespace anisamp
