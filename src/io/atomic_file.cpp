#include "io/atomic_file.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace anisamp {

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  std::string templ = path + ".tmp.XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  int fd = mkstemp(buf.data());
  if (fd < 0)
    throw InputError(path + ": cannot create output file (" + std::strerror(errno) + ")");
  fchmod(fd, 0644);
  tempPath_ = buf.data();
  file_ = fdopen(fd, "wb");
  if (!file_) {
    close(fd);
    unlink(tempPath_.c_str());
    throw InputError(path + ": cannot open output stream");
  }
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) unlink(tempPath_.c_str());
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (bytes && std::fwrite(data, 1, bytes, file_) != bytes)
    throw InputError(path_ + ": write failed (" + std::strerror(errno) + ")");
}

void AtomicFile::commit() {
  bool ok = std::fflush(file_) == 0 && fsync(fileno(file_)) == 0;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  if (!ok) throw InputError(path_ + ": could not finish writing (" + std::strerror(errno) + ")");
  if (std::rename(tempPath_.c_str(), path_.c_str()) != 0)
    throw InputError(path_ + ": could not replace the file (" + std::strerror(errno) + ")");
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

void ensureDirectory(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir + ": cannot create the directory" + (ec ? " (" + ec.message() + ")" : ""));
}

namespace {

// The process's file-creation mask, without changing it for longer than the call.
mode_t currentUmask() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return mask;
}

// An exclusive lock on a directory (flock), held while it lives: two anisamp commits into children
// of one parent never interleave their scans, links and swaps.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

bool sameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

}  // namespace

StagedDirectory::StagedDirectory(const std::string& dir) : dir_(dir.empty() ? "." : dir) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  const std::size_t slash = dir_.rfind('/');
  if (slash != std::string::npos && slash > 0) ensureDirectory(dir_.substr(0, slash));
  std::string templ = dir_ + ".tmp.XXXXXX";
  if (!::mkdtemp(templ.data())) throw InputError(dir_ + ": cannot create a temporary directory beside it");
  staging_ = templ;
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!committed_) std::filesystem::remove_all(staging_, ec);
}

// The existing directory swapped for the staged one in one step. The staging directory first gets
// a hard link of every entry of dir_ that stays (not written again, not a stale output), so that
// after renameat2(RENAME_EXCHANGE) the new dir_ holds them beside the new files; then whatever
// appeared or was replaced in dir_ between the links and the swap (by another program) is moved
// over from the old directory, so nothing written there is lost. Only where every entry can be
// linked: regular files and symbolic links, in a directory this user owns (the swapped-in one gets
// its mode), named by its own path (not a symbolic link to it). False, with dir_ untouched, where
// that is not so (a subdirectory, a special file, a link that fails, a file system without
// RENAME_EXCHANGE): the caller then moves file by file.
bool StagedDirectory::exchangeInto(const std::vector<std::string>& written, const std::vector<std::string>& stale) {
  // Not through a symbolic link (the link itself would be swapped away), not "." or "..".
  const std::string base = std::filesystem::path(dir_).filename().string();
  struct stat dirStat {};
  if (base == "." || base == ".." || ::lstat(dir_.c_str(), &dirStat) != 0 || !S_ISDIR(dirStat.st_mode) ||
      dirStat.st_uid != ::geteuid())
    return false;
  auto listed = [](const std::vector<std::string>& sorted, const std::string& name) {
    return std::binary_search(sorted.begin(), sorted.end(), name);
  };
  std::vector<std::string> linked;
  auto undo = [&] {
    for (const auto& name : linked) ::unlink((staging_ + "/" + name).c_str());
    return false;
  };
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (listed(written, name) || listed(stale, name) || name == kOutputListName) continue;
    struct stat st {};
    if (::lstat(entry.path().c_str(), &st) != 0 || !(S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) return undo();
    // linkat without AT_SYMLINK_FOLLOW links a symbolic link itself, not its target.
    if (::linkat(AT_FDCWD, entry.path().c_str(), AT_FDCWD, (staging_ + "/" + name).c_str(), 0) != 0) return undo();
    linked.push_back(name);
  }
  if (ec) return undo();
  std::sort(linked.begin(), linked.end());
  ::chmod(staging_.c_str(), dirStat.st_mode & 07777);
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
    ::chmod(staging_.c_str(), 0700);
    return undo();
  }
  // staging_ now names the old directory. Its entries that the new one lacks, or holds as another
  // file, appeared after the links were made: they move over (ours always win).
  for (const auto& entry : std::filesystem::directory_iterator(staging_, ec)) {
    const std::string name = entry.path().filename().string();
    if (listed(written, name) || listed(stale, name) || name == kOutputListName) continue;
    struct stat before {}, now {};
    if (::lstat(entry.path().c_str(), &before) != 0) continue;
    if (::lstat((dir_ + "/" + name).c_str(), &now) == 0 && sameFile(before, now)) continue;
    ::rename(entry.path().c_str(), (dir_ + "/" + name).c_str());
  }
  return true;
}

void StagedDirectory::commit() {
  std::error_code ec;
  // The list of what this commit writes, staged with the files.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(staging_)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += n + "\n";
  writeFileAtomically(staging_ + "/" + kOutputListName, list);
  const std::size_t slash = dir_.rfind('/');
  const DirectoryLock lock(slash == std::string::npos ? "." : slash == 0 ? "/" : dir_.substr(0, slash));
  if (!std::filesystem::exists(dir_, ec)) {
    // mkdtemp made the staging directory 0700; the output is an ordinary directory.
    ::chmod(staging_.c_str(), 0777 & ~currentUmask());
    if (std::rename(staging_.c_str(), dir_.c_str()) == 0) {
      committed_ = true;
      return;
    }
    ::chmod(staging_.c_str(), 0700);
  }
  ensureDirectory(dir_);
  // The previous commit's files that this one does not write again: removed, so that the
  // directory never mixes two runs (only names from the list, never the user's files).
  std::vector<std::string> stale;
  {
    std::ifstream previous(dir_ + "/" + kOutputListName);
    std::string old;
    while (std::getline(previous, old))
      if (!old.empty() && old.find('/') == std::string::npos && old != ".." && old != "." &&
          !std::binary_search(names.begin(), names.end(), old))
        stale.push_back(old);
    std::sort(stale.begin(), stale.end());
  }
  names.push_back(kOutputListName);
  std::sort(names.begin(), names.end());
  if (exchangeInto(names, stale)) {
    std::filesystem::remove_all(staging_, ec);  // the old directory: links and stale files only
    committed_ = true;
    return;
  }
  // File by file: each file atomically, the directory as a whole not.
  for (const auto& old : stale) std::filesystem::remove(dir_ + "/" + old, ec);
  for (const auto& entry : std::filesystem::directory_iterator(staging_)) {
    const std::string target = dir_ + "/" + entry.path().filename().string();
    if (std::rename(entry.path().c_str(), target.c_str()) != 0)
      throw InputError(target + ": cannot move the new file into place");
  }
  std::filesystem::remove_all(staging_, ec);
  committed_ = true;
}

std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  // A regular file is read with one read into a buffer of its size (a 32 MB .npy in ~10 ms);
  // anything else (a pipe, /dev/stdin) through the stream buffer.
  std::error_code ec;
  const auto size = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec) : 0;
  if (!ec && size > 0) {
    std::string content(size, '\0');
    in.read(content.data(), std::streamsize(size));
    if (std::size_t(in.gcount()) == size && in.peek() == std::char_traits<char>::eof()) return content;
    in.clear();
    in.seekg(0);  // the file changed under us: read it as a stream
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace anisamp
