#include "io/run_directory.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

namespace fs = std::filesystem;

std::string runDirectoryName(const std::string& target, std::size_t n, uint64_t seed, std::time_t when) {
  const fs::path file = fs::path(target).filename();
  std::string base = (file.extension() == ".json" ? file.stem() : file).string();
  for (char& c : base)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  if (base.empty() || base == "." || base == "..") base = "run";
  char stamp[32];
  std::tm utc{};
  gmtime_r(&when, &utc);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &utc);
  return base + "-n" + std::to_string(n) + "-s" + std::to_string(seed) + "-" + stamp;
}

namespace {

void writeMarker(const std::string& dir) {
  writeFileAtomically(dir + "/" + kRunMarkerName, "an anisamp run's outputs; `anisamp optimize --force` may replace them\n");
}

bool holdsFilesOtherThanTheMarker(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != kRunMarkerName) return true;
  return false;
}

}  // namespace

std::string claimFreshRunDirectory(const std::string& parent, const std::string& name) {
  ensureDirectory(parent);
  for (int k = 1; k < 10000; ++k) {
    const std::string dir = parent + "/" + name + (k == 1 ? "" : "-" + std::to_string(k));
    if (::mkdir(dir.c_str(), 0755) == 0) {
      writeMarker(dir);
      return dir;
    }
    if (errno != EEXIST) throw InputError(dir + ": cannot create the run directory (" + std::strerror(errno) + ")");
  }
  throw InputError(parent + "/" + name + ": 9999 runs of this name already; remove some");
}

void takeRunDirectory(const std::string& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    ensureDirectory(dir);
  } else if (!fs::is_directory(dir, ec)) {
    throw InputError(dir + ": exists and is not a directory");
  } else if (holdsFilesOtherThanTheMarker(dir)) {
    if (!force)
      throw InputError(dir + ": holds another run's files");
    if (!fs::exists(dir + "/" + kRunMarkerName, ec))
      throw InputError(dir + ": not an anisamp run directory (no " + kRunMarkerName +
                       "), so it is never emptied; remove its files yourself");
    for (const auto& entry : fs::directory_iterator(dir)) {
      fs::remove_all(entry.path(), ec);
      if (ec) throw InputError(entry.path().string() + ": cannot remove it (" + ec.message() + ")");
    }
  }
  writeMarker(dir);
}

void pointLatestAt(const std::string& parent, const std::string& dir) {
  const std::string link = parent + "/latest";
  const std::string temp = link + ".tmp-" + std::to_string(::getpid());
  const std::string target = fs::path(dir).filename().string();
  std::error_code ec;
  fs::remove(temp, ec);
  if (::symlink(target.c_str(), temp.c_str()) != 0 || std::rename(temp.c_str(), link.c_str()) != 0) {
    fs::remove(temp, ec);
    throw InputError(link + ": cannot point it at " + dir + " (" + std::strerror(errno) + ")");
  }
}

}  // namespace anisamp
