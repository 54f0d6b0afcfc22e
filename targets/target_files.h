// A rendered target as files: what `anisamp target` writes, for data and for eyes.
//
// For each two-axis projection P of target NAME:
//   NAME-P-T.exr, NAME-P-W.exr   the exact T and W on the grid -R..R (row 0 is nu_1 = R)
//   NAME-P-T.png                 T as a figure: frequency axes, a linear colour bar 0..2
//                                (0 in the zero regions, 1 white noise), DC marked
//   NAME-P-W.png                 W on a log colour scale whose floor sits a third below the
//                                smallest positive weight, so W = 1 stands apart from W = 0
//                                and the low-frequency boost does not black out the rest
// For each joint term J (three or more axes, e.g. xyuv):
//   NAME-J-T.npy, NAME-J-W.npy   the k-D grids (numpy indexes them by frequency, axes in order)
//   NAME-J-slice-AB-{T,W}.png    the grids' slices through the origin on the axis pair A, B
//                                (the other frequencies 0), drawn like the two-axis figures,
//                                for every pair whose slice holds a constraint (T != 1 or
//                                W != W(DC neighbourhood) somewhere off DC): for the sheared
//                                planes of dof-wedge-joint, the XU and YV slices show the
//                                double wedge nu_u = s nu_x that no single projection shows
// Every file goes through `out` (all appear together, or none).
#pragma once
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "targets/target.h"

namespace anisamp {

// The 2D grid (first axis fastest, -R..R) as an image: column nu_0 + R, row R - nu_1.
GrayImage targetGridImage(const std::vector<double>& values, int radius);

// The slice of a k-axis grid (first axis fastest, side 2R+1) on axes a < b through the origin.
std::vector<double> jointGridSlice(const std::vector<double>& grid, int k, int radius, int a, int b);

// Writes every file above into `out`; returns one line per projection naming what it wrote
// (final paths), for the caller to print.
std::vector<std::string> writeRenderedTarget(const Target& target, const RenderedTarget& rendered, StagedDirectory& out);

}  // namespace anisamp
