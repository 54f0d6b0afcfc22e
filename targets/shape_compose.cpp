// Composition of shapes: {"type": "min" | "union" | "max" | "sum", "shapes": [...],
// "weights": [...] (sum only)}. min/union: T = the smallest child T (the union of their zero
// regions), W = the largest child W; max: T = the largest T, W = the largest W; sum: T and W the
// weighted means of the children's. Zones are the children's, in order.
#include "targets/shapes.h"

namespace anisamp {

namespace {
class Composed final : public Shape {
 public:
  Composed(std::string op, std::vector<std::unique_ptr<Shape>> children, std::vector<double> weights)
      : op_(std::move(op)), children_(std::move(children)), weights_(std::move(weights)) {}
  std::string kind() const override { return op_; }
  ShapeValue at(double a, double b, double unit) const override {
    ShapeValue out{op_ == "max" ? 0.0 : (op_ == "sum" ? 0.0 : 1e300), 0.0};
    double total = 0;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      const ShapeValue v = children_[i]->at(a, b, unit);
      if (op_ == "sum") {
        out.power += weights_[i] * v.power;
        out.weight += weights_[i] * v.weight;
        total += weights_[i];
      } else {
        out.power = op_ == "max" ? std::max(out.power, v.power) : std::min(out.power, v.power);
        out.weight = std::max(out.weight, v.weight);
      }
    }
    if (op_ == "sum" && total > 0) {
      out.power /= total;
      out.weight /= total;
    }
    return out;
  }
  std::vector<Zone> zones() const override {
    std::vector<Zone> z;
    for (const auto& c : children_)
      for (const auto& zone : c->zones()) z.push_back(zone);
    return z;
  }
  int zoneOf(double a, double b, double unit) const override {
    int offset = 0;
    for (const auto& c : children_) {
      const int z = c->zoneOf(a, b, unit);
      if (z >= 0) return offset + z;
      offset += int(c->zones().size());
    }
    return -1;
  }
  double extent() const override {
    double e = 0;
    for (const auto& c : children_) e = std::max(e, c->extent());
    return e;
  }
  int minimumGridRadius() const override {
    int r = 0;
    for (const auto& c : children_) r = std::max(r, c->minimumGridRadius());
    return r;
  }

 private:
  std::string op_;
  std::vector<std::unique_ptr<Shape>> children_;
  std::vector<double> weights_;
};
}  // namespace

std::unique_ptr<Shape> makeComposedShape(JsonKeys& k, const ShapeContext& c) {
  const std::string op = c.type == "union" ? "min" : c.type;
  const nlohmann::json& list = k.raw("shapes");
  if (!list.is_array() || list.empty())
    throw InputError(k.where() + ".\"shapes\": must be a non-empty array of shapes");
  std::vector<std::unique_ptr<Shape>> children;
  for (std::size_t i = 0; i < list.size(); ++i)
    children.push_back(parseShape(list[i], k.where() + ".shapes[" + std::to_string(i) + "]", c.baseDir, c.depth + 1));
  std::vector<double> weights(children.size(), 1.0);
  if (op == "sum" && k.has("weights")) {
    const nlohmann::json& w = k.raw("weights");
    if (!w.is_array() || w.size() != children.size())
      throw InputError(k.where() + ".\"weights\": must be an array with one weight per shape");
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (!w[i].is_number() || w[i].get<double>() < 0)
        throw InputError(k.where() + ".\"weights\"[" + std::to_string(i) + "]: must be a number >= 0");
      weights[i] = w[i].get<double>();
    }
  }
  k.done();
  return std::make_unique<Composed>(op, std::move(children), weights);
}

std::unique_ptr<Shape> parseShape(const nlohmann::json& j, const std::string& where, const std::string& baseDir,
                                  int depth) {
  if (depth > kMaxShapeNesting)
    throw InputError(where + ": shapes nest more than " +
                     std::to_string(kMaxShapeNesting) + " deep");
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(where + ": a shape needs a string key \"type\"");
  const std::string type = j["type"].get<std::string>();
  const ShapeEntry& e = findShapeEntry(type, false, where, 2);
  JsonKeys k(j, where, &e.keys);
  return e.make(k, ShapeContext{type, baseDir, depth, 2});
}

}  // namespace anisamp
