#include "cli/variance_run.h"

#include "cli/commands.h"
#include "core/error.h"
#include "evaluation/exact_panel.h"
#include "io/point_io.h"
#include "samplers/sampler.h"

namespace anisamp {

void addVarianceRequestFlags(CLI::App& cmd, VarianceRequest& r) {
  cmd.add_option("--integrand", r.integrand, "integrand spec NAME:KEY=V,... or a .json file");
  cmd.add_option("--method", r.methods,
                 "exact, cones, pairs, empirical, xor or all (comma list allowed; all includes pairs "
                 "where the integrand has a closed-form autocovariance; pairs alone also takes the "
                 "others, through a grid table of the autocovariance; xor: each set's exact variance "
                 "under a random digital shift, for integrands of one or two axes, never in all)")
      ->capture_default_str();
  cmd.add_option("--cones", r.cones, "cones K of the anisotropic formula (4D: K^3 cones)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd.add_option("--shell-width", r.shellWidth, "radial shell width of the cones")->capture_default_str();
  cmd.add_option("--kmax", r.radius,
                 "one frequency radius K (the box -K..K) for exact/cones; 0: automatic frequency "
                 "set grown until the remainder bound is below 1% of the value")
      ->check(CLI::Range(0, 1 << 21))
      ->capture_default_str();
  cmd.add_option("--kmax-axis", r.caps.axis, "cap on the axis lines' radius (0: 2^21)")->capture_default_str();
  cmd.add_option("--kmax-plane", r.caps.plane, "cap on the coordinate planes' radius (0: 1024 in 2D, 512 beyond)")
      ->capture_default_str();
  cmd.add_option("--kmax-rest", r.caps.generic,
                 "cap on the radius of frequencies with 3+ non-zero entries (0: 64 in 3D, 20 in 4D, 8 in 5D)")
      ->capture_default_str();
  cmd.add_option("--remainder", r.remainder, "grow the frequency set until the remainder bound is below this fraction")
      ->check(finiteIn(1e-12, 1e6))
      ->capture_default_str();
  cmd.add_option("--time-budget", r.timeBudget, "seconds the frequency set may take to grow")
      ->check(finiteIn(0, 1e7))
      ->capture_default_str();
  cmd.add_option("--pairs-grid", r.pairsGrid,
                 "lags per axis of the autocovariance table for pairs on integrands without a closed form "
                 "(0: 2048 in 2D, 48 in 4D)")
      ->capture_default_str();
  cmd.add_option("--xor-levels", r.digitalShiftLevels,
                 "xor: dyadic cells per axis of the integrand's table, as levels (0: 20 for one axis, 11 for two)")
      ->check(CLI::Range(0, 26))
      ->capture_default_str();
  cmd.add_option("--trials", r.trials, "empirical trials T")
      ->check(CLI::Range(std::size_t(2), std::size_t(1) << 26))
      ->capture_default_str();
  cmd.add_option("--randomize", r.randomize,
                 "cp (shift after any warp), base-cp (shift the base before the shear), xor or "
                 "owen (digital, given to the sampler: before any warp), none")
      ->capture_default_str();
  cmd.add_option("--spectrum-method", r.spectrumMethod, "how E[P_S] is computed: auto, direct, nufft")
      ->capture_default_str();
  cmd.add_option("--eps", r.eps, "nufft tolerance for E[P_S]")->capture_default_str();
}

VarianceReport runVarianceOnSampler(const CLI::App& cmd, const SamplerFlags& flags, std::size_t n,
                                    const VarianceRequest& request, ProgressBar& bar) {
  if (n == 0) throw OptionError("variance: -n (number of points) is required with --sampler");
  return runVarianceOnSampler(samplerName(flags), samplerParams(cmd, flags), n, flags.dims, flags.sets, flags.seed,
                              request, [&bar](double f) { bar.update(f); });
}

VarianceReport runDigitalShiftOfProduct(const CLI::App& cmd, const SamplerFlags& flags,
                                        const std::vector<std::string>& files, const std::vector<std::string>& factors,
                                        const VarianceRequest& request, ProgressBar& bar) {
  if (!request.integrand.empty()) throw OptionError("variance: give --integrand or --factor, not both");
  if (cmd.count("--method") && request.methods != "xor")
    throw OptionError("variance: --factor is measured by --method xor alone (a product's tables are dyadic), not '" +
                      request.methods + "'");
  PointSet sets;
  for (const auto& path : files) sets.append(readPointSet(path), path);
  if (files.empty() && flags.n == 0) throw OptionError("variance: -n (number of points) is required with --sampler");
  const std::string name = samplerName(flags);
  const ParamSet params = samplerParams(cmd, flags);
  const int d = !files.empty() ? int(sets.dims())
                : flags.dims  ? flags.dims
                              : makeSampler(name, params)->defaultDimension();
  // Bad specs fail before a minute of tables.
  std::string label;
  for (const std::string& f : productIntegrandLabels(factors, d)) label += (label.empty() ? "" : " x ") + f;
  const DyadicProduct product =
      dyadicProduct(factors, d, request.digitalShiftLevels, [&bar](double f, const std::string&) { bar.update(0.9 * f); });
  if (!files.empty())
    return runDigitalShiftOnSets(sets, files.size() == 1 ? files[0] : std::to_string(files.size()) + " files", product, label);
  return runDigitalShiftOnSampler(name, params, flags.n, d, flags.sets, flags.seed, request.randomize, product, label,
                                  [&bar](double f) { bar.update(0.9 + 0.1 * f); });
}

VarianceReport runVarianceOnFiles(const std::vector<std::string>& files, const VarianceRequest& request,
                                  ProgressBar& bar) {
  PointSet sets;
  for (const auto& path : files) sets.append(readPointSet(path), path);
  return runVarianceOnSets(sets, files.size() == 1 ? files[0] : std::to_string(files.size()) + " files", request,
                           [&bar](double f) { bar.update(f); });
}

}  // namespace anisamp
