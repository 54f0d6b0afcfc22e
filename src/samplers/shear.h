// The two shears of the `sheared` sampler (sheared.cpp), shared with the variance engine (which
// pulls integrands back through them) and the scene renderer (which shears each pixel by its
// oracle slope).
#pragma once
#include <cstddef>
#include <string>

namespace anisamp {

enum class ShearWrap {
  Torus,      // x <- (x - s u) mod 1: periodic integrands (lightfield)
  Footprint,  // the footprint warp (footprint_warp.h): box-filtered pixels, no wrap
};

// "torus" or "footprint"; InputError naming `context` and the key otherwise.
ShearWrap parseShearWrap(const std::string& name, const std::string& context);
const char* toString(ShearWrap wrap);

// Shears an n x d block in place: d = 2 is (x, u) with slope s, d = 4 is (x, y, u, v) with s on
// (x, u) and t on (y, v).
void applyShear(double* pts, std::size_t n, int d, double s, double t, ShearWrap wrap);

}  // namespace anisamp
