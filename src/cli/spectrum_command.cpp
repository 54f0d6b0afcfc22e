// anisamp spectrum FILE... | --sampler NAME -n N [-m M] [-s SEED]
//   [--proj P | --axes i,j[,...]] [--res R] [--method auto|direct|nufft] [--eps E]
//   [-o spec.exr|spec.npy] [--png spec.png] [--radial radial.csv|.json] [--cones K --profiles
//   prof.csv|.json] [--slice p,q [--slice-len T] --slice-out slice.csv] [--freqs list.txt
//   --freqs-out power.csv] [--json] [--quiet]
// Every realization of every input is averaged into one expected spectrum.
#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "io/gnuplot.h"
#include "io/progress.h"
#include "cli/sampler_flags.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "spectra/frequency_list.h"
#include "spectra/profiles.h"

namespace anisamp {

namespace {

struct SpectrumArgs {
  std::vector<std::string> inputs;
  bool wrap = false;
  SamplerFlags sampler;
  std::string proj, axes, method = "auto", fftw = "auto", wisdom;
  int radius = 64;
  std::string upsampling = "auto";
  double eps = 1e-6, shellWidth = 1.0, pngMax = 2.0;
  std::string pngScale = "db";
  std::string output, png, radial, profiles, sliceSpec, sliceOut, freqs, freqsOut;
  int cones = 0, sliceLength = -1;
  bool json = false, quiet = false;
};

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

void run(CLI::App& cmd, SpectrumArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  // Inputs: files, or sets generated in memory.
  PointSet points;
  if (!a.sampler.name.empty()) {
    if (!a.inputs.empty()) throw InputError("spectrum: give FILEs or --sampler, not both");
    points = generateFromFlags(cmd, a.sampler);
  } else {
    if (a.inputs.empty()) throw InputError("spectrum: give point-set FILEs or --sampler NAME -n N");
    ReadOptions ro;
    ro.wrap = a.wrap;
    for (const auto& in : a.inputs) points.append(readPointSet(in, ro), in);
  }
  const int d = int(points.dims());
  if (!a.proj.empty() && !a.axes.empty()) throw InputError("spectrum: give --proj or --axes, not both");
  std::vector<int> axes = !a.axes.empty() ? (a.axes == "all" ? parseProjection("all", d) : parseAxes(a.axes, d))
                          : !a.proj.empty() ? parseProjection(a.proj, d)
                          : d == 1 ? std::vector<int>{0} : std::vector<int>{0, 1};
  SpectrumOptions options;
  options.method = parseSpectrumMethod(a.method);
  options.nufft.eps = a.eps;
  options.nufft.upsampling = parseNufftUpsampling(a.upsampling, "--upsampling");
  // One command makes one transform per set and grid size: FFTW_MEASURE's planning (0.3-2.5 s
  // per size) costs more than it saves unless a wisdom file carries it to the next run.
  const bool measure = a.fftw == "measure" || (a.fftw == "auto" && !a.wisdom.empty());
  options.nufft.planning = measure ? FftPlanning::Measure : FftPlanning::Estimate;
  if (options.method != SpectrumMethod::Direct) validateNufftOptions(options.nufft);
  if (a.radius < 0 || a.radius > 16384) throw OptionError("--res: radius must be in 0..16384");
  if (!a.wisdom.empty()) importFftWisdom(a.wisdom);
  ProgressBar bar("spectrum", a.quiet);
  options.progress = [&](double f) { bar.update(f); };
  DenseSpectrum spec = computeDenseSpectrum(points, axes, a.radius, options);
  bar.finish();
  if (!a.wisdom.empty()) exportFftWisdom(a.wisdom);

  nlohmann::json summary = {
      {"sets", spec.sets}, {"points", spec.points}, {"dims", d}, {"axes", axes},
      {"radius", spec.radius}, {"method", toString(spec.method)},
      {"eps", spec.eps}, {"kernel_width", spec.kernelWidth}};
  std::vector<std::string> written;
  if (!a.output.empty()) {
    if (endsWith(a.output, ".exr")) {
      writeExr(a.output, spectrumImage(spec));
    } else if (endsWith(a.output, ".npy")) {
      const int k = int(axes.size()), side = spec.side();
      const std::vector<double> c = gridInNumpyOrder(spec.power, k, spec.radius);
      writeFileAtomically(a.output, formatNpyArray(std::vector<std::size_t>(k, side), c.data()));
    } else {
      throw OptionError("-o " + a.output + ": spectra are written as .exr (2D) or .npy (any)");
    }
    written.push_back(a.output);
  }
  if (!a.png.empty()) {
    if (axes.size() != 2) throw OptionError("--png " + a.png + ": a figure shows a 2D projection (use -o X.npy for k-D grids)");
    if (a.pngScale != "db" && a.pngScale != "linear")
      throw OptionError("--png-scale: '" + a.pngScale + "' is not db or linear");
    SpectrumFigure fig;
    const std::string label = projectionLabel(axes, d);
    fig.xAxis = label.substr(0, 1);
    fig.yAxis = label.substr(label.size() - 1);
    fig.title = "power spectrum " + label + ", " + points.describe();
    fig.decibels = a.pngScale == "db";
    fig.linearMax = a.pngMax;
    plotSpectrumFigure(a.png, spectrumImage(spec), fig);
    written.push_back(a.png);
  }
  std::vector<Shell> radial = radialProfile(spec, a.shellWidth);
  summary["radial"] = radialJson(radial);
  if (!a.radial.empty()) {
    if (endsWith(a.radial, ".png"))
      plotRadialProfiles(a.radial, "spectrum " + projectionLabel(axes, d), {{points.describe(), radial}});
    else
      writeFileAtomically(a.radial, endsWith(a.radial, ".json") ? radialJson(radial).dump(1) + "\n"
                                                                : radialCsv(radial));
    written.push_back(a.radial);
  }
  if (a.cones > 0) {
    auto cones = coneProfiles(spec, a.cones, a.shellWidth);
    summary["cones"] = conesJson(cones);
    if (!a.profiles.empty()) {
      if (endsWith(a.profiles, ".png"))
        plotConeProfiles(a.profiles, "spectrum " + projectionLabel(axes, d), cones);
      else
        writeFileAtomically(a.profiles, endsWith(a.profiles, ".json") ? conesJson(cones).dump(1) + "\n"
                                                                    : conesCsv(cones));
      written.push_back(a.profiles);
    }
  } else if (!a.profiles.empty()) {
    throw OptionError("--profiles needs --cones K");
  }
  if (!a.sliceSpec.empty()) {
    auto parts = ParamSet::parse("p=" + a.sliceSpec.substr(0, a.sliceSpec.find(',')) + ",q=" +
                                     (a.sliceSpec.find(',') == std::string::npos
                                          ? std::string()
                                          : a.sliceSpec.substr(a.sliceSpec.find(',') + 1)),
                                 "--slice");
    const int p = int(parts.getInt("p", 0, -100000, 100000));
    const int q = int(parts.getInt("q", 0, -100000, 100000));
    const int steps = a.sliceLength >= 0 ? a.sliceLength : a.radius;
    // The slice's frequencies t (p, q) must stay exact integers: |p| t and |q| t below 2^30.
    if (double(std::max(std::abs(p), std::abs(q))) * double(steps) > double(1 << 30))
      throw OptionError("--slice " + a.sliceSpec + " --slice-len " + std::to_string(steps) +
                       ": frequencies up to " + std::to_string(double(std::max(std::abs(p), std::abs(q))) * steps) +
                       " exceed 2^30; shorten the slice or the direction");
    auto slice = exactSlice(points, axes, p, q, steps);
    if (a.sliceOut.empty()) throw OptionError("--slice needs --slice-out FILE");
    writeFileAtomically(a.sliceOut, sliceCsv(slice));
    written.push_back(a.sliceOut);
  }
  if (!a.freqs.empty()) {
    auto freqs = readFrequencyList(a.freqs, d);
    auto power = computeSpectrumAt(points, freqs);
    if (a.freqsOut.empty()) throw OptionError("--freqs needs --freqs-out FILE");
    writeFileAtomically(a.freqsOut, frequencyPowerCsv(freqs, power, d));
    written.push_back(a.freqsOut);
  }
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["written"] = written;
  if (a.json) {
    std::cout << summary.dump(1) << "\n";
  } else {
    std::cerr << "anisamp: spectrum of " << points.describe() << ", axes";
    for (int j : axes) std::cerr << " " << j;
    std::cerr << ", R = " << spec.radius << ", " << toString(spec.method);
    if (spec.method == SpectrumMethod::Nufft) std::cerr << " (eps " << spec.eps << ", kernel width " << spec.kernelWidth << ")";
    std::cerr << "\n";
    for (const auto& w : written) std::cerr << "anisamp: wrote " << w << "\n";
  }
}

}  // namespace

void addSpectrumCommand(CLI::App& app) {
  auto a = std::make_shared<SpectrumArgs>();
  CLI::App* cmd = app.add_subcommand("spectrum", "power spectra of point sets and projections");
  cmd->add_option("inputs", a->inputs, "point-set files (.txt .bin .npy); all sets are averaged");
  cmd->add_flag("--wrap", a->wrap, "map input coordinates outside [0,1) into it (mod 1)");
  cmd->add_option("--sampler", a->sampler.name, "generate the sets in memory with this sampler");
  addSamplerFlags(*cmd, a->sampler);
  cmd->add_option("--proj", a->proj, "projection: xy, uv, xu, yv (axes x y u v t), or all");
  cmd->add_option("--axes", a->axes, "axes by index, e.g. 0,2, or all (dense d-D grid, d <= 4)");
  cmd->add_option("--res", a->radius, "frequency radius R: grid -R..R per axis")->capture_default_str();
  cmd->add_option("--method", a->method, "auto, direct (exact) or nufft")->capture_default_str();
  cmd->add_option("--eps", a->eps, "nufft relative tolerance, 1e-12..1e-2")->capture_default_str();
  cmd->add_option("--upsampling", a->upsampling, "nufft grid upsampling: 2, 1.25 or auto (whichever of the two is faster for these points and modes; both meet --eps)")->capture_default_str();
  cmd->add_option("--fftw", a->fftw, "FFTW planning: auto (estimate; measure with --wisdom), measure or estimate")
      ->check(CLI::IsMember({"auto", "measure", "estimate"}))->capture_default_str();
  cmd->add_option("--wisdom", a->wisdom, "FFTW wisdom file, read before and updated after");
  cmd->add_option("-o,--output", a->output, "spectrum as .exr (2D, exact float values) or .npy");
  cmd->add_option("--png", a->png,
                  "figure (2D): the spectrum with frequency axes, a colour bar and DC marked (gnuplot)");
  cmd->add_option("--png-scale", a->pngScale, "colour scale of --png: db (10 log10 P) or linear")->capture_default_str();
  cmd->add_option("--png-max", a->pngMax, "top of the linear --png scale")->capture_default_str();
  cmd->add_option("--radial", a->radial, "radial mean power and anisotropy (.csv, .json, or .png: a figure)");
  cmd->add_option("--shell-width", a->shellWidth, "radial shell width")->capture_default_str();
  cmd->add_option("--cones", a->cones, "directional profiles in K cones over the half circle")
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--profiles", a->profiles, "directional profiles file (.csv, .json, or .png: a figure)");
  cmd->add_option("--slice", a->sliceSpec, "exact 1D slice along integer direction p,q");
  cmd->add_option("--slice-len", a->sliceLength, "slice length in steps (default R)")
      ->check(CLI::Range(0, 1 << 24));
  cmd->add_option("--slice-out", a->sliceOut, "slice CSV");
  cmd->add_option("--freqs", a->freqs, "list of integer frequency vectors (one per line)");
  cmd->add_option("--freqs-out", a->freqsOut, "exact power at the listed frequencies (CSV)");
  cmd->add_flag("--json", a->json, "print a JSON summary (with the radial profile) to stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  cmd->callback([cmd, a] { run(*cmd, *a); });
}

}  // namespace anisamp
