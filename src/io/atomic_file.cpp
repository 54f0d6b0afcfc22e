#include "io/atomic_file.h"

#include <fcntl.h>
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

void StagedDirectory::commit() {
  std::error_code ec;
  // The list of what this commit writes, staged with the files.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(staging_)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += n + "\n";
  writeFileAtomically(staging_ + "/" + kOutputListName, list);
  if (!std::filesystem::exists(dir_, ec)) {
    if (std::rename(staging_.c_str(), dir_.c_str()) == 0) {
      committed_ = true;
      return;
    }
  }
  ensureDirectory(dir_);
  // The previous commit's files that this one does not write again: removed, so that the
  // directory never mixes two runs (only names from the list, never the user's files).
  std::ifstream previous(dir_ + "/" + kOutputListName);
  std::string old;
  while (std::getline(previous, old))
    if (!old.empty() && old.find('/') == std::string::npos && old != ".." && old != "." &&
        !std::binary_search(names.begin(), names.end(), old))
      std::filesystem::remove(dir_ + "/" + old, ec);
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
