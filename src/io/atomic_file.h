// AtomicFile: write a file so that readers only ever see the old complete file or the new
// complete one. Data goes to a temporary file in the same directory; commit() flushes, fsyncs
// and renames it over the target. If commit() is never reached (an exception, a crash), the
// destructor removes the temporary and the target is untouched.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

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

// Multi-file outputs (a report, a target's images, maps): every file is written into a fresh
// temporary directory beside `dir` (mkdtemp: exclusive, unpredictable) and moved into `dir` by
// commit() only, so an error part-way leaves `dir` as it was. When `dir` does not exist yet, the
// temporary directory is renamed to it in one step. An existing `dir` is swapped for the staged
// one in one step too (renameat2 RENAME_EXCHANGE, after hard-linking into it the files of `dir`
// that stay; anything another program adds to `dir` meanwhile is carried over), so readers see
// the old outputs or the new ones, never a mix. Where that cannot be done (`dir` holds a
// subdirectory or a special file, belongs to another user, or its file system cannot exchange)
// each file is renamed into it instead (each file atomically). Commits into children of one
// parent directory are serialized by a lock on the parent. Without commit() the destructor
// removes the temporary directory.
// Two runs never mix: `dir` holds a list of the files the last commit wrote (kOutputListName),
// and a commit removes the files of that list that it does not write again (a 2D report after a
// 4D one leaves no stale XU image behind). Files the list does not name (the user's, or the
// points beside a report) are never touched.
constexpr const char* kOutputListName = ".anisamp-outputs";

class StagedDirectory {
 public:
  explicit StagedDirectory(const std::string& dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  // Where to write the output named `name` until commit().
  std::string path(const std::string& name) const { return staging_ + "/" + name; }
  // Where `name` will be after commit() (for messages).
  std::string finalPath(const std::string& name) const { return dir_ + "/" + name; }
  void commit();

 private:
  bool exchangeInto(const std::vector<std::string>& written, const std::vector<std::string>& stale);
  std::string dir_, staging_;
  bool committed_ = false;
};

// Creates `dir` and its parents (mkdir -p); InputError naming it when that fails.
void ensureDirectory(const std::string& dir);

// Reads a whole file; InputError naming the path if it cannot be opened.
std::string readWholeFile(const std::string& path);

}  // namespace anisamp
