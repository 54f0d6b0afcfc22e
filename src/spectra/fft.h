// Thin RAII adapter over FFTW3 (double precision, OpenMP-threaded). The rest of the toolkit
// never sees an fftw_ type. Plans are made once per (kind, shape, threads) and reused through
// FFTW's new-array execute functions; planning is serialized because FFTW's planner is not
// thread-safe. Execution of a cached plan is thread-safe on distinct arrays.
#pragma once
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace anisamp {

using Complex = std::complex<double>;

enum class FftPlanning {
  Estimate,  // heuristic plan: instant, and the same plan in every run
  Measure,   // FFTW_MEASURE: times candidate plans once per shape; faster, with optional wisdom
};

// Aligned storage for FFT input/output (fftw_malloc), so any buffer fits any cached plan.
template <typename T>
class FftBuffer {
 public:
  FftBuffer() = default;
  explicit FftBuffer(std::size_t n);
  ~FftBuffer();
  FftBuffer(const FftBuffer&) = delete;
  FftBuffer& operator=(const FftBuffer&) = delete;
  FftBuffer(FftBuffer&& o) noexcept : data_(o.data_), size_(o.size_) { o.data_ = nullptr; o.size_ = 0; }
  FftBuffer& operator=(FftBuffer&& o) noexcept;
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  void zero();

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

// Transforms on a C-order grid of shape `shape` (last axis fastest), unnormalized:
//   forwardRealToComplex: out[k] = sum_l in[l] exp(-2 pi i k.l / n); out has the r2c half shape
//                         (last axis n/2 + 1).
//   forwardComplex:       same sign, complex in and out (full shape).
//   backwardComplex:      exp(+2 pi i k.l / n), complex in and out.
// `in` may be overwritten by the real-to-complex transform.
//
// lastAxisStorage: the cells each line of the last axis occupies in `in` (and in `out` of the
// complex transforms), >= shape.back(); the cells past shape.back() are padding, never read or
// written. 0: unpadded. Why pad: FFTW_ESTIMATE (the toolkit's deterministic planning) plans
// complex transforms that walk slow axes at strides holding large powers of two, which thrash
// the cache: the same transform one cell wider per line is 3-12x faster at sides 512, 1024, 80,
// 160, 24, 40 and costs at most 18 % elsewhere (2 threads, 2026-12-22, bench/fft_padding_bench,
// docs/performance.md). Real-to-complex plans are hardly affected; the half layout of their
// output is never padded.
void fftForwardRealToComplex(const std::vector<int>& shape, double* in, Complex* out,
                             FftPlanning planning, int lastAxisStorage = 0);
void fftForwardComplex(const std::vector<int>& shape, Complex* in, Complex* out,
                       FftPlanning planning, int lastAxisStorage = 0);
void fftBackwardComplex(const std::vector<int>& shape, Complex* in, Complex* out,
                        FftPlanning planning, int lastAxisStorage = 0);

// FFTW wisdom: import before planning (missing file: ignored) and export after (atomically).
void importFftWisdom(const std::string& path);
void exportFftWisdom(const std::string& path);

// Smallest n >= target whose only prime factors are 2, 3 and 5 (fast FFT sizes), and even.
int nextSmoothSize(int target);

}  // namespace anisamp
