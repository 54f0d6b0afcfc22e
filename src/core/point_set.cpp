#include "core/point_set.h"

#include <algorithm>

#include "core/error.h"
#include "core/memory_budget.h"

namespace anisamp {

namespace {
std::size_t checkedCoordinates(std::size_t sets, std::size_t points, std::size_t dims) {
  if ((points == 0 || sets <= std::size_t(-1) / points) && fitsInMemory(sets * points, dims * sizeof(double)))
    return sets * points * dims;  // the common case: no message to build
  const std::string what = std::to_string(sets) + " sets x " + std::to_string(points) + " points x " +
                           std::to_string(dims) + " dims";
  if (points != 0 && sets > std::size_t(-1) / points) throw InputError(what + " is too large to address");
  requireMemory(sets * points, dims * sizeof(double), what);
  return sets * points * dims;
}
}  // namespace

PointSet::PointSet(std::size_t sets, std::size_t points, std::size_t dims)
    : sets_(sets), points_(points), dims_(dims), data_(checkedCoordinates(sets, points, dims), 0.0) {}

PointSet PointSet::prefix(std::size_t m) const {
  if (m < 1 || m > points_)
    throw InputError("a prefix of " + std::to_string(m) + " points of sets of " + std::to_string(points_));
  PointSet out(sets_, m, dims_);
  for (std::size_t s = 0; s < sets_; ++s) std::copy(set(s), set(s) + m * dims_, out.set(s));
  return out;
}

PointSet PointSet::realization(std::size_t s) const {
  PointSet one(1, points_, dims_);
  std::copy(set(s), set(s) + points_ * dims_, one.set(0));
  return one;
}

PointSet PointSet::project(const std::vector<int>& axes) const {
  for (int a : axes)
    if (a < 0 || static_cast<std::size_t>(a) >= dims_)
      throw InputError("axis " + std::to_string(a) + " is outside the " + std::to_string(dims_) +
                       " dimensions of the point set");
  PointSet out(sets_, points_, axes.size());
  for (std::size_t s = 0; s < sets_; ++s)
    for (std::size_t k = 0; k < points_; ++k)
      for (std::size_t j = 0; j < axes.size(); ++j) out.at(s, k, j) = at(s, k, axes[j]);
  return out;
}

void PointSet::append(const PointSet& other, const std::string& what) {
  if (empty()) {
    *this = other;
    return;
  }
  if (other.points_ != points_ || other.dims_ != dims_)
    throw InputError(what + ": has " + std::to_string(other.points_) + " points of dimension " +
                     std::to_string(other.dims_) + ", but earlier sets have " +
                     std::to_string(points_) + " points of dimension " + std::to_string(dims_));
  data_.insert(data_.end(), other.data_.begin(), other.data_.end());
  sets_ += other.sets_;
}

std::string PointSet::describe() const {
  return std::to_string(sets_) + (sets_ == 1 ? " set x " : " sets x ") + std::to_string(points_) +
         " points x " + std::to_string(dims_) + (dims_ == 1 ? " dim" : " dims");
}

}  // namespace anisamp
