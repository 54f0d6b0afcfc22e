// ccvt: capacity-constrained Voronoi tessellation (Balzer, Schlomer & Deussen 2009), 2D, on the
// torus. A uniform density is represented by capacity x N random points, dealt to the N sites in
// equal shares. Each round, for every pair of neighbouring sites, points are swapped between the
// two while a swap lowers the total squared toroidal distance (the two max-heaps of the paper);
// then every site moves to the toroidal centroid of its points. It stops after a round without
// swaps (the assignment is then stable for all neighbour pairs) or after maxIterations rounds.
// Every site keeps exactly `capacity` points throughout: capacities are equal by construction.
// Options: capacity (64), iterations (100).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "core/rng.h"
#include "core/torus.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

double dist2(const double* a, const double* b) {
  double dx = torusDelta(a[0], b[0]), dy = torusDelta(a[1], b[1]);
  return dx * dx + dy * dy;
}

// For each site, its k nearest other sites (toroidal), by brute force: O(n^2) per round, which
// is small beside the swaps for the few thousand sites CCVT is used with.
std::vector<std::pair<uint32_t, uint32_t>> neighbourPairs(const std::vector<double>& sites,
                                                          std::size_t k) {
  const std::size_t n = sites.size() / 2;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  std::vector<std::pair<double, uint32_t>> cand;
  for (uint32_t i = 0; i < n; ++i) {
    cand.clear();
    for (uint32_t j = 0; j < n; ++j)
      if (j != i) cand.push_back({dist2(&sites[2 * i], &sites[2 * j]), j});
    const std::size_t take = std::min(k, cand.size());
    std::partial_sort(cand.begin(), cand.begin() + take, cand.end());
    for (std::size_t t = 0; t < take; ++t) {
      uint32_t j = cand[t].second;
      pairs.push_back({std::min(i, j), std::max(i, j)});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace

CcvtResult runCcvt(std::size_t n, uint64_t seed, const CcvtOptions& o) {
  CcvtResult r;
  const std::size_t c = o.capacity, total = n * c;
  Rng rng(seed);
  r.sites.resize(2 * n);
  r.points.resize(2 * total);
  for (auto& v : r.sites) v = rng.uniform();
  for (auto& v : r.points) v = rng.uniform();
  std::vector<uint32_t> order = randomPermutation(uint32_t(total), rng);
  r.assignment.resize(total);
  std::vector<std::vector<uint32_t>> members(n);
  for (std::size_t t = 0; t < total; ++t) {
    r.assignment[order[t]] = uint32_t(t / c);
    members[t / c].push_back(order[t]);
  }
  using Entry = std::pair<double, uint32_t>;  // (gain of moving to the other site, slot)
  for (r.iterations = 0; r.iterations < o.maxIterations;) {
    ++r.iterations;
    bool swapped = false;
    for (auto [a, b] : neighbourPairs(r.sites, o.neighbours)) {
      const double* sa = &r.sites[2 * a];
      const double* sb = &r.sites[2 * b];
      std::priority_queue<Entry> ha, hb;
      for (uint32_t s = 0; s < members[a].size(); ++s) {
        const double* p = &r.points[2 * members[a][s]];
        ha.push({dist2(p, sa) - dist2(p, sb), s});
      }
      for (uint32_t s = 0; s < members[b].size(); ++s) {
        const double* p = &r.points[2 * members[b][s]];
        hb.push({dist2(p, sb) - dist2(p, sa), s});
      }
      while (!ha.empty() && !hb.empty() && ha.top().first + hb.top().first > 0) {
        uint32_t sa_slot = ha.top().second, sb_slot = hb.top().second;
        ha.pop();
        hb.pop();
        std::swap(members[a][sa_slot], members[b][sb_slot]);
        r.assignment[members[a][sa_slot]] = a;
        r.assignment[members[b][sb_slot]] = b;
        swapped = true;
      }
    }
    for (std::size_t s = 0; s < n; ++s) {  // toroidal centroid: mean offset from the site
      double mx = 0, my = 0;
      for (uint32_t p : members[s]) {
        mx += torusDelta(r.points[2 * p], r.sites[2 * s]);
        my += torusDelta(r.points[2 * p + 1], r.sites[2 * s + 1]);
      }
      r.sites[2 * s] = wrap01(r.sites[2 * s] + mx / double(c));
      r.sites[2 * s + 1] = wrap01(r.sites[2 * s + 1] + my / double(c));
    }
    if (!swapped) {
      r.converged = true;
      break;
    }
  }
  return r;
}

namespace {
class CcvtSampler final : public Sampler {
 public:
  explicit CcvtSampler(CcvtOptions o) : options_(o) {}
  std::string name() const override { return "ccvt"; }
  DimensionRange dimensions() const override { return {2, 2}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    CcvtResult r = runCcvt(n, seed, options_);
    std::copy(r.sites.begin(), r.sites.end(), out);
  }

 private:
  CcvtOptions options_;
};
}  // namespace

std::unique_ptr<Sampler> createCcvtSampler(const ParamSet& p) {
  CcvtOptions o;
  o.capacity = std::size_t(p.getInt("capacity", 64, 1, 100000));
  o.maxIterations = int(p.getInt("iterations", 100, 1, 100000));
  return std::make_unique<CcvtSampler>(o);
}

}  // namespace anisamp
