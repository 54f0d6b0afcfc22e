// What accuracy costs in time for variance prediction:
//  1. exact (the support-shaped frequency set, docs/variance.md): remainder target against the
//     radii reached, the value, its error against the pair sum on the same sets, the remainder
//     bound and the time, over N, in 2D and 4D;
//  2. pairs: time against N (it has no accuracy knob: it is exact), and for integrands without
//     a closed form the grid table (variance/grid_autocovariance.h): its size against its
//     resolution estimate, |pairs - exact| and the time to build it and to sum;
//  3. the anisotropic cone formula on the converged frequency set: cones K and shell width
//     against the relative error versus exact and the time of the binning;
//  4. empirical trials T against the relative width of the 95% confidence interval and time.
//
// Usage: variance_bench [-o table.md] [--quick]
#include <omp.h>

#include <cstring>
#include <memory>
#include <iostream>
#include <sstream>

#include "bench_util.h"
#include "io/atomic_file.h"
#include "variance/grid_autocovariance.h"
#include "variance/pair_variance.h"
#include "variance/variance.h"

using namespace anisamp;

namespace {

SpectralVarianceOptions exactOptions(double remainder) {
  SpectralVarianceOptions o;
  o.relativeRemainder = remainder;
  o.spectrum.nufft.planning = FftPlanning::Estimate;
  return o;
}

struct Case {
  const char* sampler;
  const char* params;
  int d;
  const char* integrand;
  std::vector<std::size_t> ns;
};

void exactAndPairsTable(const Case& c, std::size_t sets, std::ostringstream& md) {
  auto sampler = makeSampler(c.sampler, ParamSet::parse(c.params, c.sampler));
  auto f = makeIntegrand(c.integrand);
  md << "### " << c.sampler << (std::strlen(c.params) ? std::string(":") + c.params : "") << " on " << c.integrand
     << ", " << c.d << "D, " << sets << " sets\n\n"
     << "| N | remainder target | frequency set reached | frequencies | exact | remainder bound | |exact - pairs| / pairs | exact s | pairs s |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t n : c.ns) {
    PointSet ps = generatePointSet(*sampler, n, c.d, sets, 1);
    PairVariance pairs;
    const double tPairs = bench::seconds([&] { pairs = pairVariance(ps, *f); });
    for (double target : {0.1, 0.01, 0.001}) {
      SpectralVariance ex;
      const double t = bench::seconds([&] {
        SpectralVarianceOptions o = exactOptions(target);
        ex = exactVariance(convergedSpectralInputs(ps, *f, o), target);
      });
      std::ostringstream row;
      row << "| " << n << " | " << target << " | " << describe(ex.radii, c.d) << (ex.converged ? "" : " (capped)") << " | "
          << ex.frequencies << " | " << ex.variance << " | " << ex.truncationBound << " | "
          << std::abs(ex.variance - pairs.variance) / pairs.variance << " | " << t << " | " << tPairs << " |\n";
      md << row.str();
      std::cout << row.str() << std::flush;  // progress: a long run shows its rows as they come
    }
  }
  md << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  bool quick = false;
  bench::parseCommonArgs(argc, argv, out, quick);
  std::ostringstream md;
  md << "Machine: " << bench::machineLine() << ", " << omp_get_max_threads() << " threads\n\n";
  md << "#### Exact and pairs: accuracy against time\n\n";
  const std::vector<std::size_t> n2 = quick ? std::vector<std::size_t>{1024, 4096} : std::vector<std::size_t>{1024, 4096, 16384, 65536};
  const std::vector<std::size_t> n4 = quick ? std::vector<std::size_t>{1024} : std::vector<std::size_t>{1024, 4096, 16384};
  const Case tables[] = {{"nrooks", "", 2, "step:theta=0,c=0.37", n2},
                         {"jitter", "", 2, "disk:r=0.3", quick ? std::vector<std::size_t>{1024, 4096} : std::vector<std::size_t>{1024, 4096, 16384, 65536}},
                         {"xuyv", "xu=mj,yv=mj", 4, "lightfield:d=4,tex=disk,tex.r=0.3,s=0.625", n4},
                         {"sobol", "randomize=owen", 4, "lightfield:d=4,tex=disk,tex.r=0.3,s=0.625", n4}};
  for (const Case& c : tables) exactAndPairsTable(c, 4, md);

  md << "#### Pairs through a grid table (integrands without a closed form)\n\n"
     << "| integrand | N | grid | build s | pairs s (4 sets) | pairs | resolution estimate | |exact - pairs| |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  struct GridCase {
    const char* integrand;
    int d;
    std::vector<int> grids;
    std::vector<std::size_t> ns;
  };
  const GridCase gridCases[] = {
      {"occluder", 2, quick ? std::vector<int>{1024} : std::vector<int>{512, 1024, 2048, 4096},
       quick ? std::vector<std::size_t>{1024} : std::vector<std::size_t>{1024, 4096, 16384}},
      {"occluder:d=4", 4, quick ? std::vector<int>{24} : std::vector<int>{32, 48},
       quick ? std::vector<std::size_t>{1024} : std::vector<std::size_t>{1024, 4096}}};
  for (const GridCase& g : gridCases) {
    auto f = makeIntegrand(g.integrand);
    auto jitterLike = makeSampler(g.d == 2 ? "jitter" : "xuyv", ParamSet::parse(g.d == 2 ? "" : "xu=mj,yv=mj", "bench"));
    for (std::size_t n : g.ns) {
      PointSet ps = generatePointSet(*jitterLike, n, g.d, 4, 1);
      const SpectralVariance ex = exactVariance(convergedSpectralInputs(ps, *f, exactOptions(0.01)));
      for (int G : g.grids) {
        GridAutocovarianceOptions go;
        go.grid = G;
        std::unique_ptr<GridAutocovariance> table;
        const double tBuild = bench::seconds([&] { table = std::make_unique<GridAutocovariance>(*f, go); });
        double sum = 0;
        const double tPairs = bench::seconds([&] {
          for (std::size_t s = 0; s < ps.sets(); ++s) sum += pairVarianceOfSet(ps.set(s), n, g.d, *table);
        });
        const double pairs = sum / double(ps.sets());
        std::ostringstream row;
        row << "| " << g.integrand << " (" << (g.d == 2 ? "jitter" : "xuyv") << ") | " << n << " | " << G << "^" << g.d
            << " | " << tBuild << " | " << tPairs << " | " << pairs << " | " << table->unresolvedEnergy() / double(n)
            << " | " << std::abs(ex.variance - pairs) << " |\n";
        md << row.str();
        std::cout << row.str() << std::flush;
      }
    }
  }
  md << "\n";

  md << "#### The cone formula on the converged frequency set\n\n";
  struct ConeCase {
    const char* sampler;
    const char* integrand;
  };
  const ConeCase cases[] = {{"nrooks", "step:theta=0,c=0.37"}, {"jitter", "disk:r=0.3"}};
  const std::size_t n = quick ? 1024 : 16384, sets = 16;
  for (const ConeCase& c : cases) {
    auto sampler = makeSampler(c.sampler);
    auto f = makeIntegrand(c.integrand);
    PointSet ps = generatePointSet(*sampler, n, 2, sets, 1);
    SpectralVarianceOptions o = exactOptions(0.01);
    o.everyComponent = true;
    SpectralInputs in;
    const double tSpectra = bench::seconds([&] { in = convergedSpectralInputs(ps, *f, o); });
    const SpectralVariance exact = exactVariance(in);
    md << "##### " << c.sampler << " on " << c.integrand << ", N = " << n << ", " << sets << " sets, "
       << describe(in.radii, 2) << "\n\nSpectra of the sets and the integrand on the frequency set (every component): "
       << tSpectra << " s; exact variance " << exact.variance << " (std. error " << exact.standardError << ").\n\n"
       << "| cones K | shell width | relative error vs exact | binning s |\n|---|---|---|---|\n";
    for (int k : {1, 4, 16, 64, 256, 1024}) {
      for (double w : {0.5, 1.0, 2.0, 4.0}) {
        SpectralVariance v;
        const double t = bench::seconds([&] { v = conesVariance(in, k, w); });
        md << "| " << k << " | " << w << " | " << std::abs(v.variance - exact.variance) / exact.variance << " | " << t << " |\n";
      }
    }
    md << "\n| trials T | variance | 95% CI relative width | s |\n|---|---|---|---|\n";
    for (std::size_t T : {100, 300, 1000, 3000, 10000}) {
      EmpiricalVariance e;
      const double t = bench::seconds([&] {
        e = empiricalVariance(*sampler, n, 2, *f, T, 7, VarianceRandomization::CranleyPatterson);
      });
      md << "| " << T << " | " << e.variance << " | " << (e.ciHigh - e.ciLow) / e.variance << " | " << t << " |\n";
    }
    md << "\n";
    std::cout << "cones and trials done for " << c.sampler << "\n" << std::flush;
  }
  std::cout << md.str();
  if (!out.empty()) writeFileAtomically(out, md.str());
  return 0;
}
