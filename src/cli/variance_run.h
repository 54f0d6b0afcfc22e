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

}  // namespace anisamp
