#include "integrands/integrand.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

double sincPi(double w) {
  if (std::abs(w) < 1e-4) {
    const double z = M_PI * w, z2 = z * z;  // 1 - z^2/6 + z^4/120: error < 1e-24 here
    return 1.0 - z2 / 6.0 + z2 * z2 / 120.0;
  }
  // Reduce w mod 2 exactly so that sin(pi w) is exact at integers.
  const double r = w - 2.0 * std::round(w / 2.0);
  if (r == 0.0 || std::abs(r) == 1.0) return 0.0;
  return std::sin(M_PI * r) / (M_PI * w);
}

void Integrand::autocovariance(std::size_t, const double*, double*) const {
  throw InternalError("integrand " + describe() + " has no closed-form autocovariance");
}

Complex unitIntervalTransform(double w) {
  const double s = sincPi(w);
  if (s == 0.0) return 0.0;
  const double r = w - 2.0 * std::round(w / 2.0);  // exp(-pi i w) with w reduced mod 2
  return std::polar(s, -M_PI * r);
}

std::unique_ptr<Integrand> makeIntegrand(const std::string& name, const ParamSet& params) {
  for (const auto& e : integrandRegistry())
    if (e.name == name) {
      ParamSet p = params;
      p.setContext("integrand " + name);
      p.declare(e.keys);
      auto f = e.create(p);
      p.checkAllUsed();
      return f;
    }
  std::string names;
  for (const auto& e : integrandRegistry()) names += (names.empty() ? "" : ", ") + e.name;
  throw InputError("unknown integrand '" + name + "' (known: " + names + ")");
}

std::unique_ptr<Integrand> makeIntegrand(const std::string& spec) {
  // A .json file, unless it is the file of a registered kind's spec ("scene:cards.json").
  const std::string head = spec.substr(0, spec.find(':'));
  bool namesAKind = false;
  for (const auto& e : integrandRegistry()) namesAKind = namesAKind || (head != spec && e.name == head);
  if (!namesAKind && spec.size() > 5 && spec.compare(spec.size() - 5, 5, ".json") == 0) {
    const std::string text = readWholeFile(spec);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      throw InputError(spec + ": invalid JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("integrand") || !j["integrand"].is_string())
      throw InputError(spec + ": expected an object with a string key \"integrand\"");
    ParamSet p(spec);
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "integrand") continue;
      if (it->is_string()) p.set(it.key(), it->get<std::string>());
      else if (it->is_number() || it->is_boolean()) p.set(it.key(), it->dump());
      else throw InputError(spec + ": key \"" + it.key() + "\" must be a number or a string");
    }
    try {
      return makeIntegrand(j["integrand"].get<std::string>(), p);
    } catch (const InputError& e) {
      throw InputError(spec + ": " + e.what());
    }
  }
  // A bare first item is the value of key "file" ("scene:FILE,px=3,py=4").
  const ComponentSpec c = parseComponentSpec(spec, "integrand", "file");
  return makeIntegrand(c.name, c.params);
}

}  // namespace anisamp
