// Compiled against a header written by `anisamp sample cmj -o table.h`: the table is a
// constexpr array of the promised shape, inside [0,1), and still multi-jittered (each of the
// 8 x 8 cells and each of the 64 strata per axis holds one point) after rounding to float.
#include <cstdio>

#include "cmj_table.h"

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
  return 0;
}
