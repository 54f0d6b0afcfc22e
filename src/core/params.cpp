#include "core/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace anisamp {

namespace {

// The whole text one number of type T (a leading '+' allowed), nothing else.
template <typename T>
bool parseWhole(const std::string& text, T& out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && begin != end;
}

}  // namespace

bool parseDouble(const std::string& text, double& out) { return parseWhole(text, out) && std::isfinite(out); }
bool parseInt64(const std::string& text, int64_t& out) { return parseWhole(text, out); }
bool parseUint64(const std::string& text, uint64_t& out) { return parseWhole(text, out); }

std::string describeParams(const ParamDecls& decls) {
  std::string out;
  for (const auto& d : decls) {
    out += (out.empty() ? "" : ", ") + d.key + "=" + d.values;
    if (!d.fallback.empty()) out += " (" + d.fallback + ")";
  }
  return out;
}

std::string declaredKeysHint(const ParamDecls* decls) {
  if (!decls) return "";
  std::string known;
  for (const auto& d : *decls) known += (known.empty() ? "" : ", ") + d.key;
  return " (it takes: " + (known.empty() ? std::string("no keys") : known) + ")";
}

const ParamDecl* findParamDecl(const ParamDecls& decls, const std::string& key) {
  for (const auto& d : decls) {
    if (d.key == key) return &d;
    const std::size_t n = d.key.size();
    if (n >= 2 && d.key.compare(n - 2, 2, ".*") == 0 && key.compare(0, n - 1, d.key, 0, n - 1) == 0) return &d;
  }
  return nullptr;
}

void checkDeclaredRead(const ParamDecls* decls, const std::string& context, const std::string& key,
                       const std::string& fallback, bool numeric) {
  if (!decls) return;
  const ParamDecl* d = findParamDecl(*decls, key);
  if (!d) throw InternalError(context + ": reads key '" + key + "', which it does not declare");
  // A declared numeric default must be the getter's (one that names another key, e.g. "s" for
  // t, is not comparable); so must a declared word default of a text key.
  double a, b;
  const bool mismatch = numeric ? parseDouble(d->fallback, a) && parseDouble(fallback, b) && a != b
                                : !d->fallback.empty() && !fallback.empty() && d->fallback != fallback;
  if (mismatch)
    throw InternalError(context + ": key '" + key + "' declares default " + d->fallback + ", reads " + fallback);
}

void checkDeclaredChoices(const ParamDecls* decls, const std::string& context, const std::string& key,
                          const std::string& joined) {
  if (!decls) return;
  const ParamDecl* d = findParamDecl(*decls, key);
  if (d && d->values != joined)
    throw InternalError(context + ": key '" + key + "' declares " + d->values + ", reads " + joined);
}

ParamSet ParamSet::parse(const std::string& text, const std::string& context) {
  ParamSet p(context);
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                      : comma - start);
    if (!item.empty()) {
      std::size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(context + ": expected key=value, got '" + item + "'");
      p.set(item.substr(0, eq), item.substr(eq + 1));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return p;
}

void ParamSet::set(const std::string& key, const std::string& value) {
  if (values_.count(key)) throw InputError(context_ + ": key '" + key + "' given twice");
  values_[key] = value;
}

std::string ParamSet::getString(const std::string& key, const std::string& fallback) const {
  checkDeclared(key, fallback, false);
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  used_.insert(key);
  return it->second;
}

std::string exactNumberText(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

double ParamSet::getDouble(const std::string& key, double fallback, double lo, double hi) const {
  checkDeclared(key, exactNumberText(fallback), true);
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  used_.insert(key);
  double v;
  if (!parseDouble(it->second, v))
    throw InputError(context_ + ": key '" + key + "': '" + it->second +
                     "' is not a finite number");
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << context_ << ": key '" << key << "' = " << it->second << " is outside [" << lo << ", "
       << hi << "]";
    throw InputError(os.str());
  }
  return v;
}

int64_t ParamSet::getInt(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  checkDeclared(key, std::to_string(fallback), true);
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  used_.insert(key);
  int64_t v;
  if (!parseInt64(it->second, v))
    throw InputError(context_ + ": key '" + key + "': '" + it->second + "' is not an integer");
  if (v < lo || v > hi)
    throw InputError(context_ + ": key '" + key + "' = " + it->second + " is outside [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

bool ParamSet::getBool(const std::string& key, bool fallback) const {
  checkDeclared(key, "", false);
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  used_.insert(key);
  const std::string& v = it->second;
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  throw InputError(context_ + ": key '" + key + "': '" + v + "' is not a boolean (true/false)");
}

std::vector<double> ParamSet::getDoubles(const std::string& key,
                                         const std::vector<double>& fallback) const {
  checkDeclared(key, "", false);
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  used_.insert(key);
  std::vector<double> out;
  std::string item;
  std::istringstream is(it->second);
  while (std::getline(is, item, it->second.find(';') != std::string::npos ? ';' : ',')) {
    double v;
    if (!parseDouble(item, v))
      throw InputError(context_ + ": key '" + key + "': '" + item + "' is not a finite number");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(context_ + ": key '" + key + "' is an empty list");
  return out;
}

std::string ParamSet::getChoice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& allowed) const {
  std::string joined;
  for (const auto& a : allowed) joined += (joined.empty() ? "" : "|") + a;
  checkDeclaredChoices(decls_, context_, key, joined);
  std::string v = getString(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw InputError(context_ + ": key '" + key + "': '" + v + "' is not one of: " + list);
}

ParamSet ParamSet::extractPrefixed(const std::string& prefix, const std::string& context) const {
  if (decls_ && !findParamDecl(*decls_, prefix + ".*"))
    throw InternalError(context_ + ": reads keys '" + prefix + ".*', which it does not declare");
  ParamSet out(context);
  const std::string p = prefix + ".";
  for (const auto& [k, v] : values_)
    if (k.compare(0, p.size(), p) == 0) {
      out.set(k.substr(p.size()), v);
      used_.insert(k);
    }
  return out;
}

void ParamSet::checkAllUsed() const {
  std::string unused;
  for (const auto& [k, v] : values_)
    if (!used_.count(k)) unused += (unused.empty() ? "'" : ", '") + k + "'";
  if (!unused.empty()) throw InputError(context_ + ": unknown or inapplicable key(s) " + unused + declaredKeysHint(decls_));
}

ComponentSpec parseComponentSpec(const std::string& spec, const std::string& kind, const std::string& positionalKey) {
  const std::size_t colon = spec.find(':');
  ComponentSpec c{spec.substr(0, colon), ParamSet(kind + " " + spec.substr(0, colon))};
  if (colon == std::string::npos) return c;
  std::string keys = spec.substr(colon + 1);
  const std::string first = keys.substr(0, keys.find(','));
  if (!positionalKey.empty() && !first.empty() && first.find('=') == std::string::npos) keys = positionalKey + "=" + keys;
  c.params = ParamSet::parse(keys, kind + " " + c.name);
  return c;
}

std::vector<std::string> splitSpecList(const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  std::size_t i = 0;
  while (i < list.size()) {
    const char c = list[i];
    if (c == ';') {
      out.push_back(cur);
      cur.clear();
      ++i;
      continue;
    }
    if (c == ',') {
      // A new spec starts if the next item is "NAME:" or "NAME" with no '=' before the next ','.
      std::size_t j = i + 1, k = j;
      while (k < list.size() && list[k] != ',' && list[k] != ';' && list[k] != '=' && list[k] != ':') ++k;
      if (k == list.size() || list[k] == ':' || list[k] == ',' || list[k] == ';') {
        out.push_back(cur);
        cur.clear();
        i = j;
        continue;
      }
    }
    cur += c;
    ++i;
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace anisamp
