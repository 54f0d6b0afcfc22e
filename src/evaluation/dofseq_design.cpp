#include "evaluation/dofseq_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "evaluation/dofnet_design.h"
#include "samplers/dofnet.h"

namespace anisamp {

namespace {

constexpr int kMaxDesignLog2 = 16;  // the deep strips' extent (exact_panel.h deepLevelsForNet)

const std::vector<std::vector<int>>& dofPairs() {
  static const std::vector<std::vector<int>> pairs = {{0, 1}, {2, 3}, {0, 2}, {1, 3}, {0, 3}, {1, 2}};
  return pairs;
}

// Every pair of t <= 2: what the deep strips are exact for past 2^13 points, kept at every size
// so that the beam never holds a prefix that no later column can bring back under it.
constexpr int kMaxPairT = 2;
// Up to this many free bits per step (all designed matrices' new columns together) every tuple
// is scored: 2^14 candidates, about 2^8 points for sobol-xy; past it, coordinate passes.
constexpr int kExhaustiveBits = 14;
bool admissible(const GeneratorMatrices& rows, int m) {
  for (const auto& p : dofPairs())
    if (digitalNetTValue(rows, p, m) > kMaxPairT) return false;
  return true;
}

}  // namespace

DofSeqDesignReport designDofSequence(const DofSeqDesignRequest& request,
                                     const std::function<void(double, const std::string&)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  const int top = request.maxLog2;
  if (top < 2 || top > kMaxDesignLog2)
    throw InputError("points: 2^" + std::to_string(top) + "; design-seq designs 2^2..2^" +
                         std::to_string(kMaxDesignLog2) + " points",
                     "points");
  if (request.beam < 1) throw InputError("beam: must be >= 1", "beam");
  DofSeqDesignReport report;
  report.terms = exactDefocusPanel();
  // The panel's energies once, to `top` levels; each size cuts them (exact: the levels above m
  // have gain 1 for a set whose 1D projections are stratified, as every prefix here is).
  std::vector<ProductEnergies> full;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    if (progress) progress(0.2 * double(i) / double(report.terms.size()), "energies: " + report.terms[i].label);
    full.push_back(netProductEnergies(report.terms[i].specs, 4, top, request.energiesCache));
  }
  // terms[m]: the panel at 2^m points, Sobol's exact variance as each term's baseline.
  std::vector<std::vector<NetDesignTerm>> terms(std::size_t(top) + 1);
  for (int m = 1; m <= top; ++m) {
    const std::vector<int64_t> gains = sobolPanelGains(m, m);
    for (std::size_t i = 0; i < report.terms.size(); ++i) {
      NetDesignTerm t;
      t.label = report.terms[i].label;
      t.improve = report.terms[i].inWedge();
      t.energies = m == top ? full[i] : truncatedProductEnergies(full[i], m);
      t.baselineVariance = owenScrambledVariance(gains, std::size_t(1) << m, t.energies);
      terms[std::size_t(m)].push_back(std::move(t));
    }
  }
  const int matrices = dofSequenceMatrixCount(request.form);
  const int passes = 2 * matrices - 1;  // one matrix: every candidate; two: u, v, u again
  std::vector<DofSequence> beam(1);
  beam[0].form = request.form;
  beam[0].columns.assign(std::size_t(matrices), {});
  // sobol-xy holds Sobol' itself (sobolDofSequence): its path is always in the beam, so every
  // size has an admissible candidate (Sobol's pairs have t <= 2 at every prefix) and a design
  // never scores below Sobol's own ratio of 1; its new columns start the coordinate passes.
  const bool sobolForm = request.form == DofSequenceForm::SobolXY;
  const DofSequence sobolPath = sobolForm ? sobolDofSequence(top) : DofSequence{};
  const auto sobolPrefix = [&](int m) {
    DofSequence s = sobolPath;
    for (auto& c : s.columns) c.resize(std::size_t(m));
    return s;
  };
  std::vector<int> candidatesAt(std::size_t(top) + 1, 0), skippedAt(std::size_t(top) + 1, 0);
  std::vector<double> bestScore;  // of each beam entry at the last size
  double totalWork = 0, doneWork = 0;
  for (int m = 1; m <= top; ++m)
    totalWork += double(request.beam + 1) * ((m - 1) * matrices <= kExhaustiveBits ? std::ldexp(1.0, (m - 1) * matrices)
                                                                                   : passes * std::ldexp(1.0, m - 1));
  for (int m = 1; m <= top; ++m) {
    const std::size_t perPass = std::size_t(1) << (m - 1);
    const uint64_t perPassMask = perPass - 1;
    // Every candidate scored at this size, in a fixed order: its score, its beam state and its
    // new columns (the sequences themselves are built only for the few kept).
    struct Scored {
      double score;
      std::size_t state;
      std::vector<uint32_t> tuple;
    };
    std::vector<Scored> pool;
    const auto extended = [&](std::size_t state, const std::vector<uint32_t>& tuple) {
      DofSequence s = beam[state];
      for (int q = 0; q < matrices; ++q) s.columns[std::size_t(q)].push_back(tuple[std::size_t(q)]);
      return s;
    };
    int skipped = 0, scored = 0;
    for (std::size_t state = 0; state < beam.size(); ++state) {
      // Scores every tuple of new columns in `batch` (one column per designed matrix) on top of
      // `state`, adds the admissible ones to the pool, and returns the index of the best (or
      // batch.size() when none is admissible).
      const auto scoreBatch = [&](const std::vector<std::vector<uint32_t>>& batch) {
        std::vector<double> score(batch.size(), std::numeric_limits<double>::infinity());
        int batchSkipped = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : batchSkipped)
        for (std::size_t c = 0; c < batch.size(); ++c) {
          const GeneratorMatrices rows = dofSequenceMatrices(extended(state, batch[c]), m);
          if (!admissible(rows, m)) {
            ++batchSkipped;
            continue;
          }
          try {
            score[c] = scoreNetDesign(rows, m, terms[std::size_t(m)], request.score).score;
          } catch (const InputError&) {
            // The deep strips do not cover this net (a gain that must be 1 where the energies
            // are unknown): it cannot be scored exactly, so it is not a candidate. Nothing may
            // leave an OpenMP region as an exception.
            ++batchSkipped;
          }
        }
        skipped += batchSkipped;
        scored += int(batch.size());
        std::size_t best = batch.size();
        for (std::size_t c = 0; c < batch.size(); ++c) {
          if (!std::isfinite(score[c])) continue;
          if (best == batch.size() || score[c] < score[best]) best = c;
          pool.push_back({score[c], state, batch[c]});
        }
        doneWork += double(batch.size());
        if (progress) progress(0.2 + 0.8 * std::min(1.0, doneWork / totalWork), "2^" + std::to_string(m) + " points");
        return best;
      };
      const int freeBits = (m - 1) * matrices;
      if (freeBits <= kExhaustiveBits) {
        // Few enough: every tuple at once.
        std::vector<std::vector<uint32_t>> batch;
        for (uint64_t t = 0; t < (uint64_t(1) << freeBits); ++t) {
          std::vector<uint32_t> tuple;
          for (int q = 0; q < matrices; ++q) tuple.push_back(uint32_t((t >> (q * (m - 1))) & perPassMask));
          batch.push_back(std::move(tuple));
        }
        scoreBatch(batch);
        continue;
      }
      std::vector<uint32_t> guess(std::size_t(matrices), 0u);  // the other matrices' new columns
      if (sobolForm)
        for (int q = 0; q < matrices; ++q) guess[std::size_t(q)] = sobolPath.columns[std::size_t(q)][std::size_t(m - 1)];
      for (int pass = 0; pass < passes; ++pass) {
        const int i = pass % matrices;
        std::vector<std::vector<uint32_t>> batch;
        for (std::size_t c = 0; c < perPass; ++c) {
          std::vector<uint32_t> tuple = guess;
          tuple[std::size_t(i)] = uint32_t(c);
          batch.push_back(std::move(tuple));
        }
        const std::size_t best = scoreBatch(batch);
        if (best < batch.size()) guess[std::size_t(i)] = uint32_t(best);
      }
    }
    candidatesAt[std::size_t(m)] = scored;
    skippedAt[std::size_t(m)] = skipped;
    std::stable_sort(pool.begin(), pool.end(), [](const Scored& a, const Scored& b) { return a.score < b.score; });
    std::vector<std::pair<double, DofSequence>> next;
    if (sobolForm) {
      const DofSequence s = sobolPrefix(m);
      next.emplace_back(scoreNetDesign(dofSequenceMatrices(s, m), m, terms[std::size_t(m)], request.score).score, s);
    }
    for (const Scored& e : pool) {
      if (int(next.size()) >= request.beam + (sobolForm ? 1 : 0)) break;
      DofSequence s = extended(e.state, e.tuple);
      // A candidate seen in two passes (or Sobol's own) is kept once.
      if (std::any_of(next.begin(), next.end(), [&](const auto& t) { return t.second.columns == s.columns; })) continue;
      next.emplace_back(e.score, std::move(s));
    }
    if (next.empty())
      throw InputError("design-seq: every candidate at 2^" + std::to_string(m) + " points has a pair of t > " +
                       std::to_string(kMaxPairT));
    beam.clear();
    for (auto& e : next) beam.push_back(std::move(e.second));
    bestScore.clear();
    for (const auto& e : next) bestScore.push_back(e.first);
  }
  // The best of the last size (Sobol's path only if nothing beat it; the first on a tie).
  std::size_t best = 0;
  for (std::size_t q = 1; q < beam.size(); ++q)
    if (bestScore[q] < bestScore[best]) best = q;
  report.sequence = beam[best];
  for (int m = 1; m <= top; ++m) {
    DofSeqPrefix p;
    p.m = m;
    const GeneratorMatrices rows = dofSequenceMatrices(report.sequence, m);
    p.score = scoreNetDesign(rows, m, terms[std::size_t(m)], request.score);
    for (const NetDesignTerm& t : terms[std::size_t(m)]) p.sobolVariance.push_back(t.baselineVariance);
    const GeneratorMatrices* designed = designedDofNetMatrices(m);
    if (designed) {
      const std::vector<int64_t> gains = netScaledGains(*designed, m, m);
      for (const NetDesignTerm& t : terms[std::size_t(m)])
        p.designedRatios.push_back(owenScrambledVariance(gains, std::size_t(1) << m, t.energies) / t.baselineVariance);
    }
    for (const auto& pair : dofPairs()) p.pairT.push_back(digitalNetTValue(rows, pair, m));
    p.netT = digitalNetTValue(rows, {0, 1, 2, 3}, m);
    p.candidates = candidatesAt[std::size_t(m)];
    p.skipped = skippedAt[std::size_t(m)];
    report.prefixes.push_back(std::move(p));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

nlohmann::json DofSeqDesignReport::toJson() const {
  nlohmann::json j;
  j["form"] = dofSequenceFormName(sequence.form);
  j["columns"] = sequence.columns;
  j["points"] = std::size_t(1) << sequence.maxLog2();
  for (const ExactPanelTerm& t : terms)
    j["terms"].push_back({{"group", t.group}, {"label", t.label}, {"specs", t.specs}, {"improve", t.inWedge()}});
  for (const DofSeqPrefix& p : prefixes) {
    nlohmann::json e = {{"m", p.m},
                        {"points", std::size_t(1) << p.m},
                        {"score", p.score.score},
                        {"meets_criteria", p.score.meetsCriteria},
                        {"ratios", p.score.ratios},
                        {"sobol_variance", p.sobolVariance},
                        {"pair_t", {{"xy", p.pairT[0]}, {"uv", p.pairT[1]}, {"xu", p.pairT[2]}, {"yv", p.pairT[3]},
                                    {"xv", p.pairT[4]}, {"yu", p.pairT[5]}}},
                        {"net_t", p.netT},
                        {"candidates", p.candidates},
                        {"skipped", p.skipped}};
    if (!p.designedRatios.empty()) e["dofnet_designed_ratios"] = p.designedRatios;
    j["prefixes"].push_back(std::move(e));
  }
  j["seconds"] = seconds;
  return j;
}

}  // namespace anisamp
