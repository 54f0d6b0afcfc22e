#include "scenes/scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/json_keys.h"

namespace anisamp {

namespace {

std::atomic<std::size_t> gMotionEvaluations{0};

using json = nlohmann::json;

// The texture and mask kinds a card takes, with their keys (declared once: `scene --list-textures`
// prints them, and the parsers' reads are checked against them).
const ParamDecl kLow{"low", "value", "0", "value where the pattern is off"}, kHigh{"high", "value", "1", "value where it is on"};
const ParamDecl kAngle{"angle", "degrees", "0", "direction"}, kOffset{"offset", "C", "0.5", "offset along the normal"};
const ParamDecl kCx{"cx", "X", "0.5", "centre x"}, kCy{"cy", "Y", "0.5", "centre y"};
// Every patterned texture can be translated on its card: the same pattern at another alignment to
// the pixel grid (a renderer's pixels see a texture at every alignment; see Texture::dx).
const ParamDecl kDx{"dx", "X", "0", "translate the pattern by dx along x"}, kDy{"dy", "Y", "0", "translate the pattern by dy along y"};

}  // namespace

const std::vector<SceneComponentEntry>& sceneTextureKinds() {
  static const std::vector<SceneComponentEntry> kinds = {
      {"step", "half-plane step", {kAngle, kOffset, kLow, kHigh, kDx, kDy}},
      {"checker", "checkerboard", {{"scale", "(0,1e9]", "8", "squares per unit"}, kLow, kHigh, kDx, kDy}},
      {"stripes", "stripes",
       {kAngle, {"period", "(0,1e9]", "0.1", "stripe period"}, {"duty", "[0,1]", "0.5", "fraction on"}, kLow, kHigh, kDx, kDy}},
      {"disk", "a disk", {kCx, kCy, {"r", "[0,1e9]", "0.2", "radius"}, kLow, kHigh, kDx, kDy}},
      {"gauss", "a smooth Gaussian blob", {kCx, kCy, {"sigma", "(0,1e9]", "0.15", "width"}, kLow, kHigh, kDx, kDy}},
      {"noise", "smooth value noise",
       {{"scale", "(0,1e9]", "16", "cells per unit"}, {"seed", "0..1e15", "1", "noise seed"}, kLow, kHigh, kDx, kDy}},
      {"constant", "one value", {{"value", "value", "1", "the value"}}},
  };
  return kinds;
}

const std::vector<SceneComponentEntry>& sceneMaskKinds() {
  static const std::vector<SceneComponentEntry> kinds = {
      {"disk", "opaque inside a disk", {kCx, kCy, {"r", "[0,1e9]", "0.2", "radius"}, kDx, kDy}},
      {"box", "opaque inside a rectangle",
       {{"x0", "X", "0.25", "left"}, {"y0", "Y", "0.25", "bottom"}, {"x1", "X", "0.75", "right"}, {"y1", "Y", "0.75", "top"}, kDx,
        kDy}},
      {"step", "opaque on one side of a line", {kAngle, kOffset, kDx, kDy}},
  };
  return kinds;
}

namespace {

const SceneComponentEntry& findKind(const std::vector<SceneComponentEntry>& kinds, const json& j, const std::string& what,
                                    const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a " + what + " needs a string \"type\"");
  const std::string type = j["type"].get<std::string>();
  std::string names;
  for (const auto& k : kinds) {
    if (k.type == type) return k;
    names += (names.empty() ? "" : ", ") + k.type;
  }
  throw InputError(where + ".type: unknown " + what + " '" + type + "' (" + names + ")");
}

Texture parseTexture(const json& j, const std::string& where) {
  const SceneComponentEntry& kind = findKind(sceneTextureKinds(), j, "texture", where);
  JsonKeys k(j, where, &kind.keys);
  Texture t;
  const std::string& type = kind.type;
  if (type != "constant") {
    t.low = k.number("low", 0.0);
    t.high = k.number("high", 1.0);
    t.dx = k.number("dx", 0.0);
    t.dy = k.number("dy", 0.0);
  }
  if (type == "step") {
    t.kind = TextureKind::Step;
    t.a = k.number("angle", 0.0) * M_PI / 180.0;
    t.b = k.number("offset", 0.5);
  } else if (type == "checker") {
    t.kind = TextureKind::Checker;
    t.a = k.number("scale", 8.0, 1e-9, 1e9);
  } else if (type == "stripes") {
    t.kind = TextureKind::Stripes;
    t.a = k.number("angle", 0.0) * M_PI / 180.0;
    t.b = k.number("period", 0.1, 1e-9, 1e9);
    t.c = k.number("duty", 0.5, 0.0, 1.0);
  } else if (type == "disk") {
    t.kind = TextureKind::Disk;
    t.a = k.number("cx", 0.5);
    t.b = k.number("cy", 0.5);
    t.c = k.number("r", 0.2, 0.0, 1e9);
  } else if (type == "gauss") {
    t.kind = TextureKind::Gauss;
    t.a = k.number("cx", 0.5);
    t.b = k.number("cy", 0.5);
    t.c = k.number("sigma", 0.15, 1e-9, 1e9);
  } else if (type == "noise") {
    t.kind = TextureKind::Noise;
    t.a = k.number("scale", 16.0, 1e-9, 1e9);
    t.seed = uint64_t(k.number("seed", 1.0, 0, 1e15));
  } else {
    t.kind = TextureKind::Constant;
    t.low = t.high = k.number("value", 1.0);
  }
  k.done();
  t.prepare();
  return t;
}

Mask parseMask(const json& j, const std::string& where) {
  const SceneComponentEntry& kind = findKind(sceneMaskKinds(), j, "mask", where);
  JsonKeys k(j, where, &kind.keys);
  Mask m;
  m.dx = k.number("dx", 0.0);
  m.dy = k.number("dy", 0.0);
  if (kind.type == "disk") {
    m.kind = MaskKind::Disk;
    m.a = k.number("cx", 0.5);
    m.b = k.number("cy", 0.5);
    m.c = k.number("r", 0.2, 0.0, 1e9);
  } else if (kind.type == "box") {
    m.kind = MaskKind::Box;
    m.a = k.number("x0", 0.25);
    m.b = k.number("y0", 0.25);
    m.c = k.number("x1", 0.75);
    m.d = k.number("y1", 0.75);
  } else {
    m.kind = MaskKind::Step;
    m.a = k.number("angle", 0.0) * M_PI / 180.0;
    m.b = k.number("offset", 0.5);
  }
  k.done();
  m.prepare();
  return m;
}

double valueNoise(double x, double y, uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto lattice = [&](double i, double j) {
    const uint64_t h = mix64(seed ^ mix64(uint64_t(int64_t(i)) * 0x9e3779b97f4a7c15ULL ^ uint64_t(int64_t(j))));
    return double(h >> 11) * 0x1.0p-53;
  };
  const double a = lattice(fx, fy), b = lattice(fx + 1, fy), c = lattice(fx, fy + 1), d = lattice(fx + 1, fy + 1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

}  // namespace

void Texture::prepare() {
  cosA_ = std::cos(a);
  sinA_ = std::sin(a);
  scale_ = kind == TextureKind::Gauss ? 0.5 / (c * c) : 0.0;
}

double Texture::eval(double x, double y) const {
  x -= dx;
  y -= dy;
  switch (kind) {
    case TextureKind::Constant:
      return low;
    case TextureKind::Step:
      return x * cosA_ + y * sinA_ < b ? low : high;
    case TextureKind::Checker:
      return (int64_t(std::floor(x * a)) + int64_t(std::floor(y * a))) % 2 == 0 ? low : high;
    case TextureKind::Stripes: {
      const double p = (x * cosA_ + y * sinA_) / b;
      return p - std::floor(p) < c ? high : low;
    }
    case TextureKind::Disk:
      return (x - a) * (x - a) + (y - b) * (y - b) < c * c ? high : low;
    case TextureKind::Gauss:
      return low + (high - low) * std::exp(-((x - a) * (x - a) + (y - b) * (y - b)) * scale_);
    case TextureKind::Noise:
      return low + (high - low) * valueNoise(x * a, y * a, seed);
  }
  return low;
}

const char* Texture::name() const {
  static const char* names[] = {"constant", "step", "checker", "stripes", "disk", "gauss", "noise"};
  return names[int(kind)];
}

void Mask::prepare() {
  cosA_ = std::cos(a);
  sinA_ = std::sin(a);
}

bool Mask::covers(double x, double y) const {
  x -= dx;
  y -= dy;
  switch (kind) {
    case MaskKind::None:
      return true;
    case MaskKind::Disk:
      return (x - a) * (x - a) + (y - b) * (y - b) < c * c;
    case MaskKind::Box:
      return x >= a && x < c && y >= b && y < d;
    case MaskKind::Step:
      return x * cosA_ + y * sinA_ < b;
  }
  return true;
}

const char* Mask::name() const {
  static const char* names[] = {"opaque", "disk", "box", "step"};
  return names[int(kind)];
}

void concentricDisk(double u, double v, double& x, double& y) {
  // Shirley & Chiu's map: concentric squares to concentric circles, each square ring's
  // perimeter spread evenly over its circle; the area of [0,1)^2 scales by pi / 4 everywhere.
  const double a = 2 * u - 1, b = 2 * v - 1;
  if (a == 0 && b == 0) {
    x = y = 0;
    return;
  }
  double r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = M_PI / 4 * (b / a);
  } else {
    r = b;
    phi = M_PI / 2 - M_PI / 4 * (a / b);
  }
  x = r * std::cos(phi);
  y = r * std::sin(phi);
}

Scene Scene::load(const std::string& path) { return parse(readWholeFile(path), path); }

Scene Scene::parse(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(source + ": invalid JSON (" + e.what() + ")");
  }
  Scene s;
  s.source_ = source;
  static const ParamDecls sceneKeys = {{"camera", "{...}", "", "the camera, required"},
                                       {"effects", "[pixel, defocus, motion]", "", "the effects simulated"},
                                       {"cards", "[{...}]", "", "the textured cards"},
                                       {"background", "value", "0", "radiance where no card is"}};
  static const ParamDecls cameraKeys = {{"width", "1..16384", "64", "pixels across"},
                                        {"height", "1..16384", "48", "pixels down"},
                                        {"focus", "depth", "", "focus distance, required"},
                                        {"aperture", ">= 0", "0", "lens size (0: a pinhole)"},
                                        {"lens", "square|disk", "square", "aperture shape"},
                                        {"shutter", "[open, close]", "", "shutter interval (motion)"}};
  static const ParamDecls cardKeys = {{"name", "text", "", "the card's name"},
                                      {"depth", "> 0", "", "its depth, required"},
                                      {"texture", "{type, ...}", "", "its texture, required"},
                                      {"mask", "{type, ...}", "", "where it is opaque (all of it without one)"},
                                      {"velocity", "[vx, vy]", "", "motion per unit time"}};
  JsonKeys top(j, source, &sceneKeys);
  const json& cam = top.raw("camera");
  const std::string cw = source + ": camera";
  JsonKeys camera(cam, cw, &cameraKeys);
  s.camera_.width = int(camera.integer("width", 64, 1, 16384));
  s.camera_.height = int(camera.integer("height", 48, 1, 16384));
  if (!cam.contains("focus")) throw InputError(cw + ".focus: is required");
  s.camera_.focus = camera.number("focus", 1, 1e-12, 1e12);
  if (cam["focus"].get<double>() <= 0) throw InputError(cw + ".focus: must be > 0");
  s.camera_.aperture = camera.number("aperture", 0);
  if (s.camera_.aperture < 0) throw InputError(cw + ".aperture: must be >= 0 (0 is a pinhole)");
  s.camera_.lens = camera.choice("lens", "square", {"square", "disk"}) == "disk" ? LensShape::Disk : LensShape::Square;
  if (camera.has("shutter")) {
    const json& sh = camera.raw("shutter");
    if (!sh.is_array() || sh.size() != 2 || !sh[0].is_number() || !sh[1].is_number() || sh[1].get<double>() < sh[0].get<double>())
      throw InputError(cw + ".shutter: must be [open, close] with close >= open");
    s.camera_.shutterOpen = sh[0].get<double>();
    s.camera_.shutterClose = sh[1].get<double>();
  }
  camera.done();
  s.background_ = top.number("background", 0.0);
  if (!j.contains("effects") || !top.raw("effects").is_array() || j["effects"].empty())
    throw InputError(source + ": effects: must be a non-empty array of \"pixel\", \"defocus\", \"motion\"");
  for (std::size_t i = 0; i < j["effects"].size(); ++i) {
    const json& e = j["effects"][i];
    const std::string where = source + ": effects[" + std::to_string(i) + "]";
    if (!e.is_string()) throw InputError(where + ": must be a string");
    const std::string name = e.get<std::string>();
    Effect eff;
    if (name == "pixel") eff = Effect::Pixel;
    else if (name == "defocus") eff = Effect::Defocus;
    else if (name == "motion") eff = Effect::Motion;
    else throw InputError(where + ": unknown effect '" + name + "' (pixel, defocus, motion)");
    if (std::find(s.effects_.begin(), s.effects_.end(), eff) != s.effects_.end())
      throw InputError(where + ": effect '" + name + "' declared twice");
    s.effects_.push_back(eff);
  }
  if (s.has(Effect::Defocus) && s.camera_.aperture == 0)
    throw InputError(source + ": effects: 'defocus' needs camera.aperture > 0");
  // Axis order (x, y, u, v, t) restricted to the declared effects.
  if (s.has(Effect::Pixel)) {
    s.axisX_ = 0;
    s.axes_ = {"x", "y"};
  }
  if (s.has(Effect::Defocus)) {
    s.axisU_ = int(s.axes_.size());
    s.axes_.push_back("u");
    s.axes_.push_back("v");
  }
  if (s.has(Effect::Motion)) {
    s.axisT_ = int(s.axes_.size());
    s.axes_.push_back("t");
  }
  if (!j.contains("cards") || !top.raw("cards").is_array() || j["cards"].empty())
    throw InputError(source + ": cards: must be a non-empty array");
  for (std::size_t i = 0; i < j["cards"].size(); ++i) {
    const json& c = j["cards"][i];
    const std::string where = source + ": cards[" + std::to_string(i) + "]";
    JsonKeys keys(c, where, &cardKeys);
    Card card;
    card.name = keys.text("name", "card" + std::to_string(i));
    if (!c.contains("depth")) throw InputError(where + ".depth: is required");
    if (!c["depth"].is_number()) throw InputError(where + ".depth: must be a number");
    card.depth = c["depth"].get<double>();
    if (!(card.depth > 0)) throw InputError(where + ".depth: must be > 0");
    keys.number("depth", 0);  // read above with its own messages
    if (!c.contains("texture")) throw InputError(where + ".texture: is required");
    card.texture = parseTexture(keys.raw("texture"), where + ".texture");
    if (c.contains("mask") && !keys.raw("mask").is_null()) card.mask = parseMask(c["mask"], where + ".mask");
    if (keys.has("velocity")) {
      const json& v = keys.raw("velocity");
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        throw InputError(where + ".velocity: must be [vx, vy]");
      card.vx = v[0].get<double>();
      card.vy = v[1].get<double>();
    }
    keys.done();
    s.cards_.push_back(card);
  }
  top.done();
  std::stable_sort(s.cards_.begin(), s.cards_.end(), [](const Card& a, const Card& b) { return a.depth < b.depth; });
  return s;
}

bool Scene::has(Effect e) const { return std::find(effects_.begin(), effects_.end(), e) != effects_.end(); }

double Scene::pixelSlope(double depth) const {
  return (camera_.focus / depth - 1.0) * camera_.aperture * camera_.width;
}

std::size_t Scene::motionEvaluations() { return gMotionEvaluations.load(); }

double Scene::radiance(int px, int py, const double* s, double* depth) const {
  const double W = camera_.width;
  const double sx = axisX_ >= 0 ? s[axisX_] : 0.5, sy = axisX_ >= 0 ? s[axisX_ + 1] : 0.5;
  const double X = (px + sx) / W, Y = (py + sy) / W;
  double Ux = 0, Uy = 0, t = camera_.shutterOpen;
  if (axisU_ >= 0) {
    if (camera_.lens == LensShape::Disk) {
      concentricDisk(s[axisU_], s[axisU_ + 1], Ux, Uy);
      Ux *= 0.5 * camera_.aperture;
      Uy *= 0.5 * camera_.aperture;
    } else {
      Ux = camera_.aperture * (s[axisU_] - 0.5);
      Uy = camera_.aperture * (s[axisU_ + 1] - 0.5);
    }
  }
  const bool moving = axisT_ >= 0;
  if (moving) {
    t = camera_.shutterOpen + (camera_.shutterClose - camera_.shutterOpen) * s[axisT_];
    gMotionEvaluations.fetch_add(1, std::memory_order_relaxed);
  }
  for (const Card& c : cards_) {
    const double sl = camera_.focus / c.depth - 1.0;
    double cx = X + sl * Ux, cy = Y + sl * Uy;
    if (moving) {
      cx -= c.vx * t;
      cy -= c.vy * t;
    }
    if (c.mask.covers(cx, cy)) {
      if (depth) *depth = c.depth;
      return c.texture.eval(cx, cy);
    }
  }
  if (depth) *depth = 0;
  return background_;
}

}  // namespace anisamp
