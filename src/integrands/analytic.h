// Factories of the integrands with closed-form coefficients (one file each) and of the composed
// ones; registry.cpp lists them.
#pragma once
#include <memory>

#include "integrands/integrand.h"

namespace anisamp {

std::unique_ptr<Integrand> createStep(const ParamSet&);
std::unique_ptr<Integrand> createBox(const ParamSet&);
std::unique_ptr<Integrand> createDisk(const ParamSet&);
std::unique_ptr<Integrand> createGauss(const ParamSet&);
std::unique_ptr<Integrand> createLightfield(const ParamSet&);
std::unique_ptr<Integrand> createOccluder(const ParamSet&);
std::unique_ptr<Integrand> createCosine(const ParamSet&);
std::unique_ptr<Integrand> createEmbed(const ParamSet&);

// Parseval sum of |f^|^2 over a box of frequencies, for smooth closed forms whose coefficients
// decay fast (stops when a shell adds less than 1e-18 of the total).
double parsevalSumOfSquares(const Integrand& f, int maxRadius);

}  // namespace anisamp
