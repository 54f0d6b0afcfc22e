// Compiled against a header written by `anisamp sample cmj -o table.h`: the table is a
// constexpr array of the promised shape, inside [0,1), and still multi-jittered (each of the
// 8 x 8 cells and each of the 64 strata per axis holds one point) after rounding to float.
// Also a fixed-point (uint32) PMJ02 table: decoded as value * 2^-32, every elementary interval
// of area 1/256 (2^a x 2^(8-a) cells, a = 0..8) holds exactly one point of each set.
#include <cstdint>
#include <cstdio>
#include <type_traits>

#include "cmj_table.h"
#include "pmj02_fixed_table.h"

static_assert(std::is_same<std::remove_cv_t<std::remove_all_extents_t<decltype(renderer::tables::kPmj02)>>,
                           std::uint32_t>::value, "fixed-point table");
static_assert(renderer::tables::kPmj02Points == 256 && renderer::tables::kPmj02Sets == 2, "pmj02 shape");

static int checkFixedPointNet() {
  using renderer::tables::kPmj02;
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a <= 8; ++a) {
      int counts[256] = {0};
      for (int k = 0; k < 256; ++k) {
        const double x = kPmj02[s][k][0] * 0x1p-32, y = kPmj02[s][k][1] * 0x1p-32;
        if (!(x >= 0.0 && x < 1.0 && y >= 0.0 && y < 1.0)) {
          std::printf("pmj02 set %d point %d decodes outside [0,1)\n", s, k);
          return 1;
        }
        counts[int(x * (1 << a)) * (1 << (8 - a)) + int(y * (1 << (8 - a)))]++;
      }
      for (int c = 0; c < 256; ++c)
        if (counts[c] != 1) {
          std::printf("pmj02 set %d: interval %d of the 2^%d x 2^%d split holds %d points\n", s, c, a, 8 - a,
                      counts[c]);
          return 1;
        }
    }
  std::printf("fixed-point table of 2 x 256 pmj02 points is a (0,8,2)-net\n");
  return 0;
}

static_assert(renderer::tables::kCmj64Sets == 3, "sets");
static_assert(renderer::tables::kCmj64Points == 64, "points");
static_assert(renderer::tables::kCmj64Dims == 2, "dims");
static_assert(sizeof(renderer::tables::kCmj64) == 3 * 64 * 2 * sizeof(float), "float table");

int main() {
  using renderer::tables::kCmj64;
  for (int s = 0; s < 3; ++s) {
    int cells[64] = {0}, xs[64] = {0}, ys[64] = {0};
    for (int k = 0; k < 64; ++k) {
      float x = kCmj64[s][k][0], y = kCmj64[s][k][1];
      if (!(x >= 0.0f && x < 1.0f && y >= 0.0f && y < 1.0f)) {
        std::printf("set %d point %d outside [0,1): %g %g\n", s, k, x, y);
        return 1;
      }
      cells[int(x * 8) * 8 + int(y * 8)]++;
      xs[int(x * 64)]++;
      ys[int(y * 64)]++;
    }
    for (int i = 0; i < 64; ++i)
      if (cells[i] != 1 || xs[i] != 1 || ys[i] != 1) {
        std::printf("set %d: stratum %d holds %d/%d/%d points (cell/x/y), expected 1\n", s, i,
                    cells[i], xs[i], ys[i]);
        return 1;
      }
  }
  std::printf("table of 3 x 64 cmj points is stratified\n");
  return checkFixedPointNet();
}
