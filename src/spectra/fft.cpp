#include "spectra/fft.h"

#include <fftw3.h>
#include <omp.h>

#include <cstring>
#include <map>
#include <mutex>
#include <tuple>

#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

namespace {

std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}

// FFTW's threads must be initialized before any planner call, wisdom import included: wisdom
// recorded by a threaded planner does not import into an uninitialized one (the import fails,
// and a second run with the same --wisdom file would refuse its own file). Call with the
// planner mutex held.
void ensureFftwThreads() {
  static bool ready = false;
  if (!ready) {
    fftw_init_threads();
    ready = true;
  }
}

enum class Kind { R2C, C2CForward, C2CBackward };

struct PlanKey {
  Kind kind;
  std::vector<int> shape;
  int storage;  // cells per line of the last axis (>= shape.back())
  int threads;
  FftPlanning planning;
  bool operator<(const PlanKey& o) const {
    return std::tie(kind, shape, storage, threads, planning) < std::tie(o.kind, o.shape, o.storage, o.threads, o.planning);
  }
};

// FFTW's guru dimensions of a C-order grid whose last axis lines occupy `storage` cells.
std::vector<fftw_iodim64> gridDims(const std::vector<int>& shape, std::ptrdiff_t storage) {
  std::vector<fftw_iodim64> dims(shape.size());
  std::ptrdiff_t stride = 1;
  for (int j = int(shape.size()) - 1; j >= 0; --j) {
    dims[j].n = shape[j];
    dims[j].is = dims[j].os = stride;
    stride *= j + 1 == int(shape.size()) ? storage : shape[j];
  }
  return dims;
}

// Owns every plan made in the process; destroyed at exit.
class PlanCache {
 public:
  ~PlanCache() {
    for (auto& [k, p] : plans_) fftw_destroy_plan(p);
  }
  fftw_plan get(Kind kind, const std::vector<int>& shape, int storage, FftPlanning planning) {
    std::lock_guard<std::mutex> lock(plannerMutex());
    ensureFftwThreads();
    const int threads = omp_get_max_threads();
    if (storage == 0) storage = shape.back();
    if (storage < shape.back()) throw std::logic_error("fft: a line's storage is shorter than the line");
    PlanKey key{kind, shape, storage, threads, planning};
    auto it = plans_.find(key);
    if (it != plans_.end()) return it->second;
    std::vector<fftw_iodim64> dims = gridDims(shape, storage);
    std::size_t total = std::size_t(dims[0].is) * std::size_t(shape[0]);
    std::vector<int> half = shape;
    half.back() = shape.back() / 2 + 1;
    std::size_t halfTotal = 1;
    for (int s : half) halfTotal *= std::size_t(s);
    const unsigned flags = planning == FftPlanning::Measure ? FFTW_MEASURE : FFTW_ESTIMATE;
    fftw_plan_with_nthreads(threads);
    // Scratch arrays: FFTW_MEASURE overwrites what it plans on.
    fftw_plan plan = nullptr;
    const int rank = int(shape.size());
    if (kind == Kind::R2C) {
      // The input may be padded; the half-layout output is not.
      const std::vector<fftw_iodim64> halfDims = gridDims(half, half.back());
      for (int j = 0; j < rank; ++j) dims[j].os = halfDims[j].os;
      double* in = fftw_alloc_real(total);
      fftw_complex* out = fftw_alloc_complex(halfTotal);
      plan = fftw_plan_guru64_dft_r2c(rank, dims.data(), 0, nullptr, in, out, flags);
      fftw_free(in);
      fftw_free(out);
    } else {
      fftw_complex* in = fftw_alloc_complex(total);
      fftw_complex* out = fftw_alloc_complex(total);
      plan = fftw_plan_guru64_dft(rank, dims.data(), 0, nullptr, in, out,
                                  kind == Kind::C2CForward ? FFTW_FORWARD : FFTW_BACKWARD, flags);
      fftw_free(in);
      fftw_free(out);
    }
    if (!plan) throw std::runtime_error("FFTW could not plan a transform");
    plans_[key] = plan;
    return plan;
  }

 private:
  std::map<PlanKey, fftw_plan> plans_;
};

PlanCache& planCache() {
  static PlanCache cache;
  return cache;
}

}  // namespace

template <typename T>
FftBuffer<T>::FftBuffer(std::size_t n) : size_(n) {
  data_ = static_cast<T*>(fftw_malloc(sizeof(T) * (n ? n : 1)));
  if (!data_) throw std::bad_alloc();
}

template <typename T>
FftBuffer<T>::~FftBuffer() {
  if (data_) fftw_free(data_);
}

template <typename T>
FftBuffer<T>& FftBuffer<T>::operator=(FftBuffer&& o) noexcept {
  if (this != &o) {
    if (data_) fftw_free(data_);
    data_ = o.data_;
    size_ = o.size_;
    o.data_ = nullptr;
    o.size_ = 0;
  }
  return *this;
}

template <typename T>
void FftBuffer<T>::zero() {
  std::memset(static_cast<void*>(data_), 0, sizeof(T) * size_);
}

template class FftBuffer<double>;
template class FftBuffer<Complex>;

void fftForwardRealToComplex(const std::vector<int>& shape, double* in, Complex* out,
                             FftPlanning planning, int lastAxisStorage) {
  fftw_plan p = planCache().get(Kind::R2C, shape, lastAxisStorage, planning);
  fftw_execute_dft_r2c(p, in, reinterpret_cast<fftw_complex*>(out));
}

void fftForwardComplex(const std::vector<int>& shape, Complex* in, Complex* out,
                       FftPlanning planning, int lastAxisStorage) {
  fftw_plan p = planCache().get(Kind::C2CForward, shape, lastAxisStorage, planning);
  fftw_execute_dft(p, reinterpret_cast<fftw_complex*>(in), reinterpret_cast<fftw_complex*>(out));
}

void fftBackwardComplex(const std::vector<int>& shape, Complex* in, Complex* out,
                        FftPlanning planning, int lastAxisStorage) {
  fftw_plan p = planCache().get(Kind::C2CBackward, shape, lastAxisStorage, planning);
  fftw_execute_dft(p, reinterpret_cast<fftw_complex*>(in), reinterpret_cast<fftw_complex*>(out));
}

void importFftWisdom(const std::string& path) {
  std::lock_guard<std::mutex> lock(plannerMutex());
  ensureFftwThreads();
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return;
  const int ok = fftw_import_wisdom_from_file(f);
  std::fclose(f);
  if (!ok) throw InputError(path + ": not an FFTW wisdom file");
}

void exportFftWisdom(const std::string& path) {
  std::string text;
  {
    std::lock_guard<std::mutex> lock(plannerMutex());
    char* s = fftw_export_wisdom_to_string();
    if (s) {
      text = s;
      fftw_free(s);
    }
  }
  writeFileAtomically(path, text);
}

int nextSmoothSize(int target) {
  if (target < 2) target = 2;
  for (int n = target + (target & 1);; n += 2) {
    int m = n;
    for (int p : {2, 3, 5})
      while (m % p == 0) m /= p;
    if (m == 1) return n;
  }
}

}  // namespace anisamp
