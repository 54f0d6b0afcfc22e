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

// One key a component (sampler, integrand, target shape) accepts: the declaration is what
// `--list` prints, what the sampler flags are made from, and what a ParamSet checks its reads
// against, so the documentation of a key cannot drift from the code that reads it.
struct ParamDecl {
  std::string key;       // "radius"; "base.*" declares every key under the prefix "base."
  std::string values;    // what it takes: "(0,1]", "none|cp|owen" (a choice), "SAMPLER", "s[,t]"
  std::string fallback;  // the default as text ("" when required, or when it has none)
  std::string help;      // one phrase: what it means
  bool flag = false;     // commands that take a sampler also accept it as --KEY
};
using ParamDecls = std::vector<ParamDecl>;

// "radius=(0,1] (0.75), capacity=1..100000 (64)": the keys with their values and defaults.
std::string describeParams(const ParamDecls& decls);
// " (it takes: a, b, c)" for an unknown-key message ("" without declarations).
std::string declaredKeysHint(const ParamDecls* decls);
// The declaration of `key` (a "PREFIX.*" declaration covers "PREFIX.anything"), or nullptr.
const ParamDecl* findParamDecl(const ParamDecls& decls, const std::string& key);

// The checks a reader of declared keys makes (ParamSet and io/json_keys.h JsonKeys): InternalError
// unless `key` is declared, and, for a declared plain-number default (numeric) or a word default,
// unless the reader's fallback is the declared one. Nothing when `decls` is null.
void checkDeclaredRead(const ParamDecls* decls, const std::string& context, const std::string& key,
                       const std::string& fallback, bool numeric);
// InternalError unless a declared choice key's values are `joined` ("a|b|c").
void checkDeclaredChoices(const ParamDecls* decls, const std::string& context, const std::string& key,
                          const std::string& joined);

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

  // Binds the component's declarations (which must outlive the set): from then on a getter of an
  // undeclared key, or one whose fallback or choices contradict the declaration, is a program
  // error (InternalError), and checkAllUsed names the declared keys beside an unknown one.
  void declare(const ParamDecls& decls) { decls_ = &decls; }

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
  const ParamDecls* decls_ = nullptr;
  void checkDeclared(const std::string& key, const std::string& fallback, bool numeric) const {
    checkDeclaredRead(decls_, context_, key, fallback, numeric);
  }
};

// A component spec "NAME[:KEY=V,...]" (a sampler, an integrand, a texture): its name and its
// keys, the ParamSet's context "KIND NAME" (so errors say "sampler padded: ..."). The one
// place that knows the spec's syntax. With `positionalKey`, a first item without '=' is that
// key's value ("scene:FILE,px=3" with positionalKey "file").
struct ComponentSpec {
  std::string name;
  ParamSet params;
};
ComponentSpec parseComponentSpec(const std::string& spec, const std::string& kind,
                                 const std::string& positionalKey = "");

// Splits a list of component specs "NAME[:KEY=V,...]" at the ',' or ';' that starts a new
// item (one followed by a NAME with no '=' before the next separator), e.g.
// "step:theta=30,c=0.4,disk:r=0.2" -> {"step:theta=30,c=0.4", "disk:r=0.2"}.
std::vector<std::string> splitSpecList(const std::string& list);

// Strict number parsing shared by the CLI, ParamSet and the file readers: the whole text must be
// one finite number. Return false otherwise.
bool parseDouble(const std::string& text, double& out);
bool parseInt64(const std::string& text, int64_t& out);
bool parseUint64(const std::string& text, uint64_t& out);  // 0 .. 2^64 - 1 (seeds)
// `v` as text that parses back to exactly v (17 significant digits where needed).
std::string exactNumberText(double v);

}  // namespace anisamp
