// A program outside this repository's build that uses the installed library: it generates a
// table (16 sets of 1024 correlated multi-jittered 2D points), computes its mean power spectrum
// on the `blue` target's grid, checks it against the target's tolerances, and writes the table
// as a .npy file for the CTest spectrum check that follows (anisamp_add_spectrum_test).
// Exit 0 when the check passes, 1 when it fails, 2 on a library error.
#include <cstdio>
#include <exception>

#include <anisamp/core/error.h>
#include <anisamp/io/point_io.h>
#include <anisamp/samplers/sampler.h>
#include <anisamp/targets/metrics.h>
#include <anisamp/targets/target.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OUT.npy\n");
    return 2;
  }
  try {
    const auto sampler = anisamp::makeSamplerFromSpec("cmj");
    const anisamp::PointSet table = anisamp::generatePointSet(*sampler, 1024, 2, 16, 7);
    const anisamp::Target target = anisamp::loadTarget("blue");
    const anisamp::MatchReport report = anisamp::matchPointSet(target, table, anisamp::SpectrumOptions{});
    const auto failures = anisamp::checkAgainst(report, target.tolerances);
    std::printf("cmj, 16 x 1024 points against %s: zero-region mean %.4g, l2 %.4g, %zu failure(s)\n",
                target.name.c_str(), report.zeroMean, report.l2, failures.size());
    anisamp::writePointSet(argv[1], table);
    return failures.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
