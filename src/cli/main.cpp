// anisamp: one executable, one subcommand per job. Exit statuses: core/error.h, the one place
// they are decided (0 success, 1 a check that failed, 2 bad input, 3 internal error, 130
// interrupted after saving a checkpoint).
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "scenes/pixel_integrand.h"

int main(int argc, char** argv) {
  anisamp::registerSceneIntegrands();  // `scene:` and `pixel:` integrand specs
  CLI::App app{"anisamp " ANISAMP_VERSION
               ": design Monte Carlo sample patterns by their Fourier power spectra"};
  app.set_version_flag("--version", std::string("anisamp ") + ANISAMP_VERSION);
  app.require_subcommand(1);
  anisamp::addSampleCommand(app);
  anisamp::addConvertCommand(app);
  anisamp::addSpectrumCommand(app);
  anisamp::addVarianceCommand(app);
  anisamp::addConvergeCommand(app);
  anisamp::addTargetCommand(app);
  anisamp::addCheckCommand(app);
  anisamp::addEvaluateCommand(app);
  anisamp::addOptimizeCommand(app);
  anisamp::addSceneCommand(app);
  anisamp::addMergeCommand(app);
  anisamp::addFarmCommand(app);
  anisamp::addGainsCommand(app);
  anisamp::addDesignNetCommand(app);
  anisamp::addDesignSeqCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help and --version are "errors" of status 0
    const int rc = app.exit(e);
    return rc == 0 ? anisamp::kSuccessExitStatus : anisamp::kInputErrorExitStatus;
  } catch (const std::exception& e) {
    // The library names the key of a request that is wrong; on the command line that key is the
    // flag of the same name (the subcommands spell their flags as the library's keys).
    const auto* input = dynamic_cast<const anisamp::InputError*>(&e);
    const bool keyed = input && !input->key().empty() && !dynamic_cast<const anisamp::OptionError*>(&e);
    std::cerr << "anisamp: " << anisamp::errorLabelFor(e) << ": " << (keyed ? "--" : "") << e.what() << "\n";
    return anisamp::exitStatusFor(e);
  }
  return anisamp::checkExitStatus();
}
