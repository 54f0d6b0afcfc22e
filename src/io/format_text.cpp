// UTK text format (see point_io.h).
#include <charconv>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "io/point_io.h"

namespace anisamp {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Collects one realization at a time; checks that all realizations agree in N and d.
struct TextReader {
  const std::string& path;
  const ReadOptions& options;
  std::size_t dims = 0, points = 0, sets = 0;
  std::size_t firstSetPoints = 0, setStartLine = 0;
  std::vector<double> values;

  void endSet(std::size_t line) {
    if (points == 0) return;
    if (sets > 0 && points != firstSetPoints)
      throw InputError(path + ":" + std::to_string(line) + ": realization " +
                       std::to_string(sets + 1) + " (from line " + std::to_string(setStartLine) +
                       ") has " + std::to_string(points) + " points, the first has " +
                       std::to_string(firstSetPoints));
    if (sets == 0) firstSetPoints = points;
    ++sets;
    points = 0;
  }
};

}  // namespace

PointSet parseText(const std::string& content, const std::string& path, const ReadOptions& o) {
  TextReader r{path, o, 0, 0, 0, 0, 0, {}};
  std::size_t lineNo = 0, pos = 0;
  const std::size_t size = content.size();
  std::vector<double> row;
  while (pos < size) {
    std::size_t end = content.find('\n', pos);
    if (end == std::string::npos) end = size;
    ++lineNo;
    const std::string where = path + ":" + std::to_string(lineNo);
    std::size_t i = pos;
    while (i < end && isSpace(content[i])) ++i;
    if (i < end && content[i] == '#') {
      r.endSet(lineNo);
    } else if (i < end) {
      row.clear();
      while (i < end) {
        std::size_t j = i;
        while (j < end && !isSpace(content[j])) ++j;
        const char* b = content.data() + i;
        const char* e = content.data() + j;
        if (*b == '+') ++b;
        double v = 0;
        auto [ptr, ec] = std::from_chars(b, e, v);
        if (ec != std::errc() || ptr != e || b == e) {
          if (ec == std::errc::result_out_of_range)
            throw InputError(where + ": '" + std::string(content, i, j - i) +
                             "' is out of the range of double");
          throw InputError(where + ": '" + std::string(content, i, j - i) + "' is not a number");
        }
        row.push_back(checkedCoordinate(v, o, where));
        i = j;
        while (i < end && isSpace(content[i])) ++i;
      }
      if (r.dims == 0) {
        if (row.size() > kMaxDimensions)
          throw InputError(where + ": " + std::to_string(row.size()) +
                           " coordinates exceed the maximum dimension " +
                           std::to_string(kMaxDimensions));
        r.dims = row.size();
      } else if (row.size() != r.dims) {
        throw InputError(where + ": " + std::to_string(row.size()) + " coordinates, expected " +
                         std::to_string(r.dims) + " like the first point");
      }
      if (r.points == 0) r.setStartLine = lineNo;
      r.values.insert(r.values.end(), row.begin(), row.end());
      ++r.points;
    }
    pos = end + 1;
  }
  r.endSet(lineNo);
  if (r.sets == 0) throw InputError(path + ": no points in the file");
  PointSet ps(r.sets, r.firstSetPoints, r.dims);
  ps.data() = std::move(r.values);
  return ps;
}

std::string formatText(const PointSet& points) {
  std::string out;
  out.reserve(points.data().size() * 20);
  char buf[64];
  for (std::size_t s = 0; s < points.sets(); ++s) {
    if (s > 0) out += "#\n";
    for (std::size_t k = 0; k < points.points(); ++k) {
      for (std::size_t j = 0; j < points.dims(); ++j) {
        // Shortest representation that reads back to the same double: exact round trip.
        auto res = std::to_chars(buf, buf + sizeof buf, points.at(s, k, j));
        if (j) out += ' ';
        out.append(buf, res.ptr);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace anisamp
