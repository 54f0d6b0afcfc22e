// The Python module `anisamp` (pybind11): the library's API for notebooks, numpy arrays in and
// out. A front end beside the CLI, on the same calls, so a seed gives the same points, spectra
// and variances here as on the command line (tests/python/test_anisamp.py checks it against the
// CLI). Point sets are arrays of shape (sets, n, d), float64, C order: PointSet's own layout,
// returned without a copy (the array owns the moved buffer).
//
// Errors: InputError (bad input) -> ValueError, Interrupted -> KeyboardInterrupt, anything else
// -> RuntimeError; the message is the library's, naming the file, key or value.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/point_set.h"
#include "evaluation/report.h"
#include "integrands/integrand.h"
#include "io/point_io.h"
#include "optimizers/design.h"
#include "optimizers/optimize_job.h"
#include "samplers/sampler.h"
#include "scenes/pixel_integrand.h"
#include "scenes/render.h"
#include "spectra/profiles.h"
#include "spectra/spectrum.h"
#include "targets/metrics.h"
#include "targets/shapes.h"
#include "targets/target.h"
#include "variance/variance.h"
#include "variance/variance_run.h"

namespace py = pybind11;

namespace anisamp {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A vector as a numpy array of `shape` that owns it (no copy).
Array ownedArray(std::vector<double>&& values, const std::vector<py::ssize_t>& shape) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return Array(shape, owned->data(), free);
}

Array toArray(PointSet&& ps) {
  const std::vector<py::ssize_t> shape = {py::ssize_t(ps.sets()), py::ssize_t(ps.points()), py::ssize_t(ps.dims())};
  return ownedArray(std::move(ps.data()), shape);
}

// (sets, n, d) or (n, d) (one set) -> PointSet; ValueError for other shapes or coordinates
// outside [0, 1).
PointSet toPointSet(const Array& a) {
  if (a.ndim() != 2 && a.ndim() != 3)
    throw InputError("points: an array of shape (sets, n, d) or (n, d), got " + std::to_string(a.ndim()) + " axes");
  const std::size_t sets = a.ndim() == 3 ? std::size_t(a.shape(0)) : 1;
  const std::size_t n = std::size_t(a.shape(a.ndim() - 2)), d = std::size_t(a.shape(a.ndim() - 1));
  PointSet ps(sets, n, d);
  const double* src = a.data();
  for (std::size_t i = 0; i < ps.data().size(); ++i) {
    if (!(src[i] >= 0.0 && src[i] < 1.0))
      throw InputError("points: coordinate " + std::to_string(i) + " is " + std::to_string(src[i]) +
                       ", outside the unit torus [0, 1)");
    ps.data()[i] = src[i];
  }
  return ps;
}

std::vector<int> axesFor(const std::string& proj, int d) { return parseProjection(proj, d); }

SpectrumOptions spectrumOptions(const std::string& method, double eps) {
  SpectrumOptions so;
  so.method = parseSpectrumMethod(method);
  so.nufft.eps = eps;
  so.nufft.planning = FftPlanning::Estimate;
  return so;
}

py::dict shellsDict(const std::vector<Shell>& shells) {
  std::vector<double> radius, mean, anisotropy, count;
  for (const Shell& s : shells) {
    radius.push_back(s.radius);
    mean.push_back(s.mean);
    anisotropy.push_back(s.anisotropyDb);
    count.push_back(double(s.count));
  }
  py::dict d;
  d["radius"] = py::array(py::cast(radius));
  d["mean"] = py::array(py::cast(mean));
  d["anisotropy_db"] = py::array(py::cast(anisotropy));
  d["count"] = py::array(py::cast(count));
  return d;
}

// The optimizer's progress as a Python callback (called with the GIL; nothing when none given).
std::function<void(const ProgressInfo&)> progressToPython(const std::function<void(py::dict)>& progress) {
  return [progress](const ProgressInfo& p) {
    if (!progress) return;
    py::gil_scoped_acquire acquire;
    progress(py::dict(py::arg("set") = p.set, py::arg("sets") = p.sets, py::arg("iteration") = p.iteration,
                      py::arg("iterations") = p.iterations, py::arg("loss") = p.loss,
                      py::arg("zero_mean") = p.zeroMean, py::arg("elapsed") = p.elapsed));
  };
}

// Ctrl-C in a notebook or shell: Python's handler sets a flag that only Python code sees; the
// optimizer asks for it here, at its round boundaries (once seen, it stays stopped).
std::function<bool()> pythonInterrupted() {
  auto stop = std::make_shared<std::atomic<bool>>(false);
  return [stop] {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      *stop = true;
    }
    return stop->load();
  };
}

py::object fromJson(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

VarianceRequest varianceRequest(const std::string& integrand, const std::string& methods, const std::string& randomize,
                                std::size_t trials, int cones) {
  VarianceRequest r;
  r.integrand = integrand;
  r.methods = methods;
  r.randomize = randomize;
  r.trials = trials;
  r.cones = cones;
  return r;
}


}  // namespace
}  // namespace anisamp

PYBIND11_MODULE(anisamp, m) {
  using namespace anisamp;
  m.doc() = "anisamp: design Monte Carlo sample patterns by their Fourier power spectra (the C++ library's API)";
  m.attr("__version__") = ANISAMP_VERSION;
  registerSceneIntegrands();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("samplers", [] {
    py::list out;
    for (const auto& s : samplerRegistry())
      out.append(py::dict(py::arg("name") = s.name, py::arg("dims") = s.dims, py::arg("points") = s.validN,
                          py::arg("description") = s.summary, py::arg("options") = describeParams(s.keys)));
    return out;
  }, "The registered samplers: name, dimensions, valid N, description and keys of each (`anisamp sample --list`).");

  m.def("integrands", [] {
    registerSceneIntegrands();
    py::list out;
    for (const auto& e : integrandRegistry())
      out.append(py::dict(py::arg("name") = e.name, py::arg("dims") = e.dims, py::arg("description") = e.summary,
                          py::arg("keys") = describeParams(e.keys)));
    return out;
  }, "The registered integrands: name, dimensions, description and keys of each (`anisamp variance --list-integrands`).");

  m.def("shapes", [] {
    py::list out;
    for (const auto& e : shapeRegistry())
      out.append(py::dict(py::arg("type") = e.type, py::arg("joint") = e.makeJoint != nullptr,
                          py::arg("description") = e.summary, py::arg("keys") = describeParams(e.keys)));
    return out;
  }, "The target shape types: type, whether joint, description and keys of each (`anisamp target --list-shapes`).");

  m.def("sample", [](const std::string& spec, std::size_t n, int d, std::size_t sets, uint64_t seed) {
    auto sampler = makeSamplerFromSpec(spec);
    const int dims = d > 0 ? d : sampler->defaultDimension();
    PointSet ps;
    {
      py::gil_scoped_release release;
      ps = generatePointSet(*sampler, n, dims, sets, seed);
    }
    return toArray(std::move(ps));
  }, py::arg("spec"), py::arg("n"), py::arg("d") = 0, py::arg("sets") = 1, py::arg("seed") = 1,
     "Realizations of a sampler spec NAME[:KEY=V,...] as an array (sets, n, d); the same points as "
     "`anisamp sample SPEC -n N -d D -m SETS -s SEED`. d = 0: the sampler's natural dimension.");

  m.def("read_points", [](const std::string& path) { return toArray(readPointSet(path)); }, py::arg("path"),
        "A point file (.txt, .bin, .npy) as an array (sets, n, d).");
  m.def("write_points", [](const std::string& path, const Array& points, const std::string& headerType) {
    WriteOptions o;
    o.header.valueType = headerType;
    writePointSet(path, toPointSet(points), o);
  }, py::arg("path"), py::arg("points"), py::arg("header_type") = "float",
     "Writes points (sets, n, d) atomically in the format the extension names (.txt .bin .npy .h).");

  m.def("spectrum", [](const Array& points, const std::string& proj, int radius, const std::string& method, double eps) {
    const PointSet ps = toPointSet(points);
    const std::vector<int> axes = axesFor(proj, int(ps.dims()));
    DenseSpectrum s;
    {
      py::gil_scoped_release release;
      s = computeDenseSpectrum(ps, axes, radius, spectrumOptions(method, eps));
    }
    const int k = int(axes.size());
    std::vector<py::ssize_t> shape(std::size_t(k), py::ssize_t(s.side()));
    return ownedArray(gridInNumpyOrder(s.power, k, s.radius), shape);
  }, py::arg("points"), py::arg("proj") = "xy", py::arg("radius") = 64, py::arg("method") = "auto",
     py::arg("eps") = 1e-6,
     "The expected power spectrum (mean periodogram over the sets, white noise = 1) of a projection on "
     "-R..R per axis, indexed A[nu_0 + R][nu_1 + R]...; the values `anisamp spectrum` writes.");

  m.def("spectrum_at", [](const Array& points, const std::vector<std::vector<int>>& frequencies) {
    const PointSet ps = toPointSet(points);
    std::vector<int> flat;
    for (const auto& f : frequencies) {
      if (f.size() != ps.dims())
        throw InputError("spectrum_at: every frequency needs " + std::to_string(ps.dims()) + " components");
      flat.insert(flat.end(), f.begin(), f.end());
    }
    std::vector<double> p;
    {
      py::gil_scoped_release release;
      p = computeSpectrumAt(ps, flat);
    }
    return ownedArray(std::move(p), {py::ssize_t(frequencies.size())});
  }, py::arg("points"), py::arg("frequencies"),
     "Exact expected power at a list of d-dimensional integer frequencies (direct sums).");

  m.def("radial_profile", [](const Array& points, const std::string& proj, int radius, double shellWidth) {
    const PointSet ps = toPointSet(points);
    const DenseSpectrum s = computeDenseSpectrum(ps, axesFor(proj, int(ps.dims())), radius, spectrumOptions("auto", 1e-6));
    return shellsDict(radialProfile(s, shellWidth));
  }, py::arg("points"), py::arg("proj") = "xy", py::arg("radius") = 64, py::arg("shell_width") = 1.0,
     "Radial mean power and anisotropy (dB; NaN where undefined) per shell of a 2D projection.");

  m.def("cone_profiles", [](const Array& points, const std::string& proj, int radius, int cones) {
    const PointSet ps = toPointSet(points);
    const DenseSpectrum s = computeDenseSpectrum(ps, axesFor(proj, int(ps.dims())), radius, spectrumOptions("auto", 1e-6));
    py::list out;
    for (const auto& c : coneProfiles(s, cones)) {
      py::dict d = shellsDict(c.shells);
      d["angle"] = c.angle;
      out.append(d);
    }
    return out;
  }, py::arg("points"), py::arg("proj") = "xy", py::arg("radius") = 64, py::arg("cones") = 16,
     "Mean power against radius in each of K directional cones over the half circle.");

  m.def("variance", [](const std::string& sampler, const std::string& integrand, std::size_t n, int d,
                       std::size_t sets, uint64_t seed, const std::string& methods, const std::string& randomize,
                       std::size_t trials, int cones) {
    const ComponentSpec spec = parseComponentSpec(sampler, "sampler");
    VarianceReport r;
    {
      py::gil_scoped_release release;
      r = runVarianceOnSampler(spec.name, spec.params, n, d, sets, seed,
                               varianceRequest(integrand, methods, randomize, trials, cones), {});
    }
    return fromJson(toJson(r));
  }, py::arg("sampler"), py::arg("integrand"), py::arg("n"), py::arg("d") = 0, py::arg("sets") = 16,
     py::arg("seed") = 1, py::arg("methods") = "all", py::arg("randomize") = "cp", py::arg("trials") = 1000,
     py::arg("cones") = 16,
     "Every variance method `anisamp variance --sampler` runs (exact identity with its remainder bound and "
     "standard error, cone formula, pair sum, empirical with its interval), planned the same way "
     "(randomize cp, base-cp, xor, owen or none), as the dict `--json` prints.");

  m.def("variance_of_sets", [](const Array& points, const std::string& integrand, const std::string& methods,
                               const std::string& randomize, std::size_t trials, int cones) {
    const PointSet ps = toPointSet(points);
    VarianceReport r;
    {
      py::gil_scoped_release release;
      r = runVarianceOnSets(ps, "array", varianceRequest(integrand, methods, randomize, trials, cones), {});
    }
    return fromJson(toJson(r));
  }, py::arg("points"), py::arg("integrand"), py::arg("methods") = "all", py::arg("randomize") = "cp",
     py::arg("trials") = 1000, py::arg("cones") = 16, "The same on fixed sets (as `anisamp variance FILE`).");

  m.def("empirical_variance", [](const std::string& sampler, const std::string& integrand, std::size_t n, int d,
                                 std::size_t trials, uint64_t seed, const std::string& randomize) {
    const ComponentSpec spec = parseComponentSpec(sampler, "sampler");
    VarianceReport r;
    {
      py::gil_scoped_release release;
      r = runVarianceOnSampler(spec.name, spec.params, n, d, 1, seed,
                               varianceRequest(integrand, "empirical", randomize, trials, 1), {});
    }
    return fromJson(toJson(r)["empirical"]);
  }, py::arg("sampler"), py::arg("integrand"), py::arg("n"), py::arg("d") = 0, py::arg("trials") = 1000,
     py::arg("seed") = 1, py::arg("randomize") = "cp",
     "The empirical method of `variance` alone: the variance of the Monte Carlo estimate over fresh "
     "realizations (seeded as `anisamp variance -s SEED`), its chi-square 95 % interval (ci95), the mean "
     "estimate and the trials; randomize cp, xor, owen or none, as `anisamp variance --randomize`.");

  m.def("empirical_variance_of_sets", [](const Array& points, const std::string& integrand, std::size_t trials,
                                         uint64_t seed, const std::string& randomize) {
    const PointSet ps = toPointSet(points);
    auto f = makeIntegrand(integrand);
    EmpiricalVariance e;
    {
      py::gil_scoped_release release;
      e = empiricalVarianceOfSets(ps, *f, trials, seed, parseVarianceRandomization(randomize));
    }
    return py::dict(py::arg("variance") = e.variance, py::arg("ci95") = py::make_tuple(e.ciLow, e.ciHigh),
                    py::arg("trials") = e.trials, py::arg("mean_estimate") = e.mean);
  }, py::arg("points"), py::arg("integrand"), py::arg("trials") = 1000, py::arg("seed") = kFileTrialSeed,
     py::arg("randomize") = "cp",
     "The same for fixed sets: trial t uses set t mod M with a fresh CP shift (the default seed is "
     "what `anisamp variance FILE` uses).");

  m.def("exact_variance", [](const Array& points, const std::string& integrand, int cones) {
    const PointSet ps = toPointSet(points);
    auto f = makeIntegrand(integrand);
    SpectralVarianceOptions o;
    o.everyComponent = cones > 0;
    SpectralVariance exact, cone;
    {
      py::gil_scoped_release release;
      const SpectralInputs in = convergedSpectralInputs(ps, *f, o);
      exact = exactVariance(in);
      if (cones > 0) cone = conesVariance(in, cones);
    }
    py::dict d;
    d["variance"] = exact.variance;
    d["standard_error"] = exact.standardError;
    d["remainder_bound"] = exact.truncationBound;
    d["converged"] = exact.converged;
    d["warning"] = exact.warning;
    if (cones > 0) d["cones"] = cone.variance;
    return d;
  }, py::arg("points"), py::arg("integrand"), py::arg("cones") = 0,
     "The variance identity (1/N)[sigma_f^2 + sum P_f (E[P_S] - 1)] of CP-rotated sets, over a "
     "frequency set grown until its remainder bound is below 1 % of the value; cones > 0 adds the "
     "anisotropic cone formula with K cones.");

  m.def("target", [](const std::string& nameOrPath, std::size_t n, int radius) {
    const Target t = loadTarget(nameOrPath);
    const RenderedTarget r = renderTarget(t, n, radius);
    py::dict out;
    for (const auto& p : r.projections) {
      const int k = p.axes();
      std::vector<py::ssize_t> shape(std::size_t(k), py::ssize_t(p.side()));
      py::dict d;
      d["axes"] = p.spec.axes;
      d["radius"] = p.radius;
      d["T"] = ownedArray(gridInNumpyOrder(p.power, k, p.radius), shape);
      d["W"] = ownedArray(gridInNumpyOrder(p.weight, k, p.radius), shape);
      out[py::str(p.spec.label)] = d;
    }
    return out;
  }, py::arg("target"), py::arg("n") = 4096, py::arg("radius") = 0,
     "A target (preset name or JSON file) rendered for n points: per projection label, its T and W "
     "grids (numpy order, as `anisamp target` writes them) and axes.");

  m.def("check", [](const Array& points, const std::string& target) {
    const PointSet ps = toPointSet(points);
    const Target t = loadTarget(target);
    MatchReport r;
    {
      py::gil_scoped_release release;
      r = matchPointSet(t, ps, spectrumOptions("auto", 1e-6));
    }
    const auto failures = checkAgainst(r, t.tolerances);
    py::list projections, fails;
    for (const auto& p : r.projections)
      projections.append(py::dict(py::arg("projection") = p.label, py::arg("l2") = p.l2,
                                  py::arg("zero_mean") = p.zeroMean, py::arg("zero_max") = p.zeroMax));
    for (const auto& f : failures)
      fails.append(py::dict(py::arg("projection") = f.projection, py::arg("metric") = f.metric,
                            py::arg("value") = f.value, py::arg("tolerance") = f.tolerance));
    return py::dict(py::arg("passes") = failures.empty(), py::arg("l2") = r.l2, py::arg("zero_mean") = r.zeroMean,
                    py::arg("projections") = projections, py::arg("failures") = fails);
  }, py::arg("points"), py::arg("target"),
     "The matching metrics of points against a target and whether they pass its tolerances (what "
     "`anisamp check --target` decides).");

  m.def("optimize", [](const Array& start, const std::string& target, int iterations, double eps,
                       const std::string& method, const std::function<void(py::dict)>& progress) {
    OptimizeSettings settings;
    settings.target = target;
    settings.iterations = iterations;
    settings.eps = eps;
    settings.method = method;
    OptimizeJob job(settings, toPointSet(start));
    // Made (and later destroyed) while this thread holds the GIL: they hold the Python callback.
    const auto report = progressToPython(progress);
    const auto interrupted = pythonInterrupted();
    bool finished = false;
    {
      py::gil_scoped_release release;
      finished = job.run(report, interrupted);
    }
    if (!finished) throw Interrupted("optimize: interrupted at a round boundary; the points so far are lost "
                                     "(use the CLI's --checkpoint for long runs)");
    job.finish();
    PointSet optimized = job.points();
    return toArray(std::move(optimized));
  }, py::arg("start"), py::arg("target"), py::arg("iterations") = 200, py::arg("eps") = 1e-3,
     py::arg("method") = "lbfgs", py::arg("progress") = nullptr,
     "Optimizes start points (sets, n, d) toward a target, as `anisamp optimize --init FILE` does (the same "
     "points bit for bit; nothing snapped); progress(dict) is called after every iteration "
     "(set, iteration, loss, zero_mean, elapsed). Ctrl-C stops at the next round boundary with "
     "KeyboardInterrupt.");

  m.def("design", [](std::size_t n, std::size_t sets, uint64_t seed, const std::string& target, int iterations,
                     const std::function<void(py::dict)>& progress) {
    DesignRequest r;
    r.points = n;
    r.sets = sets;
    r.seed = seed;
    r.target = target;
    r.iterations = iterations;
    const auto report = progressToPython(progress);  // with the GIL, as in optimize
    const auto interrupted = pythonInterrupted();
    PointSet tables;
    {
      py::gil_scoped_release release;
      tables = designTables(r, report, interrupted);
    }
    return toArray(std::move(tables));
  }, py::arg("n") = kDesignPoints, py::arg("sets") = 1, py::arg("seed") = 1, py::arg("target") = "dof-wedge-joint",
     py::arg("iterations") = 200, py::arg("progress") = nullptr,
     "The main job's design tables (optimizers/design.h): in 4D each set the best of 16 dofnet starts, optimized "
     "toward the target, XY and UV snapped back to the start's nets; the points `anisamp optimize -n N -m SETS "
     "-s SEED` writes, bit for bit.");

  m.def("evaluate", [](const Array& points, const std::string& target, const std::string& dir, std::size_t trials,
                       std::size_t batteryTrials, uint64_t seed, std::size_t baselineSets, std::size_t batteryAlignments) {
    const PointSet ps = toPointSet(points);
    EvaluationOptions o;
    o.target = target;
    o.dir = dir;
    o.trials = trials;
    o.batteryTrials = batteryTrials;
    o.batteryAlignments = batteryAlignments;
    o.seed = seed;
    o.baselineSets = baselineSets;
    o.quiet = true;
    py::gil_scoped_release release;
    return writeEvaluationReport(ps, o);
  }, py::arg("points"), py::arg("target") = "", py::arg("dir") = "evaluation", py::arg("trials") = 400,
     py::arg("battery_trials") = 400, py::arg("seed") = 1, py::arg("baseline_sets") = 16, py::arg("battery_alignments") = 8,
     "Writes the evaluation report (report.md with its figures, report.json) into dir; returns report.md's path.");

  m.def("render", [](const std::string& scene, const std::string& sampler, std::size_t spp, std::size_t trials,
                     uint64_t seed, const std::string& shear) {
    const Scene s = Scene::load(scene);
    RenderOptions o;
    o.sampler = sampler;
    o.spp = spp;
    o.trials = trials;
    o.seed = seed;
    if (shear != "none" && shear != "oracle" && shear != "oracle-torus")
      throw InputError("render: shear is none, oracle or oracle-torus, got '" + shear + "'");
    o.oracleShear = shear != "none";
    o.wrap = shear == "oracle-torus" ? ShearWrap::Torus : ShearWrap::Footprint;
    RenderResult r;
    {
      py::gil_scoped_release release;
      r = renderScene(s, o);
    }
    const std::vector<py::ssize_t> shape = {py::ssize_t(r.height), py::ssize_t(r.width)};
    py::dict d;
    d["mean"] = ownedArray(std::move(r.mean), shape);
    if (trials > 1) d["variance"] = ownedArray(std::move(r.variance), shape);
    return d;
  }, py::arg("scene"), py::arg("sampler") = "random", py::arg("spp") = 16, py::arg("trials") = 1,
     py::arg("seed") = 1, py::arg("shear") = "none",
     "Monte Carlo render of a scene file: per-pixel mean (height, width; row 0 is the bottom of the screen) "
     "and, with trials > 1, the per-pixel variance.");
}
