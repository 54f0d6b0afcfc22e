// Memory checked before it is allocated: a size that cannot fit is an InputError that names
// what needed it, how much, and the limit, instead of std::bad_alloc (exit 3) or the kernel's
// OOM killer. The limit is the machine's physical memory (sysconf), or ANISAMP_MEMORY_LIMIT_MB
// when set (e.g. under a batch scheduler's memory limit).
#pragma once
#include <cstddef>
#include <string>

namespace anisamp {

// Bytes the toolkit may allocate for one object (read once per process).
std::size_t memoryLimitBytes();
// The check of requireMemory without building its message (for hot constructors).
bool fitsInMemory(std::size_t count, std::size_t bytesEach);
// count x bytesEach, checked for overflow and against memoryLimitBytes(); `what` names it
// ("7 sets x 2147483648 points x 2 dims") in the error.
std::size_t requireMemory(std::size_t count, std::size_t bytesEach, const std::string& what);

}  // namespace anisamp
