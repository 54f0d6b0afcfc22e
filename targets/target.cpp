#include "targets/target.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "spectra/spectrum.h"
#include "targets/presets.h"

namespace anisamp {

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& p : embeddedPresets()) names.push_back(p.name);
  return names;
}

std::string presetJson(const std::string& name) {
  for (const auto& p : embeddedPresets())
    if (p.name == name) return p.json;
  return "";
}

namespace {
void setWedgeSlopes(nlohmann::json& shape, double smin, double smax) {
  const std::string type = shape.value("type", "");
  if (type == "wedge" || type == "sheared_planes") {
    shape["smin"] = smin;
    shape["smax"] = smax;
  }
  if (shape.contains("shapes"))
    for (auto& child : shape["shapes"]) setWedgeSlopes(child, smin, smax);
}
}  // namespace

std::string defocusTargetJson(double smin, double smax, const std::string& name, const std::string& description) {
  nlohmann::json t = nlohmann::json::parse(presetJson("dof-wedge"));
  t["name"] = name;
  t["description"] = description;
  for (auto& p : t["projections"]) setWedgeSlopes(p["shape"], smin, smax);  // wedges and sheared planes
  return t.dump(1) + "\n";
}

Target parseTarget(const std::string& text, const std::string& source, const std::string& baseDir) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(source + ": invalid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw InputError(source + ": a target must be a JSON object");
  static const std::vector<std::string> known = {"name", "dims", "description", "projections", "tolerances"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end())
      throw InputError(source + ": unknown key \"" + it.key() + "\"");
  Target t;
  t.source = source;
  if (j.contains("name") && !j["name"].is_string()) throw InputError(source + ": key \"name\" must be a string");
  t.name = j.value("name", std::string("unnamed"));
  // The name becomes part of output file names (anisamp target -o DIR): no path in it.
  const bool safeName = !t.name.empty() && t.name.size() <= 100 && t.name[0] != '.' &&
                        t.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") ==
                            std::string::npos;
  if (!safeName)
    throw InputError(source + ": key \"name\" must be 1-100 letters, digits, '.', '_' or '-' (not starting with '.'): it "
                     "names output files; got \"" + t.name.substr(0, 100) + "\"");
  if (j.contains("description") && !j["description"].is_string())
    throw InputError(source + ": key \"description\" must be a string");
  t.description = j.value("description", std::string());
  if (!j.contains("dims") || !j["dims"].is_number_integer() || j["dims"].get<int>() < 2 || j["dims"].get<int>() > 8)
    throw InputError(source + ": key \"dims\" must be an integer 2..8");
  t.dims = j["dims"].get<int>();
  if (!j.contains("projections") || !j["projections"].is_array() || j["projections"].empty())
    throw InputError(source + ": key \"projections\" must be a non-empty array");
  const auto& projs = j["projections"];
  for (std::size_t i = 0; i < projs.size(); ++i) {
    const std::string where = source + ": projections[" + std::to_string(i) + "]";
    const auto& p = projs[i];
    if (!p.is_object()) throw InputError(where + ": must be an object");
    for (auto it = p.begin(); it != p.end(); ++it)
      if (it.key() != "axes" && it.key() != "lambda" && it.key() != "shape" && it.key() != "low_frequency_boost")
        throw InputError(where + ": unknown key \"" + it.key() + "\"");
    if (!p.contains("axes") || !p["axes"].is_string())
      throw InputError(where + ": key \"axes\" must be a string (\"xu\", \"xyuv\" or \"0,2\")");
    ProjectionTargetSpec spec;
    spec.label = p["axes"].get<std::string>();
    try {
      spec.axes = spec.label.find(',') != std::string::npos ? parseAxes(spec.label, t.dims) : parseProjection(spec.label, t.dims);
    } catch (const InputError& e) {
      throw InputError(where + ".\"axes\": " + e.what());
    }
    if (spec.axes.size() < 2 || spec.axes.size() > 4)
      throw InputError(where + ".\"axes\": a projection has two axes, or three or four for a joint term");
    if (p.contains("lambda")) {
      if (!p["lambda"].is_number() || p["lambda"].get<double>() < 0)
        throw InputError(where + ".\"lambda\": must be a number >= 0");
      spec.lambda = p["lambda"].get<double>();
    }
    if (p.contains("low_frequency_boost")) {
      const auto& b = p["low_frequency_boost"];
      const std::string bw = where + ".low_frequency_boost";
      if (!b.is_object()) throw InputError(bw + ": must be an object {\"radius\": R, \"power\": p}");
      for (auto it = b.begin(); it != b.end(); ++it) {
        if (it.key() != "radius" && it.key() != "power") throw InputError(bw + ": unknown key \"" + it.key() + "\"");
        if (!it->is_number()) throw InputError(bw + ".\"" + it.key() + "\": must be a number");
      }
      spec.boost.radius = b.value("radius", 0.0);
      spec.boost.power = b.value("power", 2.0);
      if (!(spec.boost.radius >= 0 && spec.boost.radius <= 1e6))
        throw InputError(bw + ".\"radius\": must be in [0, 1e6] integer frequencies");
      if (!(spec.boost.power > 0 && spec.boost.power <= 8)) throw InputError(bw + ".\"power\": must be in (0, 8]");
    }
    if (!p.contains("shape")) throw InputError(where + ": key \"shape\" is required");
    if (spec.axes.size() == 2)
      spec.shape = parseShape(p["shape"], where + ".shape", baseDir);
    else
      spec.joint = parseJointShape(p["shape"], where + ".shape", int(spec.axes.size()));
    t.projections.push_back(spec);
  }
  if (j.contains("tolerances")) {
    const auto& tol = j["tolerances"];
    if (!tol.is_object()) throw InputError(source + ": key \"tolerances\" must be an object");
    for (auto it = tol.begin(); it != tol.end(); ++it) {
      if (!it->is_number() || it->get<double>() < 0)
        throw InputError(source + ": tolerances.\"" + it.key() + "\" must be a number >= 0");
      const double v = it->get<double>();
      if (it.key() == "zero_mean") t.tolerances.zeroMean = v;
      else if (it.key() == "zone_energy") t.tolerances.zoneEnergy = v;
      else if (it.key() == "l2") t.tolerances.l2 = v;
      else throw InputError(source + ": unknown key tolerances.\"" + it.key() + "\"");
    }
  }
  return t;
}

Target loadTarget(const std::string& nameOrPath) {
  const std::string preset = presetJson(nameOrPath);
  if (!preset.empty()) return parseTarget(preset, "preset " + nameOrPath, ".");
  if (nameOrPath.find(".json") == std::string::npos) {
    std::string names;
    for (const auto& n : presetNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("unknown target '" + nameOrPath + "' (presets: " + names + "; or a .json file)");
  }
  const std::size_t slash = nameOrPath.rfind('/');
  return parseTarget(readWholeFile(nameOrPath), nameOrPath,
                     slash == std::string::npos ? "." : nameOrPath.substr(0, slash));
}

int targetGridRadius(const Target& t, std::size_t n) {
  const double unit = std::sqrt(double(n));
  int r = 8;
  for (const auto& p : t.projections) {
    if (!p.shape) continue;
    r = std::max(r, int(std::ceil(p.shape->extent() * unit)) + 2);
    r = std::max(r, p.shape->minimumGridRadius());
  }
  return r;
}

int jointGridRadius(const ProjectionTargetSpec& p, std::size_t n) {
  const double unit = std::pow(double(n), 1.0 / double(p.axes.size()));
  return std::max(1, std::min(p.joint->maximumGridRadius(), int(std::ceil(p.joint->extent(unit)))));
}

int RenderedTarget::planeRadius() const {
  for (const auto& p : projections)
    if (p.axes() == 2) return p.radius;
  return 0;
}

RenderedTarget renderTarget(const Target& t, std::size_t n, int radius) {
  if (radius <= 0) radius = targetGridRadius(t, n);
  RenderedTarget out;
  out.points = n;
  for (const auto& spec : t.projections) {
    RenderedProjection p;
    p.spec = spec;
    const int k = int(spec.axes.size());
    p.radius = k == 2 ? radius : jointGridRadius(spec, n);
    p.zones = k == 2 ? spec.shape->zones() : spec.joint->zones();
    const double unit = std::pow(double(n), 1.0 / double(k));
    std::size_t modes = 1;
    for (int j = 0; j < k; ++j) modes *= std::size_t(p.side());
    p.power.resize(modes);
    p.weight.resize(modes);
    p.zone.resize(modes);
    // The one place that tells 2D shapes from joint ones.
    auto valueAt = [&](const int* v) { return k == 2 ? spec.shape->at(v[0], v[1], unit) : spec.joint->at(v, unit); };
    auto zoneAt = [&](const int* v) { return k == 2 ? spec.shape->zoneOf(v[0], v[1], unit) : spec.joint->zoneOf(v, unit); };
    std::vector<int> nu(k), minus(k);
    for (std::size_t m = 0; m < modes; ++m) {
      const double r2 = gridFrequency(m, k, p.radius, nu.data());
      for (int j = 0; j < k; ++j) minus[j] = -nu[j];
      // Symmetrize: T(nu) = T(-nu) even for shapes that are not (image).
      const ShapeValue v = valueAt(nu.data()), w = valueAt(minus.data());
      p.power[m] = 0.5 * (v.power + w.power);
      p.weight[m] = 0.5 * (v.weight + w.weight) * spec.boost.factor(std::sqrt(r2));
      p.zone[m] = r2 == 0 ? -1 : zoneAt(nu.data());
      if (r2 == 0) p.weight[m] = 0.0;  // P(0) = N whatever the target says
    }
    out.projections.push_back(std::move(p));
  }
  return out;
}

std::vector<std::string> realizabilityWarnings(const Target& t, const RenderedTarget& r, std::size_t n) {
  std::vector<std::string> warnings;
  // Torquato's stealthiness chi = (independent constrained frequencies) / (d N): a pair nu, -nu
  // is one constraint. Disordered sets meet chi < 0.5; beyond, only crystal-like ones can.
  double frequencies = 0;
  for (const auto& p : r.projections)
    for (std::size_t m = 0; m < p.power.size(); ++m)
      if (p.power[m] < 0.05 && p.weight[m] > 0) frequencies += 1;
  const double constraints = frequencies / 2, dof = double(t.dims) * double(n);
  std::ostringstream os;
  os.precision(3);
  if (constraints > 0.5 * dof) {
    os << "target " << t.name << " at N = " << n << ": " << constraints
       << " zero-constrained frequency pairs against " << dof << " degrees of freedom (d N): ratio "
       << constraints / dof
       << (constraints >= dof ? ", more than the points can satisfy" : ", near what the points can satisfy")
       << " (disordered sets reach about 0.5)";
    warnings.push_back(os.str());
  }
  for (const auto& p : r.projections) {
    if (p.axes() != 2) continue;  // joint terms constrain low frequencies only, by design
    double sum = 0;
    std::size_t count = 0;
    const int side = p.side();
    for (std::size_t m = 0; m < p.power.size(); ++m) {
      const int a = int(m % side) - p.radius, b = int(m / side) - p.radius;
      const double rad = std::hypot(a, b);
      if (rad > p.radius - 2 && rad <= p.radius) {
        sum += p.power[m];
        ++count;
      }
    }
    const double mean = count ? sum / double(count) : 1.0;
    if (std::abs(mean - 1.0) > 0.1) {
      std::ostringstream w;
      w.precision(3);
      w << "target " << t.name << ", projection " << p.spec.label << ": T does not tend to 1 at high "
        << "frequency (mean " << mean << " on the outer ring |nu| ~ " << p.radius
        << "); no point set keeps P away from 1 there";
      warnings.push_back(w.str());
    }
  }
  return warnings;
}

}  // namespace anisamp
