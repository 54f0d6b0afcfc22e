#include "targets/metrics.h"

#include <cmath>

#include "core/error.h"

namespace anisamp {

MatchReport matchMetrics(const RenderedTarget& target, const std::vector<DenseSpectrum>& spectra) {
  if (spectra.size() != target.projections.size()) throw InternalError("metrics: spectra/projections mismatch");
  MatchReport rep;
  double pooledNum = 0, pooledDen = 0, zeroSum = 0;
  std::size_t zeroCount = 0;
  for (std::size_t i = 0; i < spectra.size(); ++i) {
    const RenderedProjection& t = target.projections[i];
    const DenseSpectrum& s = spectra[i];
    rep.radius = t.radius;
    ProjectionMetrics pm;
    pm.label = t.spec.label;
    pm.axes = t.spec.axes;
    for (const Zone& z : t.zones) pm.zones.push_back({z.name, z.zero, 0, 0.0});
    double num = 0, den = 0, zs = 0;
    const std::size_t dc = t.power.size() / 2;
    for (std::size_t m = 0; m < t.power.size(); ++m) {
      if (m == dc) continue;
      const double p = s.power[m];
      num += t.weight[m] * (p - t.power[m]) * (p - t.power[m]);
      den += t.weight[m];
      if (t.power[m] < 0.05 && t.weight[m] > 0) {
        zs += p;
        pm.zeroMax = std::max(pm.zeroMax, p);
        pm.zeroCount++;
      }
      if (t.zone[m] >= 0) {
        pm.zones[t.zone[m]].count++;
        pm.zones[t.zone[m]].meanPower += p;
      }
    }
    for (auto& z : pm.zones)
      if (z.count) z.meanPower /= double(z.count);
    pm.l2 = den > 0 ? std::sqrt(num / den) : 0.0;
    pm.zeroMean = pm.zeroCount ? zs / double(pm.zeroCount) : 0.0;
    pooledNum += t.spec.lambda * num;
    pooledDen += t.spec.lambda * den;
    zeroSum += zs;
    zeroCount += pm.zeroCount;
    rep.zeroMax = std::max(rep.zeroMax, pm.zeroMax);
    rep.projections.push_back(pm);
  }
  rep.l2 = pooledDen > 0 ? std::sqrt(pooledNum / pooledDen) : 0.0;
  rep.zeroMean = zeroCount ? zeroSum / double(zeroCount) : 0.0;
  return rep;
}

MatchReport matchPointSet(const Target& target, const PointSet& points, const SpectrumOptions& options,
                          std::vector<DenseSpectrum>* spectraOut) {
  if (int(points.dims()) != target.dims)
    throw InputError("target " + target.name + " is for " + std::to_string(target.dims) + "D points; these are " +
                     std::to_string(points.dims()) + "D");
  RenderedTarget r = renderTarget(target, points.points(), 0);
  std::vector<DenseSpectrum> spectra;
  for (const auto& p : r.projections) spectra.push_back(computeDenseSpectrum(points, p.spec.axes, p.radius, options));
  MatchReport rep = matchMetrics(r, spectra);
  if (spectraOut) *spectraOut = std::move(spectra);
  return rep;
}

std::vector<CheckFailure> checkAgainst(const MatchReport& r, const Tolerances& tol) {
  std::vector<CheckFailure> f;
  for (const auto& p : r.projections) {
    if (p.zeroCount && p.zeroMean > tol.zeroMean) f.push_back({p.label, "zero_mean", p.zeroMean, tol.zeroMean});
    for (const auto& z : p.zones)
      if (z.zero && z.count && z.meanPower > tol.zoneEnergy)
        f.push_back({p.label, "zone energy (" + z.name + ")", z.meanPower, tol.zoneEnergy});
    if (p.l2 > tol.l2) f.push_back({p.label, "l2", p.l2, tol.l2});
  }
  return f;
}

}  // namespace anisamp
