#include "targets/golden.h"

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace anisamp {

namespace {

constexpr int kMaxGoldenRadius = 4096;

// One of each pair nu, -nu: the first non-zero component positive.
bool inHalfSpace(const int* nu, int k) {
  for (int j = 0; j < k; ++j)
    if (nu[j] != 0) return nu[j] > 0;
  return false;  // DC
}

struct BinValues {
  std::string kind, name;
  GoldenBinSide golden, measured;
};

}  // namespace

std::vector<std::string> defaultGoldenProjections(int dims) {
  std::vector<std::string> out;
  for (int a = 0; a < dims; ++a)
    for (int b = a + 1; b < dims; ++b) out.push_back(projectionLabel({a, b}, dims));
  if (dims == 3 || dims == 4) {
    std::vector<int> all(dims);
    for (int a = 0; a < dims; ++a) all[a] = a;
    out.push_back(projectionLabel(all, dims));
  }
  return out;
}

GoldenSpectrum makeGolden(const PointSet& points, const std::vector<std::string>& projections, int radius,
                          int jointRadius, const std::string& source, double alpha, const SpectrumOptions& options) {
  if (radius < 1 || radius > kMaxGoldenRadius)
    throw InputError("golden: the grid radius must be in 1.." + std::to_string(kMaxGoldenRadius));
  if (jointRadius < 1 || jointRadius > 64) throw InputError("golden: the joint grid radius must be in 1..64");
  if (!(alpha > 0 && alpha < 1)) throw InputError("golden: alpha must be in (0, 1)");
  GoldenSpectrum g;
  g.anisampVersion = ANISAMP_VERSION;
  g.source = source;
  g.points = points.points();
  g.sets = points.sets();
  g.dims = int(points.dims());
  g.alpha = alpha;
  for (const std::string& label : projections) {
    GoldenProjection p;
    p.axes = label.find(',') != std::string::npos ? parseAxes(label, g.dims) : parseProjection(label, g.dims);
    p.label = projectionLabel(p.axes, g.dims);
    p.radius = p.axes.size() == 2 ? radius : jointRadius;
    SpectrumMoments moments = spectrumMoments(points, p.axes, p.radius, options);
    p.power = std::move(moments.mean);
    if (points.sets() > 1) p.secondMoment = std::move(moments.secondMoment);
    g.projections.push_back(std::move(p));
  }
  if (g.projections.empty()) throw InputError("golden: no projection to record");
  return g;
}

void writeGolden(const std::string& path, const GoldenSpectrum& g) {
  nlohmann::json j = {{"format", "anisamp-golden"},
                      {"version", g.formatVersion},
                      {"anisamp", g.anisampVersion},
                      {"source", g.source},
                      {"points", g.points},
                      {"sets", g.sets},
                      {"dims", g.dims},
                      {"alpha", g.alpha},
                      {"bins", {{"rings", "width 1"},
                                {"cones", std::to_string(kGoldenCones) + " sectors x " + std::to_string(kGoldenConeBands) +
                                              " radial bands (2D projections)"},
                                {"cells", "side " + std::to_string(kGoldenCellSide)}}}};
  nlohmann::json projs = nlohmann::json::array();
  for (const GoldenProjection& p : g.projections)
    projs.push_back({{"projection", p.label}, {"axes", p.axes}, {"radius", p.radius},
                     {"layout", "frequencies -R..R per axis, first axis fastest"}, {"power", p.power},
                     {"power_second_moment", p.secondMoment}});
  j["projections"] = projs;
  writeFileAtomically(path, j.dump(1) + "\n");
}

GoldenSpectrum readGolden(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readWholeFile(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("golden " + path + ": not JSON (" + std::string(e.what()) + ")");
  }
  auto key = [&](const nlohmann::json& obj, const std::string& k, const std::string& where) -> const nlohmann::json& {
    if (!obj.is_object() || !obj.contains(k)) throw InputError("golden " + path + ": missing key " + where + k);
    return obj.at(k);
  };
  auto integer = [&](const nlohmann::json& obj, const std::string& k, const std::string& where, long lo, long hi) {
    const nlohmann::json& v = key(obj, k, where);
    if (!v.is_number_integer() || v.get<long>() < lo || v.get<long>() > hi)
      throw InputError("golden " + path + ": key " + where + k + " must be an integer in " + std::to_string(lo) + ".." +
                       std::to_string(hi));
    return v.get<long>();
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != "anisamp-golden")
    throw InputError("golden " + path + ": key format must be \"anisamp-golden\" (golden files are written by the check command)");
  GoldenSpectrum g;
  g.formatVersion = int(integer(j, "version", "", 1, 1));
  const nlohmann::json& version = key(j, "anisamp", "");
  const nlohmann::json& source = key(j, "source", "");
  if (!version.is_string() || !source.is_string()) throw InputError("golden " + path + ": keys anisamp and source must be strings");
  g.anisampVersion = version.get<std::string>();
  g.source = source.get<std::string>();
  g.points = std::size_t(integer(j, "points", "", 1, long(1) << 40));
  g.sets = std::size_t(integer(j, "sets", "", 0, long(1) << 40));
  g.dims = int(integer(j, "dims", "", 1, 16));
  const nlohmann::json& alpha = key(j, "alpha", "");
  if (!alpha.is_number() || !(alpha.get<double>() > 0 && alpha.get<double>() < 1))
    throw InputError("golden " + path + ": key alpha must be a number in (0, 1)");
  g.alpha = alpha.get<double>();
  const nlohmann::json& projs = key(j, "projections", "");
  if (!projs.is_array() || projs.empty()) throw InputError("golden " + path + ": key projections must be a non-empty array");
  for (std::size_t i = 0; i < projs.size(); ++i) {
    const std::string where = "projections[" + std::to_string(i) + "].";
    GoldenProjection p;
    const nlohmann::json& axes = key(projs[i], "axes", where);
    if (!axes.is_array() || axes.size() < 2 || axes.size() > 4)
      throw InputError("golden " + path + ": key " + where + "axes must hold 2 to 4 axes");
    std::vector<bool> seen(g.dims, false);
    for (const auto& a : axes) {
      if (!a.is_number_integer() || a.get<long>() < 0 || a.get<long>() >= g.dims || seen[a.get<long>()])
        throw InputError("golden " + path + ": key " + where + "axes must be distinct axes below dims = " +
                         std::to_string(g.dims));
      seen[a.get<long>()] = true;
      p.axes.push_back(int(a.get<long>()));
    }
    p.label = projectionLabel(p.axes, g.dims);
    p.radius = int(integer(projs[i], "radius", where, 1, p.axes.size() == 2 ? kMaxGoldenRadius : 64));
    std::size_t modes = 1;
    for (std::size_t a = 0; a < p.axes.size(); ++a) modes *= std::size_t(2 * p.radius + 1);
    const nlohmann::json& power = key(projs[i], "power", where);
    if (!power.is_array() || power.size() != modes)
      throw InputError("golden " + path + ": key " + where + "power must hold (2R+1)^k = " + std::to_string(modes) +
                       " values");
    p.power.reserve(modes);
    for (const auto& v : power) {
      if (!v.is_number() || !(v.get<double>() >= 0) || !std::isfinite(v.get<double>()))
        throw InputError("golden " + path + ": key " + where + "power holds a value that is not a finite power >= 0");
      p.power.push_back(v.get<double>());
    }
    if (projs[i].contains("power_second_moment")) {
      const nlohmann::json& sq = projs[i]["power_second_moment"];
      if (!sq.is_array() || !(sq.empty() || sq.size() == modes))
        throw InputError("golden " + path + ": key " + where + "power_second_moment must be empty or hold " +
                         std::to_string(modes) + " values");
      for (std::size_t m = 0; m < sq.size(); ++m) {
        if (!sq[m].is_number() || !(sq[m].get<double>() >= 0) || !std::isfinite(sq[m].get<double>()))
          throw InputError("golden " + path + ": key " + where + "power_second_moment holds a value that is not finite >= 0");
        p.secondMoment.push_back(sq[m].get<double>());
      }
    }
    g.projections.push_back(std::move(p));
  }
  return g;
}

GoldenSpectrum readGoldenExr(const std::string& path, const std::string& projection, int dims) {
  GrayImage image = readExr(path);
  if (image.width != image.height || image.width % 2 == 0)
    throw InputError(path + ": a golden spectrum must be square with odd side 2R+1");
  GoldenSpectrum g;
  g.source = path + " (spectrum image)";
  g.dims = dims;
  g.sets = image.sets > 0 ? std::size_t(image.sets) : 0;
  GoldenProjection p;
  p.axes = parseProjection(projection, dims);
  if (p.axes.size() != 2) throw InputError(path + ": a spectrum image is one 2D projection, not " + projection);
  p.label = projectionLabel(p.axes, dims);
  p.radius = image.width / 2;
  const int side = image.width;
  p.power.resize(std::size_t(side) * side);
  // spectrumImage's layout: column = nu_0 + R, row = R - nu_1.
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col)
      p.power[std::size_t(side - 1 - row) * side + col] = image.at(col, row);
  g.projections.push_back(std::move(p));
  return g;
}

SpectrumMoments spectrumMoments(const PointSet& points, const std::vector<int>& axes, int radius,
                                const SpectrumOptions& options) {
  SpectrumMoments m;
  const std::size_t n = points.points(), d = points.dims();
  for (std::size_t s = 0; s < points.sets(); ++s) {
    PointSet one(1, n, d);
    std::copy(points.set(s), points.set(s) + n * d, one.set(0));
    const std::vector<double> p = computeDenseSpectrum(one, axes, radius, options).power;
    if (m.mean.empty()) {
      m.mean.assign(p.size(), 0.0);
      m.secondMoment.assign(p.size(), 0.0);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      m.mean[i] += p[i];
      m.secondMoment[i] += p[i] * p[i];
    }
  }
  const double inv = 1.0 / double(std::max<std::size_t>(1, points.sets()));
  for (std::size_t i = 0; i < m.mean.size(); ++i) {
    m.mean[i] *= inv;
    m.secondMoment[i] *= inv;
  }
  return m;
}

double goldenBinPValue(const GoldenBinSide& golden, const GoldenBinSide& measured) {
  const std::size_t c = golden.mean.size(), mg = golden.sets, mt = measured.sets;
  if (c == 0 || measured.mean.size() != c || mt == 0) return 1.0;
  // Per-frequency variance of one set's power: measured where a side has two or more sets (the
  // unbiased sample variance from its moments, pooled over both sides), else the exponential's.
  auto sampleVariance = [](const GoldenBinSide& side, std::size_t i) {
    const double m = side.mean[i];
    return std::max(0.0, side.secondMoment[i] - m * m) * double(side.sets) / double(side.sets - 1);
  };
  const bool varG = mg >= 2 && golden.secondMoment.size() == c, varT = mt >= 2 && measured.secondMoment.size() == c;
  double sumG = 0, sumT = 0, s1 = 0, sv = 0;
  for (std::size_t i = 0; i < c; ++i) {
    sumG += golden.mean[i];
    sumT += measured.mean[i];
    const double mu =
        mg > 0 ? (double(mg) * golden.mean[i] + double(mt) * measured.mean[i]) / double(mg + mt) : golden.mean[i];
    s1 += mu;
    double var = 0, weight = 0;
    if (varG) {
      var += double(mg - 1) * sampleVariance(golden, i);
      weight += double(mg - 1);
    }
    if (varT) {
      var += double(mt - 1) * sampleVariance(measured, i);
      weight += double(mt - 1);
    }
    // Never below the exponential's: a handful of sets can under-estimate a variance, and the
    // exponential is the periodogram's least (circular) fluctuation.
    sv += std::max(weight > 0 ? var / weight : 0.0, mu * mu);
  }
  const double G = sumG / double(c), T = sumT / double(c);
  const bool zeroG = G <= kGoldenZeroPower, zeroT = T <= kGoldenZeroPower;
  if (zeroG && zeroT) return 1.0;
  if (zeroG != zeroT) return 0.0;
  if (!(sv > 0)) return G == T ? 1.0 : 0.0;  // no fluctuation: exact comparison
  const double shape = s1 * s1 / sv;  // effective independent exponentials per set, <= c
  const double kt = double(mt) * shape;
  double lower = 0, upper = 0;
  if (mg == 0) {
    const boost::math::gamma_distribution<double> dist(kt, G / kt);
    lower = boost::math::cdf(dist, T);
    upper = boost::math::cdf(boost::math::complement(dist, T));
  } else {
    const double kg = double(mg) * shape;
    const boost::math::fisher_f_distribution<double> dist(2.0 * kt, 2.0 * kg);
    const double ratio = T / G;
    lower = boost::math::cdf(dist, ratio);
    upper = boost::math::cdf(boost::math::complement(dist, ratio));
  }
  return std::min(1.0, 2.0 * std::min(lower, upper));
}

GoldenComparison compareWithGolden(const GoldenSpectrum& golden, const PointSet& points, double alpha,
                                   const SpectrumOptions& options) {
  if (int(points.dims()) != golden.dims)
    throw InputError("golden: the points are " + std::to_string(points.dims()) + "D, the golden " +
                     std::to_string(golden.dims) + "D");
  GoldenComparison result;
  result.alpha = alpha > 0 ? alpha : golden.alpha;
  if (!(result.alpha > 0 && result.alpha < 1)) throw InputError("golden: alpha must be in (0, 1)");
  std::vector<GoldenBin> all;
  for (const GoldenProjection& p : golden.projections) {
    const int k = int(p.axes.size()), R = p.radius;
    const SpectrumMoments measured = spectrumMoments(points, p.axes, R, options);
    std::map<std::string, BinValues> bins;  // ordered by name: a fixed order
    std::vector<int> nu(k);
    for (std::size_t m = 0; m < p.power.size(); ++m) {
      const double r = std::sqrt(gridFrequency(m, k, R, nu.data()));
      if (!inHalfSpace(nu.data(), k)) continue;
      auto add = [&](const std::string& kind, const std::string& name) {
        BinValues& b = bins[kind + " " + name];
        b.kind = kind;
        b.name = name;
        b.golden.mean.push_back(p.power[m]);
        if (!p.secondMoment.empty()) b.golden.secondMoment.push_back(p.secondMoment[m]);
        b.measured.mean.push_back(measured.mean[m]);
        b.measured.secondMoment.push_back(measured.secondMoment[m]);
      };
      const int ring = int(std::floor(r + 0.5));
      if (ring >= 1 && ring <= R) {
        char name[32];
        std::snprintf(name, sizeof name, "|nu| = %04d", ring);
        add("ring", name);
      }
      if (k == 2 && r <= R) {
        // Angle in (-pi/2, pi/2] over the half-plane, sectors of pi / 16; bands of R / 4.
        const double theta = std::atan2(double(nu[1]), double(nu[0]));
        const int sector = std::min(kGoldenCones - 1, int(std::floor((theta + M_PI / 2) / M_PI * kGoldenCones)));
        const int band = std::min(kGoldenConeBands - 1, int(std::floor(r / R * kGoldenConeBands)));
        char name[96];
        std::snprintf(name, sizeof name, "angle %+06.1f..%+06.1f deg, |nu| %d..%d", -90.0 + 180.0 * sector / kGoldenCones,
                      -90.0 + 180.0 * (sector + 1) / kGoldenCones, band * R / kGoldenConeBands,
                      (band + 1) * R / kGoldenConeBands);
        add("cone", name);
      }
      std::string cell = "nu in";
      for (int j = 0; j < k; ++j) {
        const int lo = int(std::floor(double(nu[j] + R) / kGoldenCellSide)) * kGoldenCellSide - R;
        cell += (j ? " x " : " ") + std::to_string(lo) + ".." + std::to_string(std::min(R, lo + kGoldenCellSide - 1));
      }
      add("cell", cell);
    }
    for (auto& [id, b] : bins) {
      GoldenBin bin;
      bin.projection = p.label;
      bin.kind = b.kind;
      bin.name = b.name;
      bin.frequencies = b.golden.mean.size();
      double sg = 0, st = 0;
      for (std::size_t i = 0; i < bin.frequencies; ++i) {
        sg += b.golden.mean[i];
        st += b.measured.mean[i];
      }
      bin.golden = sg / double(bin.frequencies);
      bin.measured = st / double(bin.frequencies);
      b.golden.sets = golden.sets;
      b.measured.sets = points.sets();
      bin.pValue = goldenBinPValue(b.golden, b.measured);
      all.push_back(bin);
    }
  }
  result.bins = all.size();
  result.threshold = result.alpha / double(std::max<std::size_t>(1, result.bins));
  for (const GoldenBin& b : all) {
    if (b.pValue < result.threshold) result.failures.push_back(b);
    if (result.worst.frequencies == 0 || b.pValue < result.worst.pValue) result.worst = b;
  }
  return result;
}

}  // namespace anisamp
