#include "evaluation/exact_panel.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "integrands/integrand.h"
#include "scenes/pixel_integrand.h"
#include "spectra/spectrum.h"

namespace anisamp {

namespace {

// AXES of "AXES=INTEGRAND": letters x y u v t (axes 0..4) or indices "0,2".
std::vector<int> factorAxes(const std::string& text, int d, const std::string& spec) {
  static const std::string letters = "xyuvt";
  if (text.find_first_not_of(letters) != std::string::npos) return parseAxes(text, d);
  std::vector<int> axes;
  for (char c : text) {
    const int axis = int(letters.find(c));
    if (axis >= d)
      throw InputError("factor " + spec + ": axis '" + std::string(1, c) + "' is not one of the " + std::to_string(d) +
                       " dimensions");
    axes.push_back(axis);
  }
  return axes;
}

}  // namespace

ProductEnergies ProductIntegrand::energies(int d) const {
  ProductEnergies p = productEnergies(factors, d);
  for (double& e : p.energy) e *= scale2;
  p.aboveLevels *= scale2;
  return p;
}

namespace {

// What a product's specs are read into: a pixel's two plane factors, or a registry integrand
// on its axes (`text` its spec, for sharing one computation between factors that repeat it).
struct FactorReader {
  std::function<void(const SeparablePixel&)> pixel;
  std::function<void(const std::vector<int>& axes, const Integrand& g, const std::string& text)> factor;
};

// The specs read, checked and labelled, each factor handed to `read` (none when empty).
ProductIntegrand readProduct(const std::vector<std::string>& specs, int d,
                             const std::function<void(double, const std::string&)>& progress, const FactorReader& read) {
  if (specs.empty()) throw InputError("product integrand: no factors given");
  ProductIntegrand p;
  for (const std::string& spec : specs) {
    if (progress) progress(double(p.labels.size()) / double(specs.size()), spec);
    if (spec.rfind("pixel:", 0) == 0) {
      if (specs.size() != 1)
        throw InputError("product integrand: " + spec + " covers all four axes; give it alone, not with other factors");
      if (d != 4) throw InputError("product integrand: " + spec + " is 4D (x, y, u, v), not " + std::to_string(d) + "D");
      const SeparablePixel pixel = separablePixel(spec);
      if (read.pixel) read.pixel(pixel);
      p.scale2 = pixel.scale * pixel.scale;
      p.labels.push_back(spec);
      continue;
    }
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("factor '" + spec + "': expected AXES=INTEGRAND (e.g. xu=lightfield:tex=gauss,s=0.5) or pixel:...");
    const std::vector<int> axes = factorAxes(spec.substr(0, eq), d, spec);
    const auto integrand = makeIntegrand(spec.substr(eq + 1));
    if (read.factor) read.factor(axes, *integrand, spec.substr(eq + 1));
    p.labels.push_back(projectionLabel(axes, d) + "=" + integrand->describe());
  }
  return p;
}

// A factor whose integrand an earlier factor of the same arity already computed: that one's
// result on the new axes (a texture pair such as xu=T, yv=T is integrated once; its fine
// square is most of a panel term's time). Integrals depend on the integrand, not its axes.
template <typename Result>
struct RepeatedFactors {
  std::map<std::string, std::size_t> computed;  // integrand text -> index of its first result
  template <typename Compute>
  void add(std::vector<Result>& results, const std::vector<int>& axes, const std::string& text, Compute compute) {
    const auto same = computed.find(text);
    if (same != computed.end() && results[same->second].axes.size() == axes.size()) {
      Result copy = results[same->second];
      copy.axes = axes;
      results.push_back(std::move(copy));
    } else {
      computed[text] = results.size();
      results.push_back(compute());
    }
  }
};

}  // namespace

ProductIntegrand productIntegrand(const std::vector<std::string>& specs, int d, int levels,
                                  const std::function<void(double, const std::string&)>& progress, const DeepLevels& deep) {
  std::vector<HaarEnergies> factors;
  RepeatedFactors<HaarEnergies> repeated;
  FactorReader read;
  read.pixel = [&](const SeparablePixel& pixel) {
    factors.push_back(haarEnergies(pixel.xu, 0, 2, levels, deep));
    factors.push_back(haarEnergies(pixel.yv, 1, 3, levels, deep));
  };
  read.factor = [&](const std::vector<int>& axes, const Integrand& g, const std::string& text) {
    repeated.add(factors, axes, text, [&] { return haarEnergies(g, axes, levels, deep); });
  };
  ProductIntegrand p = readProduct(specs, d, progress, read);
  p.factors = std::move(factors);
  return p;
}

std::vector<std::string> productIntegrandLabels(const std::vector<std::string>& specs, int d) {
  return readProduct(specs, d, {}, {}).labels;
}

DyadicProduct dyadicProduct(const std::vector<std::string>& specs, int d, int levels,
                            const std::function<void(double, const std::string&)>& progress) {
  DyadicProduct product;
  RepeatedFactors<DyadicAutocorrelation> repeated;
  FactorReader read;
  read.pixel = [&](const SeparablePixel& pixel) {
    product.factors.push_back(dyadicAutocorrelation(pixel.xu, 0, 2, levels));
    product.factors.push_back(dyadicAutocorrelation(pixel.yv, 1, 3, levels));
  };
  read.factor = [&](const std::vector<int>& axes, const Integrand& g, const std::string& text) {
    repeated.add(product.factors, axes, text, [&] { return dyadicAutocorrelation(g, axes, levels); });
  };
  product.scale2 = readProduct(specs, d, progress, read).scale2;
  // The factors' axes partition the dimensions: a missing axis is a spec error, not a constant.
  unsigned used = 0;
  for (const DyadicAutocorrelation& c : product.factors)
    for (int a : c.axes) {
      if (used & (1u << a)) throw InputError("product integrand: two factors read axis " + std::to_string(a) + ": not a partition");
      used |= 1u << a;
    }
  for (int a = 0; a < d; ++a)
    if (!(used & (1u << a))) throw InputError("product integrand: no factor reads axis " + std::to_string(a));
  return product;
}

namespace {

// Version 1 files (before deep energies) have no known flags: every entry known.
constexpr char kEnergiesMagicV1[] = "anisamp product energies 1\n";
constexpr char kEnergiesMagic[] = "anisamp product energies 2\n";
static_assert(sizeof kEnergiesMagicV1 == sizeof kEnergiesMagic, "one magic length");

std::string joinedSpecs(const std::vector<std::string>& specs, int d, int levels, const DeepLevels& deep) {
  std::string key = "d=" + std::to_string(d) + " levels=" + std::to_string(levels);
  if (deep.enabled()) key += " deep=" + std::to_string(deep.levels) + " strip=" + std::to_string(deep.strip);
  for (const std::string& s : specs) key += "\n" + s;
  return key;
}

// The cache's layout: magic, key length and key, dims, levels, count, energies, aboveLevels,
// then (version 2) the number of known flags (0 or count) and the flags.
bool readEnergies(const std::string& path, const std::string& key, ProductEnergies& p) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string magic(sizeof(kEnergiesMagic) - 1, '\0');
  uint64_t keyLength = 0, count = 0;
  if (!in.read(&magic[0], std::streamsize(magic.size())) || (magic != kEnergiesMagic && magic != kEnergiesMagicV1)) return false;
  const bool hasFlags = magic == kEnergiesMagic;
  if (!in.read(reinterpret_cast<char*>(&keyLength), sizeof keyLength) || keyLength != key.size()) return false;
  std::string stored(keyLength, '\0');
  if (!in.read(&stored[0], std::streamsize(keyLength)) || stored != key) return false;
  int32_t dims = 0, levels = 0;
  in.read(reinterpret_cast<char*>(&dims), sizeof dims);
  in.read(reinterpret_cast<char*>(&levels), sizeof levels);
  in.read(reinterpret_cast<char*>(&count), sizeof count);
  if (!in || count > (uint64_t(1) << 32)) return false;
  p.dims = dims;
  p.levels = levels;
  p.energy.resize(count);
  in.read(reinterpret_cast<char*>(p.energy.data()), std::streamsize(count * sizeof(double)));
  in.read(reinterpret_cast<char*>(&p.aboveLevels), sizeof p.aboveLevels);
  p.known.clear();
  if (hasFlags) {
    uint64_t flags = 0;
    if (!in.read(reinterpret_cast<char*>(&flags), sizeof flags) || (flags != 0 && flags != count)) return false;
    p.known.resize(flags);
    in.read(reinterpret_cast<char*>(p.known.data()), std::streamsize(flags));
  }
  return bool(in);
}

void writeEnergies(const std::string& path, const std::string& key, const ProductEnergies& p) {
  std::ostringstream out;
  const uint64_t keyLength = key.size(), count = p.energy.size();
  const int32_t dims = p.dims, levels = p.levels;
  out.write(kEnergiesMagic, sizeof(kEnergiesMagic) - 1);
  out.write(reinterpret_cast<const char*>(&keyLength), sizeof keyLength);
  out.write(key.data(), std::streamsize(key.size()));
  out.write(reinterpret_cast<const char*>(&dims), sizeof dims);
  out.write(reinterpret_cast<const char*>(&levels), sizeof levels);
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  out.write(reinterpret_cast<const char*>(p.energy.data()), std::streamsize(count * sizeof(double)));
  out.write(reinterpret_cast<const char*>(&p.aboveLevels), sizeof p.aboveLevels);
  const uint64_t flags = p.known.size();
  out.write(reinterpret_cast<const char*>(&flags), sizeof flags);
  out.write(reinterpret_cast<const char*>(p.known.data()), std::streamsize(flags));
  writeFileAtomically(path, out.str());
}

}  // namespace

ProductEnergies cachedProductEnergies(const std::vector<std::string>& specs, int d, int levels, const std::string& cacheDir,
                                      const DeepLevels& deep, const std::function<void(double, const std::string&)>& progress) {
  if (cacheDir.empty()) return productIntegrand(specs, d, levels, progress, deep).energies(d);
  const std::string key = joinedSpecs(specs, d, levels, deep);
  std::ostringstream name;
  name << std::hex << std::hash<std::string>{}(key);
  std::error_code ec;
  std::filesystem::create_directories(cacheDir, ec);
  if (ec) throw InputError("energies cache " + cacheDir + ": cannot create the directory (" + ec.message() + ")");
  const std::string path = cacheDir + "/energies-d" + std::to_string(d) + "-l" + std::to_string(levels) +
                           (deep.enabled() ? "-deep" + std::to_string(deep.levels) + "x" + std::to_string(deep.strip) : "") +
                           "-" + name.str() + ".bin";
  ProductEnergies p;
  if (readEnergies(path, key, p)) return p;
  p = productIntegrand(specs, d, levels, progress, deep).energies(d);
  writeEnergies(path, key, p);
  return p;
}

DeepLevels deepLevelsForNet(int m) {
  if (m <= kPlaneSquareLevels) return {};
  const int levels = std::max(m, 16);
  return {levels, std::min(kPlaneSquareLevels, levels - kPlaneSquareLevels + 2)};
}

ProductEnergies netProductEnergies(const std::vector<std::string>& specs, int d, int m, const std::string& cacheDir,
                                   const std::function<void(double, const std::string&)>& progress) {
  const DeepLevels deep = deepLevelsForNet(m);
  const ProductEnergies all = cachedProductEnergies(specs, d, std::min(m, kPlaneSquareLevels), cacheDir, deep, progress);
  return all.levels == m ? all : truncatedProductEnergies(all, m);
}

bool ExactPanelTerm::inWedge() const { return group == "wedge-periodic" || group == "wedge-pixel" || group == "occluder"; }

const std::vector<ExactPanelTerm>& exactDefocusPanel() {
  static const std::vector<ExactPanelTerm> panel = [] {
    const std::string gauss = "gauss,tex.sigma=0.12", box = "box,tex.a=0.3,tex.b=0.7", step = "step,tex.c=0.43";
    const std::string constant = "cosine:k=1;0,a=0,c=1";
    const auto lf = [](const std::string& tex, const std::string& s) { return "lightfield:tex=" + tex + ",s=" + s; };
    const auto pair = [&](const std::string& group, const std::string& label, const std::string& tex, const std::string& s) {
      return ExactPanelTerm{group, label, {"xu=" + lf(tex, s), "yv=" + lf(tex, s)}};
    };
    return std::vector<ExactPanelTerm>{
        pair("wedge-periodic", "gauss s=0.625", gauss, "0.625"),
        pair("wedge-periodic", "box s=0.625", box, "0.625"),
        {"wedge-periodic", "step/gauss s=0.6/-0.35", {"xu=" + lf(step, "0.6"), "yv=" + lf(gauss, "-0.35")}},
        pair("wedge-periodic", "gauss s=0.25", gauss, "0.25"),
        pair("wedge-periodic", "box s=1", box, "1"),
        pair("outside-wedge", "box s=2.5", box, "2.5"),
        pair("outside-wedge", "gauss s=2.5", gauss, "2.5"),
        pair("in-focus", "box s=0", box, "0"),
        pair("in-focus", "gauss s=0", gauss, "0"),
        {"xy-only", "gauss on xy", {"xy=gauss:d=2,sigma=0.1", "uv=" + constant}},
        {"uv-only", "disk on uv", {"xy=" + constant, "uv=disk:d=2,r=0.3"}},
        {"wedge-pixel", "pixel checker s=0.625", {"pixel:s=0.625,tex=checker,tex.scale=5"}},
        {"wedge-pixel", "pixel blob s=0.625", {"pixel:s=0.625,tex=gauss,tex.sigma=0.15"}},
        {"wedge-pixel", "pixel checker s=1", {"pixel:s=1,tex=checker,tex.scale=5"}},
        {"outside-wedge", "pixel checker s=2.5", {"pixel:s=2.5,tex=checker,tex.scale=5"}},
        {"outside-wedge", "pixel blob s=0.0625", {"pixel:s=0.0625,tex=gauss,tex.sigma=0.15"}},
    };
  }();
  return panel;
}

const std::vector<ExactPanelTerm>& exactOccluderTerms() {
  static const std::vector<ExactPanelTerm> terms = {
      {"occluder", "occluder checker s=0.25/1 edge in xu",
       {"pixel:s=0.25,tex=checker,tex.scale=5,mask=step,mask.offset=0.5,s1=1,front.value=0.5"}},
      {"occluder", "occluder blob s=0.25/1 edge in xu", {"pixel:s=0.25,tex=gauss,tex.sigma=0.15,mask=step,mask.offset=0.5,s1=1"}},
      {"occluder", "occluder blob s=0.25/1 edge in yv",
       {"pixel:s=0.25,tex=gauss,tex.sigma=0.15,mask=step,mask.angle=90,mask.offset=0.4,s1=1"}},
  };
  return terms;
}

}  // namespace anisamp
