#include "optimizers/net_design.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace anisamp {

namespace {

void checkTerms(int m, const std::vector<NetDesignTerm>& terms, const NetDesignOptions& options) {
  if (!(options.improveLimit > 0) || !std::isfinite(options.improveLimit))
    throw InputError("net design: improve limit " + std::to_string(options.improveLimit) + " is not a positive number");
  if (terms.empty()) throw InputError("net design: no terms to score");
  if (std::none_of(terms.begin(), terms.end(), [](const NetDesignTerm& t) { return t.improve; }))
    throw InputError("net design: no term to improve (every term is a guard)");
  for (const NetDesignTerm& t : terms) {
    if (t.energies.levels != terms[0].energies.levels || t.energies.dims != terms[0].energies.dims)
      throw InputError("net design: term " + t.label + " has energies to another level or dimension than " +
                       terms[0].label);
    if (!(t.baselineVariance > 0))
      throw InputError("net design: term " + t.label + " has no positive baseline variance");
    if (!(t.limit >= 0) || !std::isfinite(t.limit))
      throw InputError("net design: term " + t.label + " has a limit that is not a number >= 0");
  }
}

}  // namespace

NetDesignScore scoreNetDesign(const GeneratorMatrices& rows, int m, const std::vector<NetDesignTerm>& terms,
                              const NetDesignOptions& options) {
  checkTerms(m, terms, options);
  if (int(rows.size()) != terms[0].energies.dims)
    throw InputError("net design: " + std::to_string(rows.size()) + " matrices for " +
                     std::to_string(terms[0].energies.dims) + "-dimensional terms");
  // Per thread (the walks run in parallel): a net's gains are 17^4 integers at m = 16, and
  // reusing the buffers spares the allocator and the page faults on every step.
  thread_local std::vector<int64_t> gains, scratch;
  netScaledGains(rows, m, terms[0].energies.levels, gains, scratch);
  const std::size_t n = std::size_t(1) << m;
  NetDesignScore s;
  s.meetsCriteria = true;
  std::vector<double> z;
  double improveLogs = 0;
  int improveCount = 0;
  for (const NetDesignTerm& t : terms) {
    const double ratio = owenScrambledVariance(gains, n, t.energies) / t.baselineVariance;
    s.ratios.push_back(ratio);
    const double limit = t.limit > 0 ? t.limit : t.improve ? options.improveLimit : options.guardLimit;
    z.push_back(std::log(ratio / limit));
    if (t.improve ? !(ratio < 1.0) : !(ratio <= options.guardLimit)) s.meetsCriteria = false;
    if (t.improve) {
      improveLogs += std::log(ratio);
      ++improveCount;
    }
  }
  // The smooth maximum, shifted by the largest z so that exp never overflows.
  const double top = *std::max_element(z.begin(), z.end());
  double sum = 0;
  for (double v : z) sum += std::exp(options.sharpness * (v - top));
  s.score = top + std::log(sum) / options.sharpness + options.tieWeight * improveLogs / improveCount;
  return s;
}

NetDesignResult designNet(int m, const DigitalNetRequirements& req, const std::vector<NetDesignStart>& starts,
                          const std::vector<NetDesignTerm>& terms, const NetDesignOptions& options,
                          const std::function<void(double, const NetDesignScore&)>& progress) {
  checkTerms(m, terms, options);
  if (starts.empty()) throw InputError("net design: no start matrices");
  if (options.iterations < 0) throw InputError("net design: iterations must be >= 0");
  if (!(options.rowAddShare >= 0 && options.rowAddShare <= 1))
    throw InputError("net design: row-add share " + std::to_string(options.rowAddShare) + " is not in [0, 1]");
  NetDesignResult result;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (!meetsRequirements(starts[i].rows, req, m))
      throw InputError("net design: start " + starts[i].label + " does not meet the net's requirements at m = " +
                       std::to_string(m));
    result.startScores.push_back(scoreNetDesign(starts[i].rows, m, terms, options));
  }
  // The starts by score (stable: the first given wins a tie); walk w begins at the (w mod S)-th.
  std::vector<std::size_t> ranked(starts.size());
  for (std::size_t i = 0; i < ranked.size(); ++i) ranked[i] = i;
  std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
    return result.startScores[a].score < result.startScores[b].score;
  });
  result.start = starts[ranked[0]].label;
  result.startScore = result.startScores[ranked[0]];
  result.rows = starts[ranked[0]].rows;
  for (auto& r : result.rows) r.resize(std::size_t(m));
  result.score = result.startScore;

  // Dimensions whose rows the walk may change: the fixed ones stay.
  std::vector<int> free;
  for (int j = 0; j < req.dims; ++j)
    if (std::none_of(req.fixedRows.begin(), req.fixedRows.end(), [&](const auto& f) { return f.first == j; }))
      free.push_back(j);
  if (free.empty() || options.iterations == 0) return result;
  const int restarts = std::max(1, options.restarts);
  std::vector<NetDesignResult> walks(std::size_t(restarts), result);
  int done = 0;  // steps of all walks, for progress
#pragma omp parallel for schedule(dynamic, 1)
  for (int w = 0; w < restarts; ++w) {
    NetDesignResult& walk = walks[std::size_t(w)];
    const std::size_t from = ranked[std::size_t(w) % ranked.size()];
    walk.restart = w;
    walk.start = starts[from].label;
    walk.startScore = result.startScores[from];
    walk.rows = starts[from].rows;
    for (auto& r : walk.rows) r.resize(std::size_t(m));
    walk.score = walk.startScore;
    GeneratorMatrices current = walk.rows;
    NetDesignScore currentScore = walk.startScore;
    Rng rng(deriveSeed(options.seed, uint64_t(w)), uint64_t(m) * 0x9e37u + 0xde5u);
    const uint32_t mask = m == 32 ? ~0u : (1u << m) - 1u;
    for (int it = 0; it < options.iterations; ++it) {
      GeneratorMatrices candidate = current;
      const int j = free[rng.below(uint32_t(free.size()))];
      int r = int(rng.below(uint32_t(m)));
      // The share test draws only when row adds are on, so share 0 walks as before. The last
      // row has none below it: a row add there adds to a row above instead.
      const bool rowAdd = options.rowAddShare > 0 && m > 1 && rng.uniform() < options.rowAddShare;
      if (rowAdd && r == m - 1) r = int(rng.below(uint32_t(m - 1)));
      uint32_t& row = candidate[std::size_t(j)][std::size_t(r)];
      if (rowAdd)
        row ^= candidate[std::size_t(j)][std::size_t(r + 1 + int(rng.below(uint32_t(m - 1 - r))))];
      else if (rng.uniform() < options.bitFlipShare) row ^= 1u << rng.below(uint32_t(m));
      else row = rng.next32() & mask;
      ++walk.proposals;
      if (row == current[std::size_t(j)][std::size_t(r)] || !meetsRequirements(candidate, req, m)) continue;
      ++walk.valid;
      const NetDesignScore s = scoreNetDesign(candidate, m, terms, options);
      const double rise = s.score - currentScore.score;
      const double temperature = options.temperature * (1.0 - double(it) / double(options.iterations));
      if (rise <= 0 || (temperature > 0 && rng.uniform() < std::exp(-rise / temperature))) {
        current = std::move(candidate);
        currentScore = s;
        ++walk.accepted;
        if (s.score < walk.score.score) {
          walk.rows = current;
          walk.score = s;
          ++walk.improvements;
        }
      }
      if ((it + 1) % 256 == 0) {
#pragma omp critical(net_design_progress)
        {
          done += 256;
          if (progress) progress(double(done) / (double(options.iterations) * restarts), walk.score);
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t w = 1; w < walks.size(); ++w)
    if (walks[w].score.score < walks[best].score.score) best = w;
  // A walk that never beat its own start may still not beat the best start.
  if (!(walks[best].score.score < result.score.score)) return result;
  return walks[best];
}

}  // namespace anisamp
