#include "scenes/scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"

namespace anisamp {

namespace {

std::atomic<std::size_t> gMotionEvaluations{0};

using json = nlohmann::json;

double number(const json& j, const std::string& key, double fallback, const std::string& where, double lo = -1e300,
              double hi = 1e300) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw InputError(where + "." + key + ": must be a number");
  const double v = j[key].get<double>();
  if (!(v >= lo && v <= hi))
    throw InputError(where + "." + key + ": " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

void onlyKeys(const json& j, const std::vector<std::string>& keys, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
      throw InputError(where + ": unknown key \"" + it.key() + "\"");
}

Texture parseTexture(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a texture needs a string \"type\"");
  Texture t;
  const std::string type = j["type"].get<std::string>();
  t.low = number(j, "low", 0.0, where);
  t.high = number(j, "high", 1.0, where);
  if (type == "step") {
    t.kind = TextureKind::Step;
    onlyKeys(j, {"type", "angle", "offset", "low", "high"}, where);
    t.a = number(j, "angle", 0.0, where) * M_PI / 180.0;
    t.b = number(j, "offset", 0.5, where);
  } else if (type == "checker") {
    t.kind = TextureKind::Checker;
    onlyKeys(j, {"type", "scale", "low", "high"}, where);
    t.a = number(j, "scale", 8.0, where, 1e-9, 1e9);
  } else if (type == "stripes") {
    t.kind = TextureKind::Stripes;
    onlyKeys(j, {"type", "angle", "period", "duty", "low", "high"}, where);
    t.a = number(j, "angle", 0.0, where) * M_PI / 180.0;
    t.b = number(j, "period", 0.1, where, 1e-9, 1e9);
    t.c = number(j, "duty", 0.5, where, 0.0, 1.0);
  } else if (type == "disk") {
    t.kind = TextureKind::Disk;
    onlyKeys(j, {"type", "cx", "cy", "r", "low", "high"}, where);
    t.a = number(j, "cx", 0.5, where);
    t.b = number(j, "cy", 0.5, where);
    t.c = number(j, "r", 0.2, where, 0.0, 1e9);
  } else if (type == "gauss") {
    t.kind = TextureKind::Gauss;
    onlyKeys(j, {"type", "cx", "cy", "sigma", "low", "high"}, where);
    t.a = number(j, "cx", 0.5, where);
    t.b = number(j, "cy", 0.5, where);
    t.c = number(j, "sigma", 0.15, where, 1e-9, 1e9);
  } else if (type == "noise") {
    t.kind = TextureKind::Noise;
    onlyKeys(j, {"type", "scale", "seed", "low", "high"}, where);
    t.a = number(j, "scale", 16.0, where, 1e-9, 1e9);
    t.seed = uint64_t(number(j, "seed", 1.0, where, 0, 1e15));
  } else if (type == "constant") {
    t.kind = TextureKind::Constant;
    onlyKeys(j, {"type", "value"}, where);
    t.low = t.high = number(j, "value", 1.0, where);
  } else {
    throw InputError(where + ".type: unknown texture '" + type + "' (step, checker, stripes, disk, gauss, noise, constant)");
  }
  t.prepare();
  return t;
}

Mask parseMask(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a mask needs a string \"type\"");
  Mask m;
  const std::string type = j["type"].get<std::string>();
  if (type == "disk") {
    m.kind = MaskKind::Disk;
    onlyKeys(j, {"type", "cx", "cy", "r"}, where);
    m.a = number(j, "cx", 0.5, where);
    m.b = number(j, "cy", 0.5, where);
    m.c = number(j, "r", 0.2, where, 0.0, 1e9);
  } else if (type == "box") {
    m.kind = MaskKind::Box;
    onlyKeys(j, {"type", "x0", "y0", "x1", "y1"}, where);
    m.a = number(j, "x0", 0.25, where);
    m.b = number(j, "y0", 0.25, where);
    m.c = number(j, "x1", 0.75, where);
    m.d = number(j, "y1", 0.75, where);
  } else if (type == "step") {
    m.kind = MaskKind::Step;
    onlyKeys(j, {"type", "angle", "offset"}, where);
    m.a = number(j, "angle", 0.0, where) * M_PI / 180.0;
    m.b = number(j, "offset", 0.5, where);
  } else {
    throw InputError(where + ".type: unknown mask '" + type + "' (disk, box, step)");
  }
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
  onlyKeys(j, {"camera", "effects", "cards", "background"}, source);
  if (!j.contains("camera")) throw InputError(source + ": key \"camera\" is required");
  const json& cam = j["camera"];
  const std::string cw = source + ": camera";
  onlyKeys(cam, {"width", "height", "focus", "aperture", "lens", "shutter"}, cw);
  s.camera_.width = int(number(cam, "width", 64, cw, 1, 16384));
  s.camera_.height = int(number(cam, "height", 48, cw, 1, 16384));
  if (cam.contains("width") && !cam["width"].is_number_integer()) throw InputError(cw + ".width: must be an integer");
  if (cam.contains("height") && !cam["height"].is_number_integer()) throw InputError(cw + ".height: must be an integer");
  if (!cam.contains("focus")) throw InputError(cw + ".focus: is required");
  s.camera_.focus = number(cam, "focus", 1, cw, 1e-12, 1e12);
  if (cam["focus"].get<double>() <= 0) throw InputError(cw + ".focus: must be > 0");
  s.camera_.aperture = number(cam, "aperture", 0, cw);
  if (s.camera_.aperture < 0) throw InputError(cw + ".aperture: must be >= 0 (0 is a pinhole)");
  if (cam.contains("lens")) {
    const json& lens = cam["lens"];
    if (!lens.is_string() || (lens != "square" && lens != "disk"))
      throw InputError(cw + ".lens: must be \"square\" or \"disk\"");
    s.camera_.lens = lens == "disk" ? LensShape::Disk : LensShape::Square;
  }
  if (cam.contains("shutter")) {
    const json& sh = cam["shutter"];
    if (!sh.is_array() || sh.size() != 2 || !sh[0].is_number() || !sh[1].is_number() || sh[1].get<double>() < sh[0].get<double>())
      throw InputError(cw + ".shutter: must be [open, close] with close >= open");
    s.camera_.shutterOpen = sh[0].get<double>();
    s.camera_.shutterClose = sh[1].get<double>();
  }
  s.background_ = number(j, "background", 0.0, source);
  if (!j.contains("effects") || !j["effects"].is_array() || j["effects"].empty())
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
  if (!j.contains("cards") || !j["cards"].is_array() || j["cards"].empty())
    throw InputError(source + ": cards: must be a non-empty array");
  for (std::size_t i = 0; i < j["cards"].size(); ++i) {
    const json& c = j["cards"][i];
    const std::string where = source + ": cards[" + std::to_string(i) + "]";
    onlyKeys(c, {"name", "depth", "texture", "mask", "velocity"}, where);
    Card card;
    card.name = c.contains("name") && c["name"].is_string() ? c["name"].get<std::string>() : "card" + std::to_string(i);
    if (!c.contains("depth")) throw InputError(where + ".depth: is required");
    if (!c["depth"].is_number()) throw InputError(where + ".depth: must be a number");
    card.depth = c["depth"].get<double>();
    if (!(card.depth > 0)) throw InputError(where + ".depth: must be > 0");
    if (!c.contains("texture")) throw InputError(where + ".texture: is required");
    card.texture = parseTexture(c["texture"], where + ".texture");
    if (c.contains("mask") && !c["mask"].is_null()) card.mask = parseMask(c["mask"], where + ".mask");
    if (c.contains("velocity")) {
      const json& v = c["velocity"];
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        throw InputError(where + ".velocity: must be [vx, vy]");
      card.vx = v[0].get<double>();
      card.vy = v[1].get<double>();
    }
    s.cards_.push_back(card);
  }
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
