// Farms: a table of M sets made in shards, each shard a range of global set indices written by
// `anisamp sample|optimize --shard K/S` (or --set-range A:B) as a points file OUT plus its
// manifest OUT.manifest.json, and assembled by `anisamp merge` (docs/farms.md).
//
// Set i of a table depends only on the settings and i (its seed is deriveSeed(seed, i), and an
// optimized set is optimized on its own: optimizers/optimizer.h), so a shard's sets are bit for
// bit those a single run makes at the same indices, on any machine, process or thread count.
//
// Manifest (JSON): {"format": "anisamp-shard", "format_version": 1, "anisamp_version": ...,
//   "producer": "sample"|"optimize", "settings": {...everything that decides the content...},
//   "sets_total": M, "first": A, "count": B - A, "points": N, "dims": d,
//   "points_file": "NAME" (beside the manifest), "file_sha256": ..., "set_sha256": [...],
//   "seeds": [...]}
// Merging refuses (InputError, exit 2, naming the file and what disagrees): different
// settings, producer, N, d or M; gaps and overlaps between shards; a points file or a set whose
// SHA-256 differs from its manifest.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/point_set.h"

namespace anisamp {

struct SetRange {
  std::size_t first = 0, count = 0;
};
// "K/S": shard K (0-based) of S equal-as-possible consecutive ranges of `total` sets, shard K
// holding [floor(K M / S), floor((K + 1) M / S)). InputError naming `flag` otherwise.
SetRange parseShard(const std::string& text, std::size_t total, const std::string& flag = "--shard");
// "A:B": sets A .. B - 1 of `total`.
SetRange parseSetRange(const std::string& text, std::size_t total, const std::string& flag = "--set-range");

struct ShardManifest {
  std::string producer;      // "sample" or "optimize"
  nlohmann::json settings;   // what decides the sets' content; shards merge only when equal
  std::size_t setsTotal = 0, first = 0, count = 0, points = 0;
  int dims = 0;
  std::string pointsFile;    // file name of the points, in the manifest's directory
  std::string fileSha256;
  std::vector<std::string> setSha256;
  std::vector<uint64_t> seeds;  // per set: the seed of its realization
  std::string anisampVersion;
};

std::string manifestPathFor(const std::string& pointsPath);  // pointsPath + ".manifest.json"

// Writes `sets` (realizations range.first ..) to `pointsPath` and their manifest beside it:
// checksums of the file's bytes and of every set, seeds deriveSeed(seed, i).
void writeShard(const std::string& producer, const nlohmann::json& settings, std::size_t setsTotal,
                const SetRange& range, const PointSet& sets, uint64_t seed, const std::string& pointsPath);
void writeShardManifest(const std::string& path, const ShardManifest& manifest);
// The first key whose value differs between two settings objects ("" when they are equal).
std::string firstDifferentKey(const nlohmann::json& a, const nlohmann::json& b);
// Validates every key (type, range, sizes that agree); InputError naming the file and the key.
ShardManifest readShardManifest(const std::string& path);
// True when `path` holds a valid manifest whose points file exists and matches its checksum and
// whose producer and settings are these (a finished shard: re-running it is a no-op).
bool shardIsComplete(const std::string& manifestPath, const std::string& producer, const nlohmann::json& settings);

// Marks a shard as running while it exists: OUT.running holds the host, the process id and the
// start time; the destructor removes it (normal end, error or interruption alike). A process
// killed outright leaves it behind: shardRunState tells that apart from a live run on this host.
class ShardRunMark {
 public:
  explicit ShardRunMark(const std::string& pointsPath);
  ~ShardRunMark();
  ShardRunMark(const ShardRunMark&) = delete;
  ShardRunMark& operator=(const ShardRunMark&) = delete;

 private:
  std::string path_;
};
// "" when no mark; "running on HOST (pid P) since T s" when its process lives (or runs on another
// host, which cannot be asked); "stopped (pid P on this host is gone)" when it died.
std::string shardRunState(const std::string& pointsPath, bool* alive);

struct MergedTable {
  PointSet points;
  ShardManifest manifest;  // sets 0 .. M - 1, checksums of the sets (the file's is the writer's)
};
// Reads the shards (manifest paths, or points files with their manifests beside them), checks
// them against each other and against their checksums, and assembles them in set order.
MergedTable mergeShards(const std::vector<std::string>& paths);

}  // namespace anisamp
