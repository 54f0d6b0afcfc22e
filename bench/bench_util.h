// Small timing harness shared by the benchmarks (wall clock, median of repeats).
#pragma once
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <string>
#include <sys/utsname.h>
#include <unistd.h>
#include <vector>

namespace anisamp::bench {

inline double seconds(const std::function<void()>& f) {
  auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline double medianSeconds(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) t.push_back(seconds(f));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The benchmarks' command line: -o FILE.md, --quick and --threads T (OpenMP threads; other
// arguments are left to the caller).
inline void parseCommonArgs(int argc, char** argv, std::string& out, bool& quick) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "-o" && i + 1 < argc) out = argv[++i];
    else if (std::string(argv[i]) == "--quick") quick = true;
    else if (std::string(argv[i]) == "--threads" && i + 1 < argc) omp_set_num_threads(std::atoi(argv[++i]));
  }
}

// "CPU model, N cores, date" for the tables.
inline std::string machineLine() {
  std::string model = "unknown CPU";
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  char date[32];
  std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, " + date;
}

}  // namespace anisamp::bench
