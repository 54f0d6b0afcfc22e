// UTK binary format (byte layout in point_io.h).
#include <cstdint>
#include <cstring>

#include "core/error.h"
#include "io/point_io.h"

namespace anisamp {

namespace {
constexpr uint32_t kUtkMagic = 0x214B5455;  // the bytes "UTK!" read as little-endian uint32
constexpr uint8_t kUtkFloat32 = 4, kUtkFloat64 = 5;
constexpr std::size_t kUtkHeaderBytes = 20;

uint32_t readU32(const std::string& c, std::size_t at) {
  uint32_t v;
  std::memcpy(&v, c.data() + at, 4);
  return v;
}
}  // namespace

PointSet parseUtkBinary(const std::string& content, const std::string& path,
                        const ReadOptions& o) {
  if (content.size() < kUtkHeaderBytes)
    throw InputError(path + ": truncated header: " + std::to_string(content.size()) +
                     " bytes, a UTK binary header has 20");
  if (readU32(content, 0) != kUtkMagic)
    throw InputError(path + ": byte 0: wrong magic number (expected \"UTK!\")");
  uint8_t type = static_cast<uint8_t>(content[4]);
  if (type != kUtkFloat32 && type != kUtkFloat64)
    throw InputError(path + ": byte 4: data type code " + std::to_string(type) +
                     " is not floating point (4 = float32, 5 = float64)");
  for (std::size_t at = 5; at < 8; ++at)
    if (content[at] != 0)
      throw InputError(path + ": byte " + std::to_string(at) + ": must be 0 (bytes 5-7 of a UTK binary header are zero)");
  const uint64_t m = readU32(content, 8), n = readU32(content, 12), d = readU32(content, 16);
  if (m == 0 || n == 0 || d == 0)
    throw InputError(path + ": byte 8: sets, points and dims must be positive (got " +
                     std::to_string(m) + ", " + std::to_string(n) + ", " + std::to_string(d) + ")");
  if (d > kMaxDimensions)
    throw InputError(path + ": byte 16: dimension " + std::to_string(d) + " exceeds " +
                     std::to_string(kMaxDimensions));
  const uint64_t width = type == kUtkFloat64 ? 8 : 4;
  // Each factor is below 2^32, so m*n fits; guard the next products against overflow.
  const uint64_t mn = m * n;
  if (mn > UINT64_MAX / d || mn * d > (UINT64_MAX - kUtkHeaderBytes) / width)
    throw InputError(path + ": byte 8: sizes " + std::to_string(m) + " x " + std::to_string(n) +
                     " x " + std::to_string(d) + " overflow");
  const uint64_t count = mn * d;
  const uint64_t need = kUtkHeaderBytes + count * width;
  if (content.size() < need)
    throw InputError(path + ": truncated: header promises " + std::to_string(count) +
                     " values (" + std::to_string(need) + " bytes), file has " +
                     std::to_string(content.size()) + " bytes");
  if (content.size() > need)
    throw InputError(path + ": byte " + std::to_string(need) + ": " +
                     std::to_string(content.size() - need) + " unexpected trailing bytes");
  PointSet ps(m, n, d);
  decodeCoordinates(content, kUtkHeaderBytes, width, o, path, ps.data());
  return ps;
}

std::string formatUtkBinary(const PointSet& points) {
  std::string out(kUtkHeaderBytes, '\0');
  uint32_t header[5] = {kUtkMagic, kUtkFloat64, static_cast<uint32_t>(points.sets()),
                        static_cast<uint32_t>(points.points()),
                        static_cast<uint32_t>(points.dims())};
  std::memcpy(&out[0], header, sizeof header);
  const auto& data = points.data();
  out.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(double));
  return out;
}

}  // namespace anisamp
