#include "scenes/pixel_integrand.h"

#include <mutex>
#include <sstream>

#include "core/error.h"
#include "integrands/numeric_coefficients.h"

namespace anisamp {

namespace {

class PixelIntegrand final : public Integrand {
 public:
  PixelIntegrand(std::shared_ptr<const Scene> scene, int px, int py, int grid, int super, std::string label)
      : scene_(std::move(scene)), px_(px), py_(py), label_(std::move(label)) {
    const int d = scene_->dims();
    options_.grid = grid ? grid : (d <= 2 ? 256 : (d <= 4 ? 32 : 12));
    options_.supersample = super ? super : (d <= 2 ? 4 : 2);
  }
  std::string describe() const override {
    if (!label_.empty()) return label_;
    std::ostringstream os;
    os << "scene:" << scene_->source() << ",px=" << px_ << ",py=" << py_ << " (axes";
    for (const auto& a : scene_->axes()) os << " " << a;
    os << ")";
    return os.str();
  }
  int dims() const override { return scene_->dims(); }
  double eval(const double* x) const override { return scene_->radiance(px_, py_, x); }
  double integral() const override { return table().mean(); }
  double integralOfSquare() const override { return table().meanSquare(); }
  bool closedForm() const override { return false; }
  Complex coefficient(const int* nu) const override { return table().at(nu); }
  int coefficientRadius() const override { return table().radius(); }

 private:
  const NumericCoefficients& table() const {
    std::call_once(once_, [&] { table_ = std::make_unique<NumericCoefficients>(*this, options_); });
    return *table_;
  }
  std::shared_ptr<const Scene> scene_;
  int px_, py_;
  std::string label_;
  NumericCoefficientOptions options_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<NumericCoefficients> table_;
};

}  // namespace

std::unique_ptr<Integrand> makePixelIntegrand(std::shared_ptr<const Scene> scene, int px, int py, int grid,
                                              int supersample, std::string label) {
  if (px < 0 || py < 0 || px >= scene->camera().width || py >= scene->camera().height)
    throw InputError(scene->source() + ": pixel (" + std::to_string(px) + ", " + std::to_string(py) +
                     ") is outside the " + std::to_string(scene->camera().width) + " x " +
                     std::to_string(scene->camera().height) + " image");
  return std::make_unique<PixelIntegrand>(std::move(scene), px, py, grid, supersample, std::move(label));
}

void registerSceneIntegrands() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerIntegrand({"scene", "2, 4, 5", "pixel (px, py) of a scene file, over its declared effects",
                       "FILE px py grid super", createSceneIntegrand});
    registerIntegrand({"pixel", "2, 4",
                       "a defocus pixel without a scene file: pixel box x lens (square or disk), no wrapping",
                       "s=0.5 lens=square tex=checker tex.KEY | mask=step mask.KEY s1=1 front=constant front.KEY | d=4 "
                       "grid super",
                       createPixelSpecIntegrand});
  });
}

std::unique_ptr<Integrand> createSceneIntegrand(const ParamSet& p) {
  const std::string file = p.getString("file", "");
  if (file.empty()) throw InputError(p.context() + ": give the scene file: scene:FILE,px=X,py=Y");
  auto scene = std::make_shared<const Scene>(Scene::load(file));
  return makePixelIntegrand(scene, int(p.getInt("px", 0, 0, 1 << 20)), int(p.getInt("py", 0, 0, 1 << 20)),
                            int(p.getInt("grid", 0, 0, 4096)), int(p.getInt("super", 0, 0, 64)));
}

}  // namespace anisamp
