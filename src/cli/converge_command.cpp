// anisamp converge --sampler S[,S2...] [-d D] --integrand SPEC[,SPEC2...] --n 64,256,...
//   [--trials T] [--method exact,empirical,xor] [--randomize cp[,base-cp...]] [--fit-from N]
//   [-o table.csv] [--plot plot.png]
//   [--json]
// Sweeps N, computes the variance by the chosen methods, fits the log-log slope with its
// standard error on the asymptotic part (N >= --fit-from; default the upper half of the list),
// and writes a CSV table, JSON, and a log-log plot drawn by gnuplot (one line per sampler,
// integrand and method; the fitted O(N^-r) in the legend).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "io/gnuplot.h"
#include "cli/variance_run.h"
#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

namespace {

struct Series {
  std::string sampler, integrand, method, randomization;
  std::vector<double> n, variance, low, high;
  SlopeFit fit;
};

std::vector<std::size_t> parseCounts(const std::vector<std::string>& items) {
  std::vector<std::size_t> out;
  for (const std::string& item : items) {
    int64_t v;
    if (!parseInt64(item, v) || v < 1 || v > (int64_t(1) << 31))
      throw OptionError("-n: '" + item + "' is not a point count");
    out.push_back(std::size_t(v));
  }
  if (out.size() < 2) throw OptionError("-n: give at least two point counts");
  return out;
}

void plot(const std::string& path, const std::vector<Series>& series) {
  LinePanel panel;
  panel.title = "Convergence of Monte Carlo variance (error bars: 95 % intervals)";
  panel.xLabel = "N (samples)";
  panel.yLabel = "variance";
  panel.logX = panel.logY = true;
  for (const Series& s : series) {
    std::ostringstream title;
    title.precision(3);
    title << s.sampler << " / " << s.integrand << " (" << s.method << ", " << s.randomization << "): slope "
          << s.fit.slope << " +- " << s.fit.standardError;
    panel.series.push_back({title.str(), s.n, s.variance, s.low, s.high});
  }
  plotLinePanels(path, {panel});
}

}  // namespace

void addConvergeCommand(CLI::App& app) {
  struct Args {
    SamplerFlags sampler;
    VarianceRequest request;
    std::vector<std::string> counts;
    std::string output, plotPath, jsonPath;
    std::size_t fitFrom = 0;
    bool json = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  a->request.methods = "empirical";
  CLI::App* cmd = app.add_subcommand("converge", "variance against N, fitted convergence rates");
  cmd->add_option("--sampler", a->sampler.name, "samplers (specs), comma separated")->required();
  a->sampler.sets = 16;  // realizations behind E[P_S] at each N (the help shows what runs)
  addSamplerFlags(*cmd, a->sampler, false, false);
  addVarianceRequestFlags(*cmd, a->request);
  // -n means points in every subcommand; a sweep takes several: -n 256,1024 or -n 256 -n 1024
  // (--n, the old spelling, still works).
  cmd->add_option("-n,--points,--n", a->counts, "point counts, e.g. -n 256,1024,4096,16384 (or -n repeated)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--fit-from", a->fitFrom, "fit the slope on N >= this (default: upper half)");
  cmd->add_option("-o,--output", a->output, "CSV table");
  cmd->add_option("--plot", a->plotPath, "log-log plot (PNG, drawn by gnuplot)");
  cmd->add_option("--json-out", a->jsonPath, "JSON file with every point and fit");
  cmd->add_flag("--json", a->json, "print the JSON to stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  cmd->callback([cmd, a] {
    if (a->request.integrand.empty()) throw InputError("converge: --integrand SPEC is required");
    const std::vector<std::size_t> counts = parseCounts(a->counts);
    const auto samplers = splitSpecList(a->sampler.name);
    const auto integrands = splitSpecList(a->request.integrand);
    std::vector<Series> series;
    ProgressBar bar("converge", a->quiet || a->json);
    double done = 0;
    std::vector<std::string> randomizations;
    {
      std::stringstream rs(a->request.randomize);
      std::string item;
      while (std::getline(rs, item, ',')) randomizations.push_back(item);
    }
    const double jobs = double(samplers.size() * integrands.size() * counts.size() * randomizations.size());
    for (const auto& rnd : randomizations)
    for (const auto& s : samplers)
      for (const auto& spec : integrands) {
        std::vector<Series> local;
        for (std::size_t n : counts) {
          SamplerFlags flags = a->sampler;
          flags.name = s;
          VarianceRequest req = a->request;
          req.integrand = spec;
          req.randomize = rnd;
          ProgressBar quiet("", true);
          VarianceReport r = runVarianceOnSampler(*cmd, flags, n, req, quiet);
          bar.update(++done / jobs, s + " N=" + std::to_string(n));
          auto add = [&](const std::string& method, double v, double lo, double hi) {
            Series* target = nullptr;
            for (auto& x : local)
              if (x.method == method) target = &x;
            if (!target) {
              // xor is each set's own digital-shift variance, whatever the run's randomization.
              local.push_back({s, r.integrand, method, method == "xor" ? std::string(kDigitalShiftOfEachSet) : r.randomization,
                               {}, {}, {}, {}, {}});
              target = &local.back();
            }
            target->n.push_back(double(n));
            target->variance.push_back(v);
            target->low.push_back(lo);
            target->high.push_back(hi);
          };
          if (r.hasExact) add("exact", r.exact.variance, r.exact.variance - 2 * r.exact.standardError,
                              r.exact.variance + 2 * r.exact.standardError);
          if (r.hasPairs) add("pairs", r.pairs.variance, r.pairs.variance - 2 * r.pairs.standardError,
                              r.pairs.variance + 2 * r.pairs.standardError);
          if (r.hasCones) add("cones" + std::to_string(r.cones.cones), r.cones.variance, r.cones.variance, r.cones.variance);
          if (r.hasEmpirical) add("empirical", r.empirical.variance, r.empirical.ciLow, r.empirical.ciHigh);
          if (r.hasDigitalShift)
            add("xor", r.digitalShift.variance, r.digitalShift.variance - 2 * r.digitalShift.standardError,
                r.digitalShift.variance + 2 * r.digitalShift.standardError);
        }
        for (auto& x : local) {
          std::vector<double> fn, fv;
          // Default asymptotic part: drop the first third of the sweep (pre-asymptotic N).
          const std::size_t from = x.n.size() / 3;
          for (std::size_t k = 0; k < x.n.size(); ++k)
            if ((a->fitFrom && x.n[k] >= double(a->fitFrom)) || (!a->fitFrom && k >= from)) {
              fn.push_back(x.n[k]);
              fv.push_back(x.variance[k]);
            }
          x.fit = fitLogLogSlope(fn, fv);
          series.push_back(x);
        }
      }
    bar.finish();
    nlohmann::json j = nlohmann::json::array();
    std::string csv = "sampler,integrand,method,randomization,n,variance,low,high\n";
    for (const auto& x : series) {
      nlohmann::json pts = nlohmann::json::array();
      for (std::size_t k = 0; k < x.n.size(); ++k) {
        pts.push_back({{"n", x.n[k]}, {"variance", x.variance[k]}, {"low", x.low[k]}, {"high", x.high[k]}});
        std::ostringstream row;
        row.precision(10);
        row << '"' << x.sampler << "\",\"" << x.integrand << "\"," << x.method << ",\"" << x.randomization
            << "\"," << x.n[k] << ","
            << x.variance[k] << "," << x.low[k] << "," << x.high[k] << "\n";
        csv += row.str();
      }
      j.push_back({{"sampler", x.sampler}, {"integrand", x.integrand}, {"method", x.method},
                   {"slope", x.fit.slope}, {"slope_standard_error", x.fit.standardError},
                   {"fit_points", x.fit.points}, {"randomization", x.randomization},
                   {"trials", a->request.trials}, {"points", pts}});
    }
    if (!a->output.empty()) writeFileAtomically(a->output, csv);
    if (!a->jsonPath.empty()) writeFileAtomically(a->jsonPath, j.dump(1) + "\n");
    if (!a->plotPath.empty()) plot(a->plotPath, series);
    if (a->json) {
      std::cout << j.dump(1) << "\n";
    } else {
      for (const auto& x : series) {
        std::printf("%-28s %-44s %-10s %-8s slope %+.3f +- %.3f (N %g..%g)\n", x.sampler.c_str(),
                    x.integrand.substr(0, 44).c_str(), x.method.c_str(), x.randomization.c_str(), x.fit.slope,
                    x.fit.standardError, x.n.front(), x.n.back());
      }
    }
  });
}

}  // namespace anisamp
