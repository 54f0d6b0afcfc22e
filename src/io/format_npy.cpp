// NumPy .npy format version 1.0 (https://numpy.org/neps/nep-0001-npy-format.html):
// magic "\x93NUMPY", version bytes 1 0, uint16 little-endian header length, an ASCII Python
// dict {'descr': '<f8', 'fortran_order': False, 'shape': (...), } padded with spaces and a
// final '\n' so that the data starts at a multiple of 64 bytes, then the raw values.
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/params.h"
#include "io/point_io.h"

namespace anisamp {

namespace {
const char kNpyMagic[] = "\x93NUMPY";

// The value text after 'key': in the header dict, up to the matching delimiter.
std::string dictValue(const std::string& header, const std::string& key, const std::string& path) {
  std::size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) throw InputError(path + ": npy header has no '" + key + "' key");
  // Python keeps the last of a repeated key, a first-match reader the first: refuse the ambiguity.
  if (header.find("'" + key + "'", k + key.size() + 2) != std::string::npos)
    throw InputError(path + ": npy header has the key '" + key + "' more than once");
  std::size_t colon = header.find(':', k);
  if (colon == std::string::npos) throw InputError(path + ": npy header: malformed '" + key + "'");
  std::size_t start = header.find_first_not_of(' ', colon + 1);
  if (start == std::string::npos) throw InputError(path + ": npy header: malformed '" + key + "'");
  std::size_t end;
  if (header[start] == '(') {
    end = header.find(')', start);
    if (end == std::string::npos) throw InputError(path + ": npy header: unterminated shape");
    return header.substr(start + 1, end - start - 1);
  }
  if (header[start] == '\'') {
    end = header.find('\'', start + 1);
    if (end == std::string::npos) throw InputError(path + ": npy header: unterminated string");
    return header.substr(start + 1, end - start - 1);
  }
  end = header.find_first_of(",}", start);
  return header.substr(start, end - start);
}
}  // namespace

PointSet parseNpy(const std::string& content, const std::string& path, const ReadOptions& o) {
  if (content.size() < 10 || std::memcmp(content.data(), kNpyMagic, 6) != 0)
    throw InputError(path + ": byte 0: not a .npy file (wrong magic)");
  const int major = static_cast<unsigned char>(content[6]);
  std::size_t headerLen, headerStart;
  if (major == 1) {
    headerLen = static_cast<unsigned char>(content[8]) |
                (static_cast<std::size_t>(static_cast<unsigned char>(content[9])) << 8);
    headerStart = 10;
  } else if (major == 2 || major == 3) {
    if (content.size() < 12) throw InputError(path + ": truncated npy header");
    uint32_t len;
    std::memcpy(&len, content.data() + 8, 4);
    headerLen = len;
    headerStart = 12;
  } else {
    throw InputError(path + ": byte 6: unsupported npy version " + std::to_string(major));
  }
  if (content.size() < headerStart + headerLen)
    throw InputError(path + ": truncated npy header (" + std::to_string(headerLen) + " bytes promised)");
  const std::string header = content.substr(headerStart, headerLen);
  const std::string descr = dictValue(header, "descr", path);
  std::size_t width;
  if (descr == "<f8") width = 8;
  else if (descr == "<f4") width = 4;
  else throw InputError(path + ": npy dtype '" + descr + "' is not little-endian float64 or float32");
  if (dictValue(header, "fortran_order", path) != "False")
    throw InputError(path + ": npy arrays in Fortran order are not supported");
  std::vector<uint64_t> shape;
  std::string shapeText = dictValue(header, "shape", path);
  std::size_t p = 0;
  while (p < shapeText.size()) {
    std::size_t q = shapeText.find(',', p);
    if (q == std::string::npos) q = shapeText.size();
    std::string item = shapeText.substr(p, q - p);
    std::size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a != std::string::npos) {
      item = item.substr(a, b - a + 1);
      int64_t v;
      if (!parseInt64(item, v) || v < 0) throw InputError(path + ": npy shape entry '" + item + "' is invalid");
      shape.push_back(static_cast<uint64_t>(v));
    }
    p = q + 1;
  }
  if (shape.size() != 2 && shape.size() != 3)
    throw InputError(path + ": npy shape has " + std::to_string(shape.size()) +
                     " axes; expected (N, D) or (M, N, D)");
  const uint64_t m = shape.size() == 3 ? shape[0] : 1;
  const uint64_t n = shape[shape.size() - 2], d = shape.back();
  if (m == 0 || n == 0 || d == 0) throw InputError(path + ": npy array is empty");
  if (d > kMaxDimensions)
    throw InputError(path + ": npy dimension " + std::to_string(d) + " exceeds " + std::to_string(kMaxDimensions));
  const uint64_t limit = UINT64_MAX / 8;
  if (m > limit / n || m * n > limit / d)
    throw InputError(path + ": npy shape overflows");
  const uint64_t count = m * n * d;
  const std::size_t dataStart = headerStart + headerLen;
  if ((content.size() - dataStart) / width < count || (content.size() - dataStart) != count * width)
    throw InputError(path + ": byte " + std::to_string(dataStart) + ": data has " +
                     std::to_string(content.size() - dataStart) + " bytes, shape needs " +
                     std::to_string(count * width) + (content.size() - dataStart < count * width ? " (truncated)" : ""));
  PointSet ps(m, n, d);
  decodeCoordinates(content, dataStart, width, o, path, ps.data());
  return ps;
}

std::string formatNpyArray(const std::vector<std::size_t>& shape, const double* data) {
  std::string dims;
  std::size_t count = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    dims += (i ? ", " : "") + std::to_string(shape[i]);
    count *= shape[i];
  }
  if (shape.size() == 1) dims += ",";  // Python's 1-tuple
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + dims + "), }";
  std::size_t total = 10 + dict.size() + 1;
  std::size_t padded = (total + 63) / 64 * 64;
  dict.append(padded - total, ' ');
  dict += '\n';
  std::string out(kNpyMagic, 6);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>((dict.size() >> 8) & 0xff);
  out += dict;
  out.append(reinterpret_cast<const char*>(data), count * sizeof(double));
  return out;
}

std::string formatNpy(const PointSet& points) {
  std::vector<std::size_t> shape;
  if (points.sets() > 1) shape.push_back(points.sets());
  shape.push_back(points.points());
  shape.push_back(points.dims());
  return formatNpyArray(shape, points.data().data());
}

}  // namespace anisamp
