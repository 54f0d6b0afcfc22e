#include "io/point_io.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "core/torus.h"
#include "io/atomic_file.h"

namespace anisamp {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

PointFormat formatFromPath(const std::string& path) {
  if (endsWith(path, ".txt") || endsWith(path, ".dat")) return PointFormat::Text;
  if (endsWith(path, ".bin")) return PointFormat::UtkBinary;
  if (endsWith(path, ".npy")) return PointFormat::Npy;
  if (endsWith(path, ".h") || endsWith(path, ".hpp")) return PointFormat::CppHeader;
  throw InputError(path + ": unknown point-set format (use .txt, .bin, .npy, or .h to write)");
}

double checkedCoordinate(double v, const ReadOptions& o, const std::string& where) {
  if (!std::isfinite(v)) throw InputError(where + ": coordinate is NaN or infinite");
  if (v < 0.0 || v >= 1.0) {
    if (!o.wrap) {
      char buf[32];
      auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as v
      throw InputError(where + ": coordinate " + std::string(buf, r.ptr) +
                       " is outside [0,1) (use --wrap to map it mod 1)");
    }
    v = wrap01(v);
  }
  return v;
}

void decodeCoordinates(const std::string& content, std::size_t offset, std::size_t width,
                       const ReadOptions& o, const std::string& path, std::vector<double>& out) {
  // One copy of the little-endian values, then one pass that checks them; the message naming
  // the byte is built only for a coordinate that fails (building it for each of 4e6 values
  // cost 0.2 s).
  const std::size_t count = out.size();
  if (width == 8) {
    std::memcpy(out.data(), content.data() + offset, count * 8);
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      float f;
      std::memcpy(&f, content.data() + offset + i * 4, 4);
      out[i] = f;
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    const double v = out[i];
    if (v >= 0.0 && v < 1.0) continue;  // NaN fails both comparisons
    out[i] = checkedCoordinate(v, o, path + ": byte " + std::to_string(offset + i * width));
  }
}

PointSet readPointSet(const std::string& path, const ReadOptions& options) {
  if (formatFromPath(path) == PointFormat::CppHeader) throw InputError(path + ": .h tables can be written, not read");
  return parsePointSet(readWholeFile(path), path, options);
}

PointSet parsePointSet(const std::string& content, const std::string& path, const ReadOptions& options) {
  PointFormat f = formatFromPath(path);
  if (f == PointFormat::CppHeader) throw InputError(path + ": .h tables can be written, not read");
  if (content.empty()) throw InputError(path + ": file is empty");
  switch (f) {
    case PointFormat::Text: return parseText(content, path, options);
    case PointFormat::UtkBinary: return parseUtkBinary(content, path, options);
    default: return parseNpy(content, path, options);
  }
}

void writePointSet(const std::string& path, const PointSet& points, const WriteOptions& options) {
  writeFileAtomically(path, formatPointSet(path, points, options));
}

std::string formatPointSet(const std::string& path, const PointSet& points, const WriteOptions& options) {
  if (points.empty()) throw InputError(path + ": refusing to write an empty point set");
  std::string content;
  switch (formatFromPath(path)) {
    case PointFormat::Text: content = formatText(points); break;
    case PointFormat::UtkBinary: content = formatUtkBinary(points); break;
    case PointFormat::Npy: content = formatNpy(points); break;
    case PointFormat::CppHeader: content = formatCppHeader(points, options.header); break;
  }
  return content;
}

}  // namespace anisamp
