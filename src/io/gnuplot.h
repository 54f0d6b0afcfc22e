// Plots drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal): a thin adapter that pipes a
// script into `gnuplot`, lets it write the PNG to a temporary file next to the target and
// renames it into place, so a failed plot never leaves a partial image.
#pragma once
#include <string>

#include "io/image_io.h"

namespace anisamp {

// Escapes text for a double-quoted gnuplot string in enhanced mode (quotes, backslashes, and
// underscores kept literal).
std::string gnuplotQuote(const std::string& text);

// Runs `script` (which must not set the terminal or output) with the pngcairo terminal of
// `width` x `height` pixels writing to `pngPath`. InputError naming `pngPath` when gnuplot is
// missing or fails.
void plotWithGnuplot(const std::string& pngPath, const std::string& script, int width, int height);

struct HeatmapStyle {
  std::string title, colourLabel = "value", xLabel = "pixel x", yLabel = "pixel y";
  bool logScale = false;      // a logarithmic colour axis (values below its floor drawn at the floor)
  double low = 0, high = 0;   // colour range; low == high: the data's range (log: from the 1 %
                              // quantile of the positive values, at most 8 decades below the top)
};

// The image as a heat map with axes, ticks, a colour bar and its label (row 0 of `image` at
// the top, as everywhere in image_io.h). The PNG is at least 768 pixels wide.
void plotHeatmap(const std::string& pngPath, const GrayImage& image, const HeatmapStyle& style);

}  // namespace anisamp
