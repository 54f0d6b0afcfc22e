// anisamp scene FILE info | oracle [-o DIR] | target [-n N] [-o FILE] |
//   render --sampler S --spp N [--shear oracle] [-o image.exr] [--png image.png] [--reference]
//   [--variance-map DIR --trials T]
#include <cmath>
#include <iostream>

#include "cli/commands.h"
#include "cli/progress.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "scenes/oracle.h"
#include "scenes/render.h"
#include "targets/target.h"

namespace anisamp {

namespace {

GrayImage imageOf(const std::vector<double>& v, int W, int H) {
  GrayImage img;
  img.width = W;
  img.height = H;
  img.pixels.resize(v.size());
  for (int y = 0; y < H; ++y)  // scene row 0 is the bottom of the screen: flip for images
    for (int x = 0; x < W; ++x) img.at(x, H - 1 - y) = float(v[std::size_t(y) * W + x]);
  return img;
}

// PNG for eyes: gray = 255 (v / vmax)^(1/2.2).
void writeTonePng(const std::string& path, const GrayImage& img, double vmax) {
  std::vector<uint8_t> g(img.pixels.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double v = vmax > 0 ? std::clamp(double(img.pixels[i]) / vmax, 0.0, 1.0) : 0.0;
    g[i] = uint8_t(std::lround(255.0 * std::pow(v, 1.0 / 2.2)));
  }
  writePng(path, img.width, img.height, g);
}

double maxOf(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, x);
  return m;
}

}  // namespace

void addSceneCommand(CLI::App& app) {
  struct Args {
    std::string file, dir = "oracle", output, png, varianceDir, sampler = "random", shear, targetOut = "scene-target.json";
    std::size_t spp = 16, trials = 16, n = 4096;
    bool reference = false, quiet = false;
    uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("scene", "defocus scenes: oracle, renders, variance maps, targets");
  cmd->add_option("file", a->file, "scene JSON")->required();
  cmd->require_subcommand(1);
  CLI::App* info = cmd->add_subcommand("info", "the scene's effects, dimensions and cards");
  CLI::App* oracle = cmd->add_subcommand("oracle", "per-pixel depth range, slopes and class maps (EXR, PNG)");
  oracle->add_option("-o,--output", a->dir, "output directory")->capture_default_str();
  CLI::App* target = cmd->add_subcommand("target", "a target whose XU/YV wedges span the scene's depth range");
  target->add_option("-o,--output", a->targetOut, "target JSON")->capture_default_str();
  CLI::App* render = cmd->add_subcommand("render", "Monte Carlo render (and per-pixel variance map)");
  render->add_option("--sampler", a->sampler, "sampler spec over the scene's dimensions")->capture_default_str();
  render->add_option("--spp", a->spp, "samples per pixel")->capture_default_str();
  render->add_option("--shear", a->shear, "'oracle': shear each pixel's samples by the oracle's slope");
  render->add_option("-o,--output", a->output, "image EXR");
  render->add_option("--png", a->png, "image PNG (gamma 2.2, white = the brightest pixel)");
  render->add_flag("--reference", a->reference, "a reference: 4096 samples per pixel unless --spp is given");
  render->add_option("--variance-map", a->varianceDir, "directory for the per-pixel variance over --trials (EXR, PNG)");
  render->add_option("--trials", a->trials, "trials per pixel for --variance-map")->capture_default_str();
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
                << (c.mask.type.empty() ? ", opaque" : ", mask " + c.mask.type) << ", texture " << c.texture.type << "\n";
  });
  oracle->callback([a] {
    Scene s = Scene::load(a->file);
    auto o = runOracle(s);
    const int W = s.camera().width, H = s.camera().height;
    std::vector<double> smin(o.size()), smax(o.size()), kind(o.size()), dmin(o.size()), dmax(o.size());
    for (std::size_t i = 0; i < o.size(); ++i) {
      smin[i] = o[i].slopeMin;
      smax[i] = o[i].slopeMax;
      kind[i] = double(int(o[i].kind));
      dmin[i] = o[i].depthMin;
      dmax[i] = o[i].depthMax;
    }
    ensureDirectory(a->dir);
    const std::pair<const char*, std::vector<double>*> maps[] = {
        {"slope-min", &smin}, {"slope-max", &smax}, {"class", &kind}, {"depth-min", &dmin}, {"depth-max", &dmax}};
    for (const auto& [name, v] : maps) {
      GrayImage img = imageOf(*v, W, H);
      writeExr(a->dir + "/" + name + ".exr", img);
      double lo = 0, hi = 0;
      for (double x : *v) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      std::vector<uint8_t> g(img.pixels.size());
      for (std::size_t i = 0; i < g.size(); ++i)
        g[i] = uint8_t(hi > lo ? std::lround(255.0 * (img.pixels[i] - lo) / (hi - lo)) : 0);
      writePng(a->dir + "/" + name + ".png", W, H, g);
    }
    std::size_t counts[3] = {0, 0, 0};
    for (const auto& p : o) counts[int(p.kind)]++;
    std::cerr << "anisamp: oracle of " << a->file << ": " << counts[1] << " line pixels, " << counts[2]
              << " wedge pixels, " << counts[0] << " background; maps in " << a->dir
              << "/{slope-min,slope-max,class,depth-min,depth-max}.{exr,png} (class: 0 none, 1 line, 2 wedge; PNG "
                 "scaled min..max)\n";
  });
  target->callback([a] {
    Scene s = Scene::load(a->file);
    if (!s.has(Effect::Defocus) || !s.has(Effect::Pixel))
      throw InputError(a->file + ": a scene target needs the pixel and defocus effects (4D x, y, u, v)");
    double lo = 1e300, hi = -1e300;
    for (const auto& c : s.cards()) {
      lo = std::min(lo, s.pixelSlope(c.depth));
      hi = std::max(hi, s.pixelSlope(c.depth));
    }
    std::string stem = a->file.substr(a->file.rfind('/') == std::string::npos ? 0 : a->file.rfind('/') + 1);
    stem = stem.substr(0, stem.rfind('.'));
    writeFileAtomically(a->targetOut,
                        defocusTargetJson(lo, hi, "scene-" + stem,
                                          "The dof-wedge design with XU/YV wedges spanning the pixel slopes of the scene's depths"));
    std::cerr << "anisamp: wrote " << a->targetOut << " (wedge slopes " << lo << " .. " << hi
              << "); use it with anisamp optimize --target " << a->targetOut << "\n";
  });
  render->callback([a, render] {
    Scene s = Scene::load(a->file);
    RenderOptions o;
    o.sampler = a->sampler;
    o.spp = a->reference && render->count("--spp") == 0 ? 4096 : a->spp;
    if (!a->shear.empty() && a->shear != "oracle") throw InputError("--shear: only 'oracle' is supported");
    o.oracleShear = a->shear == "oracle";
    o.trials = a->varianceDir.empty() ? 1 : a->trials;
    if (!a->varianceDir.empty() && o.trials < 2) throw InputError("--trials must be at least 2 for a variance map");
    o.seed = a->seed;
    ProgressBar bar("render", a->quiet);
    o.progress = [&](double f) { bar.update(f); };
    RenderResult r = renderScene(s, o);
    bar.finish();
    GrayImage img = imageOf(r.mean, r.width, r.height);
    if (!a->output.empty()) writeExr(a->output, img);
    if (!a->png.empty()) writeTonePng(a->png, img, maxOf(r.mean));
    if (!a->varianceDir.empty()) {
      ensureDirectory(a->varianceDir);
      GrayImage v = imageOf(r.variance, r.width, r.height);
      writeExr(a->varianceDir + "/variance.exr", v);
      writeTonePng(a->varianceDir + "/variance.png", v, maxOf(r.variance));
    }
    double total = 0;
    for (double v : r.variance) total += v;
    std::cerr << "anisamp: rendered " << a->file << " (" << r.width << " x " << r.height << ", " << o.spp << " spp, "
              << a->sampler << (o.oracleShear ? ", oracle shear" : "") << ")";
    if (o.trials > 1) std::cerr << "; mean per-pixel variance " << total / double(r.variance.size());
    std::cerr << "\n";
  });
}

}  // namespace anisamp
