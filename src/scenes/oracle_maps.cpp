// Writes the oracle's maps (oracle_maps.h).
#include "scenes/oracle_maps.h"

#include <functional>

#include "core/error.h"
#include "io/gnuplot.h"
#include "scenes/render.h"

namespace anisamp {

OracleMapSummary writeOracleMaps(const Scene& scene, const std::vector<PixelOracle>& oracle, StagedDirectory& out) {
  const int W = scene.camera().width, H = scene.camera().height;
  if (oracle.size() != std::size_t(W) * std::size_t(H))
    throw InternalError("writeOracleMaps: " + std::to_string(oracle.size()) + " pixels for a " + std::to_string(W) +
                        " x " + std::to_string(H) + " scene");
  struct Map {
    const char* name;
    const char* label;
    std::function<double(const PixelOracle&)> value;
  };
  const Map maps[] = {
      {"slope-min", "smallest defocus slope s over the pixel (sample units)", [](const PixelOracle& p) { return p.slopeMin; }},
      {"slope-max", "largest defocus slope s over the pixel (sample units)", [](const PixelOracle& p) { return p.slopeMax; }},
      {"class", "class: 0 none, 1 line (one depth), 2 wedge (several)", [](const PixelOracle& p) { return double(int(p.kind)); }},
      {"depth-min", "nearest depth seen (0: background)", [](const PixelOracle& p) { return p.depthMin; }},
      {"depth-max", "farthest depth seen (0: background)", [](const PixelOracle& p) { return p.depthMax; }},
      {"shear-slope", "the shear a pixel's samples get (render --shear oracle)", [](const PixelOracle& p) { return p.shearSlope; }},
  };
  OracleMapSummary summary;
  for (const PixelOracle& p : oracle)
    (p.kind == PixelClass::Line ? summary.line : p.kind == PixelClass::Wedge ? summary.wedge : summary.none)++;
  for (const Map& m : maps) {
    std::vector<double> values(oracle.size());
    for (std::size_t i = 0; i < oracle.size(); ++i) values[i] = m.value(oracle[i]);
    const GrayImage img = sceneImage(values, W, H);
    writeExr(out.path(std::string(m.name) + ".exr"), img);
    HeatmapStyle style;
    style.title = std::string(m.name) + " of the depth oracle";
    style.colourLabel = m.label;
    if (std::string(m.name) == "class") {
      style.low = 0;
      style.high = 2;
    }
    plotHeatmap(out.path(std::string(m.name) + ".png"), img, style);
    summary.names.push_back(m.name);
  }
  return summary;
}

}  // namespace anisamp
