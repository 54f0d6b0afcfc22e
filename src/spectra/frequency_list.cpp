// Frequency lists (frequency_list.h).
#include "spectra/frequency_list.h"

#include <cstdint>
#include <sstream>

#include "core/error.h"
#include "core/params.h"
#include "io/atomic_file.h"

namespace anisamp {

std::vector<int> parseFrequencyList(const std::string& content, const std::string& path, int d) {
  std::istringstream in(content);
  std::vector<int> out;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ls(line);
    std::string tok;
    int count = 0;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
      continue;
    while (ls >> tok) {
      int64_t v;
      if (!parseInt64(tok, v) || v < -(1 << 30) || v > (1 << 30))
        throw InputError(path + ":" + std::to_string(lineNo) + ": '" + tok +
                         "' is not an integer frequency");
      out.push_back(int(v));
      ++count;
    }
    if (count != d)
      throw InputError(path + ":" + std::to_string(lineNo) + ": " + std::to_string(count) +
                       " components, expected " + std::to_string(d) + " (the point dimension)");
  }
  if (out.empty()) throw InputError(path + ": no frequencies");
  return out;
}

std::vector<int> readFrequencyList(const std::string& path, int d) {
  return parseFrequencyList(readWholeFile(path), path, d);
}

std::string frequencyPowerCsv(const std::vector<int>& frequencies, const std::vector<double>& power, int d) {
  std::string csv;
  for (int j = 0; j < d; ++j) csv += "nu" + std::to_string(j) + ",";
  csv += "power\n";
  for (std::size_t i = 0; i < power.size(); ++i) {
    for (int j = 0; j < d; ++j) csv += std::to_string(frequencies[i * std::size_t(d) + std::size_t(j)]) + ",";
    std::ostringstream os;
    os.precision(17);
    os << power[i];
    csv += os.str() + "\n";
  }
  return csv;
}

}  // namespace anisamp
