// Shared by `variance` and `converge`: the flags of a variance run (variance/variance_run.h, the
// library's run and its randomization planning), and the calls from flags into it.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli/sampler_flags.h"
#include "io/progress.h"
#include "variance/variance_run.h"

namespace anisamp {

void addVarianceRequestFlags(CLI::App& cmd, VarianceRequest& r);

// The sampler given by the flags (-m sets for the spectral methods, default 16). The library's
// errors name the request's keys (InputError::key); main() prints them as the flags.
VarianceReport runVarianceOnSampler(const CLI::App& cmd, const SamplerFlags& flags, std::size_t n,
                                    const VarianceRequest& request, ProgressBar& bar);
VarianceReport runVarianceOnFiles(const std::vector<std::string>& files,
                                  const VarianceRequest& request, ProgressBar& bar);

// --factor SPEC...: the product integrand of those factor specs (evaluation/exact_panel.h
// dyadicProduct) by the xor method alone, on the files' sets when `files` is not empty, else on
// the sampler the flags give.
VarianceReport runDigitalShiftOfProduct(const CLI::App& cmd, const SamplerFlags& flags,
                                        const std::vector<std::string>& files, const std::vector<std::string>& factors,
                                        const VarianceRequest& request, ProgressBar& bar);

}  // namespace anisamp
