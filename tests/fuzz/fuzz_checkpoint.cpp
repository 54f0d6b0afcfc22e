// Optimizer checkpoints: loaded, then checked against a 2D and a 4D run as --resume does.
#include "fuzz_input.h"
#include "optimizers/optimizer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  anisamp::fuzz::InputFile file(data, size, ".ckpt");
  return anisamp::fuzz::expectSuccessOrInputError([&] {
    std::string settings;
    anisamp::OptimizeState s = anisamp::loadCheckpoint(file.path(), &settings);
    anisamp::checkResumable(s, 2, 100, file.path());
    anisamp::checkResumable(s, 4, 100, file.path());
  });
}
