// Point files: the first byte picks the format (.txt, .bin (UTK), .npy), the rest is the file.
#include "fuzz_input.h"
#include "io/point_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* suffixes[] = {".txt", ".bin", ".npy"};
  anisamp::fuzz::InputFile file(data + 1, size - 1, suffixes[data[0] % 3]);
  return anisamp::fuzz::expectSuccessOrInputError([&] {
    anisamp::readPointSet(file.path());
    anisamp::readPointSet(file.path(), anisamp::ReadOptions{true});
  });
}
