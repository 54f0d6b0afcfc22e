// anisamp design-net -n N [--levels L] [--iterations K] [--restarts R] [--start-seeds S] [--seed SEED] [--guard-limit G] [--improve-limit L]
//                    [--term-limit LABEL:L ...] [--net-t 1|2] [--row-add-share F] [--occluder-terms]
//                    [--sharpness A] [--temperature T] [--start REPORT.json|designed] [--energies-cache DIR] [-o FILE.json]
// dofnet's generator matrices for N = 2^m points designed by exact Owen-scrambled variance
// against Owen-scrambled Sobol' on the exact defocus panel (evaluation/dofnet_design.h): prints
// a table of the ratios (start, designed, what dofnet ships today) per panel term, writes the
// JSON report (matrices included) with -o. scripts/design_dofnet.py turns reports into the
// tables dofnet ships.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/params.h"
#include "evaluation/dofnet_design.h"
#include "io/atomic_file.h"
#include "io/progress.h"

namespace anisamp {

void addNetScoreOptions(CLI::App& cmd, NetDesignOptions& o) {
  cmd.add_option("--guard-limit", o.guardLimit,
                 "the most a guard term (outside the wedge, in focus, XY-, UV-only) may lose against Sobol' (default 1.2)")
      ->check(finiteIn(1.0, 100.0));
  cmd.add_option("--improve-limit", o.improveLimit,
                 "the ratio to Sobol' the in-wedge terms are scored against (default 1: beat it; below 1 asks for a larger "
                 "win)")
      ->check(finiteIn(0.01, 1.0));
  cmd.add_option("--sharpness", o.sharpness,
                 "of the score's smooth maximum over the terms (default 24; larger: closer to the worst term alone)")
      ->check(finiteIn(1.0, 10000.0));
}

void addDesignNetCommand(CLI::App& app) {
  struct Args {
    std::size_t n = 0;
    DofNetDesignRequest request;
    std::string out;
    std::vector<std::string> termLimits;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "design-net", "design dofnet's generator matrices for N = 2^m by exact Owen-scrambled variance against Sobol'");
  cmd->add_option("-n,--points", a->n, "points, a power of two 4..2^20 (exact; above 8192 from deep energies past 13 levels)")
      ->required();
  cmd->add_option("--levels", a->request.levels,
                  "Haar levels of the panel's energies (default: exact, log2 N, past 13 by deep strips; given, at most 13, "
                  "below log2 N approximate: the energy above them counted at gain 1)")
      ->check(CLI::Range(1, 13));
  cmd->add_option("--iterations", a->request.walk.iterations, "steps of each walk (default 200000)")->check(CLI::Range(0, 10000000));
  cmd->add_option("--start-seeds", a->request.startSeeds,
                  "dofnet's seeded searches 1..S, with x, y searched and Sobol's, scored as starts (default 16)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--seed", a->request.walk.seed, "seed of the walks (default 1)");
  cmd->add_option("--restarts", a->request.walk.restarts, "independent walks, in parallel; the best is kept (default 8)")
      ->check(CLI::Range(1, 1024));
  addNetScoreOptions(*cmd, a->request.walk);
  cmd->add_option("--temperature", a->request.walk.temperature, "start temperature of the walk's acceptance (default 0.0005)")
      ->check(finiteIn(0.0, 10.0));
  cmd->add_option("--row-add-share", a->request.walk.rowAddShare,
                  "share of the walk's moves that add a lower row of a matrix to a row, changing only the strata "
                  "between them (default 0; lets a t <= 2 walk move its coarse rows; among (1,m,4)-nets it does not help)")
      ->check(finiteIn(0.0, 1.0));
  cmd->add_option("--term-limit", a->termLimits,
                  "LABEL:L (repeatable): score the panel term LABEL (as printed, e.g. 'pixel blob s=0.625') against the "
                  "ratio L instead of the improve or guard limit; the criteria do not change");
  cmd->add_option("--net-t", a->request.netT,
                  "the whole 4D net's largest t the walk keeps (default 2, dofnet's requirement; 1: (1,m,4)-nets, the "
                  "starts searched for it, seeds whose search runs out skipped)")
      ->check(CLI::Range(1, 2));
  cmd->add_flag("--occluder-terms", a->request.occluders,
                "score the occluder stand-ins too (a straight edge at s1 = 1 over a checker or blob at s = 0.25, exact "
                "products), as in-wedge terms; the shipped tables before them were designed without");
  cmd->add_option("--start", a->request.startReport,
                  "walk from this design report's matrices (every restart, its own seed) instead of the seeded searches: "
                  "refines an earlier design; `designed`: dofnet's shipped table for N");
  cmd->add_option("--energies-cache", a->request.energiesCache,
                  "keep the panel's Haar energies in DIR and reuse them (13 levels take minutes to compute)");
  cmd->add_option("-o,--output", a->out, "write the JSON report here (atomically)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on standard error");
  cmd->callback([a] {
    if (a->n == 0 || (a->n & (a->n - 1)) != 0 || a->n > (std::size_t(1) << 20))
      throw OptionError("design-net: -n " + std::to_string(a->n) + " is not a power of two from 4 to 2^20");
    int m = 0;
    while ((std::size_t(1) << m) < a->n) ++m;
    a->request.m = m;
    for (const std::string& spec : a->termLimits) {
      const std::size_t colon = spec.rfind(':');
      double limit = 0;
      if (colon == std::string::npos || colon == 0 || !parseDouble(spec.substr(colon + 1), limit))
        throw OptionError("--term-limit '" + spec + "': expected LABEL:L, L a number (e.g. 'pixel blob s=0.625:0.6')");
      a->request.termLimits[spec.substr(0, colon)] = limit;
    }
    ProgressBar progress("design-net", a->quiet);
    const DofNetDesignReport report =
        designDofNetOnPanel(a->request, [&](double f, const std::string& detail) { progress.update(f, detail); });
    progress.finish();
    std::ostringstream text;
    text << "dofnet designed for N = " << a->n
         << (report.levels < m ? " (approximate: energies to " + std::to_string(report.levels) + " levels)"
             : report.deep.enabled() ? " (exact: a 13-level square and deep strips " + std::to_string(report.deep.levels) + " by " +
                                           std::to_string(report.deep.strip) + " levels" +
                                           (report.deep.levels > m ? ", cut to " + std::to_string(m) : std::string()) + ")"
                                     : std::string())
         << (report.netT == 2 ? std::string() : " among (" + std::to_string(report.netT) + ",m,4)-nets")
         << " from " << report.result.start << " (best of " << a->request.walk.restarts
         << " walks: " << report.result.valid << " valid of " << report.result.proposals << " moves, " << report.result.accepted << " accepted); score "
         << std::setprecision(4) << report.result.startScore.score << " -> " << report.result.score.score
         << "; the issue's criteria (beat Sobol' in the wedge, lose <= " << a->request.walk.guardLimit
         << "x elsewhere): " << (report.result.score.meetsCriteria ? "met" : "not met")
         << "; extends to " << 2 * a->n << " points with dofnet's requirements (a nested table could grow from it): "
         << (report.extends ? "yes" : "no");
    if (!report.skippedStarts.empty())
      text << "; " << report.skippedStarts.size() << " seeded searches ran out of budget and were skipped";
    text << "\n\n"
         << "| group | term | Sobol' Var | " << report.shippedLabel << " | start | designed |\n|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < report.terms.size(); ++i)
      text << "| " << report.terms[i].group << " | " << report.terms[i].label << " | " << std::setprecision(4)
           << report.sobolVariance[i] << " | " << std::setprecision(3) << report.shippedRatios[i] << " | "
           << report.result.startScore.ratios[i] << " | " << report.result.score.ratios[i] << " |\n";
    std::cout << text.str();
    if (!a->out.empty()) writeFileAtomically(a->out, report.toJson().dump(1) + "\n");
  });
}

}  // namespace anisamp
