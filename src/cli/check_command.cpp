// anisamp check FILE... --target PRESET|FILE [--tol X] [--tol-l2 Y] [--json]
// anisamp check FILE... --golden SPEC.exr [--proj P] [--z Z]
// The spectrum-matching regression test: exit 0 when every metric is within tolerance, 1 when
// not (naming the projection, the metric and by how much), 2 on bad input.
//
// Golden comparison: a periodogram fluctuates per frequency like an exponential variable, so
// single pixels are never compared. Both spectra are averaged over radial shells of width 1;
// the mean of c frequencies over M realizations has standard error mean / sqrt(c M) (M read
// from the golden's "anisampSets" attribute, infinite if absent); a shell fails when the two
// means differ by more than Z (default 5) combined standard errors.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "spectra/profiles.h"
#include "targets/metrics.h"

namespace anisamp {

int runCheckExit = 0;  // set by the callback, returned by main through checkExitStatus()

int checkExitStatus() { return runCheckExit; }

namespace {

struct Args {
  std::vector<std::string> inputs;
  std::string target, golden, proj;
  double tol = -1, tolL2 = -1, z = 5.0, eps = 1e-9;
  bool json = false;
};

int checkGolden(const PointSet& points, const Args& a) {
  GrayImage golden = readExr(a.golden);
  if (golden.width != golden.height || golden.width % 2 == 0)
    throw InputError(a.golden + ": a golden spectrum must be square with odd side 2R+1");
  const int R = golden.width / 2;
  const int d = int(points.dims());
  std::vector<int> axes = a.proj.empty() ? std::vector<int>{0, 1} : parseProjection(a.proj, d);
  SpectrumOptions o;
  o.nufft.eps = a.eps;
  o.nufft.planning = FftPlanning::Estimate;  // one transform per size: measuring costs more than it saves
  DenseSpectrum spec = computeDenseSpectrum(points, axes, R, o);
  GrayImage mine = spectrumImage(spec);
  const int shells = R;
  std::vector<double> sumG(shells + 1, 0), sumM(shells + 1, 0);
  std::vector<std::size_t> count(shells + 1, 0);
  for (int row = 0; row < golden.height; ++row)
    for (int col = 0; col < golden.width; ++col) {
      const double r = std::hypot(col - R, row - R);
      const int i = int(std::floor(r + 0.5));
      if (i == 0 || i > shells) continue;
      sumG[i] += golden.at(col, row);
      sumM[i] += mine.at(col, row);
      count[i]++;
    }
  int failures = 0;
  nlohmann::json rings = nlohmann::json::array();
  const double Mg = golden.sets > 0 ? double(golden.sets) : INFINITY, Mm = double(points.sets());
  for (int i = 1; i <= shells; ++i) {
    if (!count[i]) continue;
    const double g = sumG[i] / count[i], m = sumM[i] / count[i];
    const double se = std::sqrt(g * g / (count[i] * Mg) + m * m / (count[i] * Mm));
    const double zscore = se > 0 ? std::abs(m - g) / se : (m == g ? 0.0 : INFINITY);
    if (zscore > a.z) {
      ++failures;
      std::cerr << "check: golden " << a.golden << ": shell |nu| = " << i << ": mean power " << m
                << " against golden " << g << " (" << zscore << " standard errors, limit " << a.z << ")\n";
    }
    rings.push_back({{"radius", i}, {"power", m}, {"golden", g}, {"z", zscore}});
  }
  if (a.json) std::cout << nlohmann::json({{"golden", a.golden}, {"failures", failures}, {"shells", rings}}).dump(1) << "\n";
  if (!failures) std::cerr << "check: spectrum matches golden " << a.golden << " in all " << shells << " shells\n";
  return failures ? 1 : 0;
}

int checkTarget(const PointSet& points, const Args& a) {
  Target t = loadTarget(a.target);
  Tolerances tol = t.tolerances;
  if (a.tol >= 0) tol.zeroMean = tol.zoneEnergy = a.tol;
  if (a.tolL2 >= 0) tol.l2 = a.tolL2;
  SpectrumOptions o;
  o.nufft.eps = a.eps;
  o.nufft.planning = FftPlanning::Estimate;  // one transform per size: measuring costs more than it saves
  MatchReport rep = matchPointSet(t, points, o);
  auto failures = checkAgainst(rep, tol);
  if (a.json) {
    nlohmann::json j = {{"target", t.name}, {"sets", points.sets()}, {"points", points.points()},
                        {"l2", rep.l2}, {"zero_mean", rep.zeroMean}, {"zero_max", rep.zeroMax},
                        {"passed", failures.empty()}};
    nlohmann::json projs = nlohmann::json::array();
    for (const auto& p : rep.projections) {
      nlohmann::json zones = nlohmann::json::array();
      for (const auto& z : p.zones) zones.push_back({{"name", z.name}, {"mean_power", z.meanPower}, {"count", z.count}});
      projs.push_back({{"projection", p.label}, {"l2", p.l2}, {"zero_mean", p.zeroMean}, {"zero_max", p.zeroMax}, {"zones", zones}});
    }
    j["projections"] = projs;
    nlohmann::json fails = nlohmann::json::array();
    for (const auto& f : failures)
      fails.push_back({{"projection", f.projection}, {"metric", f.metric}, {"value", f.value}, {"tolerance", f.tolerance}});
    j["failures"] = fails;
    std::cout << j.dump(1) << "\n";
  }
  for (const auto& f : failures)
    std::cerr << "check: FAIL " << t.name << " projection " << f.projection << ": " << f.metric << " = " << f.value
              << " exceeds " << f.tolerance << " by " << f.value - f.tolerance << "\n";
  if (failures.empty())
    std::cerr << "check: " << points.describe() << " matches target " << t.name << " (l2 " << rep.l2
              << ", zero-region mean " << rep.zeroMean << ")\n";
  return failures.empty() ? 0 : 1;
}

}  // namespace

void addCheckCommand(CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("check", "spectrum-matching regression check (exit 0 pass, 1 fail, 2 bad input)");
  cmd->add_option("inputs", a->inputs, "point-set files; all sets are averaged")->required();
  cmd->add_option("--target", a->target, "preset or target JSON");
  cmd->add_option("--tol", a->tol, "tolerance of zero-region and zone mean power (white noise = 1)")
      ->check(finiteIn(0, 1e6));
  cmd->add_option("--tol-l2", a->tolL2, "tolerance of the weighted RMS error")->check(finiteIn(0, 1e6));
  cmd->add_option("--golden", a->golden, "golden spectrum EXR to compare with, ring by ring");
  cmd->add_option("--proj", a->proj, "projection for --golden (default xy)");
  cmd->add_option("--z", a->z, "standard errors allowed per ring for --golden")
      ->check(finiteIn(1e-6, 1e6))
      ->capture_default_str();
  cmd->add_option("--eps", a->eps, "nufft tolerance of the spectra")->check(finiteIn(1e-15, 1e-2))->capture_default_str();
  cmd->add_flag("--json", a->json, "print the metrics as JSON");
  cmd->callback([a] {
    if (a->target.empty() == a->golden.empty()) throw InputError("check: give --target or --golden (one of them)");
    PointSet points;
    for (const auto& in : a->inputs) points.append(readPointSet(in), in);
    runCheckExit = a->golden.empty() ? checkTarget(points, *a) : checkGolden(points, *a);
  });
}

}  // namespace anisamp
