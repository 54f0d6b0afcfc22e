// Fuzzing harnesses: one per parser that reads what a user (or an attacker) hands the toolkit.
// Each defines LLVMFuzzerTestOneInput; the contract under test is that any input ends either in
// success or in an InputError (exit 2 at the CLI): any other exception, a crash, a sanitizer
// report or a hang is a finding. Built with clang's libFuzzer by scripts/fuzz.sh, and replayed
// over the committed corpus (tests/fuzz/corpus/NAME/: seeds and every input that ever failed) by
// the CTest tests Fuzz.Replay* on every build, without libFuzzer (fuzz_replay.cpp).
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace anisamp::fuzz {

// The input as a file with `suffix` (the parsers read paths): a private temporary, removed after.
class InputFile {
 public:
  InputFile(const uint8_t* data, std::size_t size, const std::string& suffix) {
    char dir[] = "/tmp/anisamp-fuzz-XXXXXX";
    if (!::mkdtemp(dir)) throw std::runtime_error("fuzz: mkdtemp failed");
    dir_ = dir;
    path_ = dir_ + "/input" + suffix;
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f) throw std::runtime_error("fuzz: cannot write the input file");
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  ~InputFile() {
    std::remove(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string dir_, path_;
};

// Runs `body`; an InputError is the expected rejection of a bad input.
template <typename Body>
int expectSuccessOrInputError(Body body) {
  try {
    body();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace anisamp::fuzz
