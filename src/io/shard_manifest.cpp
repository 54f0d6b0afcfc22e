#include "io/shard_manifest.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/point_io.h"

namespace anisamp {

namespace {

constexpr int kFormatVersion = 1;

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string fileNameOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool exists(const std::string& path) { return std::filesystem::exists(path); }

// Parses a non-negative integer that fills `text` entirely.
bool parseCount(const std::string& text, std::size_t& out) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoull(text);
  return true;
}

}  // namespace

SetRange parseShard(const std::string& text, std::size_t total, const std::string& flag) {
  const std::size_t slash = text.find('/');
  std::size_t k = 0, shards = 0;
  if (slash == std::string::npos || !parseCount(text.substr(0, slash), k) || !parseCount(text.substr(slash + 1), shards) ||
      shards == 0 || k >= shards)
    throw InputError(flag + ": give K/S with 0 <= K < S (shard K of S), got '" + text + "'");
  if (shards > total)
    throw InputError(flag + " " + text + ": " + std::to_string(shards) + " shards for " + std::to_string(total) +
                     " sets would leave shards empty; use at most " + std::to_string(total));
  // total <= 2^24 and shards <= total: the products fit in 64 bits.
  const std::size_t a = k * total / shards, b = (k + 1) * total / shards;
  return {a, b - a};
}

SetRange parseSetRange(const std::string& text, std::size_t total, const std::string& flag) {
  const std::size_t colon = text.find(':');
  std::size_t a = 0, b = 0;
  if (colon == std::string::npos || !parseCount(text.substr(0, colon), a) || !parseCount(text.substr(colon + 1), b) ||
      a >= b)
    throw InputError(flag + ": give A:B with A < B (sets A .. B-1), got '" + text + "'");
  if (b > total)
    throw InputError(flag + " " + text + ": the table has " + std::to_string(total) + " sets (-m), so B <= " +
                     std::to_string(total));
  return {a, b - a};
}

std::string manifestPathFor(const std::string& pointsPath) { return pointsPath + ".manifest.json"; }

std::string firstDifferentKey(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b.at(k) != v) return k;
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) return k;
  return "";
}

void writeShard(const std::string& producer, const nlohmann::json& settings, std::size_t setsTotal,
                const SetRange& range, const PointSet& sets, uint64_t seed, const std::string& pointsPath) {
  const std::string bytes = formatPointSet(pointsPath, sets);
  writeFileAtomically(pointsPath, bytes);
  ShardManifest m;
  m.producer = producer;
  m.settings = settings;
  m.setsTotal = setsTotal;
  m.first = range.first;
  m.count = range.count;
  m.points = sets.points();
  m.dims = int(sets.dims());
  m.pointsFile = fileNameOf(pointsPath);
  m.fileSha256 = sha256Hex(bytes.data(), bytes.size());
  for (std::size_t s = 0; s < sets.sets(); ++s) {
    m.setSha256.push_back(sha256OfSet(sets, s));
    m.seeds.push_back(deriveSeed(seed, range.first + s));
  }
  m.anisampVersion = ANISAMP_VERSION;
  writeShardManifest(manifestPathFor(pointsPath), m);
}

void writeShardManifest(const std::string& path, const ShardManifest& m) {
  nlohmann::json j = {{"format", "anisamp-shard"},
                      {"format_version", kFormatVersion},
                      {"anisamp_version", m.anisampVersion},
                      {"producer", m.producer},
                      {"settings", m.settings},
                      {"sets_total", m.setsTotal},
                      {"first", m.first},
                      {"count", m.count},
                      {"points", m.points},
                      {"dims", m.dims},
                      {"points_file", m.pointsFile},
                      {"file_sha256", m.fileSha256},
                      {"set_sha256", m.setSha256},
                      {"seeds", m.seeds}};
  writeFileAtomically(path, j.dump(1) + "\n");
}

ShardManifest readShardManifest(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readWholeFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a JSON shard manifest (" + e.what() + ")");
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw InputError(path + ": key '" + key + "' is missing");
    return j.at(key);
  };
  auto count = [&](const char* key, std::size_t max) {
    const auto& v = need(key);
    if (!v.is_number_unsigned() || v.get<std::size_t>() > max)
      throw InputError(path + ": key '" + key + "' must be an integer in 0.." + std::to_string(max));
    return v.get<std::size_t>();
  };
  auto text = [&](const char* key) {
    const auto& v = need(key);
    if (!v.is_string()) throw InputError(path + ": key '" + key + "' must be a string");
    return v.get<std::string>();
  };
  if (text("format") != "anisamp-shard") throw InputError(path + ": key 'format' is not \"anisamp-shard\"");
  if (count("format_version", 1000) != std::size_t(kFormatVersion))
    throw InputError(path + ": key 'format_version' is " + need("format_version").dump() + "; this anisamp reads " +
                     std::to_string(kFormatVersion));
  ShardManifest m;
  m.anisampVersion = text("anisamp_version");
  m.producer = text("producer");
  if (m.producer != "sample" && m.producer != "optimize")
    throw InputError(path + ": key 'producer' is '" + m.producer + "', not sample or optimize");
  m.settings = need("settings");
  if (!m.settings.is_object()) throw InputError(path + ": key 'settings' must be an object");
  m.setsTotal = count("sets_total", std::size_t(1) << 24);
  m.first = count("first", std::size_t(1) << 24);
  m.count = count("count", std::size_t(1) << 24);
  m.points = count("points", std::size_t(1) << 31);
  m.dims = int(count("dims", kMaxDimensions));
  if (m.count == 0 || m.first + m.count > m.setsTotal)
    throw InputError(path + ": keys 'first' " + std::to_string(m.first) + " and 'count' " + std::to_string(m.count) +
                     " do not fit in 'sets_total' " + std::to_string(m.setsTotal));
  if (m.points == 0 || m.dims == 0) throw InputError(path + ": keys 'points' and 'dims' must be positive");
  m.pointsFile = text("points_file");
  if (m.pointsFile.empty() || m.pointsFile.find('/') != std::string::npos || m.pointsFile == "." || m.pointsFile == "..")
    throw InputError(path + ": key 'points_file' must name a file beside the manifest, got '" + m.pointsFile + "'");
  m.fileSha256 = text("file_sha256");
  const auto& sets = need("set_sha256");
  const auto& seeds = need("seeds");
  if (!sets.is_array() || sets.size() != m.count)
    throw InputError(path + ": key 'set_sha256' must list one checksum per set (" + std::to_string(m.count) + ")");
  if (!seeds.is_array() || seeds.size() != m.count)
    throw InputError(path + ": key 'seeds' must list one seed per set (" + std::to_string(m.count) + ")");
  for (const auto& s : sets) {
    if (!s.is_string() || s.get<std::string>().size() != 64) throw InputError(path + ": key 'set_sha256' holds a non-checksum");
    m.setSha256.push_back(s.get<std::string>());
  }
  for (const auto& s : seeds) {
    if (!s.is_number_unsigned()) throw InputError(path + ": key 'seeds' holds a non-seed");
    m.seeds.push_back(s.get<uint64_t>());
  }
  return m;
}

bool shardIsComplete(const std::string& manifestPath, const std::string& producer, const nlohmann::json& settings) {
  if (!exists(manifestPath)) return false;
  const ShardManifest m = readShardManifest(manifestPath);
  const std::string points = directoryOf(manifestPath) + m.pointsFile;
  return m.producer == producer && m.settings == settings && exists(points) && sha256OfFile(points) == m.fileSha256;
}

ShardRunMark::ShardRunMark(const std::string& pointsPath) : path_(pointsPath + ".running") {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  writeFileAtomically(path_, nlohmann::json({{"host", host}, {"pid", long(::getpid())}, {"started", long(std::time(nullptr))}}).dump() + "\n");
}

ShardRunMark::~ShardRunMark() { std::remove(path_.c_str()); }

std::string shardRunState(const std::string& pointsPath, bool* alive) {
  *alive = false;
  const std::string path = pointsPath + ".running";
  if (!exists(path)) return "";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readWholeFile(path));
  } catch (const std::exception&) {
    return "an unreadable run mark " + path;
  }
  const std::string host = j.value("host", std::string("?"));
  const long pid = j.value("pid", 0L), started = j.value("started", 0L);
  char self[256] = {0};
  ::gethostname(self, sizeof self - 1);
  if (host == self && pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
    return "stopped (pid " + std::to_string(pid) + " on this host is gone)";
  *alive = true;
  return "running on " + host + " (pid " + std::to_string(pid) + ") for " + std::to_string(long(std::time(nullptr)) - started) + " s";
}

MergedTable mergeShards(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("merge: give the shards (manifests or their points files)");
  struct Shard {
    std::string manifestPath;
    ShardManifest m;
  };
  std::vector<Shard> shards;
  for (const auto& p : paths) {
    const std::string mp = p.size() > 14 && p.compare(p.size() - 14, 14, ".manifest.json") == 0 ? p : manifestPathFor(p);
    if (!exists(mp)) throw InputError(p + ": no shard manifest " + mp + " (a shard run writes one beside its points)");
    shards.push_back({mp, readShardManifest(mp)});
  }
  const ShardManifest& ref = shards[0].m;
  for (const auto& s : shards) {
    auto differs = [&](const std::string& what, const std::string& mine, const std::string& theirs) {
      throw InputError(s.manifestPath + ": " + what + " " + mine + " differs from " + shards[0].manifestPath + "'s " +
                       theirs + "; shards of one table share every setting");
    };
    if (s.m.producer != ref.producer) differs("producer", s.m.producer, ref.producer);
    if (s.m.setsTotal != ref.setsTotal) differs("sets_total", std::to_string(s.m.setsTotal), std::to_string(ref.setsTotal));
    if (s.m.points != ref.points) differs("points", std::to_string(s.m.points), std::to_string(ref.points));
    if (s.m.dims != ref.dims) differs("dims", std::to_string(s.m.dims), std::to_string(ref.dims));
    if (s.m.settings != ref.settings) {
      const std::string key = firstDifferentKey(ref.settings, s.m.settings);
      differs("setting '" + key + "'", s.m.settings.contains(key) ? s.m.settings.at(key).dump() : "(absent)",
              ref.settings.contains(key) ? ref.settings.at(key).dump() : "(absent)");
    }
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.m.first < b.m.first; });
  std::size_t next = 0;
  for (const auto& s : shards) {
    if (s.m.first > next)
      throw InputError("merge: sets " + std::to_string(next) + " .. " + std::to_string(s.m.first - 1) +
                       " are missing (a gap before " + s.manifestPath + ")");
    if (s.m.first < next)
      throw InputError("merge: " + s.manifestPath + " holds sets from " + std::to_string(s.m.first) +
                       ", which overlap sets already given (up to " + std::to_string(next - 1) + ")");
    next = s.m.first + s.m.count;
  }
  if (next != ref.setsTotal)
    throw InputError("merge: sets " + std::to_string(next) + " .. " + std::to_string(ref.setsTotal - 1) +
                     " are missing (the table has " + std::to_string(ref.setsTotal) + ")");
  MergedTable out;
  out.points = PointSet(ref.setsTotal, ref.points, std::size_t(ref.dims));
  out.manifest = ref;
  out.manifest.first = 0;
  out.manifest.count = ref.setsTotal;
  out.manifest.setSha256.clear();
  out.manifest.seeds.clear();
  for (const auto& s : shards) {
    const std::string pointsPath = directoryOf(s.manifestPath) + s.m.pointsFile;
    if (!exists(pointsPath)) throw InputError(s.manifestPath + ": its points file " + pointsPath + " is missing");
    const std::string bytes = readWholeFile(pointsPath);  // read once: checksummed, then parsed
    if (sha256Hex(bytes.data(), bytes.size()) != s.m.fileSha256)
      throw InputError(pointsPath + ": its SHA-256 differs from the one in " + s.manifestPath + " (the file changed or is damaged)");
    const PointSet ps = parsePointSet(bytes, pointsPath);
    if (ps.sets() != s.m.count || ps.points() != s.m.points || int(ps.dims()) != s.m.dims)
      throw InputError(pointsPath + ": holds " + ps.describe() + ", its manifest says " + std::to_string(s.m.count) +
                       " sets of " + std::to_string(s.m.points) + " " + std::to_string(s.m.dims) + "D points");
    for (std::size_t k = 0; k < ps.sets(); ++k) {
      if (sha256OfSet(ps, k) != s.m.setSha256[k])
        throw InputError(pointsPath + ": set " + std::to_string(s.m.first + k) + " does not match its checksum in " +
                         s.manifestPath);
      std::copy(ps.set(k), ps.set(k) + ps.points() * ps.dims(), out.points.set(s.m.first + k));
      out.manifest.setSha256.push_back(s.m.setSha256[k]);
      out.manifest.seeds.push_back(s.m.seeds[k]);
    }
  }
  return out;
}

}  // namespace anisamp
