// image: T and W read from OpenEXR images in the spectrum image convention (io/image_io.h: side
// 2R+1, DC at the centre, first axis horizontal, second axis up), so a spectrum written by
// `anisamp spectrum -o` can serve as a target. Frequencies outside the image get T = 1, W = 0.
// Keys: power (EXR path, required), weight (EXR path; default W = 1 inside the image), relative
// to the target file's directory.
#include "io/image_io.h"
#include "targets/shapes.h"

namespace anisamp {

namespace {
class ImageShape final : public Shape {
 public:
  ImageShape(GrayImage power, GrayImage weight, bool hasWeight)
      : power_(std::move(power)), weight_(std::move(weight)), hasWeight_(hasWeight) {}
  std::string kind() const override { return "image"; }
  ShapeValue at(double a, double b, double) const override {
    const int R = power_.width / 2;
    const int col = int(std::lround(a)) + R, row = R - int(std::lround(b));
    if (col < 0 || row < 0 || col >= power_.width || row >= power_.height) return {1.0, 0.0};
    return {std::max(0.0, double(power_.at(col, row))), hasWeight_ ? std::max(0.0, double(weight_.at(col, row))) : 1.0};
  }
  double extent() const override { return 0.0; }
  int minimumGridRadius() const override { return power_.width / 2; }

 private:
  GrayImage power_, weight_;
  bool hasWeight_;
};
}  // namespace

std::unique_ptr<Shape> makeImageShape(JsonKeys& k, const ShapeContext& c) {
  auto resolve = [&](const std::string& p) { return p.empty() || p[0] == '/' ? p : c.baseDir + "/" + p; };
  const std::string powerPath = resolve(k.text("power", ""));
  if (powerPath.empty()) throw InputError(k.where() + ": key \"power\" (an EXR path) is required");
  GrayImage power = readExr(powerPath);
  if (power.width != power.height || power.width % 2 == 0)
    throw InputError(powerPath + ": a target image must be square with odd side 2R+1");
  const std::string weightPath = resolve(k.text("weight", ""));
  GrayImage weight;
  if (!weightPath.empty()) {
    weight = readExr(weightPath);
    if (weight.width != power.width || weight.height != power.height)
      throw InputError(weightPath + ": weight image size differs from the power image");
  }
  k.done();
  return std::make_unique<ImageShape>(std::move(power), std::move(weight), !weightPath.empty());
}

}  // namespace anisamp
