#include "io/gnuplot.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <sstream>

#include "core/error.h"

namespace anisamp {

std::string gnuplotQuote(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '_') out += "\\\\";  // keep underscores literal in enhanced text
    out += c;
  }
  return out;
}

void plotWithGnuplot(const std::string& pngPath, const std::string& script, int width, int height) {
  // The temporary is created exclusively (mkstemp: never an existing file or symlink) with an
  // unpredictable name; gnuplot writes into it; it is fsynced and renamed into place.
  std::string tmp = pngPath + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw InputError(pngPath + ": cannot create a temporary file beside it");
  ::close(fd);
  std::ostringstream full;
  full << "set terminal pngcairo size " << width << "," << height << " enhanced font ',10'\n"
       << "set output \"" << gnuplotQuote(tmp) << "\"\n"
       << script << "\nunset output\n";
  FILE* gp = popen("gnuplot 2>&1", "w");
  if (!gp) throw InputError(pngPath + ": cannot run gnuplot (install gnuplot-nox; scripts/setup.sh does)");
  const std::string text = full.str();
  std::fwrite(text.data(), 1, text.size(), gp);
  const int rc = pclose(gp);
  if (rc != 0) {
    std::remove(tmp.c_str());
    throw InputError(pngPath + ": gnuplot failed (status " + std::to_string(rc) + ")");
  }
  const int sync = ::open(tmp.c_str(), O_RDONLY);
  if (sync >= 0) {
    ::fsync(sync);
    ::close(sync);
  }
  if (std::rename(tmp.c_str(), pngPath.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(pngPath + ": cannot write the plot");
  }
}

void plotHeatmap(const std::string& pngPath, const GrayImage& image, const HeatmapStyle& style) {
  if (image.width < 1 || image.height < 1) throw InputError(pngPath + ": an empty image has no heat map");
  double lo = style.low, hi = style.high;
  if (!(lo < hi)) {
    std::vector<double> values;
    for (float v : image.pixels)
      if (std::isfinite(v) && (!style.logScale || v > 0)) values.push_back(v);
    std::sort(values.begin(), values.end());
    lo = values.empty() ? (style.logScale ? 1.0 : 0.0) : values.front();
    hi = values.empty() ? lo : values.back();
    // A log scale starts at the 1 % quantile of the positive values (and at most 8 decades below
    // the top): rounding-level values (1e-30 where a pixel is constant) would otherwise stretch
    // the scale over dozens of decades. Smaller values are drawn at the floor.
    if (style.logScale && !values.empty())
      lo = std::max(values[values.size() / 100], hi * 1e-8);
    if (!(lo < hi)) hi = style.logScale ? lo * 10 : lo + 1;
  }
  std::ostringstream s;
  s.precision(9);
  s << "set title \"" << gnuplotQuote(style.title) << "\"\n"
    << "set xlabel \"" << gnuplotQuote(style.xLabel) << "\"\nset ylabel \"" << gnuplotQuote(style.yLabel) << "\"\n"
    << "set cblabel \"" << gnuplotQuote(style.colourLabel) << "\"\n"
    << "set xrange [-0.5:" << image.width - 0.5 << "]\nset yrange [-0.5:" << image.height - 0.5 << "]\n"
    << "set size ratio -1\nset tics out\nset palette defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', "
       "4 '#fe9f6d', 5 '#fcfdbf')\n"
    << "set cbrange [" << lo << ":" << hi << "]\n";
  if (style.logScale) s << "set logscale cb\nset format cb '10^{%L}'\n";
  s << "plot '-' matrix with image notitle\n";
  // gnuplot's matrix rows go upwards in y: write the image's bottom row first.
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x) {
      double v = image.at(x, y);
      if (!std::isfinite(v)) v = lo;
      if (style.logScale) v = std::max(v, lo);
      s << (x ? " " : "") << v;
    }
    s << "\n";
  }
  s << "e\n";
  const int width = std::max(768, std::min(2048, image.width * 2 + 220));
  const int height = int(std::lround(double(width - 220) * image.height / image.width)) + 140;
  plotWithGnuplot(pngPath, s.str(), width, height);
}

}  // namespace anisamp
