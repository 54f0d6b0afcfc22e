// PointSet: M realizations ("sets") of N points in d dimensions on the unit torus [0,1)^d.
//
// Storage is one contiguous row-major block, value(m, k, j) = data[(m*N + k)*d + j], which is
// also the layout of the .npy (M, N, D) array and of the UTK binary format, so I/O is a copy.
// A PointSet owns its data; copies are deep. Not thread-safe for concurrent writes to one set,
// but distinct sets may be written from distinct threads.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace anisamp {

class PointSet {
 public:
  PointSet() = default;
  // All coordinates start at 0.
  PointSet(std::size_t sets, std::size_t points, std::size_t dims);

  std::size_t sets() const { return sets_; }
  std::size_t points() const { return points_; }
  std::size_t dims() const { return dims_; }
  bool empty() const { return data_.empty(); }

  double& at(std::size_t set, std::size_t point, std::size_t dim) {
    return data_[(set * points_ + point) * dims_ + dim];
  }
  double at(std::size_t set, std::size_t point, std::size_t dim) const {
    return data_[(set * points_ + point) * dims_ + dim];
  }
  // Start of realization `set`: points() rows of dims() coordinates.
  double* set(std::size_t set) { return data_.data() + set * points_ * dims_; }
  const double* set(std::size_t set) const { return data_.data() + set * points_ * dims_; }

  std::vector<double>& data() { return data_; }
  const std::vector<double>& data() const { return data_; }

  // One realization as its own PointSet (copy).
  PointSet realization(std::size_t set) const;
  // The first m points of every set (a progressive table cut at m); InputError unless
  // 1 <= m <= points().
  PointSet prefix(std::size_t m) const;
  // A PointSet with only the given axes, in that order (for projections).
  PointSet project(const std::vector<int>& axes) const;
  // Appends the realizations of `other`; throws InputError unless N and d agree.
  void append(const PointSet& other, const std::string& what);

  // Human-readable shape, e.g. "4 sets x 1024 points x 2 dims".
  std::string describe() const;

 private:
  std::size_t sets_ = 0, points_ = 0, dims_ = 0;
  std::vector<double> data_;
};

// Largest dimension the toolkit accepts for a point set.
constexpr std::size_t kMaxDimensions = 64;

}  // namespace anisamp
