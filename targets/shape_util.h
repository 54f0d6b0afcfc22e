// Shared helpers for shape files: strict JSON key reading with errors that name the key.
#pragma once
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.h"

namespace anisamp {

class ShapeKeys {
 public:
  ShapeKeys(const nlohmann::json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) throw InputError(where_ + ": a shape must be a JSON object");
  }
  double number(const std::string& key, double fallback, double lo, double hi) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    if (!j_[key].is_number()) throw InputError(where_ + ".\"" + key + "\": must be a number");
    const double v = j_[key].get<double>();
    if (!(v >= lo && v <= hi))
      throw InputError(where_ + ".\"" + key + "\": " + std::to_string(v) + " is outside [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  std::string text(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    if (!j_[key].is_string()) throw InputError(where_ + ".\"" + key + "\": must be a string");
    return j_[key].get<std::string>();
  }
  const nlohmann::json& raw(const std::string& key) {
    used_.insert(key);
    if (!j_.contains(key)) throw InputError(where_ + ": key \"" + key + "\" is required");
    return j_[key];
  }
  void done() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key()) && it.key() != "type")
        throw InputError(where_ + ": unknown key \"" + it.key() + "\"");
  }
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json& j_;
  std::string where_;
  std::set<std::string> used_;
};

}  // namespace anisamp
