#include "core/memory_budget.h"

#include <unistd.h>

#include <cstdlib>
#include <limits>

#include "core/error.h"

namespace anisamp {

std::size_t memoryLimitBytes() {
  static const std::size_t limit = [] {  // read once per process
    if (const char* env = std::getenv("ANISAMP_MEMORY_LIMIT_MB")) {
      char* end = nullptr;
      const unsigned long long mb = std::strtoull(env, &end, 10);
      if (end != env && *end == 0 && mb > 0 && mb < (1ull << 40)) return std::size_t(mb) << 20;
    }
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return std::numeric_limits<std::size_t>::max();
    return std::size_t(pages) * std::size_t(page);
  }();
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
                     " this machine has (set ANISAMP_MEMORY_LIMIT_MB to change the limit)");
  return bytes;
}

}  // namespace anisamp
