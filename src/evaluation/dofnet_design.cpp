#include "evaluation/dofnet_design.h"

#include <chrono>
#include <stdexcept>
#include <tuple>

#include "core/error.h"
#include "samplers/dofnet.h"
#include "samplers/net_extension.h"
#include "samplers/samplers.h"

namespace anisamp {

std::vector<int64_t> sobolPanelGains(int m, int levels) {
  GeneratorMatrices rows;
  for (int j = 0; j < 4; ++j) rows.push_back(sobolGeneratorRows(j, m));
  return netScaledGains(rows, m, levels);
}

DofNetDesignReport designDofNetOnPanel(const DofNetDesignRequest& request,
                                       const std::function<void(double, const std::string&)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  const int m = request.m;
  if (m < 2 || m > 20) throw InputError("design-net: 2^" + std::to_string(m) + " points; dofnet's nets have m = 2..20");
  // Exact: the square to m levels, or past 13 the square to 13 and deep strips (exact_panel.h).
  const DeepLevels deep = request.levels == 0 ? deepLevelsForNet(m) : DeepLevels{};
  const int levels = request.levels ? request.levels : std::min(m, kPlaneSquareLevels);
  if (levels > kPlaneSquareLevels)
    throw InputError("levels: the panel's 2D energies go to " + std::to_string(kPlaneSquareLevels) + " levels, not " +
                         std::to_string(levels) + " (without --levels, m > 13 takes deep energies, exactly)",
                     "levels");
  if (levels < 1) throw InputError("levels: must be >= 1", "levels");
  const int extent = deep.enabled() ? m : levels;
  if (request.startSeeds < 1) throw InputError("design-net: --start-seeds must be >= 1");
  DofNetDesignReport report;
  report.m = m;
  report.levels = extent;
  report.deep = deep;
  report.terms = exactDefocusPanel();
  report.occluders = request.occluders;
  if (request.occluders) report.terms.insert(report.terms.end(), exactOccluderTerms().begin(), exactOccluderTerms().end());
  const std::size_t n = std::size_t(1) << m;
  const std::vector<int64_t> baseline = sobolPanelGains(m, extent);
  // The seeded default (what `auto` meant before designed tables), not the designed table: a
  // rerun compares against the same thing.
  report.shippedLabel = "dofnet:matrices=" + std::to_string(defaultMatrixSeed(m));
  const GeneratorMatrices& shipped = dofNetMatrices(m, uint64_t(defaultMatrixSeed(m)));
  const std::vector<int64_t> shippedGains = netScaledGains(shipped, m, extent);
  for (const auto& [label, limit] : request.termLimits) {
    std::string labels;
    bool found = false;
    for (const ExactPanelTerm& t : report.terms) {
      found = found || t.label == label;
      labels += (labels.empty() ? "" : ", ") + t.label;
    }
    if (!found) throw InputError("term-limit: the panel has no term '" + label + "' (its terms: " + labels + ")", "term-limit");
    if (!(limit > 0) || !std::isfinite(limit) || limit > 100)
      throw InputError("term-limit: " + label + ": the limit must be in (0, 100]", "term-limit");
  }
  report.termLimits = request.termLimits;
  std::vector<NetDesignTerm> terms;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    const ExactPanelTerm& t = report.terms[i];
    if (progress) progress(0.5 * double(i) / double(report.terms.size()), "energies: " + t.label);
    NetDesignTerm term;
    term.label = t.label;
    term.improve = t.inWedge();
    if (const auto it = request.termLimits.find(t.label); it != request.termLimits.end()) term.limit = it->second;
    term.energies = request.levels ? cachedProductEnergies(t.specs, 4, levels, request.energiesCache)
                                   : netProductEnergies(t.specs, 4, m, request.energiesCache);
    term.baselineVariance = owenScrambledVariance(baseline, n, term.energies);
    report.sobolVariance.push_back(term.baselineVariance);
    report.shippedRatios.push_back(owenScrambledVariance(shippedGains, n, term.energies) / term.baselineVariance);
    terms.push_back(std::move(term));
  }
  std::vector<NetDesignStart> starts;
  if (request.startReport == "designed") {
    const GeneratorMatrices* table = designedDofNetMatrices(m);
    if (!table)
      throw InputError("start: dofnet has no designed table for 2^" + std::to_string(m) + " points to start from", "start");
    starts.push_back({"dofnet:matrices=designed", *table});
  } else if (!request.startReport.empty()) {
    int startM = 0;
    GeneratorMatrices rows;
    try {
      std::tie(startM, rows) = readDofNetDesignReport(request.startReport);
    } catch (const InputError& e) {  // its key is the sampler's `matrices`; here the file is --start
      throw InputError(std::string("start: ") + e.what(), "start");
    }
    if (startM != m)
      throw InputError("start: " + request.startReport + " is a design for 2^" + std::to_string(startM) +
                           " points, not 2^" + std::to_string(m) + " (its key m)",
                       "start");
    starts.push_back({"dofnet:matrices=" + request.startReport, std::move(rows)});
  } else {
    // The searches are independent and each deterministic, so they run in parallel; at netT = 1
    // some run out of budget (searchDofNetMatrices) and are skipped, in seed order.
    const int count = 2 * request.startSeeds;
    std::vector<GeneratorMatrices> found(static_cast<std::size_t>(count));
    std::vector<uint8_t> ranOut(std::size_t(count), 0);
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < count; ++i) {
      try {
        found[std::size_t(i)] = searchDofNetMatrices(m, uint64_t(i % request.startSeeds + 1), i >= request.startSeeds,
                                                     request.netT);
      } catch (const std::runtime_error&) {
        ranOut[std::size_t(i)] = 1;
      }
    }
    for (int i = 0; i < count; ++i) {
      const bool sobolXY = i >= request.startSeeds;
      const std::string label = std::string("dofnet:") + (sobolXY ? "xy=sobol," : "") +
                                "matrices=" + std::to_string(i % request.startSeeds + 1) +
                                (request.netT == 2 ? "" : " (searched for 4D t <= " + std::to_string(request.netT) + ")");
      if (ranOut[std::size_t(i)]) report.skippedStarts.push_back(label);
      else starts.push_back({label, std::move(found[std::size_t(i)])});
    }
    if (starts.empty())
      throw InputError("start-seeds: no seeded search of 1.." + std::to_string(request.startSeeds) +
                           " found a net with 4D t <= " + std::to_string(request.netT) + " at m = " + std::to_string(m),
                       "start-seeds");
  }
  // The seeded starts were searched for netT; a given start (a report, the shipped table) is
  // checked here so that the refusal names --start (designNet would refuse it too, unnamed).
  if (request.netT != 2 && !request.startReport.empty())
    for (const NetDesignStart& start : starts)
      if (!meetsRequirements(start.rows, dofNetRequirements(m, false, request.netT), m))
        throw InputError("start: " + start.label + " is not a (" + std::to_string(request.netT) + ",m,4)-net (net-t " +
                             std::to_string(request.netT) + " walks only among those)",
                         "start");
  report.netT = request.netT;
  report.rowAddShare = request.walk.rowAddShare;
  report.result = designNet(m, dofNetRequirements(m, false, request.netT), starts, terms, request.walk,
                            [&](double f, const NetDesignScore& best) {
                              if (progress) progress(0.5 + 0.5 * f, "walk, best score " + std::to_string(best.score));
                            });
  report.extends = m < 20 && NetExtensionSpace(report.result.rows, m + 1, dofNetRequirements(m + 1, false)).solvable();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

nlohmann::json DofNetDesignReport::toJson() const {
  nlohmann::json j;
  j["m"] = m;
  j["points"] = std::size_t(1) << m;
  j["levels"] = levels;
  j["approximate"] = levels < m;  // energies above `levels` counted at gain 1
  if (deep.enabled()) j["deep"] = {{"square_levels", kPlaneSquareLevels}, {"levels", deep.levels}, {"strip", deep.strip}};
  j["start"] = result.start;
  j["rows"] = result.rows;
  j["walk"] = {{"proposals", result.proposals}, {"valid", result.valid}, {"accepted", result.accepted},
               {"improvements", result.improvements}};
  if (rowAddShare > 0) j["walk"]["row_add_share"] = rowAddShare;  // absent at 0, as before the option
  j["score"] = {{"start", result.startScore.score}, {"designed", result.score.score},
                {"meets_criteria", result.score.meetsCriteria}, {"start_meets_criteria", result.startScore.meetsCriteria}};
  j["shipped"] = shippedLabel;
  for (std::size_t i = 0; i < terms.size(); ++i)
    j["terms"].push_back({{"group", terms[i].group}, {"label", terms[i].label}, {"specs", terms[i].specs},
                          {"improve", terms[i].inWedge()},
                          {"sobol_variance", sobolVariance[i]}, {"shipped_ratio", shippedRatios[i]},
                          {"start_ratio", result.startScore.ratios[i]}, {"designed_ratio", result.score.ratios[i]}});
  j["extends"] = extends;
  if (!termLimits.empty()) j["term_limits"] = termLimits;
  j["net_t"] = netT;
  if (occluders) j["occluder_terms"] = true;  // absent without, as before the option
  if (!skippedStarts.empty()) j["skipped_starts"] = skippedStarts;
  j["seconds"] = seconds;
  return j;
}

}  // namespace anisamp
