// Errors a user can cause and fix: a bad file, flag, key or value. The CLI reports them on
// standard error and exits with status 2; nothing half-written is left behind.
#pragma once
#include <stdexcept>
#include <string>

namespace anisamp {

// Thrown for any bad input. The message names the file and line (or byte offset), the flag,
// or the JSON key that is wrong, and says what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Exit status for InputError, fixed by the project brief.
constexpr int kInputErrorExitStatus = 2;

// Thrown when a run stops at SIGINT or SIGTERM after saving its state (a checkpoint): it unwinds
// the stack like any error, so every stream and file is flushed and closed, and the CLI exits
// with kInterruptedExitStatus (128 + SIGINT, the shell's convention).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& message) : std::runtime_error(message) {}
};
constexpr int kInterruptedExitStatus = 130;

}  // namespace anisamp
