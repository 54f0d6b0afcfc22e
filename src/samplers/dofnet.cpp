// dofnet: a 4D base-2 digital net for depth of field, from a generator-matrix search
// (digital_net.h). Its XY (pixel), UV (lens), XU and YV (the defocus projections, where a
// defocused texture's energy lies) projections are (0,m,2)-nets: every elementary interval of
// area 1/N in each of them holds exactly one point; the other two projections (XV, YU) have
// t <= 1 and the whole 4D set t <= 2, which keeps it away from the trivial answer (reusing
// matrices makes the four projections nets but puts the points on a 2D surface). For
// comparison, Sobol's first four dimensions are (0,m,2) in XY only and a 4D net of t = 3.
//
// Where the matrices come from (`matrices`):
//   designed  the table shipped for m (dofnet_designed.cpp): matrices designed by the exact
//             Owen-scrambled variance against Sobol' on the exact defocus panel, and for
//             m = 8..15 its occluder stand-ins too (`anisamp design-net`, docs/net-design.md);
//             an error for an m without one.
//   FILE.json the matrices of a design-net report (its own m only).
//   K         the seeded search: found at first use for each m (milliseconds up to m = 20)
//             with seed K, so a table is reproducible from its spec alone.
//   seeded    the seed chosen per m (below), for every m: what auto was before designed tables.
//   auto      (default) the designed table where one exists, else the seed chosen per m
//             against Owen-scrambled Sobol' on the evaluation battery (defaultMatrixSeed below;
//             seed 3, better than the old default 1 at m = 8, 10, 12, 14, 16 on trials no choice
//             saw, was weak at the odd m in between, docs/net-validation.md).
// The realization seed only drives the randomization. `xy=sobol` fixes x and y to Sobol's first two
// matrices (van der Corput and Pascal) and searches u and v only: the XY projection is then
// Sobol's own (Owen-scrambled, the same distribution as Owen-scrambled Sobol's XY), so an
// in-focus or XY-only integrand sees exactly what it sees with Sobol'; `xy=search` (default)
// searches all four. N = 2^m gives the net; any other N takes the
// first N points of the net of the next power of two (not a net: use powers of two).
// randomize: auto (default) is owen-xor with the chosen scramble where the designed matrices
// have one for m (N = 256 .. 4096: one Owen scramble chosen by exact variance among 2048,
// XORed afresh per realization, dofnet_scrambles.cpp, docs/scramble-choice.md), else owen
// (nested uniform scrambling keeps every t-value, and it is how the net is meant to be used);
// owen-cp (owen, then one shift: randomization.h), owen-xor with scramble=SEED (one fixed
// scramble XORed per realization) or scramble=chosen (the chosen one, an error where there is
// none), xor, cp or none. Either way each realization keeps every net of the matrices. m <= 20
// (N <= 1048576).
#include <map>
#include <nlohmann/json.hpp>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <string>

#include "core/error.h"
#include "io/json_keys.h"
#include "core/rng.h"
#include "samplers/digital_net.h"
#include "samplers/dofnet.h"
#include "samplers/randomization.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

// `matrices=auto`: the seed is defaultMatrixSeed(m) of the size generated.
constexpr int64_t kAutoMatrixSeed = -1;
// `matrices=designed`: designedDofNetMatrices(m) (an error for an m without a table).
constexpr int64_t kDesignedMatrices = -2;
// `matrices=FILE.json`: the matrices of a design-net report.
constexpr int64_t kFileMatrices = -3;
// `matrices=seeded`: defaultMatrixSeed(m), what auto is where no designed table exists.
constexpr int64_t kSeededMatrices = -4;

constexpr int kMaxLog2 = 20;

int ceilLog2(std::size_t n) {
  int m = 0;
  while ((std::size_t(1) << m) < n) ++m;
  return m;
}

// How the scramble is picked: as given; auto (the default), the chosen scramble XORed
// (owen-xor) where the designed matrices have one for m, else Owen; chosen (owen-xor with
// scramble=chosen), the chosen scramble or an error.
enum class ScramblePick { Given, Auto, Chosen };

class DofNetSampler final : public Sampler {
 public:
  DofNetSampler(DigitalRandomization r, ScramblePick pick, int64_t matrixSeed, bool sobolXY)
      : randomization_(r), pick_(pick), matrixSeed_(matrixSeed), sobolXY_(sobolXY) {}
  // Matrices from a design report: only its 2^m points (or a prefix of them).
  DofNetSampler(DigitalRandomization r, ScramblePick pick, std::string path, int m, GeneratorMatrices rows)
      : randomization_(r), pick_(pick), matrixSeed_(kFileMatrices), sobolXY_(false), file_(std::move(path)), fileM_(m),
        fileRows_(std::move(rows)) {}
  bool randomizedDigitally() const override {
    return scramblesDigits(randomization_.kind);
  }
  std::string name() const override { return "dofnet"; }
  DimensionRange dimensions() const override { return {4, 4}; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (n > (std::size_t(1) << kMaxLog2))
      throw InputError("sampler dofnet: at most 2^" + std::to_string(kMaxLog2) + " points (got " +
                       std::to_string(n) + ")");
    if (matrixSeed_ == kFileMatrices && ceilLog2(n) != fileM_)
      throw InputError("sampler dofnet: matrices=" + file_ + " is a net of 2^" + std::to_string(fileM_) + " points; " +
                           std::to_string(n) + " points need m = " + std::to_string(ceilLog2(n)),
                       "matrices");
    uint64_t chosen = 0;
    if (pick_ == ScramblePick::Chosen && !chosenScrambleFor(ceilLog2(n), chosen)) {
      std::string sizes;
      for (int m : chosenDofNetScrambleSizes()) sizes += (sizes.empty() ? "" : ", ") + std::to_string(std::size_t(1) << m);
      throw InputError("sampler dofnet: scramble=chosen has no scramble for " + std::to_string(n) + " points with these "
                           "matrices (chosen for the designed matrices at " + sizes + " points)",
                       "scramble");
    }
    if (matrixSeed_ == kDesignedMatrices && !designedDofNetMatrices(ceilLog2(n))) {
      std::string sizes;
      for (int m : designedDofNetSizes()) sizes += (sizes.empty() ? "" : ", ") + std::to_string(std::size_t(1) << m);
      throw InputError("sampler dofnet: matrices=designed has no table for " + std::to_string(n) + " points (designed: " +
                           (sizes.empty() ? std::string("none") : sizes) + ")",
                       "matrices");
    }
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const int m = ceilLog2(n);
    const GeneratorMatrices& rows = matricesFor(m);
    writeDigitalPoints(n, d, seed, randomizationFor(m),
                       [&](std::size_t k, int j) { return digitalNetCoordinate(rows, j, uint32_t(k)); }, out);
  }

 private:
  // auto: the designed table where one exists (x, y searched), else defaultMatrixSeed(m).
  const GeneratorMatrices& matricesFor(int m) const {
    if (matrixSeed_ == kFileMatrices) return fileRows_;
    const GeneratorMatrices* designed = sobolXY_ ? nullptr : designedDofNetMatrices(m);
    if (matrixSeed_ == kDesignedMatrices || (matrixSeed_ == kAutoMatrixSeed && designed)) return *designed;
    const bool chosen = matrixSeed_ == kAutoMatrixSeed || matrixSeed_ == kSeededMatrices;
    return dofNetMatrices(m, chosen ? uint64_t(defaultMatrixSeed(m)) : uint64_t(matrixSeed_), sobolXY_);
  }

  // The scramble chosen for m, if one is and these are the designed matrices it was chosen on.
  bool chosenScrambleFor(int m, uint64_t& seed) const {
    const bool designed =
        !sobolXY_ && (matrixSeed_ == kDesignedMatrices || (matrixSeed_ == kAutoMatrixSeed && designedDofNetMatrices(m)));
    return designed && chosenDofNetScramble(m, seed);
  }
  DigitalRandomization randomizationFor(int m) const {
    uint64_t chosen = 0;
    if (pick_ != ScramblePick::Given && chosenScrambleFor(m, chosen)) return {Randomization::OwenDigitalShift, chosen};
    return randomization_;
  }

  DigitalRandomization randomization_;  // Auto: owen, where no scramble is chosen
  ScramblePick pick_;
  int64_t matrixSeed_;  // or kAutoMatrixSeed, kDesignedMatrices, kFileMatrices
  bool sobolXY_;
  std::string file_;  // kFileMatrices: the report, its m and matrices
  int fileM_ = 0;
  GeneratorMatrices fileRows_;
};

}  // namespace

std::pair<int, GeneratorMatrices> readDofNetDesignReport(const std::string& path) {
  const nlohmann::json j = readJsonFile(path, "matrices=" + path, "matrices");
  if (!j.is_object() || !j.contains("m") || !j["m"].is_number_integer() || !j.contains("rows"))
    throw InputError("matrices=" + path + ": not a design-net report (needs keys m and rows)", "matrices");
  const int m = j["m"].get<int>();
  GeneratorMatrices rows;
  try {
    rows = j["rows"].get<GeneratorMatrices>();
  } catch (const nlohmann::json::exception&) {
    throw InputError("matrices=" + path + ": key rows is not 4 lists of m unsigned integers", "matrices");
  }
  if (m < 1 || m > kMaxLog2 || !meetsRequirements(rows, dofNetRequirements(m, false), m))
    throw InputError("matrices=" + path + ": key rows does not meet dofnet's requirements at m = " + std::to_string(m) +
                         " (XY, UV, XU, YV (0,m,2)-nets, XV, YU t <= 1, 4D t <= 2)",
                     "matrices");
  for (auto& r : rows) r.resize(std::size_t(m));
  return {m, rows};
}

DigitalNetRequirements dofNetRequirements(int m, bool sobolXY, int netT) {
  if (netT < 1 || netT > 2) throw std::invalid_argument("dofNetRequirements: netT must be 1 or 2");
  DigitalNetRequirements req;
  req.dims = 4;
  req.zeroPairs = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};  // XY, UV, XU, YV
  req.pairT = 1;
  req.netT = netT;
  if (sobolXY) req.fixedRows = {{0, sobolGeneratorRows(0, m)}, {1, sobolGeneratorRows(1, m)}};
  return req;
}

GeneratorMatrices searchDofNetMatrices(int m, uint64_t matrixSeed, bool sobolXY, int netT) {
  const DigitalNetRequirements req = dofNetRequirements(m, sobolXY, netT);
  if (m == 0) return GeneratorMatrices(4);
  // The XY-fixed search draws from its own stream: its u, v are not the free search's (either netT).
  return searchDigitalNet(m, req, deriveSeed(matrixSeed, sobolXY ? 0xd0f5 : 0xd0f));
}

const GeneratorMatrices& dofNetMatrices(int m, uint64_t matrixSeed, bool sobolXY) {
  static std::mutex mutex;
  static std::map<std::tuple<int, uint64_t, bool>, GeneratorMatrices> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(m, matrixSeed, sobolXY);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  return cache.emplace(key, searchDofNetMatrices(m, matrixSeed, sobolXY, 2)).first->second;
}

int defaultMatrixSeed(int m) {
  // Chosen among seeds 1..8 on one set of trials and kept where trials no choice saw confirmed it
  // beats seed 3 (docs/net-validation.md, "A seed per m").
  switch (m) {
    case 9: return 8;
    case 11: return 7;
    case 13: return 7;
    default: return kFallbackMatrixSeed;
  }
}

std::unique_ptr<Sampler> createDofNetSampler(const ParamSet& p) {
  // auto and scramble=chosen are dofnet's own; the rest is every digital sampler's reading, of
  // the two keys as resolved here.
  const std::string randomize =
      p.getChoice("randomize", "auto", {"auto", "none", "cp", "xor", "owen", "owen-cp", "owen-xor"});
  const bool scrambleGiven = p.has("scramble");
  const std::string scramble = p.getString("scramble", "1");
  ParamSet given("sampler dofnet");
  given.set("randomize", randomize == "auto" ? "owen" : randomize);
  ScramblePick pick = ScramblePick::Given;
  if (randomize == "auto") {
    if (scrambleGiven)
      throw InputError("scramble: randomize=auto picks the scramble (the chosen one XORed where dofnet has one, else "
                       "Owen); give randomize=owen-xor to name one",
                       "scramble");
    pick = ScramblePick::Auto;
  } else if (scrambleGiven) {
    // Read as a seed (owen-xor) or refused (any other randomization); the chosen one replaces it.
    given.set("scramble", scramble == "chosen" && randomize == "owen-xor" ? "1" : scramble);
    if (scramble == "chosen" && randomize == "owen-xor") pick = ScramblePick::Chosen;
  }
  const DigitalRandomization r = readDigitalRandomization(given, "owen");
  const std::string matrices = p.getString("matrices", "auto");
  const std::string xy = p.getChoice("xy", "search", {"search", "sobol"});
  const bool file = matrices.size() > 5 && matrices.compare(matrices.size() - 5, 5, ".json") == 0;
  if (file) {
    if (xy == "sobol") throw InputError("matrices=" + matrices + ": a design report gives all four matrices; drop xy=sobol", "matrices");
    auto [m, rows] = readDofNetDesignReport(matrices);
    return std::make_unique<DofNetSampler>(r, pick, matrices, m, std::move(rows));
  }
  int64_t seed = matrices == "designed" ? kDesignedMatrices : matrices == "seeded" ? kSeededMatrices : kAutoMatrixSeed;
  if (matrices != "auto" && matrices != "designed" && matrices != "seeded" && (!parseInt64(matrices, seed) || seed < 0))
    throw InputError("matrices '" + matrices +
                         "': expected auto, designed, seeded, a design report FILE.json or a whole number >= 0",
                     "matrices");
  if (xy == "sobol" && seed == kDesignedMatrices)
    throw InputError("matrices=designed: the designed tables search x and y too; drop xy=sobol", "matrices");
  return std::make_unique<DofNetSampler>(r, pick, seed, xy == "sobol");
}

}  // namespace anisamp
