#include "core/memory_budget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include <cstdlib>
#include <limits>

#include "core/error.h"

namespace anisamp {

namespace {

std::size_t softLimit(int resource) {
  struct rlimit r {};
  if (::getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0;
  return std::size_t(r.rlim_cur);
}

// cgroup v2: /proc/self/cgroup holds "0::/PATH"; /sys/fs/cgroup/PATH/memory.max a byte count or "max".
std::size_t cgroupLimit() {
  std::ifstream membership("/proc/self/cgroup");
  std::string line;
  while (std::getline(membership, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    std::ifstream max("/sys/fs/cgroup" + line.substr(3) + "/memory.max");
    std::string value;
    if (!(max >> value) || value == "max") return 0;
    char* end = nullptr;
    const unsigned long long bytes = std::strtoull(value.c_str(), &end, 10);
    return end != value.c_str() && *end == 0 ? std::size_t(bytes) : 0;
  }
  return 0;
}

}  // namespace

MemoryLimitSources readMemoryLimitSources() {
  MemoryLimitSources s;
  if (const char* env = std::getenv("ANISAMP_MEMORY_LIMIT_MB")) {
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(env, &end, 10);
    if (end != env && *end == 0 && mb > 0 && mb < (1ull << 40)) s.environment = std::size_t(mb) << 20;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) s.physical = std::size_t(pages) * std::size_t(page);
  s.addressSpace = softLimit(RLIMIT_AS);
  s.dataSegment = softLimit(RLIMIT_DATA);
  s.cgroup = cgroupLimit();
  return s;
}

std::size_t memoryLimitFrom(const MemoryLimitSources& s) {
  if (s.environment) return s.environment;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  for (const std::size_t l : {s.physical, s.addressSpace, s.dataSegment, s.cgroup})
    if (l) limit = std::min(limit, l);
  return limit;
}

std::size_t memoryLimitBytes() {
  static const std::size_t limit = memoryLimitFrom(readMemoryLimitSources());  // read once per process
  return limit;
}

bool fitsInMemory(std::size_t count, std::size_t bytesEach) {
  return bytesEach == 0 || (count <= std::numeric_limits<std::size_t>::max() / bytesEach &&
                            count * bytesEach <= memoryLimitBytes());
}

std::size_t requireMemory(std::size_t count, std::size_t bytesEach, const std::string& what) {
  auto gib = [](double bytes) { return std::to_string(bytes / double(1ull << 30)).substr(0, 6) + " GiB"; };
  const std::size_t limit = memoryLimitBytes();
  if (bytesEach != 0 && count > std::numeric_limits<std::size_t>::max() / bytesEach)
    throw InputError(what + " is too large to address (" + std::to_string(count) + " x " + std::to_string(bytesEach) +
                     " bytes)");
  const std::size_t bytes = count * bytesEach;
  if (bytes > limit)
    throw InputError(what + " needs " + gib(double(bytes)) + ", more than the " + gib(double(limit)) +
                     " this process may use (physical memory, ulimit -v/-d or the cgroup's memory.max; set "
                     "ANISAMP_MEMORY_LIMIT_MB to change the limit)");
  return bytes;
}

}  // namespace anisamp
