// SHA-256 checksums (OpenSSL's libcrypto, a thin adapter): of files, so that a user can check a
// farm's shards with `sha256sum`, and of point sets' coordinates, so that a merged table can be
// verified set by set whatever file format carried it.
#pragma once
#include <cstddef>
#include <string>

#include "core/point_set.h"

namespace anisamp {

// Lower-case hex SHA-256 of `bytes` bytes at `data`.
std::string sha256Hex(const void* data, std::size_t bytes);
// Of a whole file; InputError naming it if it cannot be read.
std::string sha256OfFile(const std::string& path);
// Of set `s`'s coordinates as little-endian IEEE doubles, row-major (the in-memory layout on
// every platform anisamp builds for).
std::string sha256OfSet(const PointSet& points, std::size_t s);

}  // namespace anisamp
