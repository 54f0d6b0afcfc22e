// pmj02: progressive multi-jittered (0,2) sequences (Christensen, Kensler & Kilpatrick 2018),
// the 2D sequence Pixar's RenderMan and pbrt-v4 (its PMJ02BN tables, padded to higher
// dimensions) ship. Every prefix of 2^m points is a (0,m,2)-net in base 2: each of the m + 1
// partitions of the square into 2^m elementary intervals (2^a x 2^(m-a) cells) holds exactly one
// point per cell; prefixes of 4^k points are also jittered on the 2^k x 2^k grid.
//
// Construction, by doubling: from 4^k points to 2 * 4^k, each point of the n x n grid (n = 2^k)
// gets a partner in the diagonally opposite quarter of its cell; from 2 * 4^k to 4^(k+1), each
// cell's two empty quarters get one point each, the first chosen at random between the two and
// filled for every cell before the second (so the prefix after the first pass is balanced too).
// Inside its quarter a new point goes to a free column and row of the finest 1D partitions of
// the next power of two whose elementary intervals of every shape are all free (m + 1 occupancy
// tables), then uniformly inside that cell (see place()). A valid position always exists (the paper's argument: the quarter meets
// exactly the free intervals its cell's existing points leave); a draw budget guards against a
// bug turning into a hang (std::logic_error, an internal error). Any N: the first N points of
// the sequence of the next power of two. Deterministic by seed; no keys.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/samplers.h"

namespace anisamp {

namespace {

class Pmj02Builder {
 public:
  Pmj02Builder(std::size_t total, uint64_t seed) : rng_(seed), points_(2 * total) {}

  void build(std::size_t total) {
    points_[0] = rng_.uniform();
    points_[1] = rng_.uniform();
    count_ = 1;
    for (std::size_t n = 1; count_ < total; n *= 2) {
      // count_ = n^2 here: double into the diagonal quarters.
      startLevel(2 * count_);
      const std::size_t squares = count_;
      for (std::size_t s = 0; s < squares; ++s) {
        int qx, qy;
        quarter(s, n, qx, qy);
        place(s, n, 1 - qx, 1 - qy);
      }
      if (count_ >= total) break;
      // count_ = 2 n^2: the two empty quarters of each cell.
      startLevel(2 * count_);
      std::vector<int> firstX(squares), firstY(squares);
      for (std::size_t s = 0; s < squares; ++s) {
        int qx, qy;
        quarter(s, n, qx, qy);
        if (rng_.below(2)) qx = 1 - qx;
        else qy = 1 - qy;
        firstX[s] = qx;
        firstY[s] = qy;
        place(s, n, qx, qy);
      }
      for (std::size_t s = 0; s < squares; ++s) place(s, n, 1 - firstX[s], 1 - firstY[s]);
    }
  }

  const std::vector<double>& points() const { return points_; }

 private:
  // The quarter (qx, qy) of its n x n cell that point s occupies.
  void quarter(std::size_t s, std::size_t n, int& qx, int& qy) const {
    const double x = points_[2 * s] * double(n), y = points_[2 * s + 1] * double(n);
    qx = int(std::floor(2.0 * (x - std::floor(x))));
    qy = int(std::floor(2.0 * (y - std::floor(y))));
  }

  // Occupancy tables of every elementary-interval shape of `level` = 2^m points, filled with
  // the points so far.
  void startLevel(std::size_t level) {
    level_ = level;
    log2Level_ = 0;
    while ((std::size_t(1) << log2Level_) < level) ++log2Level_;
    occupied_.assign(std::size_t(log2Level_ + 1), std::vector<char>(level, 0));
    for (std::size_t s = 0; s < count_; ++s) mark(points_[2 * s], points_[2 * s + 1]);
  }

  std::size_t cell(int shape, double x, double y) const {
    const std::size_t xdivs = std::size_t(1) << (log2Level_ - shape), ydivs = std::size_t(1) << shape;
    const std::size_t cx = std::min(xdivs - 1, std::size_t(x * double(xdivs)));
    const std::size_t cy = std::min(ydivs - 1, std::size_t(y * double(ydivs)));
    return cy * xdivs + cx;
  }
  void mark(double x, double y) {
    for (int shape = 0; shape <= log2Level_; ++shape) occupied_[shape][cell(shape, x, y)] = 1;
  }

  // A new point in quarter (qx, qy) of the cell of point s on the n x n grid. At 2^m points, a
  // point in column c and row r of the finest partitions (2^m columns, 2^m rows) lies in cell
  // (c >> a, r >> (m - a)) of shape a, whatever its position inside them: validity is a property
  // of (c, r). So: a random free column of the quarter, then a uniform choice among the rows that
  // make it valid (if none, that column is dropped and another drawn), then a uniform position in
  // the chosen column and row.
  void place(std::size_t s, std::size_t n, int qx, int qy) {
    const double i = std::floor(points_[2 * s] * double(n)), j = std::floor(points_[2 * s + 1] * double(n));
    const std::size_t span = level_ / (2 * n);  // columns (and rows) of a quarter
    const std::size_t c0 = (std::size_t(i) * 2 + qx) * span, r0 = (std::size_t(j) * 2 + qy) * span;
    columns_.clear();
    for (std::size_t c = c0; c < c0 + span; ++c)
      if (!occupied_[0][c]) columns_.push_back(c);
    while (!columns_.empty()) {
      const std::size_t pick = rng_.below(uint32_t(columns_.size()));
      const std::size_t c = columns_[pick];
      rows_.clear();
      for (std::size_t r = r0; r < r0 + span; ++r)
        if (validCell(c, r)) rows_.push_back(r);
      if (rows_.empty()) {
        columns_[pick] = columns_.back();
        columns_.pop_back();
        continue;
      }
      const std::size_t r = rows_[rng_.below(uint32_t(rows_.size()))];
      const double L = double(level_);
      const double x = std::min((double(c) + rng_.uniform()) / L, std::nextafter(double(c + 1) / L, 0.0));
      const double y = std::min((double(r) + rng_.uniform()) / L, std::nextafter(double(r + 1) / L, 0.0));
      markCell(c, r);
      points_[2 * count_] = x;
      points_[2 * count_ + 1] = y;
      ++count_;
      return;
    }
    throw InternalError("pmj02: no free elementary interval in a quarter (a construction bug)");
  }
  bool validCell(std::size_t c, std::size_t r) const {
    // Row-like shapes first: the finest rows are the most often taken, so most candidates fail
    // at the first test (about 2x faster at 65536 points than testing column-like shapes first).
    for (int a = log2Level_; a >= 0; --a)
      if (occupied_[a][(r >> (log2Level_ - a)) * (level_ >> a) + (c >> a)]) return false;
    return true;
  }
  void markCell(std::size_t c, std::size_t r) {
    for (int a = 0; a <= log2Level_; ++a) occupied_[a][(r >> (log2Level_ - a)) * (level_ >> a) + (c >> a)] = 1;
  }

  Rng rng_;
  std::vector<double> points_;  // 2 x capacity
  std::size_t count_ = 0, level_ = 1;
  int log2Level_ = 0;
  std::vector<std::vector<char>> occupied_;  // per shape a: 2^(m-a) x 2^a cells
  std::vector<std::size_t> columns_, rows_;   // free finest strata of the quarter being filled
};

class Pmj02Sampler final : public Sampler {
 public:
  std::string name() const override { return "pmj02"; }
  DimensionRange dimensions() const override { return {2, 2}; }
  void generate(std::size_t n, int d, uint64_t seed, double* out) const override {
    std::size_t total = 1;
    while (total < n) total *= 2;
    Pmj02Builder builder(total, seed);
    builder.build(total);
    const std::vector<double>& p = builder.points();
    for (std::size_t k = 0; k < n * 2; ++k) out[k] = p[k];
  }
};

}  // namespace

std::unique_ptr<Sampler> createPmj02Sampler(const ParamSet&) { return std::make_unique<Pmj02Sampler>(); }

}  // namespace anisamp
