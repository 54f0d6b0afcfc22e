// dofseq's columns chosen by exact Owen-scrambled variance (samplers/dofseq.h): the sequence
// grows one column per designed matrix at a time, from 2 to 2^maxLog2 points, each choice scored
// by optimizers/net_design.h's scoreNetDesign (the in-wedge terms of the exact defocus panel
// against Owen-scrambled Sobol', the others as guards) at that size. With one designed matrix
// (defocus-pairs) every one of the 2^c candidate columns is scored; with two (sobol-xy) the
// 4^c pairs are too many at 2^16 points, so coordinate passes score every column of u with v's
// at its best so far, then of v, then of u again. A beam keeps the `beam` best partial
// sequences of all scored at every size, so a column that is good now but leaves no good next
// one can be dropped later. Prefixes never change: the 2^k points of the result are exactly the
// net scored at k.
//
// Exactness: energies to maxLog2 levels (past 13 with deep strips, exact_panel.h), cut to each
// m; deep strips are exact only for pairs of t <= 2 (deepLevelsForNet), so a candidate with a
// pair of larger t is skipped, at every size, and so is one the variance refuses (a gain that
// is not 1 where the strips' energies are unknown: seen at 2^14 with every pair t <= 2).
// Deterministic in its inputs on any thread count.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation/exact_panel.h"
#include "optimizers/net_design.h"
#include "samplers/dofseq.h"

namespace anisamp {

struct DofSeqDesignRequest {
  int maxLog2 = 16;   // the sequence's size, 2^maxLog2 points (2..16)
  int beam = 4;       // partial sequences kept per size
  DofSequenceForm form = DofSequenceForm::SobolXY;
  NetDesignOptions score;  // sharpness, guard and improve limits, tie weight (the walk's fields unused)
  std::string energiesCache;
};

struct DofSeqPrefix {  // the chosen sequence at 2^m points
  int m = 0;
  NetDesignScore score;              // ratios to Sobol' per panel term
  std::vector<double> sobolVariance; // per term
  std::vector<double> designedRatios;  // dofnet's designed table for m (empty: none)
  std::vector<int> pairT;            // t of XY, UV, XU, YV, XV, YU
  int netT = 0;                      // t of the whole 4D net
  int candidates = 0, skipped = 0;   // tried at this size (all beams), skipped (a pair past t = 2, or refused by the strips)
};

struct DofSeqDesignReport {
  DofSequence sequence;
  std::vector<ExactPanelTerm> terms;
  std::vector<DofSeqPrefix> prefixes;  // m = 1..maxLog2
  double seconds = 0;
  nlohmann::json toJson() const;
};

DofSeqDesignReport designDofSequence(const DofSeqDesignRequest& request,
                                     const std::function<void(double, const std::string&)>& progress = {});

}  // namespace anisamp
