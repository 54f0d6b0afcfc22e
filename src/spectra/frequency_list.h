// Lists of integer frequency vectors (`spectrum --freqs FILE`): one d-component vector per line,
// white space separated, '#' comments and blank lines skipped; components within +-2^30 (so that
// every phase is exact). And the power at them as CSV (nu0,...,nu{d-1},power; 17 digits).
#pragma once
#include <string>
#include <vector>

namespace anisamp {

// The vectors flattened (vector i at [i d, (i + 1) d)); InputError naming `path` and the line.
std::vector<int> parseFrequencyList(const std::string& content, const std::string& path, int d);
std::vector<int> readFrequencyList(const std::string& path, int d);
std::string frequencyPowerCsv(const std::vector<int>& frequencies, const std::vector<double>& power, int d);

}  // namespace anisamp
