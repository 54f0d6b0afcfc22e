// The numeric-flag sweep's commands (Hardening.NumericFlagSweepEndsInSuccessOrAClearError runs
// them with hostile values; CliFlags.NumericFlagSweepCoversEveryNumericFlag checks against every
// help text that none is missing).
#pragma once
#include <string>
#include <vector>

namespace anisamp {
namespace test {

// Every numeric flag of every subcommand, each command with VAL where the swept value goes (the
// coverage test below checks against the help texts that none is missing).
inline std::vector<std::string> numericFlagSweep(const std::string& dir, const std::string& p, const std::string& scene) {
  const std::string o = " -o " + dir + "/o.npy";
  return {
      "sample random -d 2 -n VAL" + o, "sample random -n 16 -d VAL" + o, "sample random -n 16 -m VAL" + o,
      "sample poisson -n 64 --radius VAL" + o, "sample ccvt -n 64 --capacity VAL" + o, "sample sheared -n 64 --shear VAL" + o,
      "spectrum " + p + " --res VAL -o " + dir + "/s.exr", "spectrum " + p + " --res 8 --eps VAL --method nufft -o " + dir + "/s.exr",
      "spectrum " + p + " --res 8 --shell-width VAL --radial " + dir + "/r.csv", "spectrum " + p + " --res 8 --cones VAL --profiles " + dir + "/c.csv",
      "variance " + p + " --integrand gauss --trials VAL --method empirical", "variance " + p + " --integrand gauss --shell-width VAL --method cones",
      "variance " + p + " --integrand gauss --remainder VAL", "variance " + p + " --integrand gauss --time-budget VAL",
      "variance " + p + " --integrand gauss --kmax VAL --method exact", "variance " + p + " --integrand gauss --pairs-grid VAL --method pairs",
      "variance " + p + " --integrand box:w=0.2,h=0.3 --xor-levels VAL --method xor",
      "variance " + p + " --integrand disk:r=VAL", "converge --sampler random --integrand gauss -n 16,VAL --trials 10",
      "target blue --res 8 -n VAL -o " + dir + "/t", "target blue --res VAL -o " + dir + "/t", "check " + p + " --target blue --tol VAL",
      "check " + p + " --target blue --eps VAL", "check " + p + " --golden " + dir + "/g.exr --alpha VAL",
      "optimize --target blue -d 2 -n 64 --iters VAL -q --no-report" + o, "optimize --target blue -d 2 -n 64 --iters 2 --eps VAL -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 --iters 2 --round VAL -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 --iters 2 --time-limit VAL -q --no-report" + o,
      "scene " + scene + " render --spp VAL -q", "scene " + scene + " render --spp 4 --trials VAL --variance-map " + dir + "/vm -q",
      "scene " + scene + " render --spp 4 --shear oracle --slope-error VAL -q",
      "evaluate " + p + " --trials 10 --battery-trials VAL --baseline-sets 2 -q -o " + dir + "/ev",
      "evaluate " + p + " --trials 10 --battery-trials 4 --battery-alignments VAL --baseline-sets 2 -q -o " + dir + "/ev",
      "evaluate " + p + " --trials VAL --battery-trials 4 --baseline-sets 2 -q -o " + dir + "/ev",
      "evaluate " + p + " --trials 10 --battery-trials 4 --baseline-sets VAL -q -o " + dir + "/ev",
      "evaluate --sampler random -d 2 -n VAL --trials 10 --battery-trials 4 --baseline-sets 2 -q -o " + dir + "/ev",
      "optimize --target blue -d 2 -n 64 --iters 2 --battery-trials VAL -q -o " + dir + "/o.npy --report " + dir + "/rep",
      "optimize --target blue -d 2 -n 64 --iters 2 --battery-trials 4 --battery-alignments VAL -q -o " + dir + "/o.npy --report " +
          dir + "/rep",
      "optimize --target blue -d 2 -n 64 --iters 2 --nested VAL -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 --iters 2 --checkpoint-every VAL -q --no-report" + o,
      "variance " + p + " --integrand gauss --kmax-axis VAL", "variance " + p + " --integrand gauss --kmax-plane VAL",
      "variance " + p + " --integrand gauss --kmax-rest VAL",
      "spectrum " + p + " --slice 1,1 --slice-len VAL -o " + dir + "/sl.csv",
      "sample random -n 16 -m 8 --shard VAL/4 -o " + dir + "/sh.npy", "sample random -n 16 -m 8 --set-range 0:VAL -o " + dir + "/sh.npy",
      "farm init " + dir + "/farm --shards VAL -- sample random -n 16 -m 8",
      "convert " + p + " --prefix VAL -o " + dir + "/pp.npy", "scene " + scene + " oracle --at VAL,3",
      "optimize --target dof-wedge -n 64 --iters 1 --init dofnet --init-best-of VAL -q --no-report" + o,
      "optimize --target dof-wedge -n 64 --iters VAL --init dofnet --method pairing -q --no-report" + o,
      "check " + p + " --write-golden " + dir + "/wg.json --res VAL", "check " + p + " --write-golden " + dir +
      "/wg.json --joint-res VAL",
      // Sampler flags on the commands that generate points, seeds, and the rest of every numeric flag.
      "sample random -n 16 -s VAL" + o, "spectrum --sampler random -n VAL --res 4 -o " + dir + "/s.exr",
      "spectrum --sampler random -n 16 -d VAL --res 4 -o " + dir + "/s.exr",
      "spectrum --sampler random -n 16 -m VAL --res 4 -o " + dir + "/s.exr",
      "spectrum --sampler random -n 16 -s VAL --res 4 -o " + dir + "/s.exr",
      "spectrum " + p + " --res 8 --png-max VAL --png-scale linear --png " + dir + "/s.png",
      "variance --sampler random -n VAL --integrand gauss --method exact",
      "variance --sampler random -n 16 -d VAL --integrand gauss --method exact",
      "variance --sampler random -n 16 -m VAL --integrand gauss --method exact",
      "variance --sampler random -n 16 -s VAL --integrand gauss --method exact",
      "variance " + p + " --integrand gauss --cones VAL --method cones",
      "variance " + p + " --integrand gauss --eps VAL --method exact",
      "converge --sampler random --integrand gauss -n 16,32 --trials 10 -d VAL",
      "converge --sampler random --integrand gauss -n 16,32 --trials 10 -m VAL",
      "converge --sampler random --integrand gauss -n 16,32 --trials 10 -s VAL",
      "converge --sampler random --integrand gauss -n 16,32 --trials VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method cones --cones VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method cones --shell-width VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --kmax VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --kmax-axis VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --kmax-plane VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --kmax-rest VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --remainder VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --time-budget VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method pairs --pairs-grid VAL",
      "converge --sampler random --integrand box:w=0.2,h=0.3 -n 16,32 --method xor --xor-levels VAL",
      "converge --sampler random --integrand gauss -n 16,32 --method exact --eps VAL",
      "converge --sampler random --integrand gauss -n 16,32,64 --method exact --fit-from VAL",
      "check " + p + " --target blue --tol-l2 VAL", "check " + p + " --target blue --res VAL",
      "optimize --target blue -n 64 -d VAL --iters 2 -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 -m VAL --iters 2 -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 -s VAL --iters 2 -q --no-report" + o,
      "optimize --target blue -d 2 -n VAL --iters 2 -q --no-report" + o,
      "optimize --target blue -d 2 -n 64 --iters 2 --stop-zero-mean VAL -q --no-report" + o,
      "evaluate --sampler random -n 64 -d VAL --trials 10 --battery-trials 4 --baseline-sets 2 -q -o " + dir + "/ev",
      "evaluate " + p + " -s VAL --trials 10 --battery-trials 4 --baseline-sets 2 -q -o " + dir + "/ev",
      "farm run " + dir + "/farm-run --shard VAL", "farm slurm " + dir + "/farm-run --cpus-per-task VAL -o " + dir + "/s.sh",
      "scene " + scene + " render --spp 4 -s VAL -q",
      "gains sobol -n VAL -d 2", "gains dofnet -n 64 -d VAL", "gains sobol -n 64 -d 2 -m VAL",
      "gains sobol -n 64 -d 2 -s VAL", "gains dofnet -n 64 --max-level-sum VAL",
      "gains sobol -n 64 -d 1 --factor x=step:d=1,c=0.3 --levels VAL",
      "gains sobol -n 64 -d 1 --factor x=step:d=1,c=0.3 --levels 14 --strip VAL",
      "design-net -n VAL --iterations 10 --start-seeds 1 -q", "design-net -n 16 --levels VAL --iterations 10 --start-seeds 1 -q",
      "design-net -n 16 --iterations VAL --start-seeds 1 -q", "design-net -n 16 --iterations 10 --start-seeds VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --seed VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --restarts VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --guard-limit VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --improve-limit VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --sharpness VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --temperature VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --net-t VAL -q",
      "design-net -n 16 --iterations 10 --start-seeds 1 --row-add-share VAL -q",
      "design-seq -n VAL --beam 1 -q", "design-seq -n 16 --beam VAL -q", "design-seq -n 16 --beam 1 --guard-limit VAL -q",
      "design-seq -n 16 --beam 1 --improve-limit VAL -q", "design-seq -n 16 --beam 1 --sharpness VAL -q"
  };
}

}  // namespace test
}  // namespace anisamp
