// The depth oracle's maps as files (scene FILE oracle -o DIR): for each of slope-min,
// slope-max, class, depth-min, depth-max and shear-slope, NAME.exr (the exact values, one pixel
// per image pixel) and NAME.png, a heat map at a readable size (at least 768 pixels wide for
// any scene resolution) with pixel axes, a colour bar and its label (class: 0 none,
// 1 line, 2 wedge). All files appear together, or none (`out`).
#pragma once
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "scenes/oracle.h"

namespace anisamp {

struct OracleMapSummary {
  std::size_t none = 0, line = 0, wedge = 0;  // pixels per class
  std::vector<std::string> names;             // the maps written, without extension
};

OracleMapSummary writeOracleMaps(const Scene& scene, const std::vector<PixelOracle>& oracle, StagedDirectory& out);

}  // namespace anisamp
