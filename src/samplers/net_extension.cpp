#include "samplers/net_extension.h"

#include <algorithm>
#include <functional>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace anisamp {

namespace {

// The dependencies among `rows` (bit masks): a basis of the subsets (bit masks over the rows'
// positions) whose XOR is 0.
std::vector<uint64_t> dependencies(const std::vector<uint32_t>& rows) {
  struct Reduced {
    uint32_t value;
    uint64_t combination;
  };
  std::vector<Reduced> basis;
  std::vector<uint64_t> found;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Reduced r{rows[i], uint64_t(1) << i};
    for (const Reduced& b : basis)
      if ((r.value ^ b.value) < r.value) {
        r.value ^= b.value;
        r.combination ^= b.combination;
      }
    if (r.value == 0) {
      found.push_back(r.combination);
      continue;
    }
    basis.push_back(r);
    // Descending leading bits, so that one pass reduces fully.
    std::sort(basis.begin(), basis.end(), [](const Reduced& a, const Reduced& b) { return a.value > b.value; });
  }
  return found;
}

const std::vector<uint32_t>* fixedRowsOf(const DigitalNetRequirements& req, int j) {
  for (const auto& [d, given] : req.fixedRows)
    if (d == j) return &given;
  return nullptr;
}

}  // namespace

NetExtensionSpace::NetExtensionSpace(const GeneratorMatrices& base, int m, const DigitalNetRequirements& req)
    : m_(m), req_(req) {
  if (m < 2 || m > 32) throw InputError("net extension: m = " + std::to_string(m) + " is not in 2..32");
  if (int(base.size()) != req.dims)
    throw InputError("net extension: the base has " + std::to_string(base.size()) + " matrices, the requirements " +
                     std::to_string(req.dims));
  const uint32_t oldMask = (uint32_t(1) << (m - 1)) - 1u;
  base_.assign(std::size_t(req.dims), {});
  for (int j = 0; j < req.dims; ++j) {
    const std::vector<uint32_t>* fixed = fixedRowsOf(req, j);
    if (fixed) {
      if (int(fixed->size()) < m)
        throw InputError("net extension: dimension " + std::to_string(j) + " has fewer than m fixed rows");
      base_[std::size_t(j)].assign(fixed->begin(), fixed->begin() + m);
      continue;
    }
    if (int(base[std::size_t(j)].size()) < m - 1)
      throw InputError("net extension: dimension " + std::to_string(j) + " of the base has fewer than " +
                       std::to_string(m - 1) + " rows");
    for (int r = 0; r < m - 1; ++r) base_[std::size_t(j)].push_back(base[std::size_t(j)][std::size_t(r)] & oldMask);
    searched_.push_back(j);
    for (int r = 0; r < m - 1; ++r) variables_.emplace_back(j, r);
  }
  newRowBits_ = int(searched_.size()) * m;
  const auto variableOf = [&](int j, int r) {
    const auto at = std::find(variables_.begin(), variables_.end(), std::make_pair(j, r));
    return at == variables_.end() ? -1 : int(at - variables_.begin());
  };
  const std::size_t nv = variables_.size();
  // Every rank condition of req at m whose rows all exist in the base (none is a new row m-1): a
  // set of rows that must be independent over m columns. Their old columns have a kernel K; the
  // set is independent iff every nonzero combination in K has new-column parity 1, so K must
  // have dimension <= 1, and one dependency is one parity equation.
  struct Condition {
    std::vector<int> dims;
    int t;
  };
  std::vector<Condition> conditions;
  for (int a = 0; a < req.dims; ++a)
    for (int b = a + 1; b < req.dims; ++b) {
      const bool zero = std::find(req.zeroPairs.begin(), req.zeroPairs.end(), std::make_pair(a, b)) != req.zeroPairs.end();
      conditions.push_back({{a, b}, zero ? 0 : req.pairT});
    }
  if (req.dims > 2) {
    std::vector<int> all(std::size_t(req.dims));
    for (int j = 0; j < req.dims; ++j) all[std::size_t(j)] = j;
    conditions.push_back({all, req.netT});
  }
  std::vector<Bits> equations;
  for (const Condition& c : conditions) {
    const int total = m - c.t;
    if (total <= 0) continue;
    std::vector<int> parts(c.dims.size(), 0);
    // Compositions of `total` over c.dims with every part <= m - 1 (rows that exist).
    std::function<void(std::size_t, int)> visit = [&](std::size_t at, int left) {
      if (at + 1 == parts.size()) {
        if (left > m - 1) return;
        parts[at] = left;
      } else {
        for (int v = std::min(left, m - 1); v >= 0; --v) {
          parts[at] = v;
          visit(at + 1, left - v);
        }
        return;
      }
      std::vector<std::pair<int, int>> stacked;
      for (std::size_t q = 0; q < parts.size(); ++q)
        for (int r = 0; r < parts[q]; ++r) stacked.emplace_back(c.dims[q], r);
      std::vector<uint32_t> known;
      for (const auto& [j, r] : stacked) known.push_back(base_[std::size_t(j)][std::size_t(r)] & oldMask);
      const std::vector<uint64_t> deps = dependencies(known);
      if (deps.empty()) return;  // independent on the old columns already
      if (deps.size() > 1) {
        std::string dims;
        for (int j : c.dims) dims += (dims.empty() ? "" : ", ") + std::to_string(j);
        throw InputError("net extension: the base's projection (" + dims + ") is not a (" + std::to_string(c.t) + "," +
                         std::to_string(m - 1) + "," + std::to_string(c.dims.size()) + ")-net");
      }
      Bits eq(nv + 1, 0);
      eq[nv] = 1;  // the dependency's new-column bits must sum to 1
      for (std::size_t i = 0; i < stacked.size(); ++i) {
        if (!((deps[0] >> i) & 1u)) continue;
        const auto [j, r] = stacked[i];
        const int v = variableOf(j, r);
        if (v >= 0) eq[std::size_t(v)] ^= 1;
        else eq[nv] ^= uint8_t((base_[std::size_t(j)][std::size_t(r)] >> (m - 1)) & 1u);  // a fixed row's bit
      }
      equations.push_back(std::move(eq));
    };
    visit(0, total);
  }
  // Reduced row echelon form over GF(2).
  std::vector<int> pivotColumn;
  std::size_t rank = 0;
  for (std::size_t c = 0; c < nv && rank < equations.size(); ++c) {
    std::size_t p = rank;
    while (p < equations.size() && !equations[p][c]) ++p;
    if (p == equations.size()) continue;
    std::swap(equations[p], equations[rank]);
    for (std::size_t i = 0; i < equations.size(); ++i)
      if (i != rank && equations[i][c])
        for (std::size_t k = c; k <= nv; ++k) equations[i][k] ^= equations[rank][k];
    pivotColumn.push_back(int(c));
    ++rank;
  }
  solvable_ = true;
  for (std::size_t i = rank; i < equations.size(); ++i)
    if (equations[i][nv]) solvable_ = false;  // 0 = 1
  if (!solvable_) return;
  particular_.assign(nv, 0);
  for (std::size_t i = 0; i < rank; ++i) particular_[std::size_t(pivotColumn[i])] = equations[i][nv];
  for (std::size_t f = 0; f < nv; ++f) {
    if (std::find(pivotColumn.begin(), pivotColumn.end(), int(f)) != pivotColumn.end()) continue;
    Bits k(nv, 0);
    k[f] = 1;
    for (std::size_t i = 0; i < rank; ++i) k[std::size_t(pivotColumn[i])] = equations[i][f];
    kernel_.push_back(std::move(k));
  }
}

GeneratorMatrices NetExtensionSpace::build(const std::vector<uint8_t>& bits) const {
  if (!solvable_) throw InternalError("net extension: build on an unsolvable system");
  if (int(bits.size()) != freeBits())
    throw InternalError("net extension: " + std::to_string(bits.size()) + " bits for " + std::to_string(freeBits()));
  Bits column = particular_;
  for (std::size_t k = 0; k < kernel_.size(); ++k)
    if (bits[k])
      for (std::size_t v = 0; v < column.size(); ++v) column[v] ^= kernel_[k][v];
  GeneratorMatrices rows = base_;
  for (std::size_t v = 0; v < variables_.size(); ++v)
    if (column[v]) rows[std::size_t(variables_[v].first)][std::size_t(variables_[v].second)] |= uint32_t(1) << (m_ - 1);
  std::size_t at = kernel_.size();
  for (int j : searched_) {
    uint32_t row = 0;
    for (int b = 0; b < m_; ++b) row |= uint32_t(bits[at++] & 1u) << b;
    rows[std::size_t(j)].push_back(row);
  }
  return rows;
}

GeneratorMatrices extendDigitalNet(const GeneratorMatrices& base, int m, const DigitalNetRequirements& req,
                                   uint64_t seed, int attempts) {
  const NetExtensionSpace space(base, m, req);
  if (!space.solvable())
    throw InputError("net extension: no matrices for 2^" + std::to_string(m) +
                     " points keep the base's first points and meet the requirements (their parity conditions on the "
                     "new column contradict each other)");
  Rng rng(seed, uint64_t(m) * 0x51edu + 0x7u);
  std::vector<uint8_t> bits(std::size_t(space.freeBits()));
  for (int i = 0; i < attempts; ++i) {
    for (auto& b : bits) b = uint8_t(rng.next32() & 1u);
    GeneratorMatrices rows = space.build(bits);
    if (meetsRequirements(rows, req, m)) return rows;
  }
  throw InputError("net extension: " + std::to_string(attempts) + " random extensions to 2^" + std::to_string(m) +
                   " points met the conditions on the new column but none the conditions on the new rows");
}

}  // namespace anisamp
