#include "io/gnuplot.h"

#include <limits>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <sstream>

#include "core/error.h"

namespace anisamp {

std::string gnuplotPath(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string gnuplotQuote(const std::string& text) {
  std::string out;
  for (char c : gnuplotPath(text)) {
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
  ::fchmod(fd, 0644);  // mkstemp's 0600 would make every figure private (as AtomicFile does)
  ::close(fd);
  std::ostringstream full;
  full << "set terminal pngcairo size " << width << "," << height << " enhanced font ',10'\n"
       << "set output \"" << gnuplotPath(tmp) << "\"\n"
       << script << "\nunset output\n";
  // gnuplot's messages go to standard error; its standard output never reaches ours (where it
  // would write the PNG itself if the output could not be opened).
  FILE* gp = popen("gnuplot > /dev/null", "w");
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
    const bool positive = style.logScale || style.decibels;
    for (float v : image.pixels)
      if (std::isfinite(v) && (!positive || v > 0)) values.push_back(v);
    std::sort(values.begin(), values.end());
    lo = values.empty() ? (positive ? 1.0 : 0.0) : values.front();
    hi = values.empty() ? lo : values.back();
    // A log scale starts at the 1 % quantile of the positive values (and at most 8 decades below
    // the top): rounding-level values (1e-30 where a pixel is constant) would otherwise stretch
    // the scale over dozens of decades. Smaller values are drawn at the floor.
    if (positive && !values.empty())
      lo = std::max(values[values.size() / 100], hi * 1e-8);
    if (!(lo < hi)) hi = positive ? lo * 10 : lo + 1;
  }
  // In dB the colour axis is linear in 10 log10 v; the floor and top are converted with it.
  auto shown = [&](double v) { return style.decibels ? 10.0 * std::log10(v) : v; };
  const double floorValue = lo;
  std::ostringstream s;
  s.precision(9);
  s << "set title \"" << gnuplotQuote(style.title) << "\"\n"
    << "set xlabel \"" << gnuplotQuote(style.xLabel) << "\"\nset ylabel \"" << gnuplotQuote(style.yLabel) << "\"\n"
    << "set cblabel \"" << gnuplotQuote(style.colourLabel) << "\"\n"
    << "set xrange [" << style.xOffset - 0.5 << ":" << style.xOffset + image.width - 0.5 << "]\nset yrange ["
    << style.yOffset - 0.5 << ":" << style.yOffset + image.height - 0.5 << "]\n"
    << "set size ratio -1\nset tics out\nset palette defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', "
       "4 '#fe9f6d', 5 '#fcfdbf')\n"
    << "set cbrange [" << shown(lo) << ":" << shown(hi) << "]\n";
  if (style.logScale && !style.decibels) s << "set logscale cb\nset format cb '10^{%L}'\n";
  if (style.markOrigin)
    s << "set label 1 '+' at 0,0 center front textcolor rgb '#00c0ff' font ',16'\n";
  s << "plot '-' matrix using ($1 + " << style.xOffset << "):($2 + " << style.yOffset << "):3 with image notitle\n";
  // gnuplot's matrix rows go upwards in y: write the image's bottom row first.
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x) {
      double v = image.at(x, y);
      if (!std::isfinite(v)) v = floorValue;
      if (style.logScale || style.decibels) v = std::max(v, floorValue);
      s << (x ? " " : "") << shown(v);
    }
    s << "\n";
  }
  s << "e\n";
  const int width = std::max(768, std::min(2048, image.width * 2 + 220));
  const int height = int(std::lround(double(width - 220) * image.height / image.width)) + 140;
  plotWithGnuplot(pngPath, s.str(), width, height);
}

void plotSpectrumFigure(const std::string& pngPath, const GrayImage& spectrum, const SpectrumFigure& figure) {
  if (spectrum.width != spectrum.height || spectrum.width % 2 == 0)
    throw InputError(pngPath + ": a spectrum figure needs a square image of odd side 2R+1");
  HeatmapStyle style;
  style.title = figure.title;
  style.xLabel = "nu_" + figure.xAxis + " (integer frequency)";
  style.yLabel = "nu_" + figure.yAxis;
  const int R = spectrum.width / 2;
  style.xOffset = style.yOffset = -R;
  style.markOrigin = true;
  if (figure.decibels) {
    style.decibels = true;
    style.colourLabel = "power, dB of white noise (10 log10 P)";
  } else {
    style.colourLabel = "power P (white noise = 1)";
    style.low = 0;
    style.high = figure.linearMax;
  }
  // DC holds N (the set's own mean): drawn at the top of the scale it would flatten everything
  // else, so it is left out of the range and marked instead.
  GrayImage shown = spectrum;
  shown.at(R, R) = std::numeric_limits<float>::quiet_NaN();
  plotHeatmap(pngPath, shown, style);
}

void plotLinePanels(const std::string& pngPath, const std::vector<LinePanel>& panels, int width) {
  if (panels.empty()) throw InputError(pngPath + ": a plot needs at least one panel");
  // Each panel: 420 pixels of plot plus 22 per legend line (one series per line, in full).
  std::vector<int> heights;
  int total = 0;
  for (const LinePanel& p : panels) {
    heights.push_back(420 + 22 * int(p.series.size()));
    total += heights.back();
  }
  std::ostringstream s;
  s.precision(10);
  s << "set multiplot\nset grid\nset key bmargin left vertical Left reverse maxcols 1\n";
  int top = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const LinePanel& p = panels[i];
    s << "set origin 0," << double(total - top - heights[i]) / total << "\nset size 1," << double(heights[i]) / total
      << "\n";
    top += heights[i];
    s << "set bmargin " << 4 + int(p.series.size()) << "\n";  // room for the legend under the x label
    s << "set title \"" << gnuplotQuote(p.title) << "\"\nset xlabel \"" << gnuplotQuote(p.xLabel) << "\"\nset ylabel \""
      << gnuplotQuote(p.yLabel) << "\"\n";
    s << (p.logX ? "set logscale x\n" : "unset logscale x\n")
      << (p.logY ? "set logscale y\nset format y '10^{%L}'\n" : "unset logscale y\nset format y '%g'\n");
    s << "plot ";
    for (std::size_t k = 0; k < p.series.size(); ++k) {
      const LineSeries& l = p.series[k];
      const bool bars = !l.low.empty() && l.low.size() == l.y.size() && l.high.size() == l.y.size();
      s << (k ? ", " : "") << "'-' using " << (bars ? "1:2:3:4 with yerrorlines" : "1:2 with linespoints")
        << " lw 2 pt 7 ps 0.6 lc " << k + 1 << " title \"" << gnuplotQuote(l.label) << "\"";
    }
    if (p.series.empty()) s << "NaN notitle";
    s << "\n";
    for (const LineSeries& l : p.series) {
      const bool bars = !l.low.empty() && l.low.size() == l.y.size() && l.high.size() == l.y.size();
      for (std::size_t j = 0; j < l.x.size() && j < l.y.size(); ++j) {
        if (!std::isfinite(l.y[j]) || (p.logY && l.y[j] <= 0)) {
          s << "\n";  // a gap, not a point at a sentinel
          continue;
        }
        s << l.x[j] << " " << l.y[j];
        if (bars) s << " " << l.low[j] << " " << l.high[j];
        s << "\n";
      }
      s << "e\n";
    }
  }
  s << "unset multiplot\n";
  plotWithGnuplot(pngPath, s.str(), width, total);
}

}  // namespace anisamp
