// ParamSet: named options for a component (a sampler, an integrand, a target shape), given as
// strings by the CLI or a spec string and read through typed getters. Every key must be used:
// checkAllUsed() turns a misspelled or inapplicable key into an InputError (after pbrt-v4's
// ReportUnused), so a typo is never silently ignored.
#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace anisamp {

class ParamSet {
 public:
  ParamSet() = default;
  // `context` prefixes error messages, e.g. "sampler poisson" or "integrand disk".
  explicit ParamSet(std::string context) : context_(std::move(context)) {}

  // Parses "key=value,key2=value2" (values may not contain commas; lists use ';' or ':').
  static ParamSet parse(const std::string& text, const std::string& context);

  void set(const std::string& key, const std::string& value);
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& context() const { return context_; }
  void setContext(std::string c) { context_ = std::move(c); }

  // Typed getters: the default when absent; InputError naming the key when malformed or out of
  // [lo, hi]. Each marks the key as used.
  std::string getString(const std::string& key, const std::string& fallback) const;
  double getDouble(const std::string& key, double fallback, double lo = -1e300,
                   double hi = 1e300) const;
  int64_t getInt(const std::string& key, int64_t fallback, int64_t lo = INT64_MIN,
                 int64_t hi = INT64_MAX) const;
  bool getBool(const std::string& key, bool fallback) const;
  // A list of doubles separated by ',' or ';' (e.g. "0.5,0.25").
  std::vector<double> getDoubles(const std::string& key, const std::vector<double>& fallback) const;
  // One of the allowed words.
  std::string getChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed) const;

  // The keys starting with `prefix` + ".", with the prefix removed (for nested components, e.g.
  // "base.randomize=owen" for the base sampler of `sheared`). Marks them used.
  ParamSet extractPrefixed(const std::string& prefix, const std::string& context) const;

  // Throws InputError naming every key that no getter read.
  void checkAllUsed() const;
  // Every key and value, sorted by key (a canonical form, e.g. for a farm manifest's settings).
  const std::map<std::string, std::string>& entries() const { return values_; }

 private:
  std::string context_;
  std::map<std::string, std::string> values_;
  mutable std::set<std::string> used_;
};

// A component spec "NAME[:KEY=V,...]" (a sampler, an integrand, a texture): its name and its
// keys, the ParamSet's context "KIND NAME" (so errors say "sampler padded: ..."). The one
// place that knows the spec's syntax.
struct ComponentSpec {
  std::string name;
  ParamSet params;
};
ComponentSpec parseComponentSpec(const std::string& spec, const std::string& kind);

// Splits a list of component specs "NAME[:KEY=V,...]" at the ',' or ';' that starts a new
// item (one followed by a NAME with no '=' before the next separator), e.g.
// "step:theta=30,c=0.4,disk:r=0.2" -> {"step:theta=30,c=0.4", "disk:r=0.2"}.
std::vector<std::string> splitSpecList(const std::string& list);

// Strict number parsing shared by the CLI, ParamSet and the file readers: the whole text must be
// one finite number. Return false otherwise.
bool parseDouble(const std::string& text, double& out);
bool parseInt64(const std::string& text, int64_t& out);

}  // namespace anisamp
