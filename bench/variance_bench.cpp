// What accuracy costs in time for variance prediction:
//  1. the anisotropic cone formula: cones K and radial shell width against the relative error
//     versus the exact sum and the time of the binning (the spectra, shared by every row, are
//     computed once and timed separately);
//  2. empirical trials T against the relative width of the 95% confidence interval and time.
// Cases: N-rooks on an axis-aligned step (strongly anisotropic) and jitter on a disk.
//
// Usage: variance_bench [-o table.md]
#include <omp.h>

#include <cstring>
#include <iostream>
#include <sstream>

#include "bench_util.h"
#include "io/atomic_file.h"
#include "variance/variance.h"

using namespace anisamp;

int main(int argc, char** argv) {
  std::string out;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
  std::ostringstream md;
  md << "Machine: " << bench::machineLine() << ", " << omp_get_max_threads() << " threads\n\n";
  struct Case {
    const char* sampler;
    const char* integrand;
  };
  const Case cases[] = {{"nrooks", "step:theta=0,c=0.37"}, {"jitter", "disk:r=0.3"}};
  const std::size_t n = 1024, sets = 32;
  for (const Case& c : cases) {
    auto sampler = makeSampler(c.sampler);
    auto f = makeIntegrand(c.integrand);
    PointSet ps = generatePointSet(*sampler, n, 2, sets, 1);
    SpectrumOptions so;
    so.method = SpectrumMethod::Nufft;
    so.nufft.planning = FftPlanning::Estimate;
    SpectralInputs in;
    const int K = 1024;
    const double tSpectra = bench::seconds([&] { in = prepareSpectralInputs(ps, *f, K, so); });
    SpectralVariance exact;
    const double tExact = bench::seconds([&] { exact = exactVariance(in); });
    md << "### " << c.sampler << " on " << c.integrand << ", N = " << n << ", " << sets
       << " sets, K = " << K << "\n\n"
       << "Spectra of the sets and the integrand on the (2K+1)^2 grid: " << tSpectra
       << " s; exact sum: " << tExact << " s; exact variance " << exact.variance << " (std. error "
       << exact.standardError << ").\n\n"
       << "| cones K | shell width | relative error vs exact | binning s |\n|---|---|---|---|\n";
    for (int k : {1, 2, 4, 8, 16, 32, 64, 128, 256, 1024}) {
      for (double w : {0.5, 1.0, 2.0, 4.0}) {
        SpectralVariance v;
        const double t = bench::seconds([&] { v = conesVariance(in, k, w); });
        md << "| " << k << " | " << w << " | " << std::abs(v.variance - exact.variance) / exact.variance
           << " | " << t << " |\n";
      }
    }
    md << "\n| trials T | variance | 95% CI relative width | s |\n|---|---|---|---|\n";
    for (std::size_t T : {100, 300, 1000, 3000, 10000, 30000}) {
      EmpiricalVariance e;
      const double t = bench::seconds([&] {
        e = empiricalVariance(*sampler, n, 2, *f, T, 7, VarianceRandomization::CranleyPatterson);
      });
      md << "| " << T << " | " << e.variance << " | " << (e.ciHigh - e.ciLow) / e.variance << " | " << t << " |\n";
    }
    md << "\n";
    std::cout << md.str();
    std::cout.flush();
  }
  if (!out.empty()) writeFileAtomically(out, md.str());
  return 0;
}
