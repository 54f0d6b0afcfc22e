#include "spectra/profiles.h"

#include "io/gnuplot.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/error.h"

namespace anisamp {

namespace {

struct Accumulator {
  std::size_t count = 0;
  double sum = 0, sumSquares = 0;
  void add(double v) {
    ++count;
    sum += v;
    sumSquares += v * v;
  }
  Shell shell(double radius) const {
    Shell s;
    s.radius = radius;
    s.count = count;
    if (count) {
      s.mean = sum / double(count);
      s.variance = std::max(0.0, sumSquares / double(count) - s.mean * s.mean);
      s.anisotropyDb = (s.variance > 0 && s.mean > 0)
                           ? 10.0 * std::log10(s.variance / (s.mean * s.mean))
                           : std::numeric_limits<double>::quiet_NaN();
    }
    return s;
  }
};

// Calls f(nu vector, radius, power) for every non-DC frequency of the grid.
template <typename F>
void forEachFrequency(const DenseSpectrum& spec, F&& f) {
  const int k = int(spec.axes.size());
  std::vector<int> nu(k);
  for (std::size_t m = 0; m < spec.power.size(); ++m) {
    const double r2 = gridFrequency(m, k, spec.radius, nu.data());
    if (r2 == 0) continue;
    f(nu, std::sqrt(r2), spec.power[m]);
  }
}

}  // namespace

std::vector<Shell> radialProfile(const DenseSpectrum& spec, double w) {
  if (!(w > 0)) throw InputError("shell-width must be positive", "shell-width");
  const int shells = int(std::floor(spec.radius / w + 0.5));
  std::vector<Accumulator> acc(shells + 1);
  forEachFrequency(spec, [&](const std::vector<int>&, double r, double p) {
    if (r > spec.radius) return;
    const int i = int(std::floor(r / w + 0.5));
    if (i <= shells) acc[i].add(p);
  });
  std::vector<Shell> out;
  for (int i = 0; i <= shells; ++i)
    if (acc[i].count) out.push_back(acc[i].shell(i * w));
  return out;
}

std::vector<ConeProfile> coneProfiles(const DenseSpectrum& spec, int cones, double w) {
  if (spec.axes.size() != 2) throw InputError("cones: directional profiles need a 2D projection", "cones");
  if (cones < 1) throw InputError("cones must be at least 1", "cones");
  if (!(w > 0)) throw InputError("shell-width must be positive", "shell-width");
  const int shells = int(std::floor(spec.radius / w + 0.5));
  std::vector<std::vector<Accumulator>> acc(cones, std::vector<Accumulator>(shells + 1));
  const double width = M_PI / cones;
  forEachFrequency(spec, [&](const std::vector<int>& nu, double r, double p) {
    if (r > spec.radius) return;
    double theta = std::atan2(double(nu[1]), double(nu[0]));
    theta = std::fmod(theta + 0.5 * width + 2.0 * M_PI, M_PI);
    const int c = std::min(cones - 1, int(theta / width));
    const int i = int(std::floor(r / w + 0.5));
    if (i <= shells) acc[c][i].add(p);
  });
  std::vector<ConeProfile> out(cones);
  for (int c = 0; c < cones; ++c) {
    out[c].cone = c;
    out[c].angle = c * width;
    for (int i = 0; i <= shells; ++i)
      if (acc[c][i].count) out[c].shells.push_back(acc[c][i].shell(i * w));
  }
  return out;
}

std::vector<SlicePoint> exactSlice(const PointSet& points, const std::vector<int>& axes, int p,
                                   int q, int length) {
  if (axes.size() != 2) throw InputError("slice: needs a 2D projection", "slice");
  if (p == 0 && q == 0) throw InputError("slice: direction (0, 0) has no slope", "slice");
  if (length < 0) throw InputError("slice-len must be >= 0", "slice-len");
  const int g = std::gcd(std::abs(p), std::abs(q));
  p /= g;
  q /= g;
  const int d = int(points.dims());
  std::vector<int> freqs;
  for (int t = 0; t <= length; ++t) {
    std::vector<int> nu(d, 0);
    nu[axes[0]] = t * p;
    nu[axes[1]] = t * q;
    freqs.insert(freqs.end(), nu.begin(), nu.end());
  }
  std::vector<double> power = computeSpectrumAt(points, freqs);
  std::vector<SlicePoint> out;
  for (int t = 0; t <= length; ++t) out.push_back({t, {t * p, t * q}, power[t]});
  return out;
}

GrayImage spectrumImage(const DenseSpectrum& spec) {
  if (spec.axes.size() != 2) throw InputError("spectrum images need a 2D projection");
  GrayImage img;
  img.width = img.height = spec.side();
  img.sets = int(spec.sets);
  img.pixels.resize(std::size_t(img.width) * img.height);
  for (int row = 0; row < img.height; ++row)
    for (int col = 0; col < img.width; ++col) {
      const int nu[2] = {col - spec.radius, spec.radius - row};
      img.at(col, row) = float(spec.power[spec.index(nu)]);
    }
  return img;
}

namespace {
// CSV number; NaN (an anisotropy of a shell without variation) as an empty field.
std::string num(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace

std::string radialCsv(const std::vector<Shell>& shells) {
  std::string s = "radius,count,mean_power,variance,anisotropy_db\n";
  for (const auto& sh : shells)
    s += num(sh.radius) + "," + std::to_string(sh.count) + "," + num(sh.mean) + "," +
         num(sh.variance) + "," + num(sh.anisotropyDb) + "\n";
  return s;
}

std::string conesCsv(const std::vector<ConeProfile>& cones) {
  std::string s = "cone,angle_deg,radius,count,mean_power,variance,anisotropy_db\n";
  for (const auto& c : cones)
    for (const auto& sh : c.shells)
      s += std::to_string(c.cone) + "," + num(c.angle * 180.0 / M_PI) + "," + num(sh.radius) +
           "," + std::to_string(sh.count) + "," + num(sh.mean) + "," + num(sh.variance) + "," +
           num(sh.anisotropyDb) + "\n";
  return s;
}

std::string sliceCsv(const std::vector<SlicePoint>& slice) {
  std::string s = "t,nu_a,nu_b,power\n";
  for (const auto& p : slice)
    s += std::to_string(p.t) + "," + std::to_string(p.nu[0]) + "," + std::to_string(p.nu[1]) +
         "," + num(p.power) + "\n";
  return s;
}

void plotRadialProfiles(const std::string& pngPath, const std::string& title,
                        const std::vector<std::pair<std::string, std::vector<Shell>>>& profiles) {
  LinePanel power, anisotropy;
  power.title = title + ": radial mean power";
  power.xLabel = anisotropy.xLabel = "|nu| (integer frequency)";
  power.yLabel = "mean power (white noise = 1)";
  power.logY = true;
  anisotropy.title = title + ": anisotropy (variance / mean^2 in a shell; 0 dB for an isotropic random set)";
  anisotropy.yLabel = "anisotropy (dB)";
  for (const auto& [label, shells] : profiles) {
    LineSeries p{label, {}, {}, {}, {}}, a{label, {}, {}, {}, {}};
    for (const Shell& sh : shells) {
      if (sh.radius <= 0) continue;  // DC
      p.x.push_back(sh.radius);
      p.y.push_back(sh.mean);
      a.x.push_back(sh.radius);
      a.y.push_back(sh.anisotropyDb);
    }
    power.series.push_back(std::move(p));
    anisotropy.series.push_back(std::move(a));
  }
  plotLinePanels(pngPath, {power, anisotropy});
}

void plotConeProfiles(const std::string& pngPath, const std::string& title, const std::vector<ConeProfile>& cones) {
  LinePanel panel;
  panel.title = title + ": mean power in " + std::to_string(cones.size()) + " cones over the half circle";
  panel.xLabel = "|nu| (integer frequency)";
  panel.yLabel = "mean power (white noise = 1)";
  panel.logY = true;
  for (const ConeProfile& c : cones) {
    char label[64];
    std::snprintf(label, sizeof label, "cone %d: %.1f deg", c.cone, c.angle * 180.0 / M_PI);
    LineSeries l{label, {}, {}, {}, {}};
    for (const Shell& sh : c.shells) {
      if (sh.radius <= 0 || sh.count == 0) continue;
      l.x.push_back(sh.radius);
      l.y.push_back(sh.mean);
    }
    panel.series.push_back(std::move(l));
  }
  plotLinePanels(pngPath, {panel});
}

nlohmann::json radialJson(const std::vector<Shell>& shells) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : shells)
    a.push_back({{"radius", s.radius}, {"count", s.count}, {"mean_power", s.mean},
                 {"variance", s.variance}, {"anisotropy_db", s.anisotropyDb}});
  return a;
}

nlohmann::json conesJson(const std::vector<ConeProfile>& cones) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : cones)
    a.push_back({{"cone", c.cone}, {"angle_deg", c.angle * 180.0 / M_PI}, {"shells", radialJson(c.shells)}});
  return a;
}

}  // namespace anisamp
