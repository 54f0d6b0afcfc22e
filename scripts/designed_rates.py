#!/usr/bin/env python3
"""Regenerates docs/designed-rates.md: do designed 4D tables beat what renderers ship, in
constant and in rate? For each N, one table optimized toward `dof-wedge` from each start
(Owen-scrambled Sobol', the main job's padded multi-jitter), against Owen-scrambled Sobol' 4D,
padded PMJ02 and xuyv at the same N, on defocus integrands inside the wedge, outside it, an
occluder and an in-focus texture. Variance: empirical, T trials (tables: Cranley-Patterson
rotations of the one set; samplers: fresh realizations, scrambled or rotated as a renderer
would use them), with its 95% interval; slopes of log Var against log N by least squares, with
their standard errors.

Usage: scripts/designed_rates.py [--quick] [--trials T]   (from the repository root, after a build)
"""
import argparse, datetime, json, math, os, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model)

EXE = os.path.join(ROOT, "build", "anisamp")
NS = [256, 1024, 4096, 16384, 65536]
# (label, integrand, its one slope or None): the slope is what a sheared sampler needs to know.
INTEGRANDS = [
    ("in wedge, disk texture s = 0.625", "lightfield:d=4,tex=disk,tex.r=0.3,s=0.625", 0.625),
    ("in wedge, edge texture s = 0.3", "lightfield:d=4,tex=step,tex.theta=30,tex.c=0.6,s=0.3", 0.3),
    ("in wedge, smooth texture s = 0.8", "lightfield:d=4,tex=gauss,tex.sigma=0.08,s=0.8", 0.8),
    ("outside, disk texture s = 2.5", "lightfield:d=4,tex=disk,tex.r=0.3,s=2.5", 2.5),
    ("in focus, disk texture s = 0", "lightfield:d=4,tex=disk,tex.r=0.3,s=0", 0.0),
    ("occluder spanning the wedge", "occluder:d=4,s1=1,s2=0.25,mask=disk,mask.r=0.25,bg=step,bg.c=0.45", None),
]
DESIGNS = [("optimized from Owen-Sobol'", "sobol:randomize=owen"), ("optimized from padded mj", "padded:pairs=mj")]
BASELINES = [("sobol (owen)", ["--sampler", "sobol", "--randomize", "owen"]),
             ("padded (pmj02 pairs)", ["--sampler", "padded", "--pairs", "pmj02"]),
             ("xuyv (mj)", ["--sampler", "xuyv", "--xu", "mj", "--yv", "mj"]),
             ("dofnet (owen)", ["--sampler", "dofnet:randomize=owen"])]
SHEARED = "sheared Owen-Sobol' at the pixel's slope"  # needs the depth: not a table


def sheared_source(slope):
    return ["--sampler", "sheared:shear={},base=sobol,base.randomize=owen".format(slope), "--randomize", "base-cp"]


def trials_at(n, trials):
    """Fewer trials at large N (the interval widens from +-6 % to about +-15 % at 65536 with
    2000), so that the sweep stays within half an hour on 2 cores."""
    return max(300, min(trials, trials * 4096 // n))


def run_json(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def empirical(source, n, integrand, trials):
    cmd = [EXE, "variance"] + source + ["--integrand", integrand, "--method", "empirical",
                                         "--trials", str(trials), "--json", "-q"]
    if source[0] == "--sampler" and "-n" not in source:
        cmd += ["-n", str(n), "-d", "4"]
    e = run_json(cmd)["empirical"]
    return e["variance"], e["ci95"][0], e["ci95"][1]


def fit_slope(ns, vs):
    """Least-squares slope of log v on log n and its standard error."""
    x = [math.log(n) for n in ns]
    y = [math.log(v) for v in vs]
    m = len(x)
    mx, my = sum(x) / m, sum(y) / m
    sxx = sum((a - mx) ** 2 for a in x)
    b = sum((a - mx) * (c - my) for a, c in zip(x, y)) / sxx
    r = [c - my - b * (a - mx) for a, c in zip(x, y)]
    se = math.sqrt(sum(t * t for t in r) / (m - 2) / sxx) if m > 2 else 0.0
    return b, se


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N up to 4096")
    ap.add_argument("--trials", type=int, default=2000)
    ap.add_argument("--reuse", action="store_true", help="keep optimized tables already in --out-dir")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "designed-rates"))
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "designed-rates.md"))
    a = ap.parse_args()
    ns = [n for n in NS if not a.quick or n <= 4096]
    t0 = time.time()
    sources = []  # (label, {n: source args})
    for label, init in DESIGNS:
        per_n = {}
        for n in ns:
            path = os.path.join(a.out_dir, init.split(":")[0], str(n), "points.npy")
            os.makedirs(os.path.dirname(path), exist_ok=True)
            t = time.time()
            if not (a.reuse and os.path.exists(path)):
                subprocess.run([EXE, "optimize", "-n", str(n), "--init", init, "-o", path, "--no-report", "-q"],
                               check=True, capture_output=True)
                print("optimized {} N={} in {:.0f} s".format(init, n, time.time() - t), flush=True)
            per_n[n] = [path]
        sources.append((label, per_n))
    for label, args in BASELINES:
        if "pmj02" in args:
            # PMJ02 takes about 2 s per 4D set at N = 65536: draw 32 sets once per N and rotate
            # them (Cranley-Patterson) in the trials instead of drawing a set per trial.
            per_n = {}
            for n in ns:
                path = os.path.join(a.out_dir, "pmj02", str(n), "sets.npy")
                os.makedirs(os.path.dirname(path), exist_ok=True)
                if not (a.reuse and os.path.exists(path)):
                    subprocess.run([EXE, "sample", "padded", "--pairs", "pmj02", "-n", str(n), "-d", "4", "-m", "32",
                                    "-s", "1", "-o", path], check=True, capture_output=True)
                per_n[n] = [path]
            sources.append((label, per_n))
        else:
            sources.append((label, {n: args for n in ns}))
    results = {}  # (integrand label, source label) -> [(n, v, lo, hi)]
    cache_path = os.path.join(a.out_dir, "results.json")  # --reuse keeps rows measured before
    cached = json.load(open(cache_path)) if a.reuse and os.path.exists(cache_path) else {}
    for ilabel, spec, slope in INTEGRANDS:
        rows = list(sources)
        if slope is not None:
            rows.append((SHEARED, {n: sheared_source(slope) for n in ns}))
        for slabel, per_n in rows:
            key = "{} | {} | {} | {}".format(ilabel, slabel, ",".join(map(str, ns)), a.trials)
            if key not in cached:
                cached[key] = [[n] + list(empirical(per_n[n], n, spec, trials_at(n, a.trials))) for n in ns]
                with open(cache_path + ".tmp", "w") as f:
                    json.dump(cached, f)
                os.replace(cache_path + ".tmp", cache_path)
            results[(ilabel, slabel)] = [tuple(r) for r in cached[key]]
            print(ilabel, slabel, ["{:.3g}".format(r[1]) for r in results[(ilabel, slabel)]], flush=True)
    seconds = time.time() - t0
    lines = ["# Designed 4D tables against the samplers renderers ship: constant and rate", "",
             "Regenerate with `scripts/designed_rates.py{}` (after `bash scripts/build.sh`; {:.0f} s). "
             "Machine: {}, {} cores, {}.".format(" --quick" if a.quick else "", seconds, rates.cpu_model(),
                                                os.cpu_count(), datetime.date.today().isoformat()), "",
             "One table per N, each `anisamp optimize -n N --init INIT` toward `dof-wedge` (200 L-BFGS "
             "iterations, the main job's settings), against Owen-scrambled Sobol' 4D (pbrt-v4, Mitsuba 3, "
             "Cycles), PMJ02 padded to 4D (pbrt-v4) and xuyv at the same N. Each cell: N x Var, the empirical "
             "variance over {} trials (tables: Cranley-Patterson rotations of the one set; samplers: fresh "
             "realizations, Owen-scrambled or rotated; PMJ02: 32 sets drawn once per N, rotated, since it "
             "takes 2 s per set at N = 65536), with its 95% interval in brackets; fewer trials above "
             "N = 4096 (T 4096 / N, at least 300). Slope: least squares of log Var on log N over every N, +- its "
             "standard error. Bold: the lowest variance at that N among the tables and samplers (the last row, "
             "Owen-scrambled Sobol' sheared to the integrand's own slope and randomized before the shear, is "
             "not a table: it needs the pixel's depth, and is shown as what knowing it buys)."
             .format(a.trials), ""]
    for ilabel, spec, slope in INTEGRANDS:
        lines += ["## {}".format(ilabel), "", "`{}`".format(spec), ""]
        lines.append("| sampler | " + " | ".join("N = {}".format(n) for n in ns) + " | slope |")
        lines.append("|---|" + "---|" * len(ns) + "---|")
        best = {n: min(r[1] for (il, sl), rs in results.items() if il == ilabel and sl != SHEARED
                       for r in rs if r[0] == n) for n in ns}
        for slabel in [sl for sl, _ in sources] + ([SHEARED] if slope is not None else []):
            rs = results[(ilabel, slabel)]
            cells = []
            for n, v, lo, hi in rs:
                c = "{:.3g} [{:.3g}, {:.3g}]".format(n * v, n * lo, n * hi)
                cells.append("**" + c + "**" if v == best[n] else c)
            b, se = fit_slope([r[0] for r in rs], [r[1] for r in rs])
            lines.append("| {} | {} | {:+.2f} +- {:.2f} |".format(slabel, " | ".join(cells), b, se))
        lines.append("")
    with open(a.o + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(a.o + ".tmp", a.o)
    print("wrote", a.o)


if __name__ == "__main__":
    sys.exit(main())
