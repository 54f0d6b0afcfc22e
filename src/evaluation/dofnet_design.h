// dofnet's generator matrices designed on the exact defocus panel (exact_panel.h) against
// Owen-scrambled Sobol' (optimizers/net_design.h): the job behind `anisamp design-net` and the
// tables that dofnet ships (samplers/dofnet.h designedDofNetMatrices).
//
// For 2^m points: the panel's energies to m levels; Sobol's exact variance on every term (the
// baseline); the starts, dofnet's seeded searches 1..startSeeds with x, y searched and with x, y
// Sobol's (both meet dofnet's requirements with x, y free), or one earlier design
// (request.startReport); the walk from the best of them. The
// in-wedge terms are the ones to improve, the others are guards. m = 2..13 exactly from the
// square energies; 14..20 exactly from the square to 13 levels and deep strips to m
// (exact_panel.h deepLevelsForNet), or approximately from energies to fewer levels (request.levels).
#pragma once
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation/exact_panel.h"
#include "optimizers/net_design.h"

namespace anisamp {

struct DofNetDesignRequest {
  int m = 10;
  int startSeeds = 16;
  NetDesignOptions walk;
  std::string energiesCache;  // a directory for the panel's energies (exact_panel.h), empty: none
  // Haar levels of the panel's energies: 0 = exact (m, or deep strips past 13). Given (<= 13),
  // the design ranks nets by the variance with everything above `levels` at gain 1
  // (approximate; the report says so).
  int levels = 0;
  // A design report to walk from (every restart, each with its own seed) instead of the seeded
  // searches: refines an earlier design, e.g. one that missed the criteria by a little. Its m
  // must be request.m. `designed`: dofnet's shipped table for m (what a fresh checkout can refine
  // without the reports it was made from). Empty: the seeded starts.
  std::string startReport;
  // Per panel term (by its label): the ratio that term is scored against instead of the walk's
  // improve or guard limit (NetDesignTerm::limit). InputError naming `term-limit` for a label
  // the panel does not have.
  std::map<std::string, double> termLimits;
  // The whole 4D net's largest t the walk keeps (dofNetRequirements netT): 2 is dofnet's own
  // requirement; 1 walks among (1,m,4)-nets, whose 4D gains vanish one level sum further (the
  // smooth textures' variance at large N sits just above m - t, docs/net-design.md). The seeded
  // starts are then searched for t = 1; seeds whose search runs out are skipped, and a start
  // report must have t = 1 (InputError naming `start` otherwise).
  int netT = 2;
  // Score the occluder stand-ins (exact_panel.h exactOccluderTerms) too, as in-wedge terms.
  bool occluders = false;
};


struct DofNetDesignReport {
  int m = 0, levels = 0;  // levels: the energies' extent (m when exact)
  DeepLevels deep;        // enabled when m > 13 and exact: the strips computed (then cut to m)
  std::vector<ExactPanelTerm> terms;
  std::vector<double> sobolVariance;        // the baseline, per term
  std::vector<double> shippedRatios;        // dofnet's seeded default (defaultMatrixSeed) against it
  std::string shippedLabel;                 // that default's spec
  NetDesignResult result;
  std::map<std::string, double> termLimits;  // the request's, as scored
  int netT = 2;                              // the request's
  bool occluders = false;                    // the request's (the occluder terms are in `terms`)
  double rowAddShare = 0;                    // the request's walk's (NetDesignOptions)
  std::vector<std::string> skippedStarts;    // seeded starts whose search ran out (netT = 1)
  // Whether the design's net extends to 2^(m+1) points keeping its own 2^m as the first half and
  // dofnet's requirements (samplers/net_extension.h): a nested table could grow from it. m < 20.
  bool extends = false;
  double seconds = 0;
  nlohmann::json toJson() const;            // everything above, the matrices as rows of integers
};

// The baseline of the designs on the panel: the scaled gains (owen_variance.h netScaledGains) of
// Sobol's first four generator matrices for 2^m points, the net the unrandomized sampler gives.
std::vector<int64_t> sobolPanelGains(int m, int levels);

// progress(fraction, detail) for a terminal (may be empty).
DofNetDesignReport designDofNetOnPanel(const DofNetDesignRequest& request,
                                       const std::function<void(double, const std::string&)>& progress = {});

}  // namespace anisamp
