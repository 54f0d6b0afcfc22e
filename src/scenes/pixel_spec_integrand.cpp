// pixel: a defocus pixel integrand given by a spec alone, no scene file: the non-periodic
// integrands of the evaluation battery (a pixel box times a lens aperture, nothing wraps).
//   pixel:s=0.5,lens=square,tex=checker,tex.scale=4            one card at slope s
//   pixel:s=0.25,tex=checker,mask=step,mask.offset=0.5,s1=1   a masked front card at slope s1
//                                                              (texture front, constant 0) over it
//   pixel:d=2,tex=gauss                                       the pixel alone (in focus, 2D: x, y)
// The pixel is the whole card window: card coordinates c = (x, y) + s U with U the lens position
// (square: u - 1/2, v - 1/2; disk: the concentric map onto a disk of diameter 1), so the texture
// is read on [0,1)^2 widened by |s| / 2 each side, and s is the slope in sample coordinates, as
// in scene.h (a camera of one pixel, focus 1, aperture 1: a card at depth 1 / (1 + s)).
// Texture and mask keys are the scene file's (scene.h); the scene parser checks them.
#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "scenes/pixel_integrand.h"

namespace anisamp {

namespace {

nlohmann::json componentJson(const ParamSet& p, const std::string& key, const std::string& fallback) {
  nlohmann::json j = {{"type", p.getString(key, fallback)}};
  const ParamSet nested = p.extractPrefixed(key, p.context() + " " + key);
  for (const auto& [k, v] : nested.entries()) {
    double value;
    if (!parseDouble(v, value)) throw InputError(p.context() + ": key '" + key + "." + k + "' must be a number");
    j[k] = value;
  }
  return j;
}

void appendComponent(std::ostringstream& os, const std::string& key, const nlohmann::json& j) {
  os << "," << key << "=" << j["type"].get<std::string>();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "type") os << "," << key << "." << it.key() << "=" << it->get<double>();
}

double depthOfSlope(double s) { return 1.0 / (1.0 + s); }  // (F/d - 1) A W = s for F = A = W = 1

}  // namespace

namespace {

// The one-pixel scene a `pixel:` spec gives (keys checked; the scene parser checks the texture
// and mask keys), its dimension, the slopes and lens it was built from (so that separablePixel
// reads the spec once, here), and the label describe() returns.
struct PixelSpecScene {
  int d = 4;
  double s = 0;       // the back card's slope
  double s1 = 0;      // the front card's slope (only with a mask)
  std::string lens;   // "square" or "disk"
  nlohmann::json scene;
  std::string label;
};

PixelSpecScene pixelSpecScene(const ParamSet& p) {
  const int d = int(p.getInt("d", 4, 2, 4));
  if (d == 3) throw InputError(p.context() + ": key 'd' must be 2 (pixel) or 4 (pixel and lens)");
  const double s = p.getDouble("s", d == 4 ? 0.5 : 0.0, -0.999, 1e6);
  if (d == 2 && s != 0) throw InputError(p.context() + ": key 's' needs d=4 (a 2D pixel has no lens)");
  const std::string lens = p.getChoice("lens", "square", {"square", "disk"});
  if (d == 2 && p.has("lens")) throw InputError(p.context() + ": key 'lens' needs d=4");
  const nlohmann::json texture = componentJson(p, "tex", "checker");
  std::ostringstream label;
  label << "pixel:d=" << d;
  if (d == 4) label << ",s=" << s << ",lens=" << lens;
  appendComponent(label, "tex", texture);
  double s1 = 0;
  nlohmann::json cards = nlohmann::json::array();
  cards.push_back({{"name", "back"}, {"depth", depthOfSlope(s)}, {"texture", texture}});
  if (p.has("mask")) {
    if (d == 2) throw InputError(p.context() + ": key 'mask' needs d=4 (an occluder is a second depth)");
    s1 = p.getDouble("s1", 1.0, -0.999, 1e6);
    if (!(s1 > s)) throw InputError(p.context() + ": key 's1' must exceed 's': the masked card is in front");
    const nlohmann::json mask = componentJson(p, "mask", "step");
    nlohmann::json front = componentJson(p, "front", "constant");
    if (front["type"] == "constant" && !front.contains("value")) front["value"] = 0.0;
    label << ",s1=" << s1;
    appendComponent(label, "mask", mask);
    appendComponent(label, "front", front);
    cards.push_back({{"name", "front"}, {"depth", depthOfSlope(s1)}, {"texture", front}, {"mask", mask}});
  } else {
    for (const char* key : {"s1", "front"})
      if (p.has(key)) throw InputError(p.context() + ": key '" + key + "' needs 'mask' (the front card's mask)");
  }
  nlohmann::json camera = {{"width", 1}, {"height", 1}, {"focus", 1.0}, {"aperture", 1.0}, {"lens", lens}};
  nlohmann::json effects = d == 4 ? nlohmann::json::array({"pixel", "defocus"}) : nlohmann::json::array({"pixel"});
  return {d, s, s1, lens, {{"camera", camera}, {"effects", effects}, {"cards", cards}}, label.str()};
}

}  // namespace

std::unique_ptr<Integrand> createPixelSpecIntegrand(const ParamSet& p) {
  const PixelSpecScene spec = pixelSpecScene(p);
  auto parsed = std::make_shared<const Scene>(Scene::parse(spec.scene.dump(), p.context()));
  return makePixelIntegrand(parsed, 0, 0, int(p.getInt("grid", 0, 0, 4096)), int(p.getInt("super", 0, 0, 64)),
                            spec.label);
}

SeparablePixel separablePixel(const std::string& spec) {
  const ComponentSpec c = parseComponentSpec(spec, "integrand");
  const ParamSet& p = c.params;
  const std::string why = "owen variance: " + spec + " is not a separable pixel (a pixel: spec, d=4, lens=square, "
                          "tex=checker or tex=gauss; a front card only with a step mask whose edge runs along x or y "
                          "and a constant radiance at the texture's rest level): ";
  if (c.name != "pixel") throw InputError(why + "not a pixel: spec");
  // The scene as the integrand builds it (keys checked there and by the scene parser).
  const PixelSpecScene built = pixelSpecScene(p);
  if (built.d != 4) throw InputError(why + "d is not 4");
  if (built.lens != "square") throw InputError(why + "a disk lens couples x and y");
  const double s = built.s;
  const Scene scene = Scene::parse(built.scene.dump(), p.context());
  const Texture& t = scene.cards().back().texture;  // the back card (cards sort by depth)
  SeparablePixel out;
  if (t.kind == TextureKind::Checker) {
    // low where floor(a cx) + floor(a cy) is even: (low + high)/2 + (low - high)/2 sq(cx) sq(cy).
    const double a = t.a, dx = t.dx, dy = t.dy;
    const auto sq = [a](double x) { return (int64_t(std::floor(x * a)) & 1) == 0 ? 1.0 : -1.0; };
    out.offset = 0.5 * (t.low + t.high);
    out.scale = 0.5 * (t.low - t.high);
    out.xu.value = [sq, s, dx](double x, double u) { return sq(x + s * (u - 0.5) - dx); };
    out.yv.value = [sq, s, dy](double y, double v) { return sq(y + s * (v - 0.5) - dy); };
  } else if (t.kind == TextureKind::Gauss) {
    const double cx = t.a + t.dx, cy = t.b + t.dy, k = 0.5 / (t.c * t.c);
    out.offset = t.low;
    out.scale = t.high - t.low;
    out.xu.value = [cx, k, s](double x, double u) { const double e = x + s * (u - 0.5) - cx; return std::exp(-e * e * k); };
    out.yv.value = [cy, k, s](double y, double v) { const double e = y + s * (v - 0.5) - cy; return std::exp(-e * e * k); };
  } else {
    throw InputError(why + "its texture (" + std::string(t.name()) + ") is not a product of x and y");
  }
  if (scene.cards().size() == 2) {
    // An occluder: f = front where the mask covers, the texture elsewhere. With front = offset,
    // f = offset + scale (1 - m) g h, still one product when the mask m reads one card axis.
    const Card& front = scene.cards().front();
    if (front.mask.kind != MaskKind::Step)
      throw InputError(why + "its mask (" + std::string(front.mask.name()) + ") is not a straight edge");
    if (front.texture.kind != TextureKind::Constant || std::abs(front.texture.low - out.offset) > 1e-12 * (1 + std::abs(out.offset)))
      throw InputError(why + "the front card's radiance is not the constant " + std::to_string(out.offset) +
                       " (the texture's rest level), so the occluder is a sum of two products");
    const double s1 = built.s1;
    const Mask mask = front.mask;
    constexpr double kAxisAligned = 1e-12;  // |sin| or |cos| of the edge's normal angle
    if (std::abs(std::sin(mask.a)) < kAxisAligned) {  // the edge runs along y: the mask reads the card's x
      const auto g = out.xu.value;
      out.xu.value = [g, mask, s1](double x, double u) { return mask.covers(x + s1 * (u - 0.5), 0.0) ? 0.0 : g(x, u); };
    } else if (std::abs(std::cos(mask.a)) < kAxisAligned) {  // along x: it reads the card's y
      const auto h = out.yv.value;
      out.yv.value = [h, mask, s1](double y, double v) { return mask.covers(0.0, y + s1 * (v - 0.5)) ? 0.0 : h(y, v); };
    } else {
      throw InputError(why + "the mask's edge (angle " + std::to_string(mask.a * 180 / M_PI) + " degrees) couples x and y");
    }
  }
  return out;
}

}  // namespace anisamp
