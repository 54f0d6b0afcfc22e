// Declared keys (core/params.h ParamDecl): every component's declarations are what it reads, so
// listings, generated flags and error messages cannot drift from the code.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>
#include <string>

#include "core/error.h"
#include "core/params.h"
#include "integrands/integrand.h"
#include "samplers/sampler.h"
#include "scenes/pixel_integrand.h"
#include "scenes/scene.h"
#include "targets/shapes.h"
#include "targets/target.h"
#include "variance/variance.h"
#include "test_util.h"

using namespace anisamp;

namespace {

const ParamDecls kDecls = {{"radius", "[0,1]", "0.75", "a radius", true},
                           {"mode", "a|b", "a", "a choice", false},
                           {"inner.*", "V", "", "keys of a nested component", false},
                           {"t", "slope", "s", "defaults to another key", false}};

ParamSet declared(const std::string& text) {
  ParamSet p = ParamSet::parse(text, "thing");
  p.declare(kDecls);
  return p;
}

}  // namespace

TEST(DeclaredKeys, ReadingAnUndeclaredKeyIsAProgramError) {
  ParamSet p = declared("");
  EXPECT_THROW(p.getDouble("radiuss", 0.75), InternalError);
  EXPECT_THROW(p.extractPrefixed("outer", "outer"), InternalError);
  EXPECT_NO_THROW(p.extractPrefixed("inner", "inner"));
  EXPECT_NO_THROW(p.getDouble("radius", 0.75));
}

TEST(DeclaredKeys, AGetterWhoseDefaultOrChoicesContradictTheDeclarationIsAProgramError) {
  ParamSet p = declared("");
  EXPECT_THROW(p.getDouble("radius", 0.5), InternalError);
  EXPECT_THROW(p.getInt("radius", 1), InternalError);
  EXPECT_THROW(p.getChoice("mode", "b", {"a", "b"}), InternalError);
  EXPECT_THROW(p.getChoice("mode", "a", {"a", "b", "c"}), InternalError);
  EXPECT_EQ(p.getChoice("mode", "a", {"a", "b"}), "a");
  // A default that names another key is not a number: any numeric fallback agrees with it.
  EXPECT_EQ(p.getDouble("t", 0.25), 0.25);
}

TEST(DeclaredKeys, AnUnknownKeyIsAnInputErrorThatNamesTheDeclaredKeys) {
  ParamSet p = declared("radius=0.5,radiuss=0.5");
  p.getDouble("radius", 0.75);
  try {
    p.checkAllUsed();
    FAIL() << "an unknown key passed";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'radiuss'"), std::string::npos) << what;
    EXPECT_NE(what.find("radius, mode, inner.*, t"), std::string::npos) << what;
  }
}

TEST(DeclaredKeys, DescriptionListsKeysValuesAndDefaults) {
  EXPECT_EQ(describeParams(kDecls), "radius=[0,1] (0.75), mode=a|b (a), inner.*=V, t=slope (s)");
  EXPECT_EQ(findParamDecl(kDecls, "inner.r"), &kDecls[2]);
  EXPECT_EQ(findParamDecl(kDecls, "inner"), nullptr);
  EXPECT_EQ(findParamDecl(kDecls, "innerx"), nullptr);
}

TEST(DeclaredKeys, PositionalFirstItemFillsTheNamedKey) {
  const ComponentSpec c = parseComponentSpec("scene:a.json,px=3", "integrand", "file");
  EXPECT_EQ(c.name, "scene");
  EXPECT_EQ(c.params.getString("file", ""), "a.json");
  EXPECT_EQ(c.params.getInt("px", 0), 3);
  // Without a positional key a bare item stays an error.
  EXPECT_THROW(parseComponentSpec("scene:a.json", "integrand"), InputError);
}

// Every sampler, built with its defaults and with each of its declared choice keys set to each
// value, reads only keys it declares with the defaults it declares (InternalError otherwise).
TEST(DeclaredKeys, EverySamplerReadsWhatItDeclares) {
  for (const auto& e : samplerRegistry()) {
    const std::string required = e.name == "sheared" ? "shear=0.5" : "";
    SCOPED_TRACE(e.name);
    EXPECT_NO_THROW(makeSampler(e.name, ParamSet::parse(required, e.name)));
    std::set<std::string> keys;
    for (const auto& k : e.keys) {
      EXPECT_TRUE(keys.insert(k.key).second) << "declared twice: " << k.key;
      EXPECT_FALSE(k.help.empty()) << k.key;
      if (k.values.find('|') == std::string::npos || k.key.find('*') != std::string::npos) continue;
      std::size_t start = 0;
      while (start <= k.values.size()) {
        const std::size_t bar = k.values.find('|', start);
        const std::string value = k.values.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
        ParamSet p = ParamSet::parse(required, e.name);
        p.set(k.key, value);
        EXPECT_NO_THROW(makeSampler(e.name, p)) << k.key << "=" << value;
        if (bar == std::string::npos) break;
        start = bar + 1;
      }
    }
  }
}

TEST(DeclaredKeys, EveryIntegrandReadsWhatItDeclares) {
  registerSceneIntegrands();
  const std::string scene = std::string(ANISAMP_SOURCE_DIR) + "/scenes/dof-occluder.json";
  for (const auto& e : integrandRegistry()) {
    SCOPED_TRACE(e.name);
    std::set<std::string> keys;
    for (const auto& k : e.keys) {
      EXPECT_TRUE(keys.insert(k.key).second) << "declared twice: " << k.key;
      EXPECT_FALSE(k.help.empty()) << k.key;
    }
    const std::string spec = e.name == "scene" ? "scene:" + scene : e.name;
    EXPECT_NO_THROW(makeIntegrand(spec)) << spec;
  }
  // The keys that other keys switch on, read with them.
  for (const std::string spec : {"box:d=1,a=0.1,b=0.2", "gauss:sx=0.05,sy=0.07,angle=10", "lightfield:d=4,s=0.5,t=0.25",
                                 "pixel:s=0.5,lens=disk,mask=step,s1=1.5,front=constant,front.value=1",
                                 "occluder:d=4,grid=64,super=2", "embed:axes=uv,g=gauss,g.sigma=0.1"})
    EXPECT_NO_THROW(makeIntegrand(spec)) << spec;
}

// Every shape type parses with each declared key given its declared default where it has a
// plain one (so a declared key the factory never reads is an unknown-key error here).
TEST(DeclaredKeys, EveryTargetShapeReadsWhatItDeclares) {
  for (const auto& e : shapeRegistry()) {
    SCOPED_TRACE(e.type);
    if (e.type == "image") continue;  // needs EXR files: TargetShapes' image tests read them
    nlohmann::json shape = {{"type", e.type}};
    const bool composed = e.keys.front().key == "shapes";
    if (composed) shape["shapes"] = nlohmann::json::array({{{"type", "blue"}}, {{"type", "jitter"}}});
    if (e.type == "sum") shape["weights"] = {1.0, 2.0};
    bool slopes = false;
    for (const auto& k : e.keys) {
      double v;
      if (k.key == "dmin" || k.key == "dmax" || k.key == "focus" || k.key == "scale") continue;  // the depth form
      if (k.key == "smin") slopes = true;
      if (parseDouble(k.fallback, v)) shape[k.key] = v;
    }
    if (slopes) shape["smax"] = 0.5;
    const std::string axes = e.makeJoint ? "xyuv" : (slopes ? "xu" : "xy");
    const nlohmann::json target = {{"dims", 4}, {"projections", {{{"axes", axes}, {"shape", shape}}}}};
    EXPECT_NO_THROW(parseTarget(target.dump(), "t.json", ".")) << target.dump();
  }
  // The depth form of a slope range reads its four keys.
  const nlohmann::json depths = {{"type", "wedge"}, {"dmin", 0.5}, {"dmax", 2.0}, {"focus", 1.0}, {"scale", 2.0}};
  EXPECT_NO_THROW(parseTarget(nlohmann::json({{"dims", 4}, {"projections", {{{"axes", "xu"}, {"shape", depths}}}}}).dump(),
                              "t.json", "."));
}

TEST(DeclaredKeys, EverySceneTextureAndMaskReadsWhatItDeclares) {
  auto sceneWith = [](const nlohmann::json& texture, const nlohmann::json& mask) {
    nlohmann::json card = {{"depth", 2.0}, {"texture", texture}};
    if (!mask.is_null()) card["mask"] = mask;
    return nlohmann::json({{"camera", {{"focus", 1.0}, {"aperture", 0.1}}}, {"effects", {"pixel", "defocus"}},
                           {"cards", {card}}}).dump();
  };
  auto withDefaults = [](const SceneComponentEntry& e) {
    nlohmann::json j = {{"type", e.type}};
    for (const auto& k : e.keys) {
      double v;
      if (parseDouble(k.fallback, v)) j[k.key] = v;
    }
    return j;
  };
  for (const auto& e : sceneTextureKinds()) {
    SCOPED_TRACE(e.type);
    EXPECT_NO_THROW(Scene::parse(sceneWith(withDefaults(e), nullptr), "s.json"));
  }
  for (const auto& e : sceneMaskKinds()) {
    SCOPED_TRACE(e.type);
    EXPECT_NO_THROW(Scene::parse(sceneWith({{"type", "constant"}}, withDefaults(e)), "s.json"));
  }
  // An unknown texture key names the declared ones.
  try {
    Scene::parse(sceneWith({{"type", "checker"}, {"scales", 4}}, nullptr), "s.json");
    FAIL() << "an unknown texture key passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"scales\" (it takes: scale, low, high, dx, dy)"), std::string::npos) << e.what();
  }
}

// The listings print the declarations, and the sampler flags are the flagged declarations.
TEST(DeclaredKeys, ListingsAndSamplerFlagsComeFromTheDeclarations) {
  std::string out;
  ASSERT_EQ(0, test::runAnisamp("sample --list", &out));
  for (const auto& e : samplerRegistry())
    if (!e.keys.empty()) {
      EXPECT_NE(out.find("[" + describeParams(e.keys) + "]"), std::string::npos) << e.name;
    }
  ASSERT_EQ(0, test::runAnisamp("variance --list-integrands", &out));
  registerSceneIntegrands();
  for (const auto& e : integrandRegistry())
    EXPECT_NE(out.find("[" + describeParams(e.keys) + "]"), std::string::npos) << e.name;
  ASSERT_EQ(0, test::runAnisamp("target --list-shapes", &out));
  for (const auto& e : shapeRegistry())
    EXPECT_NE(out.find("[" + describeParams(e.keys) + "]"), std::string::npos) << e.type;
  ASSERT_EQ(0, test::runAnisamp("scene " + std::string(ANISAMP_SOURCE_DIR) + "/scenes/dof-occluder.json --help", &out));
  for (const auto* kinds : {&sceneTextureKinds(), &sceneMaskKinds()})
    for (const auto& e : *kinds) EXPECT_NE(out.find("[" + describeParams(e.keys) + "]"), std::string::npos) << e.type;
  for (const std::string command : {"sample", "spectrum"}) {
    ASSERT_EQ(0, test::runAnisamp(command + " --help", &out));
    for (const auto& e : samplerRegistry())
      for (const auto& k : e.keys)
        if (k.flag) {
          EXPECT_NE(out.find("  --" + k.key + " "), std::string::npos) << command << ": --" << k.key;
        }
  }
  // A flag value reaches the sampler as its key: --radius is poisson's radius.
  std::string a, b;
  ASSERT_EQ(0, test::runAnisamp("sample poisson -n 64 --radius 0.5", &a));
  ASSERT_EQ(0, test::runAnisamp("sample poisson:radius=0.5 -n 64", &b));
  EXPECT_EQ(a, b);
  EXPECT_EQ(2, test::runAnisamp("sample poisson -n 64 --radius 2", &out)) << out;
  EXPECT_NE(out.find("key 'radius'"), std::string::npos) << out;
}

// Library errors name the key (InputError::key) and never a flag; the CLI prints the key as
// the flag of the same name.
TEST(DeclaredKeys, LibraryErrorsNameKeysAndTheCliPrintsThemAsFlags) {
  try {
    parseVarianceRandomization("sideways");
    FAIL() << "a bad randomization passed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "randomize");
    EXPECT_EQ(std::string(e.what()).rfind("randomize: 'sideways'", 0), 0u) << e.what();
  }
  std::string out;
  EXPECT_EQ(2, test::runAnisamp("variance --sampler random -n 16 --integrand disk --randomize sideways", &out));
  EXPECT_NE(out.find("error: --randomize: 'sideways'"), std::string::npos) << out;
  const std::string dir = test::freshTempDir();
  ASSERT_EQ(0, test::runAnisamp("sample random -n 16 -o " + dir + "/p.txt", &out)) << out;
  EXPECT_EQ(2, test::runAnisamp("spectrum " + dir + "/p.txt --proj zz -o " + dir + "/s.exr", &out));
  EXPECT_NE(out.find("error: --proj: 'zz'"), std::string::npos) << out;
}
