// anisamp gains SAMPLER -n N [-d D] [--pair-sum] [--max-level-sum S] [--json] [-o FILE]
// Owen's gain coefficients of a base-2 construction (unrandomized: the command generates it with
// randomize=none), per projection and total level: where a net's stratification makes the
// Owen-scrambled variance vanish and how large the gains are above it (variance/owen_variance.h).
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "cli/sampler_flags.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "samplers/sampler.h"
#include "spectra/spectrum.h"
#include "variance/owen_variance.h"

namespace anisamp {

void addGainsCommand(CLI::App& app) {
  struct Args {
    SamplerFlags sampler;
    bool pairs = false, json = false;
    int maxLevelSum = 0;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "gains", "Owen's gain coefficients of a base-2 net per projection and level (exact Owen-scrambled variance)");
  cmd->add_option("sampler", a->sampler.name, "a base-2 digital construction: sobol, dofnet (generated unrandomized)")
      ->required();
  addSamplerFlags(*cmd, a->sampler, /*withRandomize=*/false);
  cmd->add_flag("--pair-sum", a->pairs, "the O(N^2) pair sum, for sets that are not digital nets (default: the net's XOR shortcut)");
  cmd->add_option("--max-level-sum", a->maxLevelSum, "largest total level k_1+...+k_d shown (default log2 N + 2)")
      ->check(CLI::Range(1, SharedDigitHistogram::kAllDigits));
  cmd->add_flag("--json", a->json, "write JSON instead of a Markdown table");
  cmd->add_option("-o,--output", a->out, "write to FILE (atomically) instead of standard output");
  cmd->callback([cmd, a] {
    ParamSet params = samplerParams(*cmd, a->sampler);
    const std::string name = samplerName(a->sampler);
    bool randomizable = false;
    for (const SamplerEntry& e : samplerRegistry())
      if (e.name == name)
        for (const ParamDecl& k : e.keys) randomizable = randomizable || k.key == "randomize";
    const auto given = params.entries().find("randomize");
    if (given != params.entries().end() && given->second != "none")
      throw OptionError("gains: the gains are the unrandomized set's (the formula is their Owen scrambling); "
                        "drop randomize=" + given->second);
    if (randomizable) params.set("randomize", "none");
    else if (!a->pairs)
      throw OptionError("gains: " + name + " has no randomization to leave out, so it is not a digital net; "
                        "--pair-sum gives the gains of its set as generated");
    if (cmd->count("-n") == 0) throw OptionError("gains: -n (number of points) is required");
    if (a->sampler.sets != 1) throw OptionError("gains: -m: the gains are those of one set, the unrandomized one");
    auto sampler = makeSampler(samplerName(a->sampler), params);
    const int d = a->sampler.dims ? a->sampler.dims : sampler->defaultDimension();
    const PointSet ps = generatePointSet(*sampler, a->sampler.n, d, 1, a->sampler.seed);
    int m = 0;
    while ((std::size_t(1) << m) < ps.points()) ++m;
    const int maxSum = a->maxLevelSum ? a->maxLevelSum : std::min(m + 2, SharedDigitHistogram::kAllDigits);
    const SharedDigitHistogram h =
        a->pairs ? SharedDigitHistogram::ofPairs(ps) : SharedDigitHistogram::ofDigitalNet(ps);
    const std::vector<GainProfile> profiles = gainProfiles(h, maxSum);
    std::ostringstream text;
    if (a->json) {
      nlohmann::json j = {{"sampler", a->sampler.name}, {"points", ps.points()}, {"dims", d},
                          {"method", a->pairs ? "pairs" : "digital net"}, {"max_level_sum", maxSum}};
      for (const GainProfile& p : profiles)
        j["projections"].push_back({{"axes", projectionLabel(p.axes, d)}, {"zero_through", p.zeroThrough},
                                    {"max_gain", p.maxGain}, {"mean_gain", p.meanGain}});
      text << j.dump(1) << "\n";
    } else {
      text << "Owen gain coefficients of " << a->sampler.name << " (unrandomized), N = " << ps.points() << ", d = " << d
           << ". Gamma_k over the levels k on exactly each projection's axes with k_1+...+k_d = s: 1 for "
              "independent points, 0 where the projection's stratification cancels the Owen-scrambled variance.\n";
      for (const bool mean : {true, false}) {
        text << "\n" << (mean ? "Mean over those k (the variance factor for energy spread evenly over them):"
                                : "Largest over those k:")
             << "\n\n| projection | zero through s |";
        for (int s = 1; s <= maxSum; ++s) text << " s = " << s << " |";
        text << "\n|---|---|";
        for (int s = 1; s <= maxSum; ++s) text << "---|";
        text << "\n";
        for (const GainProfile& p : profiles) {
          text << "| " << projectionLabel(p.axes, d) << " | " << p.zeroThrough << " |";
          for (int s = 1; s <= maxSum; ++s) {
            if (s < int(p.axes.size())) text << " - |";
            else text << " " << std::setprecision(3) << (mean ? p.meanGain[s] : p.maxGain[s]) << " |";
          }
          text << "\n";
        }
      }
    }
    if (a->out.empty()) std::cout << text.str();
    else writeFileAtomically(a->out, text.str());
  });
}

}  // namespace anisamp
