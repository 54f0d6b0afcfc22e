// Target JSON: parsed, then rendered at a small N when it parses (rendering reads every key).
#include "fuzz_input.h"
#include "targets/target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return anisamp::fuzz::expectSuccessOrInputError([&] {
    anisamp::Target t = anisamp::parseTarget(text, "fuzz.json", "/nonexistent");
    anisamp::renderTarget(t, 64, 6);
  });
}
