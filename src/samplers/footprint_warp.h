// The footprint warp: a shear of a pixel's samples that does not wrap.
//
// A pixel's light field at one depth is f(x, u) = h(x + s (u - 1/2)) over the pixel box
// x in [0,1) and the lens box u in [0,1), with h the card's radiance along the card coordinate
// z' = x + s (u - 1/2) (in pixel units) and s the defocus slope in sample coordinates. The torus
// shear x <- (a - s u) mod 1 aligns the base set's first axis with h, but it moves the pixel's
// box edge x = 0 = 1 onto a sheared line of the base square (docs/scenes.md): a discontinuity
// that no axis of the base set stratifies.
//
// The footprint warp maps the unit square onto the pixel's footprint P = {(x, u)} in the
// coordinates (z, u), z = x + s u (z = z' + s/2 in [0, 1 + |s|)), by conditional sampling:
//   z = F^-1(a), with F the CDF of z (the convolution of the pixel box, width 1, and the lens
//                 box scaled by s, width |s|: a trapezoid with ramps of length min(1,|s|), a
//                 plateau of length | |s| - 1 |, height 1 / max(1,|s|));
//   u = lo(z) + b (hi(z) - lo(z)), the lens positions that keep x = z - s u inside the pixel,
//                 [lo, hi) = [max(0, (z-1)/s), min(1, z/s)) (mirrored for s < 0);
//   x = z - s u.
// The density of z is hi - lo and u is uniform on [lo, hi), so (x, u) has density 1 on the unit
// square: a measure-preserving bijection (up to null sets), and the estimator (1/N) sum f(x_k,
// u_k) over uniformly distributed base points is unbiased, with every point used.
//
// What it keeps: the lines a = const are lines z' = const (the depth's texture edges), so a
// base set stratified along a is stratified along the sheared direction; the pixel box edges
// x = 0, 1 and the lens box edges u = 0, 1 all lie on b = 0 and b = 1, the base square's own
// boundary. For a pixel that sees one depth, f o warp depends on a alone: in 4D (a warp per
// (x,u) and (y,v) pair) the 4D pixel integral becomes a 2D integral over the base set's XY
// projection, which is why a jittered XY projection then gives the 2D rate (N^-1.5 for edges).
// What it loses: a second depth's edges are curves in (a, b), stratified by neither axis.
//
// Accuracy: x and u are exact to a few ulps; |s| below kFootprintIdentitySlope is treated as
// s = 0 (the identity), where the ramps are shorter than the rounding of a.
#pragma once
#include <cstddef>

namespace anisamp {

constexpr double kFootprintIdentitySlope = 1e-12;

// Maps base coordinates (a, b) in [0,1)^2 to the pixel sample (x, u) in [0,1)^2 for slope s.
void footprintWarp(double a, double b, double s, double& x, double& u);

// Applies the warp in place to an n x d block: d = 2 is (x, u); d = 4 is (x, y, u, v) with
// slope s on the (x, u) pair and t on the (y, v) pair.
void applyFootprintWarp(double* pts, std::size_t n, int d, double s, double t);

}  // namespace anisamp
