#include "scenes/render.h"

#include <omp.h>

#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "samplers/randomization.h"
#include "samplers/sampler.h"
#include "variance/variance.h"

namespace anisamp {

RenderResult renderScene(const Scene& scene, const RenderOptions& o) {
  const int W = scene.camera().width, H = scene.camera().height, d = scene.dims();
  if (o.spp < 1) throw InputError("--spp must be at least 1");
  if (o.oracleShear && !scene.has(Effect::Defocus))
    throw InputError("--shear oracle: the scene declares no defocus, there is nothing to shear");
  if (o.oracleShear && (d != 4 && d != 2))
    throw InputError("--shear oracle: shearing needs the (x,y,u,v) or (u,v)-free 4D/2D pixel integrand");
  auto plain = makeSamplerFromSpec(o.sampler);
  plain->validate(o.spp, d);
  std::vector<PixelOracle> oracle;
  if (o.oracleShear) oracle = runOracle(scene);
  RenderResult r;
  r.width = W;
  r.height = H;
  r.mean.assign(std::size_t(W) * H, 0.0);
  r.variance.assign(std::size_t(W) * H, 0.0);
  std::size_t done = 0;
#pragma omp parallel
  {
    std::vector<double> pts(o.spp * d);
    std::vector<double> est(o.trials);
#pragma omp for schedule(dynamic, 8)
    for (int p = 0; p < W * H; ++p) {
      const int px = p % W, py = p / W;
      std::unique_ptr<Sampler> own;
      const Sampler* sampler = plain.get();
      if (o.oracleShear && oracle[p].kind != PixelClass::None) {
        std::ostringstream spec;
        spec.precision(17);
        spec << "shear=" << oracle[p].shear() << ",randomize=cp,base=" << o.sampler.substr(0, o.sampler.find(':'));
        ParamSet ps = ParamSet::parse(spec.str(), "sampler sheared");
        if (o.sampler.find(':') != std::string::npos) {
          // Forward the base sampler's keys (base.KEY).
          std::stringstream ks(o.sampler.substr(o.sampler.find(':') + 1));
          std::string item;
          while (std::getline(ks, item, ',')) {
            const std::size_t eq = item.find('=');
            if (eq != std::string::npos) ps.set("base." + item.substr(0, eq), item.substr(eq + 1));
          }
        }
        own = makeSampler("sheared", ps);
        sampler = own.get();
      }
      for (std::size_t t = 0; t < o.trials; ++t) {
        const uint64_t seed = deriveSeed(deriveSeed(o.seed, uint64_t(p)), t);
        sampler->generate(o.spp, d, seed, pts.data());
        if (sampler == plain.get()) cranleyPattersonShift(pts.data(), o.spp, d, deriveSeed(seed, 0xc9));
        double sum = 0;
        for (std::size_t k = 0; k < o.spp; ++k) sum += scene.radiance(px, py, &pts[k * d]);
        est[t] = sum / double(o.spp);
      }
      const double mean = compensatedSum(est) / double(o.trials);
      double ss = 0;
      for (double e : est) ss += (e - mean) * (e - mean);
      r.mean[p] = mean;
      r.variance[p] = o.trials > 1 ? ss / double(o.trials - 1) : 0.0;
      if (o.progress && omp_get_thread_num() == 0) {
        std::size_t finished;
#pragma omp atomic capture
        finished = ++done;
        o.progress(double(finished) / double(W * H));
      } else {
#pragma omp atomic
        ++done;
      }
    }
  }
  return r;
}

}  // namespace anisamp
