// anisamp variance FILE... | --sampler S -n N [-d D] [-m M] --integrand SPEC | --factor AXES=INTEGRAND... | --factor pixel:...
//   [--method exact|cones|pairs|empirical|xor|all] [--cones K] [--shell-width W] [--radius K] [--xor-levels L]
//   [--trials T] [--randomize cp|base-cp|none] [--json] [--quiet]
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/progress.h"
#include "cli/sampler_flags.h"
#include "cli/variance_run.h"
#include "core/error.h"
#include "integrands/integrand.h"

namespace anisamp {

void printIntegrandList(std::ostream& os) {
  os << std::left << std::setw(12) << "name" << std::setw(9) << "dims" << "description [keys]\n";
  for (const auto& e : integrandRegistry()) {
    os << std::setw(12) << e.name << std::setw(9) << e.dims << e.summary;
    if (!e.keys.empty()) os << " [" << describeParams(e.keys) << "]";
    os << "\n";
  }
}

void printReport(const VarianceReport& r, std::ostream& os) {
  os << "variance of " << r.source << " (N = " << r.points << ", " << r.dims << "D";
  if (r.sets) os << ", " << r.sets << " sets for E[P_S]";
  os << ") on " << r.integrand << "\n  randomization: " << r.randomization << " (" << r.identity << ")\n";
  os.precision(6);
  if (r.hasExact) {
    os << "  exact       " << r.exact.variance << "  (std. error " << r.exact.standardError
       << ", remainder <= " << r.exact.truncationBound << "; " << describe(r.exact.radii, r.dims) << ", "
       << r.exact.frequencies << " frequencies, " << r.spectrumMethod << ")\n";
    if (!r.exact.converged) os << "  warning: exact: " << r.exact.warning << "\n";
  }
  if (r.hasDigitalShift)
    os << "  xor         " << r.digitalShift.variance << "  (std. error " << r.digitalShift.standardError
       << " over the sets, resolution ~ " << r.digitalShift.resolution << "; digital-shift identity on each set, "
       << r.digitalShift.levels << " levels per axis)\n";
  if (r.hasDigitalShift && !r.digitalShift.warning.empty()) os << "  warning: xor: " << r.digitalShift.warning << "\n";
  if (r.hasPairs && r.pairs.autocovariance == "closed form")
    os << "  pairs       " << r.pairs.variance << "  (std. error " << r.pairs.standardError
       << ", pair sum with no truncation, " << r.pairs.pairs << " pairs per set)\n";
  else if (r.hasPairs)
    os << "  pairs       " << r.pairs.variance << "  (std. error " << r.pairs.standardError
       << ", resolution error ~ " << r.pairs.resolutionError << "; pair sum over a " << r.pairs.autocovariance
       << ", " << r.pairs.pairs << " pairs per set)\n";
  if (r.hasPairs && !r.pairs.warning.empty()) os << "  warning: pairs: " << r.pairs.warning << "\n";
  else if (!r.pairsSkipped.empty())
    os << "  pairs       n/a (" << r.pairsSkipped << ")\n";
  if (r.hasDifference)
    os << "  exact - pairs  " << r.exactMinusPairs.mean << "  (std. error " << r.exactMinusPairs.standardError
       << ", same sets: what the frequency set leaves out)\n";
  if (r.hasCones) {
    os << "  cones(" << r.cones.cones << ")   " << r.cones.variance << "\n";
    os << "  cones(1)    " << r.isotropic.variance << "  (isotropic, Pilleboue et al. 2015)\n";
  }
  if (r.hasEmpirical)
    os << "  empirical   " << r.empirical.variance << "  (95% CI [" << r.empirical.ciLow << ", "
       << r.empirical.ciHigh << "], " << r.empirical.trials << " trials)\n";
}

void addVarianceCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    SamplerFlags sampler;
    VarianceRequest request;
    std::vector<std::string> factors;
    bool json = false, quiet = false, listIntegrands = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("variance", "predict and measure Monte Carlo variance");
  cmd->add_option("inputs", a->inputs, "point-set files: their sets give E[P_S] and the trials");
  cmd->add_option("--sampler", a->sampler.name, "sampler name or spec NAME:KEY=V,...");
  a->sampler.sets = 16;  // realizations behind E[P_S] (the help shows what runs)
  addSamplerFlags(*cmd, a->sampler, false);
  addVarianceRequestFlags(*cmd, a->request);
  cmd->add_option("--factor", a->factors,
                  "instead of --integrand, a product integrand by --method xor: AXES=INTEGRAND, a 1D or 2D integrand "
                  "read on AXES (x, xu, ...), the factors covering every axis once; or one battery-style product "
                  "pixel:... spec, its XU and YV factors (repeatable)");
  cmd->add_flag("--json", a->json, "print the result as JSON");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  cmd->add_flag("--list-integrands", a->listIntegrands, "list the integrands: name, dimensions, description, keys");
  cmd->callback([cmd, a] {
    if (a->listIntegrands) {
      printIntegrandList(std::cout);
      return;
    }
    if (a->request.integrand.empty() && a->factors.empty())
      throw InputError("variance: --integrand SPEC (or --factor) is required");
    ProgressBar bar("variance", a->quiet || a->json);
    VarianceReport r = !a->factors.empty()
                           ? runDigitalShiftOfProduct(*cmd, a->sampler, a->inputs, a->factors, a->request, bar)
                       : !a->inputs.empty()
                           ? runVarianceOnFiles(a->inputs, a->request, bar)
                           : runVarianceOnSampler(*cmd, a->sampler, a->sampler.n, a->request, bar);
    bar.finish();
    // The warning is part of the report: a line of the text, "converged"/"warning" in JSON.
    if (a->json) std::cout << toJson(r).dump(1) << "\n";
    else printReport(r, std::cout);
  });
}

}  // namespace anisamp
