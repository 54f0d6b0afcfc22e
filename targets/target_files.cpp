// Writes a rendered target's data and figures (target_files.h).
#include "targets/target_files.h"

#include <algorithm>

#include "io/gnuplot.h"
#include "io/point_io.h"
#include "spectra/spectrum.h"

namespace anisamp {

namespace {

const char* const kAxisLetters = "xyuvt";

std::string axisName(const ProjectionTargetSpec& p, int j) {
  const int axis = p.axes[std::size_t(j)];
  return axis >= 0 && axis < 5 ? std::string(1, kAxisLetters[axis]) : std::to_string(axis);
}

// T on a linear scale (0 in the zero regions, 1 white noise); W on a log scale, since the
// low-frequency boost puts its weights decades above the rest.
void plotTargetPair(const std::string& base, const GrayImage& T, const GrayImage& W, const std::string& title,
                    const std::string& xAxis, const std::string& yAxis, int radius) {
  SpectrumFigure fig;
  fig.xAxis = xAxis;
  fig.yAxis = yAxis;
  fig.title = title + ": target power T";
  fig.decibels = false;
  fig.linearMax = 2.0;
  plotSpectrumFigure(base + "-T.png", T, fig);
  HeatmapStyle ws;
  ws.title = title + ": weight W";
  ws.colourLabel = "weight W (log scale)";
  ws.xLabel = "nu_" + xAxis + " (integer frequency)";
  ws.yLabel = "nu_" + yAxis;
  ws.xOffset = ws.yOffset = -radius;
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
}

// Whether a slice constrains anything off DC: a positive weight somewhere but the centre.
bool sliceHoldsAConstraint(const std::vector<double>& weight, int radius) {
  const int side = 2 * radius + 1;
  for (int i = 0; i < side * side; ++i)
    if (i != radius * side + radius && weight[std::size_t(i)] > 0) return true;
  return false;
}

}  // namespace

GrayImage targetGridImage(const std::vector<double>& values, int radius) {
  GrayImage img;
  img.width = img.height = 2 * radius + 1;
  img.pixels.resize(std::size_t(img.width) * img.height);
  const int side = img.width;
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col)
      img.at(col, row) = float(values[std::size_t(radius - row + radius) * side + std::size_t(col)]);
  return img;
}

std::vector<double> jointGridSlice(const std::vector<double>& grid, int k, int radius, int a, int b) {
  const std::size_t side = std::size_t(2 * radius + 1);
  std::vector<long long> stride(std::size_t(k), 1);
  for (int j = 1; j < k; ++j) stride[std::size_t(j)] = stride[std::size_t(j - 1)] * (long long)side;
  long long origin = 0;
  for (int j = 0; j < k; ++j) origin += radius * stride[std::size_t(j)];
  std::vector<double> slice(side * side);
  for (int j = -radius; j <= radius; ++j)
    for (int i = -radius; i <= radius; ++i)
      slice[std::size_t(j + radius) * side + std::size_t(i + radius)] =
          grid[std::size_t(origin + i * stride[std::size_t(a)] + j * stride[std::size_t(b)])];
  return slice;
}

std::vector<std::string> writeRenderedTarget(const Target& t, const RenderedTarget& r, StagedDirectory& out) {
  std::vector<std::string> lines;
  for (const auto& p : r.projections) {
    const std::string stem = t.name + "-" + p.spec.label, base = out.path(stem), shown = out.finalPath(stem);
    if (p.axes() > 2) {  // a joint term: its k-D grid as data, its constrained slices as figures
      const std::vector<std::size_t> shape(std::size_t(p.axes()), std::size_t(p.side()));
      writeFileAtomically(base + "-T.npy", formatNpyArray(shape, gridInNumpyOrder(p.power, p.axes(), p.radius).data()));
      writeFileAtomically(base + "-W.npy", formatNpyArray(shape, gridInNumpyOrder(p.weight, p.axes(), p.radius).data()));
      std::string slices;
      for (int a = 0; a < p.axes(); ++a)
        for (int b = a + 1; b < p.axes(); ++b) {
          const std::vector<double> w = jointGridSlice(p.weight, p.axes(), p.radius, a, b);
          if (!sliceHoldsAConstraint(w, p.radius)) continue;
          const std::string pair = axisName(p.spec, a) + axisName(p.spec, b);
          const std::vector<double> T = jointGridSlice(p.power, p.axes(), p.radius, a, b);
          plotTargetPair(base + "-slice-" + pair, targetGridImage(T, p.radius), targetGridImage(w, p.radius),
                         t.name + " " + p.spec.label + ", slice " + pair + " (other frequencies 0)", axisName(p.spec, a),
                         axisName(p.spec, b), p.radius);
          slices += (slices.empty() ? "" : ",") + pair;
        }
      lines.push_back(shown + "-{T,W}.npy (" + std::to_string(p.axes()) + "D grid, R = " + std::to_string(p.radius) +
                      ")" + (slices.empty() ? "" : "; slices " + shown + "-slice-{" + slices + "}-{T,W}.png"));
      continue;
    }
    const GrayImage T = targetGridImage(p.power, p.radius), W = targetGridImage(p.weight, p.radius);
    writeExr(base + "-T.exr", T);
    writeExr(base + "-W.exr", W);
    plotTargetPair(base, T, W, t.name + " " + p.spec.label, axisName(p.spec, 0), axisName(p.spec, 1), p.radius);
    lines.push_back(shown + "-{T,W}.{exr,png} (R = " + std::to_string(p.radius) + ")");
  }
  return lines;
}

}  // namespace anisamp
