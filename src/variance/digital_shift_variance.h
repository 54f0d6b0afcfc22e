// The variance of fixed point sets under a random digital shift, exactly at a stated
// resolution: what a renderer gets that ships one table (a fixed Owen-scrambled net, say) and
// XORs every coordinate of it with one random binary word per pixel and axis. The XOR keeps
// every dyadic box a dyadic box, so a net stays a net of the same t and a pixel box [0,1)^2 is
// not cut (a Cranley-Patterson shift's wrap cuts it); averaged over scrambles, a fixed Owen
// scramble's digital-shift variance is the Owen-scrambled variance itself (owen_variance.h), and
// one scramble chosen among many can have less (docs/scramble-selection.md).
//
// Identity (the Walsh counterpart of the CP identity, docs/theory.md): for a shift D with
// independent uniform binary digits, the estimate (1/N) sum_i f(x_i XOR D) has
//   Var = (1/N^2) sum_{i,i'} C_f(x_i XOR x_i') - (int f)^2,   C_f(z) = int f(y) f(y XOR z) dy,
// the dyadic autocorrelation (C_f = sum_k |f^_k|^2 wal_k over the Walsh coefficients f^_k).
//
// Resolution: f is taken as P_L f, its averages over the 2^L dyadic cells of each axis it
// depends on; C of P_L f is exact on the cell grid (it depends on the top L digits of z alone),
// so the pair sum gives the variance of P_L f exactly to rounding. The part left out, f - P_L f
// with energy `residual` (the cells' inner variance), is added as residual / N: what it
// contributes when the sets' digits past L are as random as independent points' (an Owen
// scramble's are, on average; owen_variance.h treats the levels past its table alike). That
// added part is reported as `resolution`, the size of the estimate's error. Measured (64 Owen
// realizations of Sobol', `gauss:d=2,sigma=0.15,cx=0.5625,cy=0.5625`, N = 1024, against the
// same sets at L = 12): the pair sum alone fell short by 0.68 / 0.99 / 1.02 times the added
// part at L = 9 / 10 / 11; with it added the values are 3.4 % / 0.03 % / 0.01 % off. The added part grows against the value with N (N Var falls, N residual / N does not),
// and for a net of N = 2^m points it is a fair estimate only while L > m: a (0,m,2)-net weighs
// the levels up to m per axis unlike independent points. A set chosen among Owen scrambles at
// N = 4096 had 5.49e-7 at L = 10 and 6.50e-7 at L = 12, against 6.55e-7 [6.42, 6.68] from
// 20000 trials: so `warning` says so when N > 2^(L - 1).
// f may depend on at most two axes: the axes where its energy lies (Integrand::energyOnSupport),
// e.g. a 2D integrand, or an `embed` of one in 4D (a texture in focus on XY, a lens term on UV);
// a table on those axes has 2^(L |axes|) cells. The pair sum is O(N^2) per set.
//
// Products. A product f = prod_k g_k of factors on disjoint axes (a defocus pixel's XU and YV
// factors, exact_panel.h) has C_f(z) = prod_k C_k(z on g_k's axes): the 4D variance from 2D
// tables. With C'_k = C_k - m_k^2 the mean-free tables, the pair sum takes
//   prod_k (m_k^2 + C'_k) - prod_k m_k^2   (two factors: m_1^2 C'_2 + m_2^2 C'_1 + C'_1 C'_2),
// built factor by factor as A <- A (m^2 + C') + B C', B <- B m^2, so no two large terms cancel.
// P_L of a product is the product of the P_L g_k, so its residual is prod ||g_k||^2 -
// prod ||P_L g_k||^2, built the same way.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/point_set.h"
#include "integrands/integrand.h"
#include "variance/owen_variance.h"

namespace anisamp {

// Default resolution per axis: 1D tables 2^20 cells, 2D 2^11 x 2^11 (4 million cells, 32 MB).
constexpr int kDigitalShiftLevels1D = 20;
constexpr int kDigitalShiftLevels2D = 11;
// The largest set the pair sum takes (2^32 pairs: about a minute a set on one core).
constexpr std::size_t kMaxDigitalShiftPoints = 65536;

struct DyadicAutocorrelation {
  std::vector<int> axes;      // the axes of f it reads (1 or 2), in the table's order (first slowest)
  int levels = 0;             // L, per axis
  double mean = 0;            // int P_L f = int f
  // C of P_L f less mean^2 (mean-free, so that small variances do not cancel against the mean's
  // square) at the 2^(L |axes|) cells of z, first axis slowest.
  std::vector<double> table;
  double residual = 0;        // ||f - P_L f||^2
};

// The axes an integrand's energy lies on (energyOnSupport); f depends on no other.
std::vector<int> axesOfEnergy(const Integrand& f);

// C of P_L f for an integrand of at most two axes of energy (InputError naming f otherwise);
// levels = 0: the default above for its number of axes. 1D: 16-point Gauss-Legendre per cell;
// 2D: 4 x 4 per cell (owen_variance.h cellIntegrals).
DyadicAutocorrelation dyadicAutocorrelation(const Integrand& f, int levels = 0);
// A factor of a product read on `axes` (1 or 2; InputError for a repeated axis): the same table,
// from the factor's cell integrals (owen_variance.h); levels as above (0: the default).
DyadicAutocorrelation dyadicAutocorrelation(const AxisFactor& g, int axis, int levels = 0);
DyadicAutocorrelation dyadicAutocorrelation(const PlaneFactor& g, int axisA, int axisB, int levels = 0);
// A 1D or 2D registry integrand as the factor on `axes` (checkIntegrandFactor, owen_variance.h).
DyadicAutocorrelation dyadicAutocorrelation(const Integrand& factor, const std::vector<int>& axes, int levels);

// f = prod_k g_k on disjoint axes, times a constant: Var of f's estimate is scale2 times the
// product's (a pixel's (high - low)^2 / 4, exact_panel.h; constants added to f change nothing).
struct DyadicProduct {
  std::vector<DyadicAutocorrelation> factors;
  double scale2 = 1;
  double mean() const;      // int of the product, without the scale
  double residual() const;  // ||prod g_k - prod P_L g_k||^2, without the scale
};

struct DigitalShiftVariance {
  double variance = 0;       // the mean over the sets of each set's variance
  double standardError = 0;  // of that mean over the sets (0 for one set)
  double resolution = 0;     // residual / N: the part each set's value adds for f - P_L f (above), its error's size
  int levels = 0;              // the least of the factors' levels
  std::vector<double> perSet;  // each set's variance, in set order
  std::string warning;         // non-empty when N > 2^(L - 1): the grid is coarser than the set's strata
};

// Each set's variance under a random digital shift of f, whose table `c` is (c.axes must be
// axes of the sets). N <= kMaxDigitalShiftPoints, InputError otherwise. Threads over pairs;
// the same result on any thread count (the sums are taken in a fixed order).
DigitalShiftVariance digitalShiftVariance(const PointSet& sets, const DyadicAutocorrelation& c);
// The same for a product: its factors' axes disjoint axes of the sets (InputError otherwise).
DigitalShiftVariance digitalShiftVariance(const PointSet& sets, const DyadicProduct& f);

}  // namespace anisamp
