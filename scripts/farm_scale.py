#!/usr/bin/env python3
"""Regenerates docs/farms.md's measured tables: what a table library costs and how a farm scales.

1. Time per optimized set against N: `anisamp optimize` (the default 4D dof-wedge target, the
   default 200 iterations, the default init) in fresh processes, one thread (a farm runs one
   shard per core), a few sets per N, the whole command's wall time divided by the sets.
2. The farm on this machine: the same 8 sets as one process on 2 threads, and as a farm of 8
   shards run by GNU parallel with -j2 (one thread each); merged table compared bit for bit.
3. The library: sample counts 16 .. 4096 (powers of 2), 4096 sets each, three designs: core-hours
   from (1) and the table sizes as pbrt-style uint32 headers and as .npy doubles.

Usage: scripts/farm_scale.py   (from the repository root, after bash scripts/build.sh)
"""
import datetime, json, os, resource, shutil, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "anisamp")
WORK = os.path.join(ROOT, "out", "farm-scale")
SIZES = [(16, 16), (64, 16), (256, 8), (1024, 4), (4096, 2)]  # (N, sets timed)
LIBRARY_COUNTS = [16, 32, 64, 128, 256, 512, 1024, 2048, 4096]
LIBRARY_SETS, DESIGNS = 4096, 3


def run(args, env=None):
    t0 = time.time()
    subprocess.run(args, check=True, capture_output=True, text=True, cwd=ROOT, env=env)
    return time.time() - t0


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    one = dict(os.environ, OMP_NUM_THREADS="1")
    per_set, rss = {}, {}
    for n, sets in SIZES:
        seconds = run([EXE, "optimize", "-n", str(n), "-m", str(sets), "-o", os.path.join(WORK, "t%d.npy" % n),
                       "--no-report", "-q"], env=one)
        per_set[n] = seconds / sets
        # Peak resident memory of the children so far: N grows, so this is this run's.
        rss[n] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        print("N = %5d: %.2f s per set" % (n, per_set[n]), file=sys.stderr)
    # The farm against one process, 8 sets of N = 1024.
    cmd = ["optimize", "-n", "1024", "-m", "8"]
    single = run([EXE] + cmd + ["-o", os.path.join(WORK, "single.npy"), "--no-report", "-q"])
    farm = os.path.join(WORK, "farm")
    run([EXE, "farm", "init", farm, "--shards", "8", "--"] + cmd)
    farm_seconds = run(["parallel", "-j2", EXE, "farm", "run", farm, "--shard", "{}", ":::"] + [str(k) for k in range(8)], env=one)
    run([EXE, "farm", "merge", farm, "-o", os.path.join(WORK, "merged.npy")])
    identical = open(os.path.join(WORK, "single.npy"), "rb").read() == open(os.path.join(WORK, "merged.npy"), "rb").read()
    # Library cost: per-set time interpolated in log-log between measured N, extrapolated from the
    # last two beyond them.
    import math
    ns = sorted(per_set)
    def t(n):
        for a, b in zip(ns, ns[1:]):
            if n <= b:
                break
        slope = math.log(per_set[b] / per_set[a]) / math.log(b / a)
        return per_set[a] * (n / a) ** slope
    rows = []
    total_hours = total_u32 = total_npy = 0
    for n in LIBRARY_COUNTS:
        hours = DESIGNS * LIBRARY_SETS * t(n) / 3600
        u32 = DESIGNS * LIBRARY_SETS * n * 4 * 4
        npy = DESIGNS * LIBRARY_SETS * n * 4 * 8
        total_hours += hours
        total_u32 += u32
        total_npy += npy
        rows.append((n, t(n), hours, u32, npy))
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    out = []
    out.append("## Measured (`scripts/farm_scale.py`; %s, %d cores, %s)\n" % (cpu, os.cpu_count(), datetime.date.today().isoformat()))
    out.append("### Time per optimized set\n")
    out.append("`anisamp optimize -n N -m SETS` (4D dof-wedge, 200 iterations, init Owen-scrambled Sobol'), one thread, the "
               "whole command's wall time (start-up, planning, writing) divided by the sets:\n")
    out.append("| N | sets timed | seconds per set | peak memory of the process |\n|---|---|---|---|")
    for n, sets in SIZES:
        out.append("| %d | %d | %.2f | %.0f MB |" % (n, sets, per_set[n], rss[n]))
    out.append("\n### A farm on this machine\n")
    out.append("8 sets of N = 1024: one process on %d threads %.1f s; a farm of 8 shards run by `parallel -j2` (one "
               "thread each) %.1f s; merged table %s the single-process table.\n"
               % (os.cpu_count(), single, farm_seconds, "bit-identical to" if identical else "DIFFERENT FROM"))
    out.append("### The library\n")
    out.append("Sample counts 16 .. 4096 (powers of 2), %d sets each, %d designs; seconds per set interpolated "
               "log-log between the measured N (4096 measured, 2048 interpolated):\n" % (LIBRARY_SETS, DESIGNS))
    out.append("| N | seconds per set | core-hours (%d designs) | uint32 .h tables | .npy (doubles) |\n|---|---|---|---|---|" % DESIGNS)
    for n, ts, hours, u32, npy in rows:
        out.append("| %d | %.2f | %.1f | %.1f MB | %.1f MB |" % (n, ts, hours, u32 / 1e6, npy / 1e6))
    out.append("| all | | %.1f | %.2f GB | %.2f GB |\n" % (total_hours, total_u32 / 1e9, total_npy / 1e9))
    out.append("Each design is costed as dof-wedge (the designs differ in their target, not in N or iterations). "
               "%.0f core-hours is %.0f hours of this %d-core machine, %.1f hours of 64 cores, %.0f minutes of 512 "
               "(shards of 64 sets: %d Slurm tasks for the whole library); the sample counts above 1024 are %.0f %% of it.\n"
               % (total_hours, total_hours / os.cpu_count(), os.cpu_count(), total_hours / 64, 60 * total_hours / 512,
                  DESIGNS * len(LIBRARY_COUNTS) * LIBRARY_SETS // 64,
                  100 * sum(h for n, _, h, _, _ in rows if n > 1024) / total_hours))
    out.append("One shard per core beats one process on all cores here (%.1fx on 2 cores at N = 1024): the optimizer's "
               "threads share one set's transforms, shards share nothing.\n" % (single / farm_seconds))
    json.dump({"per_set": per_set, "single": single, "farm": farm_seconds, "identical": identical,
               "core_hours": total_hours}, open(os.path.join(WORK, "results.json"), "w"), indent=1)
    path = os.path.join(ROOT, "docs", "farms.md")
    text = open(path).read()
    marker = "## Measured"
    head = text[:text.index(marker)] if marker in text else text
    tail = text[text.index("## Scaling to a cluster"):] if "## Scaling to a cluster" in text else ""
    with open(path + ".tmp", "w") as f:
        f.write(head + "\n".join(out) + "\n" + tail)
    os.replace(path + ".tmp", path)
    print("wrote docs/farms.md", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
