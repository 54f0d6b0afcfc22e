// Convex polygons in the unit square and the closed-form Fourier transform of their indicator,
// by the divergence theorem: for nu != 0,
//   int_P exp(-2 pi i nu . x) dx = (i / (2 pi |nu|^2)) sum_edges (nu . n_e) L_e exp(-2 pi i nu . a_e)
//                                   E(nu . (b_e - a_e)),
// n_e L_e = (dy, -dx) the outward normal times the length of edge a_e -> b_e (counter-clockwise),
// E the unit-interval transform (integrand.h). Used by the step and box integrands.
#pragma once
#include <array>
#include <complex>
#include <vector>

namespace anisamp {

struct ConvexPolygon {
  std::vector<std::array<double, 2>> vertices;  // counter-clockwise

  static ConvexPolygon unitSquare();
  // Keeps the part where a x + b y < c (Sutherland-Hodgman).
  ConvexPolygon clip(double a, double b, double c) const;
  double area() const;
  std::complex<double> fourier(int nu0, int nu1) const;
  // Area of the intersection with this polygon translated by (tx, ty) (clipped by each edge of
  // the translated copy).
  double overlapWithTranslate(double tx, double ty) const;
  // The periodic autocorrelation of the indicator of a polygon inside the unit square:
  // sum over integer m of area(P and P + delta + m). With delta reduced to [0,1)^2 only
  // m in {-1, 0}^2 can meet P, so four overlaps.
  double periodicAutocorrelation(double dx, double dy) const;
};

}  // namespace anisamp
