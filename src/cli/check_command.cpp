// anisamp check FILE... --target PRESET|FILE [--tol X] [--tol-l2 Y] [--json]
// anisamp check FILE... --golden GOLDEN.json|SPEC.exr [--proj P (for .exr)] [--alpha A] [--json]
// anisamp check FILE... --write-golden GOLDEN.json [--proj xy,xu,...] [--res R] [--joint-res R]
//                       [--source TEXT] [--alpha A]
// The spectrum-matching regression test: exit 0 when every metric is within tolerance (or every
// bin matches the golden), 1 when not (naming the projection, the metric or bin and by how
// much), 2 on bad input. The golden test (rings, cones and cells per projection, a family-wise
// false-alarm rate alpha) is targets/golden.h's.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "spectra/profiles.h"
#include "targets/golden.h"
#include "targets/metrics.h"

namespace anisamp {

int runCheckExit = 0;  // set by the callback, returned by main through checkExitStatus()

int checkExitStatus() { return runCheckExit; }

namespace {

struct Args {
  std::vector<std::string> inputs;
  std::string target, golden, writeGolden, proj, source;
  double tol = -1, tolL2 = -1, alpha = 0, eps = 1e-9;
  int res = 32, jointRes = 6;
  bool json = false;
};

// --write-golden's --proj list: letter projections separated by commas ("xy,xu,xyuv"), or, where
// an axis is a number ("0,2;1,3"), separated by ';' (the commas are inside each); spaces always
// separate.
std::vector<std::string> projectionList(const std::string& text) {
  const bool numeric = text.find_first_of("0123456789") != std::string::npos;
  const std::string separators = numeric ? "; " : ",; ";
  std::vector<std::string> out;
  std::string item;
  for (char c : text + " ") {
    if (separators.find(c) != std::string::npos) {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

SpectrumOptions checkSpectrumOptions(const Args& a) {
  SpectrumOptions o;
  o.nufft.eps = a.eps;
  o.nufft.planning = FftPlanning::Estimate;  // one transform per size: measuring costs more than it saves
  return o;
}

int writeGoldenFile(const PointSet& points, const Args& a) {
  const std::vector<std::string> projs =
      a.proj.empty() ? defaultGoldenProjections(int(points.dims())) : projectionList(a.proj);
  std::string source = a.source;
  if (source.empty())
    for (const auto& in : a.inputs) source += (source.empty() ? "" : " ") + in;
  const GoldenSpectrum g = makeGolden(points, projs, a.res, a.jointRes, source, a.alpha > 0 ? a.alpha : kGoldenDefaultAlpha,
                                      checkSpectrumOptions(a));
  writeGolden(a.writeGolden, g);
  std::cerr << "check: wrote golden " << a.writeGolden << " (" << points.describe() << "; projections";
  for (const auto& p : g.projections) std::cerr << " " << p.label << " R=" << p.radius;
  std::cerr << "; alpha " << g.alpha << ")\n";
  return 0;
}

int checkGolden(const PointSet& points, const Args& a) {
  const bool exr = a.golden.size() > 4 && a.golden.compare(a.golden.size() - 4, 4, ".exr") == 0;
  if (!exr && !a.proj.empty())
    throw InputError("check --golden " + a.golden + ": --proj applies to .exr goldens; a .json golden names its projections");
  const GoldenSpectrum golden =
      exr ? readGoldenExr(a.golden, a.proj.empty() ? "xy" : a.proj, int(points.dims())) : readGolden(a.golden);
  const GoldenComparison c = compareWithGolden(golden, points, a.alpha, checkSpectrumOptions(a));
  auto binJson = [](const GoldenBin& b) {
    return nlohmann::json{{"projection", b.projection}, {"kind", b.kind}, {"bin", b.name}, {"frequencies", b.frequencies},
                          {"golden", b.golden}, {"measured", b.measured}, {"p_value", b.pValue}};
  };
  if (a.json) {
    nlohmann::json fails = nlohmann::json::array();
    for (const auto& b : c.failures) fails.push_back(binJson(b));
    std::cout << nlohmann::json({{"golden", a.golden}, {"source", golden.source}, {"alpha", c.alpha}, {"bins", c.bins},
                                 {"threshold", c.threshold}, {"passed", c.passed()}, {"worst", binJson(c.worst)},
                                 {"failures", fails}})
                     .dump(1)
              << "\n";
  }
  const std::size_t shown = std::min<std::size_t>(c.failures.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) {
    const GoldenBin& b = c.failures[i];
    std::cerr << "check: FAIL golden " << a.golden << " projection " << b.projection << " " << b.kind << " " << b.name
              << ": mean power " << b.measured << " against golden " << b.golden << " (" << b.frequencies
              << " frequencies, p = " << b.pValue << " < alpha / bins = " << c.threshold << ")\n";
  }
  if (c.failures.size() > shown) std::cerr << "check: ... and " << c.failures.size() - shown << " more bins fail\n";
  if (c.passed())
    std::cerr << "check: " << points.describe() << " matches golden " << a.golden << " in all " << c.bins
              << " bins (rings, cones, cells; family-wise false-alarm rate " << c.alpha << "; smallest p "
              << c.worst.pValue << " in " << c.worst.projection << " " << c.worst.kind << " " << c.worst.name << ")\n";
  return c.passed() ? kSuccessExitStatus : kCheckFailedExitStatus;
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
  return failures.empty() ? kSuccessExitStatus : kCheckFailedExitStatus;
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
  cmd->add_option("--golden", a->golden,
                  "golden to compare with: a .json from --write-golden (rings, cones and cells of each of its "
                  "projections) or a spectrum .exr (one projection, --proj)");
  cmd->add_option("--write-golden", a->writeGolden, "write the inputs' mean spectra as a golden .json");
  cmd->add_option("--proj", a->proj,
                  "projections of --write-golden (xy,xu,xyuv; or axis lists 0,2;1,3; default every pair of axes and, in 3D/4D, all "
                  "axes jointly), or the projection of an .exr --golden (default xy)");
  cmd->add_option("--res", a->res, "grid radius of --write-golden's 2D projections")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--joint-res", a->jointRes, "grid radius of --write-golden's joint projections (3 or more axes)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--source", a->source, "what made the points, recorded in the golden (default: the input files)");
  cmd->add_option("--alpha", a->alpha,
                  "family-wise false-alarm rate of the golden test (default: the golden's, 0.01 when written)")
      ->check(finiteIn(1e-12, 0.5));
  cmd->add_option("--eps", a->eps, "nufft tolerance of the spectra")->check(finiteIn(1e-15, 1e-2))->capture_default_str();
  cmd->add_flag("--json", a->json, "print the metrics as JSON");
  cmd->callback([a] {
    const int modes = int(!a->target.empty()) + int(!a->golden.empty()) + int(!a->writeGolden.empty());
    if (modes != 1) throw InputError("check: give one of --target, --golden or --write-golden");
    PointSet points;
    for (const auto& in : a->inputs) points.append(readPointSet(in), in);
    runCheckExit = !a->writeGolden.empty() ? writeGoldenFile(points, *a)
                   : a->golden.empty()     ? checkTarget(points, *a)
                                           : checkGolden(points, *a);
  });
}

}  // namespace anisamp
