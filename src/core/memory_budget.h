// Memory checked before it is allocated: a size that cannot fit is an InputError that names
// what needed it, how much, and the limit, instead of std::bad_alloc (exit 3) or the kernel's
// OOM killer. The limit is what this process may use: the smallest of the machine's physical
// memory (sysconf), its address-space and data limits (ulimit -v, -d) and its cgroup's memory.max
// (a container's or a batch scheduler's limit, cgroup v2), or ANISAMP_MEMORY_LIMIT_MB when set.
#pragma once
#include <cstddef>
#include <string>

namespace anisamp {

// Where a memory limit can come from; 0 where that source sets none.
struct MemoryLimitSources {
  std::size_t environment = 0;   // ANISAMP_MEMORY_LIMIT_MB (a positive whole number of MiB)
  std::size_t physical = 0;      // sysconf(_SC_PHYS_PAGES) x page size
  std::size_t addressSpace = 0;  // RLIMIT_AS's soft limit
  std::size_t dataSegment = 0;   // RLIMIT_DATA's soft limit
  std::size_t cgroup = 0;        // memory.max of this process's cgroup (v2)
};
MemoryLimitSources readMemoryLimitSources();
// The environment's limit when set, else the smallest of the others (SIZE_MAX when none is).
std::size_t memoryLimitFrom(const MemoryLimitSources& sources);

// Bytes the toolkit may allocate (memoryLimitFrom(readMemoryLimitSources()), read once per process).
std::size_t memoryLimitBytes();
// The check of requireMemory without building its message (for hot constructors).
bool fitsInMemory(std::size_t count, std::size_t bytesEach);
// count x bytesEach, checked for overflow and against memoryLimitBytes(); `what` names it
// ("7 sets x 2147483648 points x 2 dims") in the error.
std::size_t requireMemory(std::size_t count, std::size_t bytesEach, const std::string& what);

}  // namespace anisamp
