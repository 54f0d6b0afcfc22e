#include "spectra/spectrum.h"

#include "core/memory_budget.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "spectra/direct.h"
#include "core/params.h"

namespace anisamp {

std::string toString(SpectrumMethod m) {
  switch (m) {
    case SpectrumMethod::Auto: return "auto";
    case SpectrumMethod::Direct: return "direct";
    case SpectrumMethod::Nufft: return "nufft";
  }
  return "auto";
}

SpectrumMethod parseSpectrumMethod(const std::string& s) {
  if (s == "auto") return SpectrumMethod::Auto;
  if (s == "direct") return SpectrumMethod::Direct;
  if (s == "nufft") return SpectrumMethod::Nufft;
  throw InputError("method: '" + s + "' is not one of auto, direct, nufft", "method");
}

std::size_t DenseSpectrum::index(const int* nu) const {
  std::size_t idx = 0, stride = 1;
  for (std::size_t j = 0; j < axes.size(); ++j) {
    idx += std::size_t(nu[j] + radius) * stride;
    stride *= std::size_t(side());
  }
  return idx;
}

std::vector<double> gridInNumpyOrder(const std::vector<double>& grid, int k, int radius) {
  const std::size_t side = std::size_t(2 * radius + 1);
  std::vector<double> c(grid.size());
  for (std::size_t m = 0; m < c.size(); ++m) {
    std::size_t rest = m, idx = 0;
    for (int j = 0; j < k; ++j) {
      const std::size_t i = rest % side;
      rest /= side;
      std::size_t stride = 1;
      for (int t = j + 1; t < k; ++t) stride *= side;
      idx += i * stride;
    }
    c[idx] = grid[m];
  }
  return c;
}

std::vector<int> parseProjection(const std::string& proj, int d) {
  if (proj == "all") {
    std::vector<int> a(d);
    for (int j = 0; j < d; ++j) a[j] = j;
    return a;
  }
  static const std::string names = "xyuvt";
  if (proj.size() < 2 || proj.size() > names.size())
    throw InputError("proj: '" + proj + "' is not a projection (xy, uv, xu, yv, xyuv, ... or all)", "proj");
  std::vector<int> a;
  for (char c : proj) {
    const std::size_t j = names.find(c);
    if (j == std::string::npos || std::find(a.begin(), a.end(), int(j)) != a.end())
      throw InputError("proj: '" + proj + "' is not a projection (xy, uv, xu, yv, xyuv, ... or all)", "proj");
    if (int(j) >= d)
      throw InputError("proj " + proj + ": axis '" + names[j] + "' (dim " + std::to_string(j) +
                       ") does not exist in " + std::to_string(d) + "D points", "proj");
    a.push_back(int(j));
  }
  return a;
}

std::string projectionLabel(const std::vector<int>& axes, int d) {
  static const std::string names = "xyuvt";
  std::string s;
  for (int a : axes) {
    if (d <= int(names.size()) && a >= 0 && a < d) {
      s += names[a];
    } else {
      if (!s.empty()) s += ",";
      s += std::to_string(a);
    }
  }
  return s;
}

std::vector<int> parseAxes(const std::string& text, int d) {
  std::vector<int> a;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int64_t v;
    if (!parseInt64(item, v) || v < 0 || v >= d)
      throw InputError("axes: '" + item + "' is not an axis of " + std::to_string(d) +
                       "D points (0.." + std::to_string(d - 1) + ")", "axes");
    for (int b : a)
      if (b == v) throw InputError("axes: axis " + item + " is repeated", "axes");
    a.push_back(int(v));
  }
  if (a.empty()) throw InputError("axes: no axes given", "axes");
  return a;
}

SpectrumMethod chooseMethod(std::size_t n, int k, std::size_t modes, double eps) {
  if (k > 4 || eps < 1e-12) return SpectrumMethod::Direct;  // beyond what nufft delivers
  // Cost model fitted to bench/spectrum_bench on the reference machine (docs/performance.md):
  // direct ~ 1 ns per point-frequency pair; nufft ~ spreading w^k per point plus an FFT of the
  // upsampled grid.
  const EsKernel kernel = esKernelFor(std::max(eps, 1e-12), 2.0);
  const double direct = double(n) * double(modes) * 1.0e-9;
  const double fine = double(modes) * std::pow(2.0, k);
  const double nufft = double(n) * std::pow(double(kernel.width), k) * 4e-9 +
                       fine * std::log2(fine + 2.0) * 2e-9 + 2e-3;
  return nufft < direct ? SpectrumMethod::Nufft : SpectrumMethod::Direct;
}

void fourierSumsDense(const double* coords, std::size_t n, int k, int radius,
                      SpectrumMethod method, const NufftOptions& nufft, Complex* out) {
  std::vector<int> modes(k, 2 * radius + 1);
  std::size_t total = 1;
  for (int m : modes) total *= std::size_t(m);
  if (method == SpectrumMethod::Auto) method = chooseMethod(n, k, total, nufft.eps);
  if (method == SpectrumMethod::Direct) {
    directDenseSums(coords, n, k, modes, out);
  } else {
    NufftOptions sized = nufft;
    if (sized.pointsHint == 0) sized.pointsHint = n;
    NufftPlan plan(k, modes, sized);
    plan.setPoints(coords, n);
    plan.type1(static_cast<const double*>(nullptr), out);
  }
}

DenseSpectrum computeDenseSpectrum(const PointSet& points, const std::vector<int>& axes,
                                   int radius, const SpectrumOptions& options) {
  if (points.empty()) throw InputError("spectrum: no points");
  if (radius < 0) throw InputError("res: the frequency radius must be >= 0", "res");
  const int k = int(axes.size());
  DenseSpectrum spec;
  spec.axes = axes;
  spec.radius = radius;
  spec.sets = points.sets();
  spec.points = points.points();
  std::size_t total = 1;
  for (int j = 0; j < k; ++j) {
    if (double(total) * spec.side() > 1e15) throw InputError("res: grid is far too large", "res");
    total *= std::size_t(spec.side());
  }
  SpectrumMethod method = options.method;
  if (method == SpectrumMethod::Auto) method = chooseMethod(points.points(), k, total, options.nufft.eps);
  if (method == SpectrumMethod::Nufft && k > 4)
    throw InputError("method: nufft supports 1 to 4 axes; method direct computes " + std::to_string(k), "method");
  NufftOptions nufft = options.nufft;
  if (nufft.pointsHint == 0) nufft.pointsHint = points.points();
  // Working memory: power (8 B) + one complex sum (16 B) per mode, plus nufft's upsampled grid.
  double bytes = double(total) * 24.0;
  if (method == SpectrumMethod::Nufft)
    bytes += double(total) * std::pow(chooseUpsampling(k, std::vector<int>(k, spec.side()), nufft), k) * 16.0 * 2.0;
  const std::size_t memoryLimit = options.memoryLimit ? options.memoryLimit : memoryLimitBytes();
  if (bytes > double(memoryLimit)) {
    std::ostringstream os;
    os << "res " << radius << ": a dense " << k << "D spectrum grid of side " << spec.side() << " (" << total
       << " frequencies) needs about " << bytes / double(1 << 30) << " GiB, more than the "
       << double(memoryLimit) / double(1 << 30)
       << " GiB this process may use (ANISAMP_MEMORY_LIMIT_MB sets it); use a smaller res, a 2D projection, or a "
          "frequency list";
    throw InputError(os.str(), "res");
  }
  spec.method = method;
  spec.power.assign(total, 0.0);
  std::vector<Complex> sums(total);
  std::vector<double> coords(points.points() * k);
  std::unique_ptr<NufftPlan> plan;
  if (method == SpectrumMethod::Nufft) {
    plan = std::make_unique<NufftPlan>(k, std::vector<int>(k, spec.side()), nufft);
    spec.eps = options.nufft.eps;
    spec.kernelWidth = plan->kernel().width;
  }
  for (std::size_t s = 0; s < points.sets(); ++s) {
    const double* set = points.set(s);
    for (std::size_t p = 0; p < points.points(); ++p)
      for (int j = 0; j < k; ++j) coords[p * k + j] = set[p * points.dims() + axes[j]];
    if (plan) {
      plan->setPoints(coords.data(), points.points());
      plan->type1(static_cast<const double*>(nullptr), sums.data());
    } else {
      auto rowProgress = [&](double f) {
        if (options.progress) options.progress((double(s) + f) / double(points.sets()));
      };
      directDenseSums(coords.data(), points.points(), k, std::vector<int>(k, spec.side()),
                      sums.data(), options.progress ? rowProgress : std::function<void(double)>());
    }
    const double invN = 1.0 / double(points.points());
    for (std::size_t m = 0; m < total; ++m) spec.power[m] += std::norm(sums[m]) * invN;
    if (options.progress) options.progress(double(s + 1) / double(points.sets()));
  }
  for (double& p : spec.power) p /= double(points.sets());
  return spec;
}

std::vector<double> computeSpectrumAt(const PointSet& points, const std::vector<int>& freqs) {
  const int d = int(points.dims());
  if (freqs.size() % d != 0) throw InputError("spectrum: frequency list is not m x d");
  const std::size_t m = freqs.size() / d;
  std::vector<double> power(m, 0.0);
  std::vector<Complex> sums(m);
  for (std::size_t s = 0; s < points.sets(); ++s) {
    directListSums(points.set(s), points.points(), d, freqs, sums.data());
    for (std::size_t i = 0; i < m; ++i) power[i] += std::norm(sums[i]) / double(points.points());
  }
  for (double& p : power) p /= double(points.sets());
  return power;
}

}  // namespace anisamp
