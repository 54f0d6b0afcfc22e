// Exact Fourier sums F(nu) = sum_k exp(-2 pi i nu . x_k) of point sets, the reference every fast
// path is tested against, made fast enough to be a method of its own.
//
// Dense grids use the phase recurrence exp(-2 pi i (t+1) x) = exp(-2 pi i t x) exp(-2 pi i x)
// along the first axis, re-seeded exactly every kReseedInterval steps, so each term carries at
// most ~kReseedInterval rounding steps: |error| <= 1e-13 per term (measured ~1e-14), i.e.
// relative error of F below 1e-13 sqrt(N) / |F|. Points are processed in blocks held in
// structure-of-arrays form so that the compiler vectorizes the recurrence (AVX2 clone chosen at
// run time where the CPU has it); rows are threaded with OpenMP, each row by one thread, so the
// result does not depend on the thread count.
//
// Phases are reduced mod 1 before the exponential, with the rounding error of each product
// nu_j x_j recovered by an FMA, so large frequencies (nu up to 2^20 and beyond) keep full
// accuracy: the reduced phase is exact to ~1e-16 cycles.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

#include "spectra/fft.h"

namespace anisamp {

constexpr int kReseedInterval = 128;

// (sum_j nu_j x_j) mod 1 in [0,1), accurate to a few ulps whatever the size of nu.
double reducedPhase(const int* nu, const double* x, int d);

// Dense grid: modes[j] = 2 R_j + 1 per axis; out[m] with m = sum_j (nu_j + R_j) prod_{i<j} M_i.
// points: n x d row-major. `progress` (optional) receives the fraction done, from thread 0.
void directDenseSums(const double* points, std::size_t n, int d, const std::vector<int>& modes,
                     Complex* out, const std::function<void(double)>& progress = {});

// Only the listed rows of the same dense grid (row r = the frequencies of axes 1..d-1 with
// mixed-radix index r, all nu_0): out has the full grid's layout, other rows are untouched.
// For sampled references and benchmarks.
void directDenseRows(const double* points, std::size_t n, int d, const std::vector<int>& modes,
                     const std::vector<std::size_t>& rows, Complex* out);

// Arbitrary integer frequencies: freqs is m x d row-major; out[i] = F(freqs[i]).
void directListSums(const double* points, std::size_t n, int d, const std::vector<int>& freqs,
                    Complex* out);

}  // namespace anisamp
