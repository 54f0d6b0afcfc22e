// The toolkit's errors, one hierarchy, and the exit status of each, decided here and nowhere
// else (the CLI's main() maps what reaches it through exitStatusFor):
//
//   0    success
//   1    a check that ran and found a mismatch (`check`, the spectrum regression test)
//   2    InputError: bad input a user can fix -- a file (named with its line, offset or JSON
//        key), a spec key, a value out of range; OptionError, its command-line kind, names the
//        flag (library code throws InputError naming keys, with the key in InputError::key;
//        main() prints a keyed message as the flag of that name; only the CLI names flags)
//   3    InternalError, or any other exception: a bug (a broken contract inside the toolkit)
//   130  Interrupted: SIGINT or SIGTERM stopped a run after it saved its state (128 + SIGINT,
//        the shell's convention); it unwinds like any error, so every stream is flushed
//
// Nothing half-written is left behind whichever of them ends a run: outputs are written to
// temporaries and renamed into place (io/atomic_file.h).
#pragma once
#include <exception>
#include <stdexcept>
#include <string>

namespace anisamp {

constexpr int kSuccessExitStatus = 0;
constexpr int kCheckFailedExitStatus = 1;
constexpr int kInputErrorExitStatus = 2;
constexpr int kInternalErrorExitStatus = 3;
constexpr int kInterruptedExitStatus = 130;

// The root of the toolkit's errors: each knows its exit status.
class Error : public std::runtime_error {
 public:
  Error(const std::string& message, int exitStatus) : std::runtime_error(message), exitStatus_(exitStatus) {}
  int exitStatus() const { return exitStatus_; }

 private:
  int exitStatus_;
};

// Any bad input. The message names the file and line (or byte offset), the spec or JSON key
// that is wrong, and says what was expected.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message, kInputErrorExitStatus) {}
  // `key`: the request key the message is about ("randomize", "method"), so that a front end can
  // say which of its flags or arguments that is without reading the message.
  InputError(const std::string& message, std::string key) : Error(message, kInputErrorExitStatus), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Bad input on the command line: the message names the flag.
class OptionError : public InputError {
 public:
  explicit OptionError(const std::string& message) : InputError(message) {}
};

// A broken contract inside the toolkit (a bug, not the user's input).
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(message, kInternalErrorExitStatus) {}
};

// A run stopped at SIGINT or SIGTERM after saving its state (a checkpoint).
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& message) : Error(message, kInterruptedExitStatus) {}
};

// The exit status for an exception that ends a command: its own for the toolkit's errors,
// kInternalErrorExitStatus for anything else (std::bad_alloc, a standard library logic_error).
inline int exitStatusFor(const std::exception& e) {
  if (const auto* error = dynamic_cast<const Error*>(&e)) return error->exitStatus();
  return kInternalErrorExitStatus;
}

// How main() labels the message of each kind on standard error ("anisamp: error: ...").
inline const char* errorLabelFor(const std::exception& e) {
  switch (exitStatusFor(e)) {
    case kInputErrorExitStatus: return "error";
    case kInterruptedExitStatus: return "interrupted";
    default: return "internal error";
  }
}

}  // namespace anisamp
