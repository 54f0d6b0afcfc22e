// dofnet's generator matrices (dofnet.cpp, digital_net.h): what the net must satisfy, the
// seeded searches that find matrices meeting it, and the tables designed by exact variance
// (optimizers/net_design.h) that the sampler ships (dofnet_designed.cpp).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "samplers/digital_net.h"

namespace anisamp {

// What dofnet's net of 2^m points must be: XY, UV, XU and YV (0,m,2)-nets, XV and YU t <= 1,
// the whole 4D set t <= netT (2: dofnet's requirement; 1: a (1,m,4)-net, a subset of those
// nets that `design-net --net-t 1` walks in); sobolXY: x and y are Sobol's first two matrices.
DigitalNetRequirements dofNetRequirements(int m, bool sobolXY, int netT = 2);

// The seeded search (searchDigitalNet with dofNetRequirements(m, sobolXY, netT)), not cached:
// deterministic in (m, matrix seed, XY choice, netT). Throws std::runtime_error where the
// search's budget runs out, which netT = 1 meets for some seeds (at m = 16, 9 of seeds 1..16
// free and all 16 with sobolXY; docs/net-design.md).
GeneratorMatrices searchDofNetMatrices(int m, uint64_t matrixSeed, bool sobolXY, int netT);

// searchDofNetMatrices(m, matrixSeed, sobolXY, 2), found once per (m, matrix seed, XY choice)
// and cached. m <= 20.
const GeneratorMatrices& dofNetMatrices(int m, uint64_t matrixSeed, bool sobolXY = false);

// dofnet's `matrices` seed when none is given (`auto`) and no designed table exists for m: the
// search seed chosen for N = 2^m where a choice per m was measured (docs/net-validation.md, "A
// seed per m"), 3 elsewhere (the seed validated against Owen-scrambled Sobol' at m = 8, 10, 12,
// 14, 16).
int defaultMatrixSeed(int m);
constexpr int kFallbackMatrixSeed = 3;

// The matrices designed for 2^m points by exact Owen-scrambled variance against Sobol' on the
// exact defocus panel, at m = 8..15 with its occluder stand-ins (`anisamp design-net`,
// docs/net-design.md), each meeting
// dofNetRequirements(m, false); nullptr for an m without a designed table.
const GeneratorMatrices* designedDofNetMatrices(int m);
// The m that have a designed table, ascending.
std::vector<int> designedDofNetSizes();

// The Owen scramble chosen for the designed matrices at 2^m points (dofnet_scrambles.cpp,
// docs/scramble-choice.md): its realization seed, for randomize=owen-xor (what dofnet's default
// randomize=auto uses where one exists); false for an m without one.
bool chosenDofNetScramble(int m, uint64_t& seed);
// The m that have a chosen scramble, ascending.
std::vector<int> chosenDofNetScrambleSizes();

// A design-net report (`anisamp design-net -o FILE.json`, what `matrices=FILE.json` reads): its m
// and its rows cut to m, checked against dofNetRequirements(m, false); InputError naming the
// file and the key (`rows`, `m`) otherwise.
std::pair<int, GeneratorMatrices> readDofNetDesignReport(const std::string& path);

}  // namespace anisamp
