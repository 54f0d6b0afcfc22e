// dofnet: a 4D base-2 digital net for depth of field, from a generator-matrix search
// (digital_net.h). Its XY (pixel), UV (lens), XU and YV (the defocus projections, where a
// defocused texture's energy lies) projections are (0,m,2)-nets: every elementary interval of
// area 1/N in each of them holds exactly one point; the other two projections (XV, YU) have
// t <= 1 and the whole 4D set t <= 2, which keeps it away from the trivial answer (reusing
// matrices makes the four projections nets but puts the points on a 2D surface). For
// comparison, Sobol's first four dimensions are (0,m,2) in XY only and a 4D net of t = 3.
//
// The matrices are found at first use for each m (milliseconds up to m = 20) by a search with
// a fixed seed (`matrices`), so a table is reproducible from its spec alone. A seed is an
// independent search at each m, so the default (`auto`) is chosen per m where that was measured
// against Owen-scrambled Sobol' on the evaluation battery (defaultMatrixSeed below; seed 3, better
// than the old default 1 at m = 8, 10, 12, 14, 16 on trials no choice saw, was weak at the odd m
// in between, docs/net-validation.md); the
// realization seed only drives the randomization. `xy=sobol` fixes x and y to Sobol's first two
// matrices (van der Corput and Pascal) and searches u and v only: the XY projection is then
// Sobol's own (Owen-scrambled, the same distribution as Owen-scrambled Sobol's XY), so an
// in-focus or XY-only integrand sees exactly what it sees with Sobol'; `xy=search` (default)
// searches all four. N = 2^m gives the net; any other N takes the
// first N points of the net of the next power of two (not a net: use powers of two).
// randomize: owen (default: nested uniform scrambling keeps every t-value, and it is how the
// net is meant to be used), xor, cp or none. m <= 20 (N <= 1048576).
#include <map>
#include <mutex>
#include <tuple>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/digital_net.h"
#include "samplers/randomization.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

// `matrices=auto`: the seed is defaultMatrixSeed(m) of the size generated.
constexpr int64_t kAutoMatrixSeed = -1;

constexpr int kMaxLog2 = 20;

int ceilLog2(std::size_t n) {
  int m = 0;
  while ((std::size_t(1) << m) < n) ++m;
  return m;
}

class DofNetSampler final : public Sampler {
 public:
  DofNetSampler(Randomization r, int64_t matrixSeed, bool sobolXY)
      : randomization_(r), matrixSeed_(matrixSeed), sobolXY_(sobolXY) {}
  bool randomizedDigitally() const override {
    return randomization_ == Randomization::Owen || randomization_ == Randomization::DigitPermutation ||
           randomization_ == Randomization::DigitalShift;
  }
  std::string name() const override { return "dofnet"; }
  DimensionRange dimensions() const override { return {4, 4}; }
  void validate(std::size_t n, int d) const override {
    Sampler::validate(n, d);
    if (n > (std::size_t(1) << kMaxLog2))
      throw InputError("sampler dofnet: at most 2^" + std::to_string(kMaxLog2) + " points (got " +
                       std::to_string(n) + ")");
  }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    const int m = ceilLog2(n);
    const GeneratorMatrices& rows =
        dofNetMatrices(m, matrixSeed_ == kAutoMatrixSeed ? uint64_t(defaultMatrixSeed(m)) : uint64_t(matrixSeed_), sobolXY_);
    writeDigitalPoints(n, d, seed, randomization_,
                       [&](std::size_t k, int j) { return digitalNetCoordinate(rows, j, uint32_t(k)); }, out);
  }

 private:
  Randomization randomization_;
  int64_t matrixSeed_;  // kAutoMatrixSeed: defaultMatrixSeed of each size's m
  bool sobolXY_;
};

}  // namespace

const GeneratorMatrices& dofNetMatrices(int m, uint64_t matrixSeed, bool sobolXY) {
  static std::mutex mutex;
  static std::map<std::tuple<int, uint64_t, bool>, GeneratorMatrices> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(m, matrixSeed, sobolXY);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  DigitalNetRequirements req;
  req.dims = 4;
  req.zeroPairs = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};  // XY, UV, XU, YV
  req.pairT = 1;
  req.netT = 2;
  if (sobolXY) req.fixedRows = {{0, sobolGeneratorRows(0, m)}, {1, sobolGeneratorRows(1, m)}};
  GeneratorMatrices rows;
  if (m == 0) {
    rows.assign(4, {});
  } else {
    // The XY-fixed search draws from its own stream: its u, v are not the free search's.
    rows = searchDigitalNet(m, req, deriveSeed(matrixSeed, sobolXY ? 0xd0f5 : 0xd0f));
  }
  return cache.emplace(key, std::move(rows)).first->second;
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
  const Randomization r = readRandomization(p, "owen", {"none", "cp", "xor", "owen"});
  const std::string matrices = p.getString("matrices", "auto");
  int64_t seed = kAutoMatrixSeed;
  if (matrices != "auto" && (!parseInt64(matrices, seed) || seed < 0))
    throw InputError("matrices '" + matrices + "': expected auto or a whole number >= 0", "matrices");
  const std::string xy = p.getChoice("xy", "search", {"search", "sobol"});
  return std::make_unique<DofNetSampler>(r, seed, xy == "sobol");
}

}  // namespace anisamp
