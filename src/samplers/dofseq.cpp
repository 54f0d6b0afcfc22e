// dofseq's matrices (dofseq.h) and the sampler that draws its first N points, Owen-scrambled.
//
// Parameters: columns = sobol (default: sobolDofSequence, Owen-scrambled Sobol' in this form, to
// 2^20 points) or FILE.json (a design-seq report); randomize = owen (default), owen-cp, owen-xor (with scramble), xor, cp or none.
// N up to 2^maxLog2 of the sequence; any N is the first N points (a net when N is a power of
// two: U1, U2 and P are upper triangular, so the rows past k add nothing to the first 2^k).
// No designed sequence ships: none that design-seq found beats Sobol' (docs/net-design.md).
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/json_keys.h"
#include "samplers/dofseq.h"
#include "samplers/randomization.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

constexpr int kMaxSobolLog2 = 20;  // columns=sobol: as many points as dofnet's nets

// Rows of an m x m matrix product A B over GF(2) (rows as masks over columns).
std::vector<uint32_t> multiply(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  std::vector<uint32_t> out(a.size(), 0);
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t k = 0; k < b.size(); ++k)
      if ((a[r] >> k) & 1u) out[r] ^= b[k];
  return out;
}

class DofSeqSampler final : public Sampler {
 public:
  DofSeqSampler(DigitalRandomization r, DofSequence seq, std::string source)
      : randomization_(r), seq_(std::move(seq)), source_(std::move(source)) {}
  std::string name() const override { return "dofseq"; }
  DimensionRange dimensions() const override { return {4, 4}; }
  bool randomizedDigitally() const override {
    return scramblesDigits(randomization_.kind);
  }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (n > (std::size_t(1) << seq_.maxLog2()))
      throw InputError("sampler dofseq: columns=" + source_ + " has 2^" + std::to_string(seq_.maxLog2()) +
                           " points; " + std::to_string(n) + " asked",
                       "columns");
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    int m = 0;
    while ((std::size_t(1) << m) < n) ++m;
    const GeneratorMatrices rows = dofSequenceMatrices(seq_, m);
    writeDigitalPoints(n, d, seed, randomization_,
                       [&](std::size_t k, int j) { return digitalNetCoordinate(rows, j, uint32_t(k)); }, out);
  }

 private:
  DigitalRandomization randomization_;
  DofSequence seq_;
  std::string source_;
};

}  // namespace

GeneratorMatrices dofSequenceMatrices(const DofSequence& seq, int m) {
  if (m < 0 || m > seq.maxLog2() || int(seq.columns.size()) != dofSequenceMatrixCount(seq.form))
    throw InternalError("dofSequenceMatrices: m = " + std::to_string(m) + " of a sequence of 2^" +
                        std::to_string(seq.maxLog2()) + " points with " + std::to_string(seq.columns.size()) +
                        " designed matrices");
  std::vector<uint32_t> identity(static_cast<std::size_t>(m), 0u);
  for (int r = 0; r < m; ++r) identity[std::size_t(r)] = uint32_t(1) << r;
  std::vector<std::vector<uint32_t>> upper;
  for (const std::vector<uint32_t>& cols : seq.columns) {
    std::vector<uint32_t> rows(static_cast<std::size_t>(m), 0u);
    for (int r = 0; r < m; ++r) {
      uint32_t row = uint32_t(1) << r;
      for (int c = r + 1; c < m; ++c) row |= ((cols[std::size_t(c)] >> r) & 1u) << c;
      rows[std::size_t(r)] = row;
    }
    upper.push_back(std::move(rows));
  }
  const std::vector<uint32_t> pascal = m > 0 ? sobolGeneratorRows(1, m) : std::vector<uint32_t>{};
  if (seq.form == DofSequenceForm::SobolXY) return {identity, pascal, upper[0], upper[1]};
  return {identity, upper[0], pascal, multiply(pascal, upper[0])};
}

int dofSequenceMatrixCount(DofSequenceForm form) { return form == DofSequenceForm::SobolXY ? 2 : 1; }

DofSequenceForm parseDofSequenceForm(const std::string& name) {
  if (name == "sobol-xy") return DofSequenceForm::SobolXY;
  if (name == "defocus-pairs") return DofSequenceForm::DefocusPairs;
  throw InputError("form '" + name + "': expected sobol-xy or defocus-pairs", "form");
}

const char* dofSequenceFormName(DofSequenceForm form) {
  return form == DofSequenceForm::SobolXY ? "sobol-xy" : "defocus-pairs";
}

DofSequence sobolDofSequence(int m) {
  DofSequence seq;
  seq.form = DofSequenceForm::SobolXY;
  for (int dim : {2, 3}) {
    // Row operations that add row r to the rows below it leave S = L U's upper factor U.
    std::vector<uint32_t> rows = sobolGeneratorRows(dim, m);
    for (int r = 0; r < m; ++r) {
      if (!((rows[std::size_t(r)] >> r) & 1u))
        throw InternalError("sobolDofSequence: Sobol's matrix " + std::to_string(dim) + " has a singular leading block");
      for (int j = r + 1; j < m; ++j)
        if ((rows[std::size_t(j)] >> r) & 1u) rows[std::size_t(j)] ^= rows[std::size_t(r)];
    }
    std::vector<uint32_t> cols(std::size_t(m), 0u);
    for (int c = 0; c < m; ++c)
      for (int r = 0; r < c; ++r) cols[std::size_t(c)] |= ((rows[std::size_t(r)] >> c) & 1u) << r;
    seq.columns.push_back(std::move(cols));
  }
  return seq;
}

DofSequence readDofSequenceReport(const std::string& path) {
  const nlohmann::json j = readJsonFile(path, "columns=" + path, "columns");
  if (!j.is_object() || !j.contains("form") || !j["form"].is_string() || !j.contains("columns"))
    throw InputError("columns=" + path + ": not a design-seq report (needs keys form and columns)", "columns");
  DofSequence seq;
  try {
    seq.form = parseDofSequenceForm(j["form"].get<std::string>());
  } catch (const InputError& e) {
    throw InputError("columns=" + path + ": key " + e.what(), "columns");
  }
  try {
    seq.columns = j["columns"].get<std::vector<std::vector<uint32_t>>>();
  } catch (const nlohmann::json::exception&) {
    throw InputError("columns=" + path + ": key columns is not lists of unsigned integers", "columns");
  }
  const int count = dofSequenceMatrixCount(seq.form);
  if (int(seq.columns.size()) != count)
    throw InputError("columns=" + path + ": key columns has " + std::to_string(seq.columns.size()) + " lists; form " +
                         dofSequenceFormName(seq.form) + " designs " + std::to_string(count),
                     "columns");
  for (const auto& cols : seq.columns) {
    if (cols.empty() || cols.size() > 20 || cols.size() != seq.columns[0].size())
      throw InputError("columns=" + path + ": key columns: lists of 1..20 entries, all of one length, expected",
                       "columns");
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (cols[c] >> c)
        throw InputError("columns=" + path + ": key columns: entry " + std::to_string(c) +
                             " has bits on or below the diagonal (must be below 2^" + std::to_string(c) + ")",
                         "columns");
  }
  return seq;
}

std::unique_ptr<Sampler> createDofSeqSampler(const ParamSet& p) {
  const DigitalRandomization r = readDigitalRandomization(p, "owen");
  const std::string columns = p.getString("columns", "sobol");
  if (columns == "sobol") return std::make_unique<DofSeqSampler>(r, sobolDofSequence(kMaxSobolLog2), columns);
  if (columns.size() > 5 && columns.compare(columns.size() - 5, 5, ".json") == 0)
    return std::make_unique<DofSeqSampler>(r, readDofSequenceReport(columns), columns);
  throw InputError("columns '" + columns + "': expected sobol or a design-seq report FILE.json", "columns");
}

}  // namespace anisamp
