// Plots drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal): a thin adapter that pipes a
// script into `gnuplot`, lets it write the PNG to a temporary file next to the target and
// renames it into place, so a failed plot never leaves a partial image.
#pragma once
#include <string>
#include <vector>

#include "io/image_io.h"

namespace anisamp {

// Escapes text for a double-quoted gnuplot string in enhanced mode (quotes, backslashes, and
// underscores kept literal): titles, labels, legends.
std::string gnuplotQuote(const std::string& text);
// Escapes a file name for a double-quoted gnuplot string (quotes and backslashes only: an
// underscore in a path is a character of the path, not enhanced-text markup).
std::string gnuplotPath(const std::string& path);

// Runs `script` (which must not set the terminal or output) with the pngcairo terminal of
// `width` x `height` pixels writing to `pngPath`. InputError naming `pngPath` when gnuplot is
// missing or fails.
void plotWithGnuplot(const std::string& pngPath, const std::string& script, int width, int height);

struct HeatmapStyle {
  std::string title, colourLabel = "value", xLabel = "pixel x", yLabel = "pixel y";
  bool logScale = false;      // a logarithmic colour axis (values below its floor drawn at the floor)
  bool decibels = false;      // values drawn as 10 log10(v) on a linear colour axis (floor as log)
  double low = 0, high = 0;   // colour range; low == high: the data's range (log and dB: from the
                              // 1 % quantile of the positive values, at most 8 decades below the top)
  // Axis coordinates: column c is at x = c + xOffset, image row r at y = (height - 1 - r) + yOffset
  // (so a spectrum image of radius R has xOffset = yOffset = -R: frequencies).
  double xOffset = 0, yOffset = 0;
  bool markOrigin = false;    // a small cross at (0, 0): a spectrum's DC
};

// The image as a heat map with axes, ticks, a colour bar and its label (row 0 of `image` at
// the top, as everywhere in image_io.h). The PNG is at least 768 pixels wide.
void plotHeatmap(const std::string& pngPath, const GrayImage& image, const HeatmapStyle& style);

// Line plots in one or more panels stacked vertically (one figure): each panel has its axes,
// optional log scales, and series drawn as lines with points, with error bars where a series
// has low/high (the interval around y). Legends are written in full, below each panel.
struct LineSeries {
  std::string label;
  std::vector<double> x, y, low, high;  // low/high empty: no error bars
};
struct LinePanel {
  std::string title, xLabel, yLabel;
  bool logX = false, logY = false;
  std::vector<LineSeries> series;
};
void plotLinePanels(const std::string& pngPath, const std::vector<LinePanel>& panels, int width = 1000);

// A power spectrum image (spectrumImage's layout: column nu_0 + R, row R - nu_1) as a figure:
// frequency axes named after the projection's axes (e.g. "nu_x", "nu_u"), a colour bar in dB of
// white noise (10 log10 P; P = 1 is 0 dB) by default or linear in [0, linearMax], DC marked.
// A zero region at 1e-7 and one at 1e-2 then look 50 dB apart, where a linear scale shows both
// black.
struct SpectrumFigure {
  std::string title, xAxis = "x", yAxis = "y";
  bool decibels = true;
  double linearMax = 2.0;  // the top of a linear scale
};
void plotSpectrumFigure(const std::string& pngPath, const GrayImage& spectrum, const SpectrumFigure& figure);

}  // namespace anisamp
