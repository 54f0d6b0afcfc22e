// Reading and writing point sets. The format is chosen by the file extension:
//   .txt  UTK text: one point per line, white-space separated coordinates, realizations
//         separated by a line starting with '#'. Written with shortest round-trip digits, so
//         a write-read round trip is exact.
//   .bin  UTK binary, little endian: bytes 0-3 magic "UTK!" (uint32 0x214B5455), byte 4 the
//         data type (4 = float32, 5 = float64; the integer codes 0-3 are rejected), bytes 5-7
//         zero, then uint32 M (sets), uint32 N (points), uint32 D (dims) at offsets 8, 12, 16,
//         then M*N*D values from offset 20 in (set, point, dim) order. Written as float64.
//   .npy  NumPy format 1.0, little-endian float64 (float32 also read), C order, shape (N, D)
//         for one set and (M, N, D) for several.
//   .h    write only: a C++17 header with a constexpr table [M][N][D] (see HeaderOptions).
// Reading checks everything and throws InputError naming the file and the line or byte
// offset: non-numeric tokens, NaN/Inf, ragged lines, coordinates outside [0,1) (unless
// ReadOptions::wrap maps them mod 1), empty files, truncated data, bad magic, overflowing sizes.
// Writing is atomic (io/atomic_file.h).
#pragma once
#include <string>
#include <vector>

#include "core/point_set.h"

namespace anisamp {

struct ReadOptions {
  bool wrap = false;  // map coordinates outside [0,1) into it (mod 1) instead of failing
};

struct HeaderOptions {
  std::string valueType = "float";        // "float" or "double"
  std::string nameSpace = "anisamp_table"; // C++ namespace of the table
  std::string arrayName = "kSamples";      // name of the constexpr array
};

struct WriteOptions {
  HeaderOptions header;
};

enum class PointFormat { Text, UtkBinary, Npy, CppHeader };

// InputError for an unknown extension.
PointFormat formatFromPath(const std::string& path);

PointSet readPointSet(const std::string& path, const ReadOptions& options = {});
// A file's content already in memory, in the format `path`'s extension names.
PointSet parsePointSet(const std::string& content, const std::string& path, const ReadOptions& options = {});
void writePointSet(const std::string& path, const PointSet& points,
                   const WriteOptions& options = {});
// The bytes writePointSet writes (for writers that also checksum them).
std::string formatPointSet(const std::string& path, const PointSet& points, const WriteOptions& options = {});
// The .txt rendering (for standard output).
std::string formatText(const PointSet& points);

// Format implementations (one file each); `path` is used in error messages only.
PointSet parseText(const std::string& content, const std::string& path, const ReadOptions& o);
PointSet parseUtkBinary(const std::string& content, const std::string& path,
                        const ReadOptions& o);
PointSet parseNpy(const std::string& content, const std::string& path, const ReadOptions& o);
std::string formatUtkBinary(const PointSet& points);
std::string formatNpy(const PointSet& points);
// Any C-order float64 array (spectra, maps) in .npy format 1.0.
std::string formatNpyArray(const std::vector<std::size_t>& shape, const double* data);
std::string formatCppHeader(const PointSet& points, const HeaderOptions& options);

// Shared check for all readers: a value must be finite and in [0,1) (or is wrapped). `where`
// locates it ("file.txt:12" or "file.bin: byte 44").
double checkedCoordinate(double v, const ReadOptions& o, const std::string& where);
// Decodes out.size() little-endian float32 (width 4) or float64 (width 8) values starting at
// byte `offset`, each checked by checkedCoordinate with its byte offset.
void decodeCoordinates(const std::string& content, std::size_t offset, std::size_t width,
                       const ReadOptions& o, const std::string& path, std::vector<double>& out);

}  // namespace anisamp
