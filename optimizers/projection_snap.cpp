#include "optimizers/projection_snap.h"

#include <lemon/network_simplex.h>
#include <lemon/smart_graph.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/torus.h"

namespace anisamp {

namespace {

double torusDistance2(const double* a, const double* b, int k) {
  double d2 = 0;
  for (int j = 0; j < k; ++j) {
    double d = std::abs(a[j] - b[j]);
    d = std::min(d, 1.0 - d);
    d2 += d * d;
  }
  return d2;
}

// The `count` nearest points of `to` to each point of `from` (torus), by a grid of about two
// points per cell searched in growing shells until the count is certain.
std::vector<uint32_t> nearestCandidates(const double* from, const double* to, std::size_t n, int k, int count) {
  const int g = std::max(1, int(std::floor(std::pow(double(n) / 2.0, 1.0 / k))));
  std::size_t cells = 1;
  for (int j = 0; j < k; ++j) cells *= std::size_t(g);
  auto cellOf = [&](const double* p, int* c) {
    for (int j = 0; j < k; ++j) c[j] = std::min(g - 1, int(wrap01(p[j]) * g));
  };
  std::vector<std::vector<uint32_t>> grid(cells);
  int c[4];
  for (std::size_t i = 0; i < n; ++i) {
    cellOf(to + i * k, c);
    std::size_t idx = 0;
    for (int j = k - 1; j >= 0; --j) idx = idx * g + std::size_t(c[j]);
    grid[idx].push_back(uint32_t(i));
  }
  std::vector<uint32_t> out(n * std::size_t(count));
  std::vector<std::pair<double, uint32_t>> found;
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = from + i * k;
    cellOf(p, c);
    // Shell r covers cells within r of p's cell; every point outside it is farther than
    // r / g (minus nothing: p lies inside its own cell), so once `count` points lie within
    // r / g the search can stop.
    for (int r = 1;; ++r) {
      found.clear();
      const int side = std::min(g, 2 * r + 1);
      int off[4] = {0, 0, 0, 0};
      const std::size_t visits = std::size_t(std::pow(double(side), k) + 0.5);
      for (std::size_t v = 0; v < visits; ++v) {
        std::size_t rest = v, idx = 0;
        for (int j = 0; j < k; ++j) {
          off[j] = int(rest % side) - (side == g ? 0 : r);
          rest /= side;
        }
        for (int j = k - 1; j >= 0; --j) {
          const int cj = side == g ? off[j] : ((c[j] + off[j]) % g + g) % g;
          idx = idx * g + std::size_t(cj);
        }
        for (uint32_t t : grid[idx]) found.push_back({torusDistance2(p, to + std::size_t(t) * k, k), t});
      }
      const double certain = double(r) / g;
      std::size_t within = 0;
      for (const auto& f : found) within += f.first <= certain * certain;
      if (within >= std::size_t(count) || side == g) {
        const std::size_t keep = std::min<std::size_t>(count, found.size());
        std::partial_sort(found.begin(), found.begin() + keep, found.end());
        for (std::size_t q = 0; q < std::size_t(count); ++q)
          out[i * count + q] = found[std::min(q, keep - 1)].second;
        break;
      }
    }
  }
  return out;
}

}  // namespace

std::vector<uint32_t> torusAssignment(const double* from, const double* to, std::size_t n, int k) {
  if (k < 1 || k > 4) throw InputError("torus assignment: 1 to 4 coordinates per point, not " + std::to_string(k));
  if (n == 0) return {};
  if (n >= (std::size_t(1) << 31)) throw InputError("torus assignment: too many points");
  const double spacing2 = std::pow(double(n), -2.0 / k);
  for (int count = std::min<std::size_t>(kSnapCandidates, n);; count = int(std::min<std::size_t>(2 * count, n))) {
    const std::vector<uint32_t> candidates = nearestCandidates(from, to, n, k, count);
    lemon::SmartDigraph graph;
    graph.reserveNode(int(2 * n));
    graph.reserveArc(int(n * count));
    std::vector<lemon::SmartDigraph::Node> sources(n), targets(n);
    for (std::size_t i = 0; i < n; ++i) sources[i] = graph.addNode();
    for (std::size_t i = 0; i < n; ++i) targets[i] = graph.addNode();
    lemon::SmartDigraph::ArcMap<long long> cost(graph);
    lemon::SmartDigraph::NodeMap<int> supply(graph);
    for (std::size_t i = 0; i < n; ++i) {
      supply[sources[i]] = 1;
      supply[targets[i]] = -1;
    }
    std::vector<lemon::SmartDigraph::Arc> arcs;
    arcs.reserve(n * count);
    for (std::size_t i = 0; i < n; ++i) {
      uint32_t previous = UINT32_MAX;
      for (int q = 0; q < count; ++q) {
        const uint32_t t = candidates[i * count + q];
        if (t == previous) continue;  // fewer than `count` distinct candidates (tiny n)
        previous = t;
        const auto arc = graph.addArc(sources[i], targets[t]);
        cost[arc] = std::llround(torusDistance2(from + i * k, to + std::size_t(t) * k, k) / spacing2 * 1e9);
        arcs.push_back(arc);
      }
    }
    lemon::NetworkSimplex<lemon::SmartDigraph, int, long long> simplex(graph);
    simplex.costMap(cost).supplyMap(supply);
    if (simplex.run() == lemon::NetworkSimplex<lemon::SmartDigraph, int, long long>::OPTIMAL) {
      std::vector<uint32_t> assigned(n, UINT32_MAX);
      for (const auto& arc : arcs)
        if (simplex.flow(arc) > 0) assigned[std::size_t(graph.id(graph.source(arc)))] =
                                        uint32_t(graph.id(graph.target(arc)) - int(n));
      return assigned;
    }
    if (std::size_t(count) == n) throw std::runtime_error("torus assignment: no perfect assignment on a complete graph");
  }
}

std::vector<SnapResult> snapProjections(PointSet& table, const PointSet& start, const std::vector<std::vector<int>>& groups) {
  if (table.sets() != start.sets() || table.points() != start.points() || table.dims() != start.dims())
    throw InputError("snap: the start holds " + start.describe() + ", the table " + table.describe());
  const std::size_t n = table.points(), d = table.dims();
  std::vector<SnapResult> results;
  for (std::size_t s = 0; s < table.sets(); ++s) {
    for (const std::vector<int>& axes : groups) {
      const int k = int(axes.size());
      for (int a : axes)
        if (a < 0 || std::size_t(a) >= d) throw InputError("snap: axis " + std::to_string(a) + " of " + std::to_string(d) + "D points");
      std::vector<double> from(n * k), to(n * k);
      for (std::size_t i = 0; i < n; ++i)
        for (int j = 0; j < k; ++j) {
          from[i * k + j] = wrap01(table.at(s, i, axes[j]));
          to[i * k + j] = start.at(s, i, axes[j]);
        }
      const std::vector<uint32_t> assigned = torusAssignment(from.data(), to.data(), n, k);
      SnapResult r;
      r.set = s;
      r.axes = axes;
      const double spacing = std::pow(double(n), -1.0 / k);
      for (std::size_t i = 0; i < n; ++i) {
        const double dist = std::sqrt(torusDistance2(&from[i * k], &to[std::size_t(assigned[i]) * k], k)) / spacing;
        r.meanDisplacement += dist / double(n);
        r.maxDisplacement = std::max(r.maxDisplacement, dist);
        for (int j = 0; j < k; ++j) table.at(s, i, axes[j]) = to[std::size_t(assigned[i]) * k + j];
      }
      results.push_back(r);
    }
  }
  return results;
}

}  // namespace anisamp
