// Generator matrices designed by the exact Owen-scrambled variance (variance/owen_variance.h):
// a walk over the matrices of a base-2 digital net that keeps its stratification requirements
// (digital_net.h: dofnet's XY, UV, XU, YV (0,m,2)-nets, 4D t <= 2) and lowers its variance
// against a baseline (Owen-scrambled Sobol') on a panel of product integrands.
//
// Why exact variance and not spectra or trials: the variance of an Owen-scrambled net is a sum
// of gain coefficients times the integrand's Haar energies, so one candidate is scored on every
// integrand in milliseconds and without noise; trials of 200 realizations are uncertain by about
// x/1.3 per integrand, which is larger than most differences between candidates.
//
// The score asks what issue #11 asks of a table: beat the baseline on the `improve` terms (ratio
// < 1) and lose by at most `guardLimit` on the others. With z_i = log(ratio_i / limit_i) (limit
// the term's own when it has one, else improveLimit, 1 by default, or guardLimit), score = (1 / sharpness) log sum_i exp(sharpness z_i) (a smooth maximum of the
// z_i, within log(terms) / sharpness of it) + tieWeight * mean over improve terms of log ratio_i;
// a design meets the criteria when every improve ratio is < 1 and every guard ratio <= guardLimit
// (whatever improveLimit is). Lower is better.
//
// Why improveLimit: a design aims at what the score rewards. With limit 1, the worst in-wedge
// ratio stops mattering once its z falls to the guards' fixed z (the in-focus terms tie Sobol'
// at every N: z = log(1 / guardLimit)), so large-N designs settle near 0.85 while small-N ones
// reach 0.2-0.9: the ratio then rises with N and the fitted rate is flatter than Sobol's even
// where every N wins. A limit below 1 asks for a larger win on the worst in-wedge term; measured
// at N = 4096 (docs/net-design.md, "The rate") it moved variance between the terms instead of
// lowering them all, so lowering it with N is not a way to a rate.
//
// The walk: walk w starts from the (w mod S)-th best-scoring of the S given starts; each step changes one row of
// one matrix (a random row, or one bit of it, or, a share rowAddShare of the steps, the row plus
// a lower row of the same matrix), rejects it unless meetsRequirements holds, and
// accepts it if the score does not rise, or with probability exp(-rise / T) (T falls linearly
// from `temperature` to 0). `restarts` walks, each with its own seed; the best design any of
// them saw is returned (the lowest restart index on a tie; the best start when no walk beat
// it). Deterministic in (inputs, seed, restarts) on any thread count.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "samplers/digital_net.h"
#include "variance/owen_variance.h"

namespace anisamp {

struct NetDesignTerm {
  std::string label;
  bool improve = true;  // must beat the baseline; otherwise a guard (lose by at most guardLimit)
  ProductEnergies energies;  // to m levels: exact; fewer: the variance above them at gain 1 (owen_variance.h netScaledGains)
  double baselineVariance = 0;  // > 0: the baseline's exact variance on this term
  // > 0: the ratio this term alone is scored against, in place of improveLimit or guardLimit
  // (e.g. a larger win asked of one term at one N, to steer a ratio's trend over N); 0: those.
  // The criteria do not change.
  double limit = 0;
};

struct NetDesignStart {
  std::string label;  // e.g. "dofnet:matrices=7"
  GeneratorMatrices rows;
};

struct NetDesignOptions {
  int iterations = 200000;  // the shipped tables: 200000 (600000 at m = 12, 800000 at 13 and 14)
  uint64_t seed = 1;
  double guardLimit = 1.2;
  double improveLimit = 1.0;  // the ratio the improve terms are scored against (z = log(ratio / improveLimit))
  double sharpness = 24;
  double tieWeight = 0.1;
  double temperature = 0.0005;  // most moves leave the score unchanged; rises are ~1e-3
  double bitFlipShare = 0.7;  // moves that flip one bit of a row (the rest redraw the row)
  // Moves that add row s > r of the same matrix to row r (the bit flips and redraws share the
  // rest). Why: a net's strata depend on the spans of each matrix's top k rows, and a new row r
  // changes the spans of every k > r, so most redraws or flips of a coarse row break the
  // requirements and the valid ones are mostly at the fine rows, where the variance hardly moves.
  // Adding row s changes only the spans of k = r+1..s (s = r + 1: one), so coarse levels can
  // move: at 2048 and 4096 a walk with half its moves row adds went 17x and 3x as far as one
  // without (docs/net-design.md, "Row adds"); among (1,m,4)-nets it did not help. 0 keeps the
  // walks of the tables shipped before the option step for step.
  double rowAddShare = 0;
  int restarts = 8;           // independent walks (seeds derived from `seed`, run in parallel); the best is kept
};

struct NetDesignScore {
  std::vector<double> ratios;  // per term: variance / baseline
  double score = 0;
  bool meetsCriteria = false;  // every improve ratio < 1, every guard ratio <= guardLimit
};

struct NetDesignResult {
  GeneratorMatrices rows;
  std::string start;  // the start the returned walk began from, and its score
  NetDesignScore startScore, score;
  std::vector<NetDesignScore> startScores;  // one per start, in the order given
  int restart = 0;  // the walk that found `rows`; the counts below are its own
  int proposals = 0, valid = 0, accepted = 0, improvements = 0;
};

// The score of the net of 2^m points of `rows` on `terms`.
NetDesignScore scoreNetDesign(const GeneratorMatrices& rows, int m, const std::vector<NetDesignTerm>& terms,
                              const NetDesignOptions& options);

// starts: at least one, each meeting `req` for m (InputError otherwise); terms: at least one
// improve term, all with energies to one number of levels, baselines > 0. progress(fraction, best score)
// is called now and then (may be empty).
NetDesignResult designNet(int m, const DigitalNetRequirements& req, const std::vector<NetDesignStart>& starts,
                          const std::vector<NetDesignTerm>& terms, const NetDesignOptions& options,
                          const std::function<void(double, const NetDesignScore&)>& progress = {});

}  // namespace anisamp
