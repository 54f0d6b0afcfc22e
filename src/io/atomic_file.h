// AtomicFile: write a file so that readers only ever see the old complete file or the new
// complete one. Data goes to a temporary file in the same directory; commit() flushes, fsyncs
// and renames it over the target. If commit() is never reached (an exception, a crash), the
// destructor removes the temporary and the target is untouched.
#pragma once
#include <cstdio>
#include <string>

namespace anisamp {

class AtomicFile {
 public:
  // Throws InputError naming `path` if the temporary file cannot be created.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* stream() { return file_; }
  void write(const void* data, std::size_t bytes);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Makes the new content visible under `path`. Throws InputError on any I/O failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tempPath_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Convenience: the whole content at once.
void writeFileAtomically(const std::string& path, const std::string& content);

// Creates `dir` and its parents (mkdir -p); InputError naming it when that fails.
void ensureDirectory(const std::string& dir);

// Reads a whole file; InputError naming the path if it cannot be opened.
std::string readWholeFile(const std::string& path);

}  // namespace anisamp
