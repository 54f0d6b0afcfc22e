#include "samplers/composite.h"

#include "core/error.h"

namespace anisamp {

std::vector<std::string> splitNames(const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : list) {
    if (ch == '+' || ch == ',' || ch == ';') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

std::unique_ptr<Sampler> makeComponentSampler(const std::string& name, int dims,
                                              const std::string& role) {
  if (name.empty()) throw InputError(role + ": empty sampler name");
  auto s = makeSampler(name);
  if (!s->dimensions().contains(dims))
    throw InputError(role + ": sampler " + name + " cannot make " + std::to_string(dims) +
                     "D sets");
  return s;
}

void scatterPair(const std::vector<double>& pair, const std::vector<uint32_t>& order, int a,
                 int b, int d, double* out) {
  for (std::size_t k = 0; k < order.size(); ++k) {
    out[k * d + a] = pair[2 * order[k]];
    out[k * d + b] = pair[2 * order[k] + 1];
  }
}

}  // namespace anisamp
