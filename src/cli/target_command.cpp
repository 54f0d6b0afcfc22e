// anisamp target PRESET|FILE [-n N] [--res R] [-o DIR] [--list]: each projection's T and W as
// EXR (exact values) and PNG (T as spectra are shown: 255 min(T/2, 1); W scaled to its max),
// with the realizability warnings on standard error.
#include "io/atomic_file.h"

#include <iostream>

#include "cli/commands.h"
#include "io/gnuplot.h"
#include "core/error.h"
#include "io/point_io.h"
#include "spectra/spectrum.h"
#include "spectra/profiles.h"
#include "targets/target.h"

namespace anisamp {

GrayImage gridImage(const std::vector<double>& values, int radius) {
  GrayImage img;
  img.width = img.height = 2 * radius + 1;
  img.pixels.resize(std::size_t(img.width) * img.height);
  const int side = img.width;
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col)
      img.at(col, row) = float(values[std::size_t(radius - row + radius) * side + std::size_t(col)]);
  return img;
}

void addTargetCommand(CLI::App& app) {
  struct Args {
    std::string target, dir = ".";
    std::size_t n = 4096;
    int radius = 0;
    bool list = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("target", "render a target spectrum (T and W per projection)");
  cmd->add_option("target", a->target, "preset name or target JSON file");
  cmd->add_option("-n,--points", a->n, "number of points the target is rendered for")
      ->check(CLI::Range(std::size_t(1), std::size_t(1) << 24))
      ->capture_default_str();
  cmd->add_option("--res", a->radius, "grid radius R (default: what the target needs; at most 4096)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("-o,--output", a->dir, "output directory")->capture_default_str();
  cmd->add_flag("--list", a->list, "list the preset targets");
  cmd->callback([a] {
    if (a->list) {
      for (const auto& name : presetNames()) {
        Target t = loadTarget(name);
        std::cout << name << " (" << t.dims << "D): " << t.description << "\n";
      }
      return;
    }
    if (a->target.empty()) throw InputError("target: give a PRESET or FILE (see --list)");
    Target t = loadTarget(a->target);
    RenderedTarget r = renderTarget(t, a->n, a->radius);
    for (const auto& w : realizabilityWarnings(t, r, a->n)) std::cerr << "anisamp: warning: " << w << "\n";
    StagedDirectory out(a->dir);  // all of the target's files appear together, or none
    for (const auto& p : r.projections) {
      const std::string stem = t.name + "-" + p.spec.label, base = out.path(stem), shown = out.finalPath(stem);
      if (p.axes() > 2) {  // a joint term: its k-D grid as data (numpy indexes it by frequency)
        const std::vector<std::size_t> shape(p.axes(), std::size_t(p.side()));
        writeFileAtomically(base + "-T.npy", formatNpyArray(shape, gridInNumpyOrder(p.power, p.axes(), p.radius).data()));
        writeFileAtomically(base + "-W.npy", formatNpyArray(shape, gridInNumpyOrder(p.weight, p.axes(), p.radius).data()));
        std::cerr << "anisamp: wrote " << shown << "-{T,W}.npy (" << p.axes() << "D grid, R = " << p.radius << ")\n";
        continue;
      }
      GrayImage T = gridImage(p.power, p.radius), W = gridImage(p.weight, p.radius);
      writeExr(base + "-T.exr", T);
      writeExr(base + "-W.exr", W);
      // T on a linear scale (0 in the zero regions, 1 white noise); W on a log scale, since the
      // low-frequency boost puts its weights decades above the rest.
      SpectrumFigure fig;
      fig.xAxis = p.spec.label.substr(0, 1);
      fig.yAxis = p.spec.label.substr(p.spec.label.size() - 1);
      fig.title = t.name + " " + p.spec.label + ": target power T";
      fig.decibels = false;
      fig.linearMax = 2.0;
      plotSpectrumFigure(base + "-T.png", T, fig);
      HeatmapStyle ws;
      ws.title = t.name + " " + p.spec.label + ": weight W";
      ws.colourLabel = "weight W (log scale)";
      ws.xLabel = "nu_" + fig.xAxis + " (integer frequency)";
      ws.yLabel = "nu_" + fig.yAxis;
      ws.xOffset = ws.yOffset = -p.radius;
      ws.logScale = true;
      ws.markOrigin = true;
      // The floor a third of the smallest weight: weights of 1 stand apart from W = 0 (black).
      float wmin = 0, wmax = 0;
      for (float v : W.pixels)
        if (v > 0) {
          wmin = wmin > 0 ? std::min(wmin, v) : v;
          wmax = std::max(wmax, v);
        }
      if (wmax > 0) {
        ws.low = wmin / 3.0;
        ws.high = std::max(double(wmax), ws.low * 10.0);
      }
      plotHeatmap(base + "-W.png", W, ws);
      std::cerr << "anisamp: wrote " << shown << "-{T,W}.{exr,png} (R = " << p.radius << ")\n";
    }
    out.commit();
  });
}

}  // namespace anisamp
