// The design of docs/optimizer.md as library calls: what `anisamp optimize` does with its
// defaults (the main job), for a renderer's build or a notebook that wants the tables without
// the command line.
//
// In 4D: each set starts from the best of 16 realizations of dofnet (XY, UV, XU and YV all
// (0,m,2)-nets; optimizers/start_selection.h), is optimized toward `dof-wedge-joint` (L-BFGS on
// the NUFFT objective), and gets its XY and UV snapped back to the start's nets
// (optimizers/projection_snap.h). In 2D and other dimensions the start is a single realization
// of cmj or Owen-scrambled Sobol' and nothing is snapped.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "core/point_set.h"
#include "optimizers/optimizer.h"

namespace anisamp {

// The main job's size: a power of two, so that the default 4D start (dofnet) is a net, and one
// to two minutes of work on 2 cores.
constexpr std::size_t kDesignPoints = 16384;
// Realizations the default 4D start is chosen from.
constexpr int kDesignBestOf = 16;

// The default start sampler of a d-dimensional design: cmj (2D), dofnet Owen-scrambled afresh
// (4D: `dofnet:randomize=owen`, not dofnet's default, which at N = 256..1024 is one chosen
// scramble XORed per realization: the best of kDesignBestOf starts is a choice among independent
// scrambles, and XOR shifts of one table would give it nothing else to choose), Owen-scrambled
// Sobol' (otherwise).
std::string defaultDesignStart(int d);

// How a design starts and ends: the start (a sampler spec or a point file), the realizations
// each set is chosen from, and whether XY and UV are snapped back to the start's.
struct DesignStart {
  std::string init;
  int bestOf = 1;
  bool snapToStart = false;
};

// Fills in what was not given (init empty, bestOf 0, snap unset): bestOf 16 for a 4D sampler
// start, and snapping where it keeps something -- a 4D start that is a digitally randomized net
// or sequence (a random start's XY is no better than the optimized one), not with the pairing
// method, prefix (nested) terms or kept strata, whose structure a global assignment would break.
DesignStart resolveDesignStart(int d, const std::string& init, int bestOf, int snap /* -1 unset, 0, 1 */,
                               OptimizeMethod method, int nestedLevels, bool keepStrata);

// True when `init` names a point file rather than a sampler spec.
bool isPointFileStart(const std::string& init);

// What designTables makes.
struct DesignRequest {
  std::string target = "dof-wedge-joint";
  std::size_t points = kDesignPoints, sets = 1;
  uint64_t seed = 1;
  int iterations = 200;
  double eps = 1e-3;
  std::string init;  // empty: defaultDesignStart of the target's dimension
  int bestOf = 0;    // 0: as resolveDesignStart
  int snap = -1;     // -1: as resolveDesignStart
};

// The design's tables (sets x points x the target's dimension), bit-identical to `anisamp
// optimize` with the same settings. `progress` as Optimizer::run's; `shouldStop` polled at
// round boundaries (returning true throws Interrupted).
PointSet designTables(const DesignRequest& request, const std::function<void(const ProgressInfo&)>& progress = {},
                      const std::function<bool()>& shouldStop = {});

}  // namespace anisamp
