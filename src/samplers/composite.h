// Helpers for samplers built from other samplers (padded, xuyv, sheared).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "samplers/sampler.h"

namespace anisamp {

// Names in a list "jitter+mj" or "jitter,mj" (',' when given by a CLI flag).
std::vector<std::string> splitNames(const std::string& list);

// Creates the 2D sampler `name` for a component of a composite sampler and checks that it
// makes 2D sets; `role` names the component in errors ("padded pair 2").
std::unique_ptr<Sampler> makeComponentSampler(const std::string& name, int dims,
                                              const std::string& role);

// Writes the 2D set `pair` (n x 2) into columns (a, b) of the n x d block `out`, reordered by
// the permutation `order` (point k of the output gets point order[k] of the pair).
void scatterPair(const std::vector<double>& pair, const std::vector<uint32_t>& order, int a,
                 int b, int d, double* out);

}  // namespace anisamp
