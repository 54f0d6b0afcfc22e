#!/usr/bin/env python3
"""Regenerates docs/battery.md: the evaluation battery (src/evaluation/battery.h) on one designed
table per N -- `anisamp optimize -n N`, the main job's defaults at each N (target dof-wedge-joint,
the best of 16 dofnet starts, XY and UV snapped back to the start's nets) -- against what renderers ship, with and without the footprint warp. Per N:
the verdict per integrand group (`anisamp evaluate`'s battery verdicts); over N: the slope of
log Var against log N per integrand and row, with its standard error, and the median per group.

Usage: scripts/battery_study.py [--quick] [--trials T] [--reuse]   (repository root, after a build)
"""
import argparse, datetime, json, math, os, statistics, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model)
from designed_rates import fit_slope  # noqa: E402

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))  # ANISAMP: another build
NS = [256, 1024, 4096, 16384, 65536]
# The rows whose rates the study compares (labels as the battery writes them; "optimized" is the
# designed table).
ROWS = ["optimized", "dofnet", "sobol (owen)", "padded (pmj02 tables)", "xuyv (mj)", "padded (mj pairs)", "random",
        "optimized + warp", "dofnet + warp", "sobol (owen) + warp", "padded (pmj02 tables) + warp"]
# Judged: the designed table, and dofnet (4D digital nets whose XY, UV, XU, YV are all (0,m,2)-nets,
# freshly Owen-scrambled per trial: `anisamp evaluate --sampler dofnet`), each also warped.
JUDGED = ["optimized", "optimized + warp", "dofnet", "dofnet + warp"]


def run(cmd):
    subprocess.run(cmd, check=True, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N up to 4096")
    ap.add_argument("--trials", type=int, default=200, help="battery trials per row and integrand")
    ap.add_argument("--reuse", action="store_true", help="keep tables and reports already in --out-dir")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "battery-study"))
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "battery.md"))
    ap.add_argument("--refresh-notes", action="store_true",
                    help="measure nothing: re-append docs/battery-notes.md to the page -o names, its tables kept")
    args = ap.parse_args()
    if args.refresh_notes:
        rates.refresh_generated_notes(args.o, "battery-notes.md")
        return
    ns = [n for n in NS if n <= 4096] if args.quick else NS
    os.makedirs(args.out_dir, exist_ok=True)
    start = time.time()
    reports = {}
    # Seconds each N took (optimize and both evaluations), kept beside the outputs so that a
    # --reuse run reports the time of the run that computed them.
    timing_file = os.path.join(args.out_dir, "timing.json")
    timing = {}
    if args.reuse and os.path.exists(timing_file):
        with open(timing_file) as f:
            timing = json.load(f)
    for n in ns:
        t0 = time.time()
        computed = False
        table = os.path.join(args.out_dir, "optimized-%d.npy" % n)
        ev = os.path.join(args.out_dir, "evaluation-%d" % n)
        if not (args.reuse and os.path.exists(table)):
            t_opt = time.time()
            run([EXE, "optimize", "-n", str(n), "-o", table, "--no-report", "-q"])
            timing["optimize-%d" % n] = time.time() - t_opt
            computed = True
        common = ["--target", "dof-wedge", "--trials", "20", "--baseline-sets", "8", "--battery-trials",
                  str(args.trials), "-q"]
        if not (args.reuse and os.path.exists(os.path.join(ev, "report.json"))):
            run([EXE, "evaluate", table] + common + ["-o", ev])
            computed = True
        evd = os.path.join(args.out_dir, "evaluation-dofnet-%d" % n)
        if not (args.reuse and os.path.exists(os.path.join(evd, "report.json"))):
            run([EXE, "evaluate", "--sampler", "dofnet", "-n", str(n)] + common + ["-o", evd])
            computed = True
        with open(os.path.join(ev, "report.json")) as f:
            battery = json.load(f)["battery"]
        with open(os.path.join(evd, "report.json")) as f:
            dof = json.load(f)["battery"]
        for row in battery["rows"]:
            row["label"] = row["label"].replace(table, "optimized")
        for j in battery["judgements"]:
            j["label"] = j["label"].replace(table, "optimized")
        # The baselines of both reports are the same realizations (same seed and labels): keep the
        # judged rows of the second.
        battery["rows"] += [r for r in dof["rows"] if not r["baseline"]]
        battery["judgements"] += dof["judgements"]
        reports[n] = battery
        if computed or str(n) not in timing:
            timing[str(n)] = time.time() - t0
        print("N = %d done at %.0f s" % (n, time.time() - start), file=sys.stderr)
    with open(timing_file, "w") as f:
        json.dump(timing, f)
    elapsed = sum(timing[str(n)] for n in ns)
    write_doc(args, ns, reports, elapsed, timing)


def fmt(v):
    return "%.3g" % v


def write_doc(args, ns, reports, elapsed, timing):
    first = reports[ns[0]]
    specs = [r["spec"] for r in first["rows"][0]["results"]]
    groups = []
    for r in first["rows"][0]["results"]:
        if r["group"] not in groups:
            groups.append(r["group"])
    group_of = {r["spec"]: r["group"] for r in first["rows"][0]["results"]}

    def value(n, label, spec):
        for row in reports[n]["rows"]:
            if row["label"] == label:
                for r in row["results"]:
                    if r["spec"] == spec:
                        return r
        return None

    out = []
    w = out.append
    w("# The evaluation battery: designed tables against what renderers ship, over N\n")
    w("Generated by `scripts/battery_study.py%s` on %s, %s (%d cores), %.0f s. Each N: one table of N 4D points "
      "made by `anisamp optimize -n N` with the main job's defaults (target `dof-wedge-joint`, the best of 16 "
      "dofnet starts, 200 L-BFGS iterations, XY and UV snapped back to the start's nets: "
      "[optimizer.md](optimizer.md)), then `anisamp evaluate TABLE --target dof-wedge --battery-trials %d --baseline-sets 8`: %d trials per row and "
      "integrand. What the battery holds and how each row is randomized: [the battery's contract](../src/evaluation/battery.h); "
      "in short, tables (the designed one, padded PMJ02) are Cranley-Patterson rotated per trial, Owen-scrambled "
      "Sobol' is freshly scrambled per trial (as pbrt-v4, Mitsuba 3 and Cycles use it), and `+ warp` rows map each "
      "trial onto the pixel's sheared footprint at the integrand's depth (a renderer with a depth oracle, "
      "[docs/scenes.md](scenes.md)). Since 2026-12-25 every texture is seen at %d alignments to the pixel "
      "(translations under an eighth of the pixel, as an image's pixels meet a texture at every offset; "
      "lens-only integrands stay; variances pooled within alignments: the battery's contract); the runs before "
      "saw each texture at one alignment, where the in-focus checkerboard's edges sit at multiples of 1/5, which "
      "costs Owen-scrambled nets and favours rotated tables ([battery-notes.md](battery-notes.md)).\n"
      % (" --quick" if args.quick else "", datetime.date.today().isoformat(), rates.cpu_model(), os.cpu_count(),
         elapsed, args.trials, args.trials, first.get("alignments", 1)))
    w("Seconds to make each table (`anisamp optimize -n N`, whole command): %s.\n"
      % ", ".join("N = %d: %s" % (n, ("%.0f" % timing["optimize-%d" % n]) if "optimize-%d" % n in timing else "-")
                  for n in ns))
    w("## Verdicts per group and N\n")
    w("Wins / ties / losses against the best baseline on each integrand (disjoint 95 % intervals), and the "
      "geometric mean of variance ratios (judged / best baseline; below 1 is better). Warped rows are judged "
      "against the warped baselines (Owen-scrambled Sobol' and padded PMJ02, warped).\n")
    header = "| group |" + "".join(" N = %d |" % n for n in ns)
    for judged in JUDGED:
        w("**%s**\n" % judged)
        w(header)
        w("|---|" + "---|" * len(ns))
        for g in groups:
            cells = []
            for n in ns:
                summaries = [j["groups"] for j in reports[n]["judgements"] if j["label"] == judged]
                cells.append(rates.group_cell(summaries[0], g)
                             if summaries and any(x["group"] == g for x in summaries[0]) else "-")
            w("| %s | %s |" % (g, " | ".join(cells)))
        w("")
    if len(ns) >= 3:
        w("## Rates\n")
        w("Slope of log Var against log N over N = %s (least squares, +- its standard error), per integrand; "
          "an exact zero at some N (a net integrating an aligned texture exactly) leaves that integrand out of the "
          "fit. Last table: the median slope per group.\n" % ", ".join(str(n) for n in ns))
        slopes = {}
        w("| integrand | " + " | ".join(ROWS) + " |")
        w("|---|" + "---|" * len(ROWS))
        for spec in specs:
            cells = []
            for label in ROWS:
                vs = [value(n, label, spec) for n in ns]
                if any(v is None or v["empirical"] <= 0 for v in vs):
                    cells.append("-")
                    continue
                b, se = fit_slope(ns, [v["empirical"] for v in vs])
                slopes.setdefault((group_of[spec], label), []).append(b)
                cells.append("%.2f +- %.2f" % (b, se))
            w("| `%s` | %s |" % (spec, " | ".join(cells)))
        w("")
        w("| group (median slope) | " + " | ".join(ROWS) + " |")
        w("|---|" + "---|" * len(ROWS))
        for g in groups:
            cells = []
            for label in ROWS:
                v = slopes.get((g, label))
                cells.append("%.2f" % statistics.median(v) if v else "-")
            w("| %s | %s |" % (g, " | ".join(cells)))
        w("")
    w("## N x Var at each N\n")
    for n in ns:
        w("### N = %d\n" % n)
        w("| integrand | " + " | ".join(ROWS) + " |")
        w("|---|" + "---|" * len(ROWS))
        for spec in specs:
            cells = []
            for label in ROWS:
                v = value(n, label, spec)
                cells.append(fmt(v["n_times_empirical"]) if v else "-")
            w("| `%s` | %s |" % (spec, " | ".join(cells)))
        w("")
    rates.write_generated_doc(args.o, out, "battery-notes.md")


if __name__ == "__main__":
    main()
