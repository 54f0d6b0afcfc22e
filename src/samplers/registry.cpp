// The sampler registry: one line per sampler. The rest of the toolkit names no concrete sampler.
#include "samplers/samplers.h"

namespace anisamp {

const std::vector<SamplerEntry>& samplerRegistry() {
  // Keys shared by several samplers are declared once here, so that their spelling, values and
  // help read the same in every listing and in the generated sampler flags.
  auto randomize = [](const std::string& values, const std::string& fallback) {
    return ParamDecl{"randomize", values, fallback, "randomization", true};
  };
  // The digital samplers' randomizations (samplers/randomization.h readDigitalRandomization).
  const std::string digital = "none|cp|xor|owen|owen-cp|owen-xor";
  const ParamDecl scramble{"scramble", "0..2^64-1", "1",
                           "owen-xor: seed of the fixed Owen scramble every realization XORs (docs/scramble-selection.md)", false};
  static const std::vector<SamplerEntry> entries = {
      {"random", "1..64", "any", "white noise", {}, createRandomSampler},
      {"jitter", "1..64", "m^d", "one uniform point per cell of an m^d grid", {}, createJitterSampler},
      {"nrooks", "1..64", "any", "Latin hypercube: one point per stratum in every dimension", {},
       createNRooksSampler},
      {"mj", "2", "any (m x n, near square)", "multi-jittered (Chiu, Shirley & Wang 1994)", {},
       createMultiJitterSampler},
      {"cmj", "2", "any (m x n, near square)",
       "correlated multi-jittered (Kensler 2013), stateless hashed permutations", {}, createCmjSampler},
      {"pmj02", "2", "any (prefixes of 2^m are nets)",
       "progressive multi-jittered (0,2) sequence (Christensen, Kensler & Kilpatrick 2018)", {},
       createPmj02Sampler},
      {"poisson", "1..4", "any", "dart-throwing Poisson disk, toroidal distance",
       {{"radius", "[1e-6,1]", "0.75", "minimum distance relative to the densest packing's", true}},
       createPoissonSampler},
      {"ccvt", "2", "any", "capacity-constrained Voronoi (Balzer et al. 2009), point swapping",
       {{"capacity", "1..100000", "64", "density points per site", true},
        {"iterations", "1..100000", "100", "maximum swap rounds", true}},
       createCcvtSampler},
      {"halton", "1..32", "any", "radical inverses in the first d primes", {randomize("none|cp|perm|owen", "none")},
       createHaltonSampler},
      {"sobol", "1..1024", "any (2^m for nets)", "Sobol' (Joe-Kuo directions), Gray-code order",
       {randomize(digital, "none"), scramble}, createSobolSampler},
      {"dofnet", "4", "any (2^m are nets, m <= 20)",
       "digital net with XY, UV, XU, YV all (0,m,2)-nets, 4D t <= 2 (generator-matrix search)",
       {{"randomize", "auto|" + digital, "auto",
         "randomization; auto: owen-xor with the scramble chosen for the designed matrices where one exists "
         "(N = 256 .. 4096: docs/scramble-choice.md, scramble-choice-4096.md), else owen",
         true},
        {"scramble", "0..2^64-1, chosen", "1",
         "owen-xor: seed of the fixed Owen scramble every realization XORs (docs/scramble-selection.md); chosen: "
         "the one chosen for m (docs/scramble-choice.md)",
         false},
        {"matrices", "auto, designed, seeded, FILE.json, 0..", "auto",
         "seed of the generator-matrix search; designed: the table designed by exact variance for m = log2 N "
         "(docs/net-design.md); seeded: the seed chosen for m; FILE.json: the matrices of an `anisamp design-net` "
         "report; auto: the designed table where one exists, else seeded",
         false},
        {"xy", "search|sobol", "search", "search: all four matrices searched; sobol: XY is Sobol's", false}},
       createDofNetSampler},
      {"dofseq", "4", "any up to the sequence's 2^m (2^k prefixes are nets)",
       "nested 4D digital sequence (x, y, u, v) = (I, P, U1, U2) or (I, U1, P, P U1), columns chosen per prefix by "
       "exact variance (`anisamp design-seq`, docs/net-design.md \"Nested tables\")",
       {randomize(digital, "owen"), scramble,
        {"columns", "sobol, FILE.json", "sobol",
         "sobol: Sobol's first four dimensions in this form (the same exact variance); FILE.json: the columns of an "
         "`anisamp design-seq` report",
         false}},
       createDofSeqSampler},
      {"padded", "2k", "as the pair samplers", "Cook's padding: independent 2D pairs, permuted",
       {{"pairs", "SAMPLER[+SAMPLER...]", "jitter", "2D sampler(s) per pair, e.g. jitter or jitter,mj (jitter+mj in a spec)", true}},
       createPaddedSampler},
      {"xuyv", "4", "as the xu/yv samplers", "stratified XU and YV projections, permuted",
       {{"xu", "SAMPLER", "jitter", "2D sampler of the XU projection", true},
        {"yv", "SAMPLER", "jitter", "2D sampler of the YV projection", true}},
       createXuyvSampler},
      {"sheared", "2 (x,u), 4", "as the base sampler",
       "a base set randomized, then sheared by slopes s (x,u) and t (y,v): on the torus, or onto the pixel footprint",
       {{"shear", "s[;t]", "", "slopes s (x,u) and t (y,v), required", true},
        {"wrap", "torus|footprint", "torus", "where sheared points land", false},
        {"base", "SAMPLER", "nrooks", "base sampler", true},
        randomize("cp|none", "cp"),
        {"base.*", "V", "", "a key of the base sampler", false}},
       createShearedSampler},
  };
  return entries;
}

}  // namespace anisamp
