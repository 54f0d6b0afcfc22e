// Choosing a table's start among realizations ("scrambles chosen per table"): a table is one
// realization of its start sampler, rotated per pixel by a renderer, so the luck of that one
// realization's low frequencies stays in every pixel; a freshly scrambled sampler averages it
// out. Of K candidate realizations, the start kept is the one whose lowest frequencies carry the
// least power in the given axis pairs (XY and UV for 4D depth-of-field tables), weighted as a
// smooth integrand's spectrum falls:
//   score = sum over pairs sum_{0 < |nu| <= 8} P(nu) / |nu|^4,
// the variance such an integrand would see under rotation (docs/theory.md section 2) up to its
// constant. Candidates of set i are realizations i K .. i K + K - 1 of the sampler, so a set's
// start depends only on the settings and its global index (farm shards agree).
#pragma once
#include <cstdint>
#include <vector>

#include "core/point_set.h"
#include "samplers/sampler.h"

namespace anisamp {

constexpr int kStartScoreRadius = 8;

// The score above of set s of `points`.
double lowFrequencyScore(const PointSet& points, std::size_t s, const std::vector<std::vector<int>>& pairs);

// Sets first .. first + count - 1 of a table whose set i is the best of realizations
// i K .. i K + K - 1 of `sampler` (seed as generatePointSetRange). K = 1: those realizations.
PointSet bestStarts(const Sampler& sampler, std::size_t n, int d, std::size_t first, std::size_t count, uint64_t seed,
                    int candidates, const std::vector<std::vector<int>>& pairs);

}  // namespace anisamp
