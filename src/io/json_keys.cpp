#include "io/json_keys.h"

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace anisamp {

JsonKeys::JsonKeys(const nlohmann::json& j, std::string where, const ParamDecls* decls)
    : j_(j), where_(std::move(where)), decls_(decls) {
  if (!j_.is_object()) throw InputError(where_ + ": must be a JSON object");
}

void JsonKeys::read(const std::string& key, const std::string& fallback, bool numeric) {
  used_.insert(key);
  checkDeclaredRead(decls_, where_, key, fallback, numeric);
}

double JsonKeys::number(const std::string& key, double fallback, double lo, double hi) {
  read(key, exactNumberText(fallback), true);
  if (!j_.contains(key)) return fallback;
  if (!j_[key].is_number()) throw InputError(at(key) + ": must be a number");
  const double v = j_[key].get<double>();
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << at(key) << ": " << v << " is outside [" << lo << ", " << hi << "]";
    throw InputError(os.str());
  }
  return v;
}

int64_t JsonKeys::integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) {
  read(key, std::to_string(fallback), true);
  if (!j_.contains(key)) return fallback;
  if (!j_[key].is_number_integer()) throw InputError(at(key) + ": must be an integer");
  const int64_t v = j_[key].get<int64_t>();
  if (v < lo || v > hi)
    throw InputError(at(key) + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

std::string JsonKeys::text(const std::string& key, const std::string& fallback) {
  read(key, fallback, false);
  if (!j_.contains(key)) return fallback;
  if (!j_[key].is_string()) throw InputError(at(key) + ": must be a string");
  return j_[key].get<std::string>();
}

std::string JsonKeys::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
  std::string joined;
  for (const auto& a : allowed) joined += (joined.empty() ? "" : "|") + a;
  checkDeclaredChoices(decls_, where_, key, joined);
  const std::string v = text(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  throw InputError(at(key) + ": \"" + v + "\" is not one of " + joined);
}

const nlohmann::json& JsonKeys::raw(const std::string& key) {
  read(key, "", false);
  if (!j_.contains(key)) throw InputError(where_ + ": key \"" + key + "\" is required");
  return j_[key];
}

void JsonKeys::done() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!used_.count(it.key()) && it.key() != "type")
      throw InputError(where_ + ": unknown key \"" + it.key() + "\"" + declaredKeysHint(decls_));
}

nlohmann::json readJsonFile(const std::string& path, const std::string& label, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw InputError(label + ": cannot read the file", key);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label + ": not JSON (" + e.what() + ")", key);
  }
}

}  // namespace anisamp
