// One directory per run, so that two runs never overwrite or mix each other's files.
//
// A run directory holds one run's outputs (points, report, checkpoint) and a marker file,
// kRunMarkerName, that says an anisamp run made it. Runs claim a fresh directory by an exclusive
// mkdir; a directory named by the user is taken only when it does not exist or is empty, or,
// with `force`, when it is an earlier run's (it holds the marker): its files are then deleted
// first. A directory without the marker is never emptied, whatever the flags.
#pragma once
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <string>

namespace anisamp {

constexpr const char* kRunMarkerName = ".anisamp-run";

// "<target>-n<N>-s<seed>-<UTC yyyymmdd-hhmmss>", the name of a run started at `when`: a target
// given as a path names the run by its file's stem (without .json); characters other than
// letters, digits, '-', '_' and '.' become '_'.
std::string runDirectoryName(const std::string& target, std::size_t n, uint64_t seed, std::time_t when);

// Creates parent/name, or parent/name-2, -3, ... when it exists (exclusive: two runs started in
// the same second get different directories), writes the marker, and returns the path.
std::string claimFreshRunDirectory(const std::string& parent, const std::string& name);

// Takes `dir` for a run: creates it (and its parents) when missing; an empty directory (or one
// holding only the marker: a run that wrote nothing) is taken as it is; a non-empty one throws InputError naming it, unless `force` and it holds the marker,
// in which case its entries are removed. Writes the marker.
void takeRunDirectory(const std::string& dir, bool force);

// Points parent/latest at `dir` (a relative symbolic link, replaced atomically), so that the
// newest run's report is always at parent/latest/report.md.
void pointLatestAt(const std::string& parent, const std::string& dir);

}  // namespace anisamp
