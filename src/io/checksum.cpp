#include "io/checksum.h"

#include <openssl/evp.h>

#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

std::string sha256Hex(const void* data, std::size_t bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(data, bytes, digest, &length, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256: OpenSSL's EVP_Digest failed");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string sha256OfFile(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  return sha256Hex(bytes.data(), bytes.size());
}

std::string sha256OfSet(const PointSet& points, std::size_t s) {
  static_assert(sizeof(double) == 8, "IEEE doubles");
  return sha256Hex(points.set(s), points.points() * points.dims() * sizeof(double));
}

}  // namespace anisamp
