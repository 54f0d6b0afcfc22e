#!/usr/bin/env python3
"""The battery's in-wedge integrands at every power of two from 256 to 65536, odd m included, with
more trials than the battery: does Owen-scrambled dofnet beat Owen-scrambled Sobol' at every N,
and converge as fast, where the exact identity cannot say (curved edges, disk lenses, occluders:
not products)?

The battery (docs/battery.md) runs 200 trials at N = 4^k alone: a ratio of two variances from 200
trials has a 95 % interval of about x/ 1.3, so gains of 10-20 % read as ties, and odd m (2048,
8192, 32768) are not seen. Here each N gets T(N) trials per sampler (1000 up to 4096, then 1000 *
4096 / N, at least 250), the variances' 95 % intervals from `anisamp variance --method empirical`,
the ratio's interval from the two (independent) intervals on the log scale, and the slope of log
Var on log N over all nine N by least squares with its standard error.

Samplers, as a renderer would draw them per pixel: Owen-scrambled Sobol' 4D (`sobol`, fresh
scramble per trial), Owen-scrambled dofnet (`dofnet:randomize=owen`) and, at the N where dofnet's
default XORs a chosen scramble (256, 512, 1024: src/samplers/dofnet_scrambles.cpp), that default
(`dofnet`). The integrands are the battery's own (src/evaluation/battery.cpp, read from a small
`anisamp evaluate` run) in the in-wedge groups, each at the battery's one spec (the battery also
translates textures to 8 alignments and pools them: for slopes one alignment is enough, and
docs/alignment-study.md part 2: alignment moved dofnet / Owen-Sobol' on the product pixels by at most 4 %); the product
pixels among them have exact values at every N in docs/net-design-rates.md.

Values are kept in out/wedge-rates/values.json as they come (a rerun resumes; --fresh measures
again). Writes docs/wedge-rates.md (machine, date, wall time).
Usage: scripts/wedge_rates.py [--quick] [--fresh] [-o FILE.md]   (repository root, after a build)
"""
import argparse, datetime, json, math, os, statistics, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, json caches, write_generated_doc)
from designed_rates import fit_slope  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
IN_WEDGE = ["wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder"]
NS = [2 ** m for m in range(8, 17)]
CHOSEN_NS = [256, 512, 1024]  # dofnet's default is a chosen scramble XORed here, Owen elsewhere
SAMPLERS = [("sobol (Owen)", ["--sampler", "sobol", "--randomize", "owen"]),
            ("dofnet (Owen)", ["--sampler", "dofnet:randomize=owen", "--randomize", "none"]),
            ("dofnet (default)", ["--sampler", "dofnet", "--randomize", "none"])]


def trials_at(n, quick):
    base = 200 if quick else 1000
    return max(base // 4, min(base, base * 4096 // n))


def battery_integrands():
    """(group, spec) of the battery's in-wedge integrands, in the battery's order."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([EXE, "evaluate", "--sampler", "random", "-n", "64", "-d", "4", "--trials", "2",
                        "--battery-trials", "16", "--baseline-sets", "1", "-q", "-o", os.path.join(tmp, "ev")],
                       check=True, capture_output=True)
        with open(os.path.join(tmp, "ev", "report.json")) as f:
            rows = json.load(f)["battery"]["rows"]
    return [(r["group"], r["spec"]) for r in rows[0]["results"] if r["group"] in IN_WEDGE]


def empirical(source, n, spec, trials):
    """N Var and its 95 % interval (times N) from T trials of a sampler at N points."""
    out = subprocess.run([EXE, "variance"] + source + ["-n", str(n), "-d", "4", "-m", "1", "--integrand", spec,
                                                       "--method", "empirical", "--trials", str(trials), "-q", "--json"],
                         check=True, capture_output=True, text=True).stdout
    e = json.loads(out)["empirical"]
    return [n * e["variance"], n * e["ci95"][0], n * e["ci95"][1]]


def ratio_interval(a, b):
    """a / b with a 95 % interval from the two values' own (log-scale half-widths added in quadrature)."""
    ha = (math.log(a[2]) - math.log(a[1])) / 2
    hb = (math.log(b[2]) - math.log(b[1])) / 2
    r = a[0] / b[0]
    h = math.hypot(ha, hb)
    return r, r * math.exp(-h), r * math.exp(h)


def verdict(r):
    return "win" if r[2] < 1 else "loss" if r[1] > 1 else "tie"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N up to 4096, 200 trials, two integrands per group")
    ap.add_argument("--fresh", action="store_true", help="measure everything again (default: resume from the cache)")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "wedge-rates.md"))
    a = ap.parse_args()
    ns = [n for n in NS if not a.quick or n <= 4096]
    os.makedirs(os.path.join(ROOT, "out", "wedge-rates"), exist_ok=True)
    cache_path = os.path.join(ROOT, "out", "wedge-rates", "values-quick.json" if a.quick else "values.json")
    cache = rates.load_json_cache(cache_path, not a.fresh)
    integrands = battery_integrands()
    if a.quick:
        integrands = [x for g in IN_WEDGE for x in [i for i in integrands if i[0] == g][:2]]
    start = time.time()
    values = {}  # (spec, sampler label, n) -> [N Var, lo, hi]
    jobs = [(g, spec, label, src, n) for g, spec in integrands for label, src in SAMPLERS for n in ns
            if label != "dofnet (default)" or n in CHOSEN_NS]
    for k, (g, spec, label, src, n) in enumerate(jobs):
        key = f"{spec}|{label}|{n}|{trials_at(n, a.quick)}"
        if key not in cache:
            cache[key] = empirical(src, n, spec, trials_at(n, a.quick))
            rates.save_json_cache(cache_path, cache)
        values[(spec, label, n)] = cache[key]
        if sys.stderr.isatty():
            print(f"\r{k + 1}/{len(jobs)} ({time.time() - start:.0f} s)", end="", file=sys.stderr, flush=True)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    seconds = time.time() - start

    sob, dof, dft = (s[0] for s in SAMPLERS)
    lines = ["# The in-wedge battery integrands at every N from 256 to 65536: dofnet against Owen-Sobol' (generated)", "",
             f"`scripts/wedge_rates.py{' --quick' if a.quick else ''}`; machine: {rates.cpu_model()}, {os.cpu_count()} cores, "
             f"{datetime.date.today().isoformat()}; {seconds:.0f} s for the values not already in out/wedge-rates. "
             "N Var from T trials per sampler and N (T = " + ", ".join(f"{trials_at(n, a.quick)} at {n}" for n in ns) +
             "), fresh realizations per trial: Owen-scrambled Sobol' 4D and Owen-scrambled dofnet (`dofnet:randomize=owen`), "
             f"and dofnet's default (`dofnet`: a chosen scramble XORed per trial at {', '.join(map(str, CHOSEN_NS))}, Owen "
             "elsewhere). Ratios to Owen-Sobol' with 95 % intervals from the two values' own; a win or loss where "
             "the interval excludes 1. Slopes: log Var on log N over every N, +- the fit's standard error. "
             "What it means: [battery-notes.md](battery-notes.md), \"Every N, odd m included\".", ""]
    # Per N: in-wedge geometric mean of the ratios and the verdict counts.
    lines += ["## Per N: dofnet / Owen-Sobol' over the in-wedge integrands", "",
              "| N | trials | dofnet (Owen): geometric mean ratio | wins / ties / losses | dofnet (default): geometric mean ratio | wins / ties / losses |",
              "|---|---|---|---|---|---|"]
    for n in ns:
        cells = []
        for label in (dof, dft):
            if label == dft and n not in CHOSEN_NS:
                cells += ["(= Owen)", "-"]
                continue
            rs = [ratio_interval(values[(spec, label, n)], values[(spec, sob, n)]) for _, spec in integrands]
            v = [verdict(r) for r in rs]
            cells += [f"{math.exp(statistics.mean(math.log(r[0]) for r in rs)):.3f}",
                      f"{v.count('win')} / {v.count('tie')} / {v.count('loss')}"]
        lines.append(f"| {n} | {trials_at(n, a.quick)} | " + " | ".join(cells) + " |")
    lines.append("")
    # Slopes per integrand.
    lines += ["## Slopes over every N", "",
              "| group | integrand | Owen-Sobol' | dofnet (Owen) | dofnet - Owen-Sobol' | ratio at 256 | ratio at "
              f"{ns[-1]} |", "|---|---|---|---|---|---|---|"]
    diffs = []
    for g, spec in integrands:
        bs, es = fit_slope(ns, [values[(spec, sob, n)][0] / n for n in ns])  # of Var, not N Var
        bd, ed = fit_slope(ns, [values[(spec, dof, n)][0] / n for n in ns])
        diffs.append(bd - bs)
        r0 = ratio_interval(values[(spec, dof, ns[0])], values[(spec, sob, ns[0])])
        r1 = ratio_interval(values[(spec, dof, ns[-1])], values[(spec, sob, ns[-1])])
        lines.append(f"| {g} | `{spec}` | {bs:.2f} +- {es:.2f} | {bd:.2f} +- {ed:.2f} | {bd - bs:+.2f} +- "
                     f"{math.hypot(es, ed):.2f} | {r0[0]:.2f} [{r0[1]:.2f}, {r0[2]:.2f}] | {r1[0]:.2f} [{r1[1]:.2f}, {r1[2]:.2f}] |")
    lines += ["", f"Median slope difference (dofnet - Owen-Sobol'; negative: dofnet converges faster): "
                  f"{statistics.median(diffs):+.3f}; mean {statistics.mean(diffs):+.3f}.", ""]
    # The values.
    lines += ["## N Var per integrand", ""]
    for g, spec in integrands:
        lines += [f"### {g}: `{spec}`", "", "| sampler | " + " | ".join(f"N = {n}" for n in ns) + " |",
                  "|---|" + "---|" * len(ns)]
        for label, _ in SAMPLERS:
            cells = []
            for n in ns:
                v = values.get((spec, label, n))
                cells.append(f"{v[0]:.4g} [{v[1]:.3g}, {v[2]:.3g}]" if v else "-")
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        for label in (dof, dft):
            cells = []
            for n in ns:
                if (spec, label, n) not in values:
                    cells.append("-")
                    continue
                r = ratio_interval(values[(spec, label, n)], values[(spec, sob, n)])
                cells.append(f"{r[0]:.2f} ({verdict(r)})")
            lines.append(f"| {label} / Owen-Sobol' | " + " | ".join(cells) + " |")
        lines.append("")
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
