// Optimizing point sets toward a target spectrum.
//
// The run is a sequence of rounds of `roundIterations` iterations of the chosen method; between
// rounds the coordinates are wrapped mod 1 (the objective is periodic), the target metrics are
// measured, the stopping rules are applied and a checkpoint may be written. L-BFGS restarts its
// history at each round, so a run resumed from a checkpoint (always a round boundary) ends at
// exactly the points of an uninterrupted run with the same iteration count.
//
// Methods:
//   lbfgs  Ceres GradientProblemSolver with L-BFGS and the analytic gradient (Debian's Ceres 2.1
//          has no dynamically sized automatic differentiation for this objective).
//   gd     gradient descent with a fixed schedule: step eta_k = eta_0 / (1 + k / 50) along
//          -grad / max|grad|, eta_0 a tenth of the mean point spacing; a baseline to compare
//          drivers against.
//   pairing  (4D) no point moves: only which (u, v) goes with which (x, y) changes, by greedy
//          swaps (optimizers/pairing.h); an iteration is a sweep of N proposals. The XY and UV
//          projections stay exactly the start's (a net's, from dofnet), and only the target's
//          terms that pair them (XU, YV, XYUV) can improve.
// The objective is scaled so that the first line-search step moves points by about a tenth of
// the mean point spacing.
//
// Stopping: iterations, wall time (makes the result depend on the machine; off by default),
// target metric reached (every projection's zero-region mean below `stopZeroMean`), or no
// progress (relative decrease below `functionTolerance` over a round).
//
// With strataCells > 0 the points never leave their start cells (OptimizeOptions::strataCells).
// NUFFT tolerance: if a round stalls (its line search fails or it makes no progress) while eps
// is looser than 1e-10, eps is tightened 100-fold and the round repeated; each tightening is
// recorded in the result. Exact duplicate points in the initial set are separated by a seeded
// jitter of 1e-6 of the spacing (identical points get identical gradients and never part).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "optimizers/objective.h"
#include "targets/target.h"

namespace anisamp {

enum class OptimizeMethod { Lbfgs, GradientDescent, Pairing };
OptimizeMethod parseOptimizeMethod(const std::string& s);
std::string toString(OptimizeMethod m);

struct OptimizeOptions {
  OptimizeMethod method = OptimizeMethod::Lbfgs;
  ObjectiveMethod objective = ObjectiveMethod::Nufft;
  int iterations = 200;          // total iterations per set
  int roundIterations = 25;      // iterations between wraps / metrics / checkpoints
  double timeLimit = 0;          // seconds for the whole batch, 0 = none
  double stopZeroMean = 0;       // stop when every zero-region mean is below this (0 = off)
  double functionTolerance = 1e-7;
  NufftOptions nufft;            // eps of the objective's transforms
  // Keep the start's strata: with K > 0 every coordinate stays inside the cell of width 1/K it
  // starts in (L-BFGS optimizes z with x = (cell + sigmoid(z)) / K; gradient descent projects),
  // so a start with one point per K x K cell in XY (and UV) keeps it: the jittered
  // stratification that gives 2D rates survives while the rest of the spectrum is shaped.
  // validateStrata() checks a start against it.
  int strataCells = 0;
  // Progressive tables: with L > 0 the loss adds the prefixes of N/2, N/4, ..., N/2^L points
  // (those of at least 16), each against the target rendered for its own size
  // (SpectralObjective::addPrefixTerm), so that the table can be cut at each.
  int nestedLevels = 0;
};

// Throws InputError unless every set has exactly one point per cell of the K x K grid in each
// pair of axes (x, y) and, in 4D, (u, v), with K^2 = N: what --keep-strata needs of its start.
void validateStrata(const PointSet& sets, int cells);

struct ProgressInfo {
  std::size_t set = 0, sets = 0;
  int iteration = 0, iterations = 0;
  double loss = 0, zeroMean = 0, elapsed = 0;
};

struct SetResult {
  int iterations = 0;
  double initialLoss = 0, finalLoss = 0;
  std::string stopReason;
  std::vector<std::string> events;  // tolerance tightenings, warnings
};

// State that a checkpoint holds: all sets, how far each got, and each set's current NUFFT
// tolerance. Every set is optimized on its own: its tolerance starts at the options' eps (a
// tightening in one set never carries into the next), and the seeded jitter that separates
// duplicates uses its global index firstSet + s. So set i comes out bit for bit the same
// whichever run, shard, process or thread count optimizes it (farms: --shard, anisamp merge).
struct OptimizeState {
  PointSet points;                 // current points of every set
  std::vector<int> iterationsDone; // per set
  std::vector<SetResult> results;
  std::size_t currentSet = 0;
  std::size_t firstSet = 0;        // global index of set 0 (a shard's first set)
  std::vector<double> tolerance;   // per set: its current NUFFT eps (0: not started)
};

class Optimizer {
 public:
  Optimizer(const Target& target, std::size_t n, const OptimizeOptions& options);
  // Runs (or continues) every set in `state` to completion, in order. `progress` is called after
  // every iteration; `checkpoint` at every round boundary (the callee decides whether to write).
  // `interrupted` is polled: when it returns true the run stops at the last round boundary and
  // returns false (the state then is exactly that boundary's).
  bool run(OptimizeState& state, const std::function<void(const ProgressInfo&)>& progress,
           const std::function<void(const OptimizeState&)>& checkpoint,
           const std::function<bool()>& interrupted);
  SpectralObjective& objective() { return objective_; }

 private:
  // The rounds of --method pairing for set s (from its iterationsDone), whose loss at its current
  // points is initialCost; false if interrupted.
  bool runPairing(OptimizeState& state, std::size_t s, double initialCost,
                  const std::function<void(const ProgressInfo&)>& progress,
                  const std::function<void(const OptimizeState&)>& checkpoint,
                  const std::function<bool()>& interrupted, std::string& reason);
  OptimizeOptions options_;
  SpectralObjective objective_;
};

// Checkpoint file: a text header line "anisamp-checkpoint 1", a JSON line (state and options),
// then the points as little-endian doubles. Written atomically.
void saveCheckpoint(const std::string& path, const OptimizeState& state, const std::string& settingsJson);
// Checks what can be checked alone (sizes, counts, coordinates in [0,1)); InputError naming the
// file and the key otherwise.
OptimizeState loadCheckpoint(const std::string& path, std::string* settingsJson);
// Checks a loaded state against the run that resumes it: the target's dimension and the
// iteration count. InputError naming `path` when they disagree.
void checkResumable(const OptimizeState& state, int dims, int iterations, const std::string& path);

}  // namespace anisamp
