// Scene JSON: parsed, then one radiance evaluation per declared dimension set and the oracle of
// one pixel.
#include <vector>

#include "fuzz_input.h"
#include "scenes/oracle.h"
#include "scenes/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return anisamp::fuzz::expectSuccessOrInputError([&] {
    anisamp::Scene s = anisamp::Scene::parse(text, "fuzz.json");
    std::vector<double> sample(s.dims(), 0.37);
    s.radiance(0, 0, sample.data());
    anisamp::oracleAt(s, 0, 0);
  });
}
