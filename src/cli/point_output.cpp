#include <iostream>

#include "cli/commands.h"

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
