#include "optimizers/optimizer.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <numeric>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "core/torus.h"
#include "io/atomic_file.h"
#include "optimizers/pairing.h"

namespace anisamp {

OptimizeMethod parseOptimizeMethod(const std::string& s) {
  if (s == "lbfgs") return OptimizeMethod::Lbfgs;
  if (s == "gd") return OptimizeMethod::GradientDescent;
  if (s == "pairing") return OptimizeMethod::Pairing;
  throw InputError("method: '" + s + "' is not one of lbfgs, gd, pairing", "method");
}

std::string toString(OptimizeMethod m) {
  return m == OptimizeMethod::Lbfgs ? "lbfgs" : m == OptimizeMethod::GradientDescent ? "gd" : "pairing";
}

namespace {

// Ceres adapter: the scaled objective of one set.
class ScaledObjective final : public ceres::FirstOrderFunction {
 public:
  ScaledObjective(SpectralObjective& f, double scale) : f_(f), scale_(scale) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    if (!f_.evaluate(x, cost, gradient)) return false;
    *cost *= scale_;
    if (gradient)
      for (int i = 0; i < NumParameters(); ++i) gradient[i] *= scale_;
    return true;
  }
  int NumParameters() const override { return int(f_.points() * f_.dims()); }

 private:
  SpectralObjective& f_;
  double scale_;
};

// x = (cell + sigmoid(z)) / K per coordinate: the objective over unconstrained z whose points
// stay in their cells; dL/dz = dL/dx sigmoid'(z) / K.
class ConfinedObjective final : public ceres::FirstOrderFunction {
 public:
  ConfinedObjective(SpectralObjective& f, double scale, const std::vector<double>& cellLow, int cells)
      : f_(f), scale_(scale), low_(cellLow), width_(1.0 / cells), x_(cellLow.size()), g_(cellLow.size()) {}
  static double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }
  void toPoints(const double* z, double* x) const {
    for (std::size_t i = 0; i < low_.size(); ++i) x[i] = low_[i] + width_ * sigmoid(z[i]);
  }
  bool Evaluate(const double* z, double* cost, double* gradient) const override {
    toPoints(z, x_.data());
    if (!f_.evaluate(x_.data(), cost, gradient ? g_.data() : nullptr)) return false;
    *cost *= scale_;
    if (gradient)
      for (std::size_t i = 0; i < low_.size(); ++i) {
        const double sg = sigmoid(z[i]);
        gradient[i] = scale_ * g_[i] * width_ * sg * (1.0 - sg);
      }
    return true;
  }
  int NumParameters() const override { return int(low_.size()); }

 private:
  SpectralObjective& f_;
  double scale_;
  const std::vector<double>& low_;
  double width_;
  mutable std::vector<double> x_, g_;
};

// The cells' lower corners of x and z = logit of the position inside them (kept off the cell
// walls by 1e-9 of a cell, where the logit would overflow).
void toCellCoordinates(const double* x, std::size_t count, int cells, std::vector<double>& low, std::vector<double>& z) {
  low.resize(count);
  z.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double c = std::min(double(cells - 1), std::floor(x[i] * cells));
    low[i] = c / cells;
    const double t = std::clamp(x[i] * cells - c, 1e-9, 1.0 - 1e-9);
    z[i] = std::log(t / (1.0 - t));
  }
}

class Callback final : public ceres::IterationCallback {
 public:
  explicit Callback(std::function<bool(const ceres::IterationSummary&)> f) : f_(std::move(f)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return f_(s) ? ceres::SOLVER_CONTINUE : ceres::SOLVER_ABORT;
  }

 private:
  std::function<bool(const ceres::IterationSummary&)> f_;
};

// Moves every exact duplicate (after the first of its group) by a seeded jitter of size `size`;
// returns how many moved.
std::size_t separateDuplicates(double* x, std::size_t n, std::size_t d, double size, uint64_t seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(x + a * d, x + a * d + d, x + b * d, x + b * d + d);
  };
  std::sort(order.begin(), order.end(), less);
  Rng rng(seed);
  std::size_t moved = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (std::equal(x + order[i] * d, x + order[i] * d + d, x + order[i - 1] * d)) {
      for (std::size_t j = 0; j < d; ++j) x[order[i] * d + j] = wrap01(x[order[i] * d + j] + size * (rng.uniform() - 0.5));
      ++moved;
    }
  return moved;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

void validateStrata(const PointSet& sets, int cells) {
  const std::size_t n = sets.points(), d = sets.dims();
  if (cells < 1 || std::size_t(cells) * std::size_t(cells) != n)
    throw InputError("keep-strata: N = " + std::to_string(n) + " is not a square K x K (the strata are K x K cells)", "keep-strata");
  if (d != 2 && d != 4) throw InputError("keep-strata: the strata are XY (2D) and XY, UV (4D) cells", "keep-strata");
  for (std::size_t s = 0; s < sets.sets(); ++s)
    for (std::size_t pair = 0; pair < d / 2; ++pair) {
      std::vector<char> seen(n, 0);
      for (std::size_t k = 0; k < n; ++k) {
        const double* p = sets.set(s) + k * d + 2 * pair;
        const std::size_t i = std::min<std::size_t>(cells - 1, std::size_t(p[0] * cells));
        const std::size_t j = std::min<std::size_t>(cells - 1, std::size_t(p[1] * cells));
        if (seen[i * cells + j]++)
          throw InputError(std::string("keep-strata: set ") + std::to_string(s) + " has two points in one " +
                           (pair ? "UV" : "XY") + " cell of the " + std::to_string(cells) + " x " +
                           std::to_string(cells) + " grid; start from a set with one point per cell (--init dofnet, "
                           "or jitter)", "keep-strata");
      }
    }
}

Optimizer::Optimizer(const Target& target, std::size_t n, const OptimizeOptions& options)
    : options_(options), objective_(target, n, options.nufft, options.objective) {
  if (options_.iterations < 0) throw InputError("iters must be >= 0", "iters");
  if (options_.nestedLevels < 0 || options_.nestedLevels > 30) throw InputError("nested must be in 0..30", "nested");
  for (int j = 1; j <= options_.nestedLevels && (n >> j) >= 16; ++j) objective_.addPrefixTerm(target, n >> j);
  if (options_.roundIterations < 1) throw InputError("round iterations must be >= 1");
  if (options_.method == OptimizeMethod::Pairing) {
    if (target.dims != 4) throw InputError("method pairing pairs (x, y) with (u, v): the target must be 4D", "method");
    if (options_.strataCells > 0) throw InputError("method pairing moves no point: keep-strata does not apply", "method");
    if (options_.nestedLevels > 0) throw InputError("method pairing has no prefix terms: nested does not apply", "method");
  }
}

bool Optimizer::runPairing(OptimizeState& state, std::size_t s, double initialCost,
                           const std::function<void(const ProgressInfo&)>& progress,
                           const std::function<void(const OptimizeState&)>& checkpoint,
                           const std::function<bool()>& interrupted, std::string& reason) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = state.points.points(), sets = state.points.sets();
  double* x = state.points.set(s);
  PairingSearch search(objective_.rendered());
  int& done = state.iterationsDone[s];
  // The terms a swap cannot change (XY, UV) are constant: the whole loss (the caller's, at x) is
  // theirs plus the search's.
  const double fixed = initialCost - search.reset(x, n);
  bool atBoundary = true;  // the search's sums are exact at x already
  const uint64_t seed = deriveSeed(0x9a1e, state.firstSet + s);
  while (done < options_.iterations) {
    if (interrupted && interrupted()) return false;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options_.timeLimit > 0 && elapsed > options_.timeLimit) {
      reason = "time limit";
      return true;
    }
    const int roundIters = std::min(options_.roundIterations, options_.iterations - done);
    std::vector<double> saved(x, x + n * 4);
    // Exact sums at every round boundary: a resumed run starts from the same state.
    if (!atBoundary) search.reset(x, n);
    atBoundary = false;
    std::size_t kept = 0;
    for (int k = 0; k < roundIters; ++k) {
      if (interrupted && interrupted()) {
        std::copy(saved.begin(), saved.end(), x);  // back to the round boundary
        return false;
      }
      kept += search.run(x, 1, seed, done + k);
      if (progress) {
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress({s, sets, done + k + 1, options_.iterations, fixed + search.loss(), 0.0, t});
      }
    }
    done += roundIters;
    if (checkpoint) checkpoint(state);
    if (kept == 0) {
      reason = "no progress";
      return true;
    }
  }
  return true;
}

bool Optimizer::run(OptimizeState& state, const std::function<void(const ProgressInfo&)>& progress,
                    const std::function<void(const OptimizeState&)>& checkpoint,
                    const std::function<bool()>& interrupted) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const std::size_t n = state.points.points(), d = state.points.dims(), sets = state.points.sets();
  const double spacing = std::pow(double(n), -1.0 / double(d));
  state.iterationsDone.resize(sets, 0);
  state.results.resize(sets);
  state.tolerance.resize(sets, 0.0);
  for (std::size_t s = state.currentSet; s < sets; ++s) {
    state.currentSet = s;
    if (options_.objective == ObjectiveMethod::Nufft) {
      if (!(state.tolerance[s] > 0)) state.tolerance[s] = options_.nufft.eps;
      if (objective_.tolerance() != state.tolerance[s]) objective_.setTolerance(state.tolerance[s]);
    }
    double* x = state.points.set(s);
    std::vector<double> grad(n * d);
    double cost = 0;
    if (!objective_.evaluate(x, &cost, grad.data()))
      throw InputError("optimize: the objective is not finite at the initial points of set " + std::to_string(s));
    SetResult& result = state.results[s];
    if (state.iterationsDone[s] == 0 && options_.method != OptimizeMethod::Pairing) {
      // Coincident points get identical gradients and would move as one forever: separate
      // exact duplicates by a deterministic jitter of 1e-6 of the point spacing.
      const std::size_t moved = separateDuplicates(x, n, d, spacing * 1e-6, deriveSeed(0xd0b1e, state.firstSet + s));
      if (moved) {
        result.events.push_back(std::to_string(moved) + " duplicate points separated by a 1e-6-spacing jitter");
        objective_.evaluate(x, &cost, grad.data());
      }
      result.initialLoss = cost;
    }
    // Fixed scale from the initial gradient of this set's first round: the first step
    // (gradient x scale) moves the points by ~0.1 spacing.
    int& done = state.iterationsDone[s];
    std::string reason = "iterations";
    if (options_.method == OptimizeMethod::Pairing && done == 0) result.initialLoss = cost;
    if (options_.method == OptimizeMethod::Pairing && !runPairing(state, s, cost, progress, checkpoint, interrupted, reason))
      return false;
    while (options_.method != OptimizeMethod::Pairing && done < options_.iterations) {
      if (interrupted && interrupted()) return false;
      if (options_.timeLimit > 0 && elapsed() > options_.timeLimit) {
        reason = "time limit";
        break;
      }
      const int roundIters = std::min(options_.roundIterations, options_.iterations - done);
      std::vector<double> saved(x, x + n * d);
      double before = 0;
      objective_.evaluate(x, &before, grad.data());
      const double gmax = maxAbs(grad);
      if (!(gmax > 0)) {
        reason = "zero gradient (optimum)";
        break;
      }
      const double scale = 0.1 * spacing / gmax;
      bool lineSearchFailed = false, aborted = false;
      int performed = 0;
      const int K = options_.strataCells;
      std::vector<double> cellLow, z;
      if (K > 0) toCellCoordinates(x, n * d, K, cellLow, z);
      if (options_.method == OptimizeMethod::Lbfgs) {
        // Confined: the first step moves z by about 1, a tenth of a cell near its middle.
        ceres::GradientProblem problem(K > 0 ? static_cast<ceres::FirstOrderFunction*>(new ConfinedObjective(
                                                   objective_, 4.0 * K / gmax, cellLow, K))
                                             : new ScaledObjective(objective_, scale));
        ceres::GradientProblemSolver::Options o;
        o.line_search_direction_type = ceres::LBFGS;
        o.max_num_iterations = roundIters;
        o.function_tolerance = 0;   // the round decides about progress
        o.gradient_tolerance = 0;
        o.parameter_tolerance = 0;
        o.logging_type = ceres::SILENT;
        Callback cb([&](const ceres::IterationSummary& it) {
          if (it.iteration > 0 && progress) {
            ProgressInfo info{s, sets, done + it.iteration, options_.iterations, it.cost / scale, 0.0, elapsed()};
            progress(info);
          }
          return !(interrupted && interrupted());
        });
        o.callbacks.push_back(&cb);
        ceres::GradientProblemSolver::Summary summary;
        ceres::Solve(o, problem, K > 0 ? z.data() : x, &summary);
        if (K > 0)
          for (std::size_t i = 0; i < n * d; ++i) x[i] = cellLow[i] + ConfinedObjective::sigmoid(z[i]) / K;
        performed = int(summary.iterations.size()) - 1;
        aborted = summary.termination_type == ceres::USER_FAILURE;
        lineSearchFailed = summary.termination_type == ceres::FAILURE;
        if (performed < roundIters && !aborted && summary.termination_type != ceres::NO_CONVERGENCE &&
            summary.message.find("line search") != std::string::npos)
          lineSearchFailed = true;
      } else {
        for (int k = 0; k < roundIters; ++k) {
          if (interrupted && interrupted()) {
            aborted = true;
            break;
          }
          double c = 0;
          objective_.evaluate(x, &c, grad.data());
          const double g = maxAbs(grad);
          if (!(g > 0)) break;
          const double eta = 0.1 * spacing / (1.0 + double(done + k) / 50.0);
          for (std::size_t i = 0; i < n * d; ++i) x[i] -= eta * grad[i] / g;
          if (K > 0)  // projected: back into the cell
            for (std::size_t i = 0; i < n * d; ++i)
              x[i] = std::clamp(x[i], cellLow[i] + 1e-9 / K, cellLow[i] + (1.0 - 1e-9) / K);
          ++performed;
          if (progress) progress({s, sets, done + k + 1, options_.iterations, c, 0.0, elapsed()});
        }
      }
      if (aborted) {
        std::copy(saved.begin(), saved.end(), x);  // back to the round boundary
        return false;
      }
      for (std::size_t i = 0; i < n * d; ++i) x[i] = wrap01(x[i]);
      double after = 0;
      objective_.evaluate(x, &after, nullptr);
      const bool stalled = lineSearchFailed || performed == 0 || before - after <= options_.functionTolerance * before;
      if (stalled && options_.objective == ObjectiveMethod::Nufft && objective_.tolerance() > 1e-10) {
        // A gradient only eps-accurate stalls the line search once the loss is small: tighten.
        const double eps = std::max(1e-12, objective_.tolerance() * 1e-2);
        result.events.push_back(std::string(lineSearchFailed ? "line search failed" : "no progress") + " at eps " +
                                std::to_string(objective_.tolerance()) + " (iteration " + std::to_string(done) +
                                ", loss " + std::to_string(after) + "): NUFFT tolerance tightened to " + std::to_string(eps));
        objective_.setTolerance(eps);
        state.tolerance[s] = eps;
        std::copy(saved.begin(), saved.end(), x);  // repeat the round at the tighter tolerance
        continue;
      }
      done += roundIters;  // a round counts in full, so rounds align on resume
      if (checkpoint) checkpoint(state);
      if (options_.stopZeroMean > 0) {
        // Zero-region means on the objective's own grid (the last evaluation's power).
        bool all = true;
        const auto& rt = objective_.rendered();
        for (std::size_t p = 0; p < rt.projections.size(); ++p) {
          double sum = 0;
          std::size_t count = 0;
          for (std::size_t m = 0; m < rt.projections[p].power.size(); ++m)
            if (rt.projections[p].power[m] < 0.05 && rt.projections[p].weight[m] > 0) {
              sum += objective_.lastPower()[p][m];
              ++count;
            }
          if (count && sum / double(count) > options_.stopZeroMean) all = false;
        }
        if (all) {
          reason = "target metric reached";
          break;
        }
      }
      if (stalled) {
        reason = lineSearchFailed ? "line search failed at the tightest tolerance" : "no progress";
        break;
      }
    }
    double final = 0;
    objective_.evaluate(x, &final, nullptr);
    result.finalLoss = final;
    result.iterations = done;
    result.stopReason = reason;
    if (!std::isfinite(final)) throw std::runtime_error("optimize: the loss became non-finite");
  }
  state.currentSet = sets;
  return true;
}

void saveCheckpoint(const std::string& path, const OptimizeState& state, const std::string& settingsJson) {
  nlohmann::json j;
  j["sets"] = state.points.sets();
  j["points"] = state.points.points();
  j["dims"] = state.points.dims();
  j["current_set"] = state.currentSet;
  j["first_set"] = state.firstSet;
  j["iterations_done"] = state.iterationsDone;
  j["tolerance"] = state.tolerance;
  nlohmann::json results = nlohmann::json::array();
  for (const auto& r : state.results)
    results.push_back({{"iterations", r.iterations}, {"initial_loss", r.initialLoss}, {"final_loss", r.finalLoss},
                       {"stop", r.stopReason}, {"events", r.events}});
  j["results"] = results;
  j["settings"] = settingsJson;
  std::string text = "anisamp-checkpoint 1\n" + j.dump() + "\n";
  const auto& data = state.points.data();
  text.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(double));
  writeFileAtomically(path, text);
}

OptimizeState loadCheckpoint(const std::string& path, std::string* settingsJson) {
  const std::string text = readWholeFile(path);
  const std::string magic = "anisamp-checkpoint 1\n";
  if (text.compare(0, magic.size(), magic) != 0) throw InputError(path + ": not an anisamp checkpoint");
  const std::size_t eol = text.find('\n', magic.size());
  if (eol == std::string::npos) throw InputError(path + ": truncated checkpoint header");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.substr(magic.size(), eol - magic.size()));
  } catch (const std::exception& e) {
    throw InputError(path + ": corrupted checkpoint header (" + e.what() + ")");
  }
  OptimizeState s;
  try {
    const std::size_t m = j.at("sets"), n = j.at("points"), d = j.at("dims");
    if (m == 0 || n == 0 || d == 0 || d > kMaxDimensions || m > (1u << 24) || n > (1u << 31))
      throw InputError(path + ": checkpoint sizes out of range");
    if (text.size() - eol - 1 != m * n * d * sizeof(double))
      throw InputError(path + ": checkpoint data is truncated (" + std::to_string(text.size() - eol - 1) + " bytes for " +
                       std::to_string(m * n * d) + " coordinates)");
    s.points = PointSet(m, n, d);
    std::memcpy(s.points.data().data(), text.data() + eol + 1, m * n * d * sizeof(double));
    s.currentSet = j.at("current_set");
    for (const auto& v : j.at("iterations_done")) {
      if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > (int64_t(1) << 30))
        throw InputError(path + ": checkpoint key 'iterations_done' holds " + v.dump() + ", not a count in 0..2^30");
      s.iterationsDone.push_back(int(v.get<int64_t>()));
    }
    if (j.contains("first_set")) s.firstSet = j.at("first_set");
    if (j.contains("tolerance")) s.tolerance = j.at("tolerance").get<std::vector<double>>();
    for (double eps : s.tolerance)
      if (!(eps == 0 || (eps >= 1e-15 && eps <= 0.1)))
        throw InputError(path + ": checkpoint key 'tolerance' holds " + std::to_string(eps) + ", not a NUFFT tolerance");
    if (s.results.size() > m)
      throw InputError(path + ": checkpoint key 'results' lists more sets than its " + std::to_string(m));
    for (double v : s.points.data())
      if (!(v >= 0 && v < 1)) throw InputError(path + ": checkpoint holds a coordinate outside [0,1): " + std::to_string(v));
    if (s.iterationsDone.size() > m || s.tolerance.size() > m || s.currentSet > m)
      throw InputError(path + ": checkpoint state lists more sets than its " + std::to_string(m));
    for (const auto& r : j.at("results")) {
      SetResult sr;
      sr.iterations = r.at("iterations");
      sr.initialLoss = r.at("initial_loss");
      sr.finalLoss = r.at("final_loss");
      sr.stopReason = r.at("stop");
      sr.events = r.at("events").get<std::vector<std::string>>();
      s.results.push_back(sr);
    }
    if (settingsJson) *settingsJson = j.at("settings");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": checkpoint header has a missing or mistyped key (" + e.what() + ")");
  }
  return s;
}

void checkResumable(const OptimizeState& state, int dims, int iterations, const std::string& path) {
  if (int(state.points.dims()) != dims)
    throw InputError(path + ": the checkpoint holds " + std::to_string(state.points.dims()) + "D points, its target is " +
                     std::to_string(dims) + "D");
  for (std::size_t s = 0; s < state.iterationsDone.size(); ++s)
    if (state.iterationsDone[s] > iterations)
      throw InputError(path + ": set " + std::to_string(s) + " has done " + std::to_string(state.iterationsDone[s]) +
                       " iterations, more than the run's " + std::to_string(iterations));
}

}  // namespace anisamp
