// FFTW_ESTIMATE plans on grids whose lines of the last axis are padded by one cell, against the
// same grids unpadded: why the NUFFT's fine grid stores each last-axis line one cell wider
// (src/spectra/fft.h, lastAxisStorage). Shapes are the NUFFT's fine grids and their neighbours;
// complex forward (the type-2 and weighted transforms) and real-to-complex (type 1 of a point
// set's spectrum). Median of repeats in one process, plans made before timing.
// Run: build/bench/fft_padding_bench [--quick] [--threads T] [--grid AxBx...]... [-o FILE.md]
#include <iostream>
#include <sstream>

#include "bench_util.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "spectra/fft.h"

using namespace anisamp;

namespace {

std::string shapeName(const std::vector<int>& shape) {
  std::string s;
  for (std::size_t j = 0; j < shape.size(); ++j) s += (j ? "x" : "") + std::to_string(shape[j]);
  return s;
}

// Seconds per transform, median of `repeats`, for the last axis stored in `storage` cells.
double complexSeconds(const std::vector<int>& shape, int storage, int repeats) {
  std::size_t cells = std::size_t(storage);
  for (std::size_t j = 0; j + 1 < shape.size(); ++j) cells *= std::size_t(shape[j]);
  FftBuffer<Complex> in(cells), out(cells);
  Rng rng(3);
  for (std::size_t i = 0; i < cells; ++i) in[i] = Complex(rng.uniform(), rng.uniform());
  fftForwardComplex(shape, in.data(), out.data(), FftPlanning::Estimate, storage);  // plan
  return bench::medianSeconds(repeats, [&] {
    fftForwardComplex(shape, in.data(), out.data(), FftPlanning::Estimate, storage);
  });
}

double realSeconds(const std::vector<int>& shape, int storage, int repeats) {
  std::size_t cells = std::size_t(storage), half = std::size_t(shape.back() / 2 + 1);
  for (std::size_t j = 0; j + 1 < shape.size(); ++j) {
    cells *= std::size_t(shape[j]);
    half *= std::size_t(shape[j]);
  }
  FftBuffer<double> in(cells);
  FftBuffer<Complex> out(half);
  Rng rng(5);
  // The r2c transform may overwrite its input; refilling is not timed, the content does not
  // change FFTW's operation count.
  for (std::size_t i = 0; i < cells; ++i) in[i] = rng.uniform();
  fftForwardRealToComplex(shape, in.data(), out.data(), FftPlanning::Estimate, storage);
  return bench::medianSeconds(repeats, [&] {
    fftForwardRealToComplex(shape, in.data(), out.data(), FftPlanning::Estimate, storage);
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  bool quick = false;
  bench::parseCommonArgs(argc, argv, out, quick);
  // --grid AxBx...: time these grids instead of the default list.
  std::vector<std::vector<int>> chosen;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--grid") {
      std::vector<int> shape;
      std::stringstream spec(argv[++i]);
      for (std::string part; std::getline(spec, part, 'x');) shape.push_back(std::stoi(part));
      chosen.push_back(shape);
    }
  const std::vector<std::vector<int>> shapes =
      !chosen.empty() ? chosen
      : quick ? std::vector<std::vector<int>>{{512, 512}, {24, 24, 24, 24}}
            : std::vector<std::vector<int>>{{300, 300}, {512, 512},   {648, 648},     {1024, 1024},
                                            {2160, 2160}, {80, 80, 80}, {144, 144, 144}, {160, 160, 160},
                                            {24, 24, 24, 24}, {30, 30, 30, 30}, {40, 40, 40, 40},
                                            {48, 48, 48, 48}, {72, 72, 72, 72}};
  std::ostringstream md;
  md << "Machine: " << bench::machineLine() << ", " << omp_get_max_threads() << " threads\n\n"
     << "| grid | complex s | complex, lines padded by 1, s | padded speed-up | r2c s | r2c, input lines "
        "padded by 1, s | padded speed-up |\n|---|---|---|---|---|---|---|\n";
  std::cout << md.str() << std::flush;
  for (const auto& shape : shapes) {
    std::size_t cells = 1;
    for (int s : shape) cells *= std::size_t(s);
    // Repeats: about 3e7 cell operations per timing (fewer with --quick), at least 3.
    const int repeats = std::max(3, int(3e7 / double(cells)) / (quick ? 4 : 1));
    const int n = shape.back();
    const double c = complexSeconds(shape, n, repeats), cp = complexSeconds(shape, n + 1, repeats);
    const double r = realSeconds(shape, n, repeats), rp = realSeconds(shape, n + 1, repeats);
    std::ostringstream row;
    row.precision(3);
    row << "| " << shapeName(shape) << " | " << c << " | " << cp << " | " << c / cp << " | " << r << " | " << rp
        << " | " << r / rp << " |\n";
    md << row.str();
    std::cout << row.str() << std::flush;
  }
  if (!out.empty()) writeFileAtomically(out, md.str());
  return 0;
}
