// Reading and writing point files at the sizes users run: 1e6 4D points (32 MB of doubles) in
// .npy, .bin (UTK) and .txt; the median of 5 repeats in one process (the file is in the page
// cache after the first), read = file to PointSet with every coordinate checked.
// Run: build/bench/io_bench [--quick] [-o FILE.md]
#include <cstring>
#include <iostream>
#include <sstream>

#include "bench_util.h"
#include "core/point_set.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/point_io.h"

using namespace anisamp;

int main(int argc, char** argv) {
  std::string out;
  bool quick = false;
  bench::parseCommonArgs(argc, argv, out, quick);
  const std::size_t n = quick ? 100000 : 1000000;
  const int d = 4;
  PointSet ps(1, n, d);
  Rng rng(7);
  for (std::size_t i = 0; i < n * d; ++i) ps.data()[i] = rng.uniform();
  std::ostringstream md;
  md << "Machine: " << bench::machineLine() << "\n\n"
     << "| format | points | file MB | write s | read s | read MB/s |\n|---|---|---|---|---|---|\n";
  const std::string dir = "/tmp/anisamp-io-bench";
  ensureDirectory(dir);
  for (const char* ext : {"npy", "bin", "txt"}) {
    const std::string path = dir + "/points." + ext;
    const double write = bench::medianSeconds(quick ? 3 : 5, [&] { writePointSet(path, ps, {}); });
    PointSet back;
    const double read = bench::medianSeconds(quick ? 3 : 5, [&] { back = readPointSet(path); });
    const double mb = double(readWholeFile(path).size()) / 1e6;
    std::ostringstream row;
    row.precision(3);
    row << "| ." << ext << " | " << n << " | " << mb << " | " << write << " | " << read << " | " << mb / read << " |\n";
    md << row.str();
    std::cout << row.str() << std::flush;
    std::remove(path.c_str());
  }
  if (!out.empty()) writeFileAtomically(out, md.str());
  else std::cout << "\n" << md.str();
  return 0;
}
