// Replays a harness over files, without libFuzzer: `fuzz_replay_NAME DIR...` runs
// LLVMFuzzerTestOneInput on every regular file in the directories (sorted), reports each, and
// fails (exit 1) on the first input that throws anything but an InputError; a crash fails the
// test by itself. The CTest tests Fuzz.Replay* run it over tests/fuzz/corpus/NAME/.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
    for (const auto& e : std::filesystem::directory_iterator(argv[i]))
      if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "fuzz replay: no inputs in the given directories\n");
    return 1;
  }
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fuzz replay: %s: uncaught %s\n", f.c_str(), e.what());
      return 1;
    }
  }
  std::printf("fuzz replay: %zu inputs, none failed\n", files.size());
  return 0;
}
