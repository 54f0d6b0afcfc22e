#include <cmath>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"

namespace anisamp {

void addPointOutputOptions(CLI::App& cmd, PointOutputOptions& o) {
  cmd.add_option("-o,--output", o.path,
                 "output file; format by extension: .txt .bin .npy .h (default: .txt to stdout)");
  addHeaderOptions(cmd, o.write);
}

void addHeaderOptions(CLI::App& cmd, WriteOptions& write) {
  cmd.add_option("--header-type", write.header.valueType, "value type of a .h table (uint32: fixed point x 2^32, as pbrt-v4 stores its tables)")
      ->check(CLI::IsMember({"float", "double", "uint32"}))
      ->capture_default_str();
  cmd.add_option("--header-namespace", write.header.nameSpace, "C++ namespace of a .h table")
      ->capture_default_str();
  cmd.add_option("--header-array", write.header.arrayName, "array name of a .h table")
      ->capture_default_str();
}

CLI::Validator finiteIn(double lo, double hi) {
  std::ostringstream name;
  name << "in [" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& text) {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return std::string("not a number: '" + text + "'");
        } catch (...) {
          return std::string("not a number: '" + text + "'");
        }
        if (!std::isfinite(v) || v < lo || v > hi)
          return "must be finite and in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + text;
        return std::string();
      },
      name.str());
}

void addShardFlags(CLI::App& cmd, ShardFlags& f) {
  auto* shard = cmd.add_option("--shard", f.shard,
                               "make only shard K of S (K/S, 0-based) of the -m sets, with a manifest beside -o "
                               "(farms: docs/farms.md)");
  auto* range = cmd.add_option("--set-range", f.setRange, "make only sets A..B-1 (A:B) of the -m sets, with a manifest");
  shard->excludes(range);
}

SetRange resolveShard(const ShardFlags& f, std::size_t total) {
  if (!f.shard.empty()) return parseShard(f.shard, total);
  if (!f.setRange.empty()) return parseSetRange(f.setRange, total);
  return {0, total};
}

void checkShardOutput(const ShardFlags& f, const std::string& path) {
  if (!f.active()) return;
  if (path.size() < 4 || path.compare(path.size() - 4, 4, ".npy") != 0)
    throw OptionError("-o " + (path.empty() ? std::string("(none)") : path) +
                     ": a shard is written as .npy (lossless doubles, checked against its manifest when merged); "
                     "merge writes any format");
}

void emitPoints(const PointSet& points, const PointOutputOptions& o, const std::string& what) {
  if (o.path.empty()) {
    std::cout << formatText(points);
    std::cout.flush();
    return;
  }
  writePointSet(o.path, points, o.write);
  std::cerr << "anisamp: wrote " << what << " (" << points.describe() << ") to " << o.path << "\n";
}

}  // namespace anisamp
