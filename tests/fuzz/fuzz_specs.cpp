// Sampler and integrand spec strings ("NAME:KEY=V,..."): the first byte picks which; a sampler
// that accepts its spec is validated and run for a few points in 2D and 4D; an integrand is
// evaluated once.
#include <vector>

#include "fuzz_input.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "scenes/pixel_integrand.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  anisamp::registerSceneIntegrands();  // pixel: specs too, as the CLI reads them
  if (size == 0 || size > 256) return 0;
  const std::string spec(reinterpret_cast<const char*>(data + 1), size - 1);
  if (spec.find("scene:") != std::string::npos || spec.find(".json") != std::string::npos) return 0;  // files: other harnesses
  return anisamp::fuzz::expectSuccessOrInputError([&] {
    if (data[0] % 2 == 0) {
      auto sampler = anisamp::makeSamplerFromSpec(spec);
      for (int d : {2, 4}) {
        try {
          sampler->validate(16, d);
        } catch (const anisamp::InputError&) {
          continue;
        }
        std::vector<double> out(16 * d);
        sampler->generate(16, d, 1, out.data());
      }
    } else {
      auto f = anisamp::makeIntegrand(spec);
      std::vector<double> x(f->dims(), 0.3);
      f->eval(x.data());
    }
  });
}
