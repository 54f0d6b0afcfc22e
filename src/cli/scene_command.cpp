// anisamp scene FILE info | oracle [-o DIR] [--at X,Y] | target [-o FILE] |
//   render --sampler S --spp N [--shear none|oracle|oracle-torus] [--slope-error E]
//   [--randomize cp|sampler] [-o image.exr] [--png image.png] [--plot image-map.png]
//   [--reference] [--compare reference.exr] [--variance-map DIR --trials T] [--json]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/progress.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/gnuplot.h"
#include "io/image_io.h"
#include "scenes/oracle.h"
#include "scenes/oracle_maps.h"
#include "scenes/render.h"
#include "scenes/scene_target.h"

namespace anisamp {

namespace {

double maxOf(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, x);
  return m;
}

}  // namespace

void addSceneCommand(CLI::App& app) {
  struct Args {
    std::string file, dir = "oracle", output, png, plot, varianceDir, sampler = "random", shear = "none",
                      targetOut = "scene-target.json", compare, randomize = "cp", at;
    std::size_t spp = 16, trials = 16, n = 4096;
    double slopeError = 0;
    bool reference = false, quiet = false, json = false;
    uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("scene", "defocus scenes: oracle, renders, variance maps, targets");
  cmd->add_option("file", a->file, "scene JSON")->required();
  cmd->require_subcommand(1);
  // The texture and mask kinds of a card, from their declarations (scenes/scene.h).
  std::string kinds = "Card textures (\"texture\": {\"type\": KIND, KEY: VALUE, ...}):";
  for (const auto& k : sceneTextureKinds()) kinds += "\n  " + k.type + ": " + k.summary + " [" + describeParams(k.keys) + "]";
  kinds += "\nCard masks (\"mask\": {...}):";
  for (const auto& k : sceneMaskKinds()) kinds += "\n  " + k.type + ": " + k.summary + " [" + describeParams(k.keys) + "]";
  cmd->footer(kinds);
  CLI::App* info = cmd->add_subcommand("info", "the scene's effects, dimensions and cards");
  CLI::App* oracle = cmd->add_subcommand("oracle", "per-pixel depth range, slopes and class maps (EXR, PNG)");
  oracle->add_option("-o,--output", a->dir, "output directory")->capture_default_str();
  oracle->add_option("--at", a->at, "print one pixel's oracle X,Y (depths, slopes, class, shear) instead of maps");
  CLI::App* target = cmd->add_subcommand("target", "a target whose XU/YV wedges span the scene's depth range");
  target->add_option("-o,--output", a->targetOut, "target JSON")->capture_default_str();
  CLI::App* render = cmd->add_subcommand("render", "Monte Carlo render (and per-pixel variance map)");
  render->add_option("--sampler", a->sampler, "sampler spec over the scene's dimensions")->capture_default_str();
  render->add_option("--spp", a->spp, "samples per pixel")
      ->check(CLI::Range(std::size_t(1), std::size_t(1) << 24))
      ->capture_default_str();
  render->add_option("--shear", a->shear,
                     "none; oracle: warp each pixel's samples onto its footprint sheared by the oracle's slope (no "
                     "wrap); oracle-torus: the torus shear by the same slope (wraps across the pixel box)")
      ->capture_default_str();
  render->add_option("--slope-error", a->slopeError, "relative error put on the oracle's slopes (0.05: 5 % too steep)")
      ->check(finiteIn(-0.99, 100))
      ->capture_default_str();
  render->add_option("--randomize", a->randomize,
                     "cp: a Cranley-Patterson shift per pixel and trial (before any shear); sampler: the sampler's own "
                     "randomization only (e.g. sobol:randomize=owen)")
      ->capture_default_str();
  render->add_option("--plot", a->plot, "the image as a heat map with axes and a colour bar (PNG, gnuplot)");
  render->add_option("--compare", a->compare, "reference image (EXR of the same size): report the RMSE against it");
  render->add_flag("--json", a->json, "print the render's figures as JSON on stdout");
  render->add_option("-o,--output", a->output, "image EXR");
  render->add_option("--png", a->png, "image PNG (gamma 2.2, white = the brightest pixel; pixels drawn as squares up to 384 wide)");
  render->add_flag("--reference", a->reference, "a reference: 4096 samples per pixel unless --spp is given");
  render->add_option("--variance-map", a->varianceDir, "directory for the per-pixel variance over --trials (EXR, PNG)");
  render->add_option("--trials", a->trials, "trials per pixel for --variance-map")
      ->check(CLI::Range(std::size_t(2), std::size_t(1) << 20))
      ->capture_default_str();
  render->add_option("-s,--seed", a->seed, "seed")->capture_default_str();
  render->add_flag("-q,--quiet", a->quiet, "no progress bar");
  info->callback([a] {
    Scene s = Scene::load(a->file);
    std::cout << a->file << ": " << s.camera().width << " x " << s.camera().height << ", focus " << s.camera().focus
              << ", aperture " << s.camera().aperture << "; integrand axes:";
    for (const auto& x : s.axes()) std::cout << " " << x;
    std::cout << " (" << s.dims() << "D)\n";
    for (const auto& c : s.cards())
      std::cout << "  " << c.name << ": depth " << c.depth << ", pixel slope " << s.pixelSlope(c.depth)
                << (c.mask.kind == MaskKind::None ? std::string(", opaque") : std::string(", mask ") + c.mask.name())
                << ", texture " << c.texture.name() << "\n";
  });
  oracle->callback([a] {
    Scene s = Scene::load(a->file);
    if (!a->at.empty()) {
      int px = -1, py = -1;
      char tail = 0;
      if (std::sscanf(a->at.c_str(), "%d,%d%c", &px, &py, &tail) != 2 || px < 0 || py < 0 ||
          px >= s.camera().width || py >= s.camera().height)
        throw OptionError("--at: give a pixel X,Y inside the " + std::to_string(s.camera().width) + " x " +
                         std::to_string(s.camera().height) + " image, got '" + a->at + "'");
      const PixelOracle p = oracleAt(s, px, py);
      const char* kinds[] = {"none", "line", "wedge"};
      nlohmann::json j = {{"pixel", {px, py}},          {"class", kinds[int(p.kind)]},
                          {"depth_min", p.depthMin},    {"depth_max", p.depthMax},
                          {"slope_min", p.slopeMin},    {"slope_max", p.slopeMax},
                          {"shear_depth", p.shearDepth}, {"shear_slope", p.shearSlope}};
      std::cout << j.dump() << "\n";
      return;
    }
    const std::vector<PixelOracle> o = runOracle(s);
    StagedDirectory out(a->dir);  // every map appears together, or none
    const OracleMapSummary m = writeOracleMaps(s, o, out);
    out.commit();
    std::string names;
    for (const auto& n : m.names) names += (names.empty() ? "" : ",") + n;
    std::cerr << "anisamp: oracle of " << a->file << ": " << m.line << " line pixels, " << m.wedge << " wedge pixels, "
              << m.none << " background; maps in " << a->dir << "/{" << names
              << "}.{exr,png} (PNG: heat maps with a colour bar; class: 0 none, 1 line, 2 wedge)\n";
  });
  target->callback([a] {
    const SceneTarget t = sceneDefocusTarget(Scene::load(a->file), a->file);
    writeFileAtomically(a->targetOut, t.json);
    std::cerr << "anisamp: wrote " << a->targetOut << " (wedge slopes " << t.slopeMin << " .. " << t.slopeMax
              << "); use it with anisamp optimize --target " << a->targetOut << "\n";
  });
  render->callback([a, render] {
    Scene s = Scene::load(a->file);
    RenderOptions o;
    o.sampler = a->sampler;
    o.spp = a->reference && render->count("--spp") == 0 ? 4096 : a->spp;
    if (a->shear != "none" && a->shear != "oracle" && a->shear != "oracle-torus")
      throw OptionError("--shear: none, oracle or oracle-torus, got '" + a->shear + "'");
    o.oracleShear = a->shear != "none";
    o.wrap = a->shear == "oracle-torus" ? ShearWrap::Torus : ShearWrap::Footprint;
    if (a->slopeError != 0 && !o.oracleShear) throw OptionError("--slope-error needs --shear oracle or oracle-torus");
    o.slopeError = a->slopeError;
    if (a->randomize != "cp" && a->randomize != "sampler")
      throw OptionError("--randomize: cp or sampler, got '" + a->randomize + "'");
    o.cranleyPatterson = a->randomize == "cp";
    o.trials = a->varianceDir.empty() ? 1 : a->trials;
    if (!a->varianceDir.empty() && o.trials < 2) throw OptionError("--trials must be at least 2 for a variance map");
    o.seed = a->seed;
    GrayImage reference;
    if (!a->compare.empty()) {
      reference = readExr(a->compare);
      if (reference.width != s.camera().width || reference.height != s.camera().height)
        throw InputError(a->compare + ": the reference is " + std::to_string(reference.width) + " x " +
                         std::to_string(reference.height) + ", the scene renders " +
                         std::to_string(s.camera().width) + " x " + std::to_string(s.camera().height));
    }
    ProgressBar bar("render", a->quiet);
    o.progress = [&](double f) { bar.update(f); };
    RenderResult r = renderScene(s, o);
    bar.finish();
    GrayImage img = sceneImage(r.mean, r.width, r.height);
    const std::string what = a->sampler + ", " + std::to_string(o.spp) + " spp" +
                             (o.oracleShear ? ", " + a->shear + " shear" : "");
    if (!a->output.empty()) writeExr(a->output, img);
    if (!a->png.empty())  // at least 384 pixels wide: a 48 x 32 render is drawn 8 x 8 per pixel
      writeTonePng(a->png, img, maxOf(r.mean), std::max(1, (384 + img.width - 1) / img.width));
    if (!a->plot.empty()) {
      HeatmapStyle style;
      style.title = a->file + ": " + what;
      style.colourLabel = "pixel value";
      plotHeatmap(a->plot, img, style);
    }
    double meanVariance = 0, rmse = 0;
    for (double v : r.variance) meanVariance += v;
    meanVariance /= double(r.variance.size());
    if (!a->varianceDir.empty()) {
      StagedDirectory out(a->varianceDir);
      GrayImage v = sceneImage(r.variance, r.width, r.height);
      writeExr(out.path("variance.exr"), v);
      HeatmapStyle style;
      style.title = "per-pixel variance over " + std::to_string(o.trials) + " trials: " + what;
      style.colourLabel = "variance of the pixel estimate";
      style.logScale = true;
      plotHeatmap(out.path("variance.png"), v, style);
      out.commit();
    }
    if (!a->compare.empty()) rmse = rmseBetween(img, reference, a->compare);
    std::cerr << "anisamp: rendered " << a->file << " (" << r.width << " x " << r.height << ", " << what << ")";
    if (o.trials > 1) std::cerr << "; mean per-pixel variance " << meanVariance;
    if (!a->compare.empty()) std::cerr << "; RMSE against " << a->compare << " " << rmse;
    std::cerr << "\n";
    if (a->json) {
      nlohmann::json j = {{"scene", a->file},  {"width", r.width},        {"height", r.height},
                          {"sampler", a->sampler}, {"spp", o.spp},         {"shear", a->shear},
                          {"slope_error", o.slopeError}, {"randomize", a->randomize}, {"trials", o.trials}};
      if (o.trials > 1) j["mean_pixel_variance"] = meanVariance;
      if (!a->compare.empty()) j["rmse"] = rmse;
      std::cout << j.dump() << "\n";
    }
  });
}

}  // namespace anisamp
