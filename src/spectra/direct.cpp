#include "spectra/direct.h"

#include <omp.h>

#include <cmath>

namespace anisamp {

double reducedPhase(const int* nu, const double* x, int d) {
  double sum = 0.0;
  for (int j = 0; j < d; ++j) {
    const double f = double(nu[j]);
    const double p = f * x[j];
    const double err = std::fma(f, x[j], -p);  // exact: p + err == nu_j x_j
    sum += (p - std::floor(p)) + err;          // p - floor(p) is exact in binary floating point
  }
  sum -= std::floor(sum);
  return sum >= 1.0 ? 0.0 : sum;
}

namespace {

constexpr std::size_t kBlock = 512;  // points per block: 4 arrays x 4 KB stay in L1

// One row of M0 frequencies for one block of points: acc[t] += sum_p c_p z_p^t, with c and z in
// structure-of-arrays form. c is advanced in place.
__attribute__((target_clones("arch=haswell", "default")))
void rowRecurrence(double* cre, double* cim, const double* zre, const double* zim, std::size_t b,
                   int steps, double* accRe, double* accIm) {
  for (int t = 0; t < steps; ++t) {
    double sr = 0.0, si = 0.0;
#pragma omp simd reduction(+ : sr, si)
    for (std::size_t p = 0; p < b; ++p) {
      const double r = cre[p], i = cim[p];
      sr += r;
      si += i;
      cre[p] = r * zre[p] - i * zim[p];
      cim[p] = r * zim[p] + i * zre[p];
    }
    accRe[t] += sr;
    accIm[t] += si;
  }
}

}  // namespace

namespace {

// Computes the rows listed in `rowList` (indices into the mixed-radix order of axes 1..d-1);
// when `mirror` is set, also writes each row's mirror image F(-nu) = conj(F(nu)).
void denseRows(const double* points, std::size_t n, int d, const std::vector<int>& modes,
               const std::vector<std::size_t>& rowList, bool mirror, Complex* out,
               const std::function<void(double)>& progress) {
  const int M0 = modes[0], R0 = M0 / 2;
  std::size_t rows = 1;
  for (int j = 1; j < d; ++j) rows *= std::size_t(modes[j]);
  // Stretches of equal length no longer than kReseedInterval, each seeded exactly.
  const int stretches = (M0 + kReseedInterval - 1) / kReseedInterval;
  const int stretch = (M0 + stretches - 1) / stretches;
  const std::size_t work = rowList.size();
  std::size_t done = 0;
#pragma omp parallel
  {
    std::vector<double> cre(kBlock), cim(kBlock), zre(kBlock), zim(kBlock);
    std::vector<double> accRe(M0), accIm(M0);
    std::vector<int> nu(d);
#pragma omp for schedule(dynamic, 1)
    for (std::size_t ri = 0; ri < work; ++ri) {
      const std::size_t r = rowList[ri];
      std::size_t rest = r;
      for (int j = 1; j < d; ++j) {
        nu[j] = int(rest % modes[j]) - modes[j] / 2;
        rest /= modes[j];
      }
      std::fill(accRe.begin(), accRe.end(), 0.0);
      std::fill(accIm.begin(), accIm.end(), 0.0);
      for (std::size_t p0 = 0; p0 < n; p0 += kBlock) {
        const std::size_t b = std::min(kBlock, n - p0);
        for (std::size_t p = 0; p < b; ++p) {
          const double ang = -2.0 * M_PI * points[(p0 + p) * d];
          zre[p] = std::cos(ang);
          zim[p] = std::sin(ang);
        }
        for (int t0 = 0; t0 < M0; t0 += stretch) {
          nu[0] = t0 - R0;
          for (std::size_t p = 0; p < b; ++p) {  // exact seed of this stretch
            const double ph = -2.0 * M_PI * reducedPhase(nu.data(), points + (p0 + p) * d, d);
            cre[p] = std::cos(ph);
            cim[p] = std::sin(ph);
          }
          const int steps = std::min(stretch, M0 - t0);
          rowRecurrence(cre.data(), cim.data(), zre.data(), zim.data(), b, steps,
                        accRe.data() + t0, accIm.data() + t0);
        }
      }
      Complex* row = out + r * M0;
      for (int t = 0; t < M0; ++t) row[t] = Complex(accRe[t], accIm[t]);
      if (mirror && rows - 1 - r != r) {
        Complex* image = out + (rows - 1 - r) * M0;
        for (int t = 0; t < M0; ++t) image[M0 - 1 - t] = Complex(accRe[t], -accIm[t]);
      }
      if (progress && omp_get_thread_num() == 0) {
        std::size_t finished;
#pragma omp atomic capture
        finished = ++done;
        progress(double(finished) / double(work));
      } else {
#pragma omp atomic
        ++done;
      }
    }
  }
}

}  // namespace

void directDenseSums(const double* points, std::size_t n, int d, const std::vector<int>& modes,
                     Complex* out, const std::function<void(double)>& progress) {
  std::size_t rows = 1;
  for (int j = 1; j < d; ++j) rows *= std::size_t(modes[j]);
  // F(-nu) = conj(F(nu)) for real points: compute rows r >= rows/2 (rest-frequency >= 0 in the
  // mixed-radix order) and mirror them onto the others.
  std::vector<std::size_t> rowList;
  for (std::size_t r = rows / 2; r < rows; ++r) rowList.push_back(r);
  denseRows(points, n, d, modes, rowList, true, out, progress);
}

void directDenseRows(const double* points, std::size_t n, int d, const std::vector<int>& modes,
                     const std::vector<std::size_t>& rowList, Complex* out) {
  denseRows(points, n, d, modes, rowList, false, out, {});
}

void directListSums(const double* points, std::size_t n, int d, const std::vector<int>& freqs,
                    Complex* out) {
  const std::size_t m = freqs.size() / d;
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t i = 0; i < m; ++i) {
    double sr = 0.0, si = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const double ph = -2.0 * M_PI * reducedPhase(&freqs[i * d], points + p * d, d);
      sr += std::cos(ph);
      si += std::sin(ph);
    }
    out[i] = Complex(sr, si);
  }
}

}  // namespace anisamp
