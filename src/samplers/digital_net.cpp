#include "samplers/digital_net.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/rng.h"

namespace anisamp {

namespace {

// True when the rows (bit masks) are linearly independent over GF(2).
bool independent(const uint32_t* rows, int count) {
  uint32_t basis[32];
  int size = 0;
  for (int i = 0; i < count; ++i) {
    uint32_t r = rows[i];
    for (int b = 0; b < size; ++b) r = std::min(r, r ^ basis[b]);
    if (!r) return false;
    basis[size++] = r;
  }
  return true;
}

// Every composition k of `total` over `dims.size()` parts with k_j <= cap_j, calling visit(k);
// stops early when visit returns false. Returns false if stopped.
template <typename Visit>
bool compositions(const std::vector<int>& caps, int total, std::vector<int>& k, std::size_t at, Visit&& visit) {
  if (at + 1 == caps.size()) {
    if (total > caps[at]) return true;
    k[at] = total;
    return visit(k);
  }
  for (int v = std::min(total, caps[at]); v >= 0; --v) {
    k[at] = v;
    if (!compositions(caps, total - v, k, at + 1, visit)) return false;
  }
  return true;
}

// The rank condition for `dims` at quality t with only the first available[j] rows of matrix j
// (indexed by position in `dims`), over the compositions that use the newest row of dims[newest]
// (the others were checked before it existed; newest < 0: every composition). Independence
// passes to subsets, so only compositions of the largest reachable total need checking.
bool conditionHolds(const GeneratorMatrices& rows, const std::vector<int>& dims, int m, int t,
                    const std::vector<int>& available, int newest) {
  int reachable = 0;
  for (int a : available) reachable += a;
  const int target = std::min(m - t, reachable);
  if (target <= 0) return true;
  if (newest >= 0 && available[newest] == 0) return true;
  std::vector<int> k(dims.size());
  uint32_t stacked[32];
  const uint32_t mask = m == 32 ? ~0u : (1u << m) - 1u;
  return compositions(available, target, k, 0, [&](const std::vector<int>& parts) {
    if (newest >= 0 && parts[newest] != available[newest]) return true;
    int count = 0;
    for (std::size_t j = 0; j < dims.size(); ++j)
      for (int r = 0; r < parts[j]; ++r) stacked[count++] = rows[dims[j]][r] & mask;
    return independent(stacked, count);
  });
}

}  // namespace

int digitalNetTValue(const GeneratorMatrices& rows, const std::vector<int>& dims, int m) {
  const std::vector<int> full(dims.size(), m);
  for (int t = 0; t < m; ++t)
    if (conditionHolds(rows, dims, m, t, full, -1)) return t;
  return m;
}

uint32_t digitalNetCoordinate(const GeneratorMatrices& rows, int j, uint32_t i) {
  uint32_t v = 0;
  const auto& c = rows[j];
  for (std::size_t r = 0; r < c.size(); ++r) v |= uint32_t(__builtin_parity(c[r] & i)) << (31 - r);
  return v;
}

bool meetsRequirements(const GeneratorMatrices& rows, const DigitalNetRequirements& req, int m) {
  if (int(rows.size()) != req.dims || m < 1 || m > 32) return false;
  for (const auto& r : rows)
    if (int(r.size()) < m) return false;
  const uint32_t mask = m == 32 ? ~0u : (1u << m) - 1u;
  for (const auto& [j, given] : req.fixedRows) {
    if (j < 0 || j >= req.dims || int(given.size()) < m) return false;
    for (int q = 0; q < m; ++q)
      if ((rows[j][q] & mask) != (given[q] & mask)) return false;
  }
  const auto holds = [&](const std::vector<int>& dims, int t) {
    return conditionHolds(rows, dims, m, t, std::vector<int>(dims.size(), m), -1);
  };
  for (int a = 0; a < req.dims; ++a)
    for (int b = a + 1; b < req.dims; ++b) {
      const bool zero = std::find(req.zeroPairs.begin(), req.zeroPairs.end(), std::make_pair(a, b)) != req.zeroPairs.end();
      if (!holds({a, b}, zero ? 0 : req.pairT)) return false;
    }
  std::vector<int> all(req.dims);
  for (int j = 0; j < req.dims; ++j) all[j] = j;
  return req.dims <= 2 || holds(all, req.netT);
}

GeneratorMatrices searchDigitalNet(int m, const DigitalNetRequirements& req, uint64_t seed) {
  if (m < 1 || m > 32 || req.dims < 1) throw std::invalid_argument("searchDigitalNet: bad size");
  std::vector<const std::vector<uint32_t>*> fixed(std::size_t(req.dims), nullptr);
  for (const auto& [j, given] : req.fixedRows) {
    if (j < 0 || j >= req.dims || int(given.size()) < m)
      throw std::invalid_argument("searchDigitalNet: fixed rows of dimension " + std::to_string(j) + " do not fit");
    fixed[std::size_t(j)] = &given;
  }
  GeneratorMatrices rows(req.dims);
  std::vector<std::vector<int>> otherPairs;
  for (int a = 0; a < req.dims; ++a)
    for (int b = a + 1; b < req.dims; ++b)
      if (std::find(req.zeroPairs.begin(), req.zeroPairs.end(), std::make_pair(a, b)) == req.zeroPairs.end())
        otherPairs.push_back({a, b});
  std::vector<int> all(req.dims);
  for (int j = 0; j < req.dims; ++j) all[j] = j;
  // Conditions that involve dimension j: (dims, t) with j's position in dims.
  struct Condition {
    std::vector<int> dims;
    int t;
  };
  std::vector<Condition> conditions;
  for (const auto& [a, b] : req.zeroPairs) conditions.push_back({{a, b}, 0});
  for (const auto& p : otherPairs) conditions.push_back({p, req.pairT});
  if (req.dims > 2) conditions.push_back({all, req.netT});
  Rng rng(seed, uint64_t(m));
  const uint32_t mask = m == 32 ? ~0u : (1u << m) - 1u;
  // Row r of dimension j is drawn after rows 0..r of dimensions < j and rows 0..r-1 of the rest:
  // it must pass every condition that uses it, given what exists. Fixed dimensions exist whole
  // from the start (so a searched row meets all of their rows at once, not a late row that no
  // longer fits). Up to kTriesPerEntry draws per entry; a row that fails kRowRestarts times from
  // its first dimension backtracks one row.
  for (int j = 0; j < req.dims; ++j)
    if (fixed[std::size_t(j)])
      for (int q = 0; q < m; ++q) rows[j].push_back((*fixed[std::size_t(j)])[std::size_t(q)] & mask);
  constexpr int kTriesPerEntry = 256, kRowRestarts = 64;
  const long budget = 50000000;
  long attempts = 0;
  std::vector<int> restarts(m, 0);
  auto accepts = [&](int r, int j) {
    for (const auto& c : conditions) {
      const auto at = std::find(c.dims.begin(), c.dims.end(), j);
      if (at == c.dims.end()) continue;
      std::vector<int> available(c.dims.size());
      for (std::size_t q = 0; q < c.dims.size(); ++q)
        available[q] = fixed[std::size_t(c.dims[q])] ? m : c.dims[q] <= j ? r + 1 : r;
      if (!conditionHolds(rows, c.dims, m, c.t, available, int(at - c.dims.begin()))) return false;
    }
    return true;
  };
  int r = 0;
  while (r < m) {
    bool rowDone = true;
    for (int j = 0; j < req.dims && rowDone; ++j) {
      if (fixed[std::size_t(j)]) continue;
      rows[j].push_back(0);
      bool found = false;
      for (int k = 0; k < kTriesPerEntry && !found; ++k) {
        if (++attempts > budget)
          throw std::runtime_error("searchDigitalNet: attempt budget exhausted at m = " + std::to_string(m));
        rows[j][r] = rng.next32() & mask;
        found = accepts(r, j);
      }
      if (!found) {
        for (int q = 0; q <= j; ++q)
          if (!fixed[std::size_t(q)]) rows[q].pop_back();
        rowDone = false;
      }
    }
    if (rowDone) {
      ++r;
      if (r < m) restarts[r] = 0;
      continue;
    }
    if (++restarts[r] < kRowRestarts) continue;
    // Row r cannot be completed on top of rows 0..r-1: drop row r - 1 and redraw it.
    if (r == 0) throw std::runtime_error("searchDigitalNet: no net found for m = " + std::to_string(m));
    --r;
    for (int j = 0; j < req.dims; ++j)
      if (!fixed[std::size_t(j)]) rows[j].pop_back();
  }
  return rows;
}

}  // namespace anisamp
