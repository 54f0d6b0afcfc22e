// JsonKeys: the keys of one JSON object (a target shape, a scene's camera, card, texture or mask)
// read the way ParamSet reads a spec: typed getters with ranges, errors that name the object and
// the key ("scene.json: cards[1].texture.\"r\": ..."), and, with declarations (core/params.h
// ParamDecl), reads checked against them and unknown keys answered with the declared ones. So a
// spec string and a JSON object are one parameter system with one set of rules.
#pragma once
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/params.h"

namespace anisamp {

class JsonKeys {
 public:
  // InputError unless `j` is an object. `decls` (optional, must outlive this) are its keys.
  JsonKeys(const nlohmann::json& j, std::string where, const ParamDecls* decls = nullptr);

  // The default when absent; InputError naming the key when of the wrong JSON type or outside [lo, hi].
  double number(const std::string& key, double fallback, double lo = -1e300, double hi = 1e300);
  // An integral JSON number in [lo, hi].
  int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi);
  std::string text(const std::string& key, const std::string& fallback);
  // One of the allowed words.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  // The value as it is (arrays, nested objects); InputError when absent.
  const nlohmann::json& raw(const std::string& key);
  bool has(const std::string& key) const { return j_.contains(key); }
  // InputError naming the first key no getter read ("type" is the dispatcher's, always allowed).
  void done() const;
  const std::string& where() const { return where_; }

 private:
  void read(const std::string& key, const std::string& fallback, bool numeric);
  std::string at(const std::string& key) const { return where_ + ".\"" + key + "\""; }

  const nlohmann::json& j_;
  std::string where_;
  const ParamDecls* decls_;
  std::set<std::string> used_;
};

// The JSON document in `path`; InputError (with `key`, e.g. a spec key naming the file) that
// says "<label>: cannot read the file" or "<label>: not JSON (...)" otherwise.
nlohmann::json readJsonFile(const std::string& path, const std::string& label, const std::string& key);

}  // namespace anisamp
