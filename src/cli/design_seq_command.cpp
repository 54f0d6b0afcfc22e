// anisamp design-seq -n N [--form sobol-xy|defocus-pairs] [--beam B] [--guard-limit G] [--improve-limit L] [--sharpness A]
//                    [--energies-cache DIR] [-o FILE.json]
// dofseq's columns for a nested sequence of N = 2^m points, chosen one size at a time by exact
// Owen-scrambled variance against Owen-scrambled Sobol' on the exact defocus panel
// (evaluation/dofseq_design.h): prints per prefix 2^k the in-wedge worst and geometric mean,
// the worst elsewhere and the t-values, beside dofnet's designed table of that size; writes the
// JSON report (the columns included) with -o. scripts/design_dofseq.py ships a report.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"
#include "evaluation/dofseq_design.h"
#include "io/atomic_file.h"
#include "io/progress.h"

namespace anisamp {

namespace {

struct Summary {
  double worstIn = 0, geoIn = 1, worstOut = 0;
};

Summary summarize(const std::vector<ExactPanelTerm>& terms, const std::vector<double>& ratios) {
  Summary s;
  double logs = 0;
  int count = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (terms[i].inWedge()) {
      s.worstIn = std::max(s.worstIn, ratios[i]);
      logs += std::log(ratios[i]);
      ++count;
    } else {
      s.worstOut = std::max(s.worstOut, ratios[i]);
    }
  }
  s.geoIn = std::exp(logs / std::max(count, 1));
  return s;
}

}  // namespace

void addDesignSeqCommand(CLI::App& app) {
  struct Args {
    std::size_t n = 0;
    std::string form = "sobol-xy";
    DofSeqDesignRequest request;
    std::string out;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "design-seq", "design dofseq, a nested 4D digital sequence, by exact variance against Sobol' at every prefix");
  cmd->add_option("-n,--points", a->n, "points of the whole sequence, a power of two 4..65536")->required();
  cmd->add_option("--form", a->form,
                  "sobol-xy: (x, y, u, v) = (I, P, U1, U2), Sobol's XY at every prefix (default); defocus-pairs: "
                  "(I, U1, P, P U1), XU and YV (0,2) at every prefix")
      ->check(CLI::IsMember({"sobol-xy", "defocus-pairs"}));
  cmd->add_option("--beam", a->request.beam, "partial sequences kept per size (default 4)")->check(CLI::Range(1, 64));
  addNetScoreOptions(*cmd, a->request.score);
  cmd->add_option("--energies-cache", a->request.energiesCache, "keep the panel's Haar energies in DIR and reuse them");
  cmd->add_option("-o,--output", a->out, "write the JSON report here (atomically)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress on standard error");
  cmd->callback([a] {
    if (a->n < 4 || (a->n & (a->n - 1)) != 0 || a->n > 65536)
      throw OptionError("design-seq: -n " + std::to_string(a->n) + " is not a power of two from 4 to 65536");
    int m = 0;
    while ((std::size_t(1) << m) < a->n) ++m;
    a->request.maxLog2 = m;
    a->request.form = parseDofSequenceForm(a->form);
    ProgressBar progress("design-seq", a->quiet);
    const DofSeqDesignReport report =
        designDofSequence(a->request, [&](double f, const std::string& detail) { progress.update(f, detail); });
    progress.finish();
    std::ostringstream text;
    text << "dofseq " << a->form << ", " << a->n << " points, beam " << a->request.beam << " ("
         << std::setprecision(3) << report.seconds << " s): every prefix 2^k is a net, designed at its size\n\n"
         << "| N | in-wedge worst | in-wedge geo. mean | elsewhere worst | criteria | dofnet designed (worst / geo / elsewhere) "
            "| t: XY UV XU YV XV YU 4D |\n|---|---|---|---|---|---|---|\n";
    for (const DofSeqPrefix& p : report.prefixes) {
      if (p.m < 2) continue;
      const Summary s = summarize(report.terms, p.score.ratios);
      text << "| " << (std::size_t(1) << p.m) << " | " << std::setprecision(3) << s.worstIn << " | " << s.geoIn << " | "
           << s.worstOut << " | " << (p.score.meetsCriteria ? "met" : "not met") << " | ";
      if (p.designedRatios.empty()) {
        text << "none";
      } else {
        const Summary d = summarize(report.terms, p.designedRatios);
        text << d.worstIn << " / " << d.geoIn << " / " << d.worstOut;
      }
      text << " |";
      for (int t : p.pairT) text << " " << t;
      text << " " << p.netT << " |\n";
    }
    std::cout << text.str();
    if (!a->out.empty()) writeFileAtomically(a->out, report.toJson().dump(1) + "\n");
  });
}

}  // namespace anisamp
