// Shared helpers for the test suite: brute-force references and stratification counters.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <utility>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "core/point_set.h"
#include "scenes/pixel_integrand.h"

namespace anisamp::test {

// Every test sees the integrand registry the CLI sees (scene: and pixel: specs included).
inline const bool kSceneIntegrandsRegistered = (registerSceneIntegrands(), true);

// Number of points of set `s` in each cell of a grid with `cells[j]` cells along axes[j].
// `nudge` is added to x * cells before flooring: points of exact constructions sit on k / cells,
// and the rounding of x * cells may otherwise put them one cell down.
inline std::vector<int> cellCounts(const PointSet& ps, std::size_t s, const std::vector<int>& axes,
                                   const std::vector<long>& cells, double nudge = 0.0) {
  long total = 1;
  for (long c : cells) total *= c;
  std::vector<int> count(total, 0);
  for (std::size_t k = 0; k < ps.points(); ++k) {
    long idx = 0;
    for (std::size_t j = 0; j < axes.size(); ++j) {
      long c = std::min(cells[j] - 1, long(std::floor(ps.at(s, k, axes[j]) * cells[j] + nudge)));
      idx = idx * cells[j] + c;
    }
    count[idx]++;
  }
  return count;
}

// True (with a message naming the first offending cell) if every cell holds exactly one point.
inline ::testing::AssertionResult oneInEachCell(const PointSet& ps, std::size_t s,
                                                const std::vector<int>& axes,
                                                const std::vector<long>& cells,
                                                double nudge = 0.0) {
  auto c = cellCounts(ps, s, axes, cells, nudge);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] != 1) {
      std::string grid;
      for (long v : cells) grid += (grid.empty() ? "" : "x") + std::to_string(v);
      return ::testing::AssertionFailure()
             << "set " << s << ", grid " << grid << ": cell " << i << " holds " << c[i]
             << " points (expected 1)";
    }
  return ::testing::AssertionSuccess();
}

// Brute force, independent of the rank criterion: the projection of set s onto `dims` is a
// (t,m,|dims|)-net when every elementary interval of volume 2^(t-m) (2^k_j cells along dims[j],
// sum k_j = m - t) holds exactly 2^t of the 2^m points.
inline ::testing::AssertionResult isNet(const PointSet& ps, std::size_t s, int m, int t, const std::vector<int>& dims) {
  const int q = m - t;
  std::vector<int> k(dims.size(), 0);
  std::function<::testing::AssertionResult(std::size_t, int)> visit = [&](std::size_t at, int left) {
    if (at + 1 == dims.size()) {
      k[at] = left;
      std::vector<int> counts(std::size_t(1) << q, 0);
      for (std::size_t p = 0; p < ps.points(); ++p) {
        std::size_t cell = 0;
        for (std::size_t j = 0; j < dims.size(); ++j)
          cell = (cell << k[j]) | std::size_t(ps.at(s, p, dims[j]) * double(1L << k[j]));
        ++counts[cell];
      }
      for (std::size_t c = 0; c < counts.size(); ++c)
        if (counts[c] != (1 << t)) {
          auto r = ::testing::AssertionFailure() << "cell " << c << " of splits";
          for (int v : k) r << " 2^" << v;
          return r << " holds " << counts[c] << " points, not " << (1 << t);
        }
      return ::testing::AssertionSuccess();
    }
    for (int v = 0; v <= left; ++v) {
      k[at] = v;
      auto r = visit(at + 1, left - v);
      if (!r) return r;
    }
    return ::testing::AssertionSuccess();
  };
  return visit(0, q);
}

// A scratch directory of the running test case alone, so that tests run in parallel by CTest
// never share files.
inline std::string tempDir() {
  std::string dir = ANISAMP_TEST_TMP;
  ::mkdir(dir.c_str(), 0755);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info) {
    dir += std::string("/") + info->test_suite_name() + "." + info->name();
    ::mkdir(dir.c_str(), 0755);
  }
  return dir;
}

// tempDir(), emptied first: for tests whose outputs would change the next run's behaviour
// (a farm shard that finds its previous output does nothing).
inline std::string freshTempDir() {
  const std::string dir = tempDir();
  std::filesystem::remove_all(dir);
  return tempDir();
}

inline bool fileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeRaw(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs the anisamp executable with `args`; returns its exit status; output in `out` (stdout and
// stderr together); `environment` ("VAR=value ...") is set for that run only; with
// `timeoutSeconds`, a run still going then is killed and reported as 124 (timeout(1)).
inline int runAnisamp(const std::string& args, std::string* out = nullptr, const std::string& environment = "",
                      int timeoutSeconds = 0) {
  std::string log = tempDir() + "/cli_output.log";
  std::string cmd = (timeoutSeconds > 0 ? "timeout " + std::to_string(timeoutSeconds) + " " : std::string()) +
                    (environment.empty() ? "" : "env " + environment + " ") + std::string(ANISAMP_EXE) + " " + args +
                    " > " + log + " 2>&1";
  int rc = std::system(cmd.c_str());
  if (out) {
    std::ifstream in(log);
    out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// runAnisamp with the working directory `dir` (for commands whose default outputs are relative).
inline int runAnisampIn(const std::string& dir, const std::string& args, std::string* out = nullptr) {
  return runAnisamp(args, out, "--chdir=" + dir);
}

// PNG width and height from its IHDR chunk (bytes 16..23, big-endian); {0, 0} if not a PNG.
inline std::pair<int, int> pngSize(const std::string& path) {
  const std::string b = readFile(path);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be = [&](std::size_t i) {
    return (int(uint8_t(b[i])) << 24) | (int(uint8_t(b[i + 1])) << 16) | (int(uint8_t(b[i + 2])) << 8) | int(uint8_t(b[i + 3]));
  };
  return {be(16), be(20)};
}

}  // namespace anisamp::test
