// anisamp: one executable, one subcommand per job. Exit status: 0 success, 1 a check that ran
// and failed (`check`), 2 bad input (any InputError or command-line error), 3 internal error,
// 130 interrupted by SIGINT/SIGTERM after saving a checkpoint (`optimize`).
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : anisamp::kInputErrorExitStatus;
  } catch (const anisamp::Interrupted& e) {
    std::cerr << "anisamp: interrupted: " << e.what() << "\n";
    return anisamp::kInterruptedExitStatus;
  } catch (const anisamp::InputError& e) {
    std::cerr << "anisamp: error: " << e.what() << "\n";
    return anisamp::kInputErrorExitStatus;
  } catch (const std::exception& e) {
    std::cerr << "anisamp: internal error: " << e.what() << "\n";
    return 3;
  }
  return anisamp::checkExitStatus();
}
