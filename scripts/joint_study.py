#!/usr/bin/env python3
"""Regenerates docs/joint-study.md: three directions against the designed tables' two failures in
docs/battery.md (in-wedge gains that fade with N; XY / UV floors that do not fall with N),
measured by the evaluation battery at N = 1024, 4096, 16384, all from dofnet (seed 1):
- the XYUV term's radius grown like N^(1/3) (0.7 N^(1/3): the most the 4D sheared planes can
  hold at the d N degrees of freedom of N points) instead of the preset's 0.6 N^(1/4), which
  cannot improve a rate; with and without the floors (XY and UV terms weighted 4x, lowest
  modes boosted);
- the pairing search (`optimize --method pairing`, optimizers/pairing.h): the dofnet table's
  XY and UV kept exactly (both (0,m,2)-nets), only which (u, v) goes with which (x, y) chosen,
  toward the same N^(1/3) target; beside the unpaired dofnet table (its start), rotated as a
  table;
- choosing the start (`optimize --init-best-of 16`, optimizers/start_selection.h): of 16 dofnet
  realizations, the one with the least power at its lowest XY and UV frequencies, alone and
  optimized toward the N^(1/3) target and snapped back to it in one run;
- snapping (`optimize --snap-to-start`, optimizers/projection_snap.h): an optimized table's XY
  and UV replaced by the start's (dofnet's nets) through a minimum-cost assignment, so the
  pairing carries the optimized joint structure and XY, UV are nets again. Made here by `anisamp
  convert TABLE --snap-to START` from the tables above, which is what `optimize --snap-to-start`
  does at the end of the same run (ProjectionSnapCli.OptimizeSnapToStartEqualsOptimizeThen...).
Each: the battery's group verdicts per N (`anisamp evaluate`, 200 trials) and the median slope
of log Var against log N per group beside Owen-scrambled Sobol' and padded PMJ02.

Usage: scripts/joint_study.py [--reuse] [--ns 1024,4096,16384]   (repository root, after a build)
"""
import argparse, datetime, json, os, statistics, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model, timed_run, group_cell, write_generated_doc)
from designed_rates import fit_slope  # noqa: E402

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))  # ANISAMP: another build
PAIRING_SWEEPS = 100


def joint_target(path, n, floors):
    """dof-wedge with its XYUV radius 0.7 N^(1/3) (in the shape's N^(1/4) units, grid capped just
    above it) and, with floors, the XY and UV terms weighted 4x with their lowest modes boosted."""
    with open(os.path.join(ROOT, "targets", "presets", "dof-wedge.json")) as f:
        t = json.load(f)
    t["name"] = "dof-wedge-joint-cube%s-%d" % ("-floors" if floors else "", n)
    for p in t["projections"]:
        if p["axes"] == "xyuv":
            radius = 0.7 * n ** (1.0 / 3.0)
            p["shape"]["rho"] = radius / n ** 0.25
            p["shape"]["radius_max"] = int(radius) + 1
        if floors and p["axes"] in ("xy", "uv"):
            p["lambda"] = 4
            p["low_frequency_boost"] = {"radius": 8, "power": 2}
    with open(path, "w") as f:
        json.dump(t, f, indent=1)
    return path


# (label, how the table is made, target, extra): "optimize" variants take the target and extra
# flags; "snap" variants snap the table of variant `extra` to the dofnet start (variant 3).
VARIANTS = [
    ("preset (XYUV 0.6 N^(1/4))", "optimize", None, []),
    ("XYUV 0.7 N^(1/3)", "optimize", "cube", []),
    ("XYUV 0.7 N^(1/3) + floors", "optimize", "cube-floors", []),
    ("dofnet table (rotated)", "sample", None, []),
    ("pairing, XYUV 0.7 N^(1/3)", "optimize", "cube", ["--method", "pairing", "--iters", str(PAIRING_SWEEPS)]),
    ("preset, snapped", "snap", None, 0),
    ("XYUV 0.7 N^(1/3), snapped", "snap", "cube", 1),
    ("XYUV 0.7 N^(1/3) + floors, snapped", "snap", "cube-floors", 2),
    ("best of 16 dofnet starts (rotated)", "optimize", None, ["--init-best-of", "16", "--iters", "0"]),
    ("XYUV 0.7 N^(1/3), best of 16 starts, snapped", "optimize", "cube",
     ["--init-best-of", "16", "--snap-to-start"]),
]
START = 3  # the dofnet table: every optimized table's start
BASELINES = ["sobol (owen)", "padded (pmj02 tables)"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", default="1024,4096,16384")
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "joint-study"))
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "joint-study.md"))
    args = ap.parse_args()
    ns = [int(v) for v in args.ns.split(",")]
    os.makedirs(args.out_dir, exist_ok=True)
    total = 0.0
    made = {}     # (k, n) -> seconds to make the table
    battery = {}  # (k, n) -> the report's battery
    for n in ns:
        targets = {"cube": joint_target(os.path.join(args.out_dir, "cube-%d.json" % n), n, False),
                   "cube-floors": joint_target(os.path.join(args.out_dir, "cube-floors-%d.json" % n), n, True)}
        for k, (label, how, target, extra) in enumerate(VARIANTS):
            table = os.path.join(args.out_dir, "table-%d-%d.npy" % (k, n))
            target_arg = targets[target] if target else "dof-wedge"
            if how == "sample":
                cmd = [EXE, "sample", "dofnet", "-n", str(n), "-d", "4", "-s", "1", "-o", table]
            elif how == "snap":
                cmd = [EXE, "convert", os.path.join(args.out_dir, "table-%d-%d.npy" % (extra, n)), "--snap-to",
                       os.path.join(args.out_dir, "table-%d-%d.npy" % (START, n)), "-o", table]
            else:
                cmd = [EXE, "optimize", "-n", str(n), "--target", target_arg, "--init", "dofnet:randomize=owen", "-o", table,
                       "--no-report", "-q"] + extra
            made[(k, n)] = rates.timed_run(cmd, table + ".seconds", args.reuse, table)
            ev = os.path.join(args.out_dir, "evaluation-%d-%d" % (k, n))
            seconds = rates.timed_run(
                [EXE, "evaluate", table, "--target", target_arg, "--trials", "20", "--baseline-sets", "8",
                 "--battery-trials", str(args.trials), "-q", "-o", ev], ev + ".seconds", args.reuse,
                os.path.join(ev, "report.json"))
            total += made[(k, n)] + seconds
            with open(os.path.join(ev, "report.json")) as f:
                battery[(k, n)] = json.load(f)["battery"]
            print("N = %d, %s: %.0f s" % (n, label, made[(k, n)]), file=sys.stderr)
    out = []
    w = out.append
    w("# A joint radius that grows like N^(1/3), and tables that keep their nets: what each buys\n")
    w("Generated by `scripts/joint_study.py` on %s, %s (%d cores), %.0f s. Tables of N 4D points, all from dofnet "
      "(seed 1): L-BFGS toward `dof-wedge` or its variants (200 iterations, the main job's settings), or the pairing "
      "search (%d sweeps); each judged by the evaluation battery (`anisamp evaluate`, %d trials per row and integrand, "
      "tables Cranley-Patterson rotated per trial, Owen-scrambled Sobol' freshly scrambled: "
      "[battery.md](battery.md)).\n"
      % (datetime.date.today().isoformat(), rates.cpu_model(), os.cpu_count(), total, PAIRING_SWEEPS, args.trials))
    w("## Seconds to make each table\n")
    w("(A snapped table's seconds are the snap's alone; add its optimized table's.)\n")
    w("| table | " + " | ".join("N = %d" % n for n in ns) + " |")
    w("|---|" + "---|" * len(ns))
    for k, (label, *_rest) in enumerate(VARIANTS):
        w("| %s | %s |" % (label, " | ".join("%.0f" % made[(k, n)] for n in ns)))
    w("")
    w("## Verdicts per group: wins / ties / losses against the best baseline (variance ratio)\n")
    groups = [g["group"] for g in battery[(0, ns[0])]["judgements"][0]["groups"]]
    header = "| group | " + " | ".join("N = %d" % n for n in ns) + " |"
    for k, (label, *_rest) in enumerate(VARIANTS):
        w("**%s**\n" % label)
        w(header)
        w("|---|" + "---|" * len(ns))
        for g in groups:
            w("| %s | %s |" % (g, " | ".join(rates.group_cell(battery[(k, n)]["judgements"][0]["groups"], g)
                                             for n in ns)))
        w("")
    if len(ns) >= 3:
        w("## Median slope of log Var against log N per group\n")
        w("Least squares over N = %s per integrand (integrands with an exact zero at some N left out), then the "
          "median over the group.\n" % ", ".join(str(n) for n in ns))
        cols = [label for label, *_rest in VARIANTS] + BASELINES
        w("| group | " + " | ".join(cols) + " |")
        w("|---|" + "---|" * len(cols))

        def series(k, label):
            """spec -> (group, [empirical variance per N]) of row `label` (None: the pattern's row 0)."""
            result = {}
            for n in ns:
                rows = battery[(k, n)]["rows"]
                row = rows[0] if label is None else next(r for r in rows if r["label"] == label)
                for r in row["results"]:
                    result.setdefault(r["spec"], (r["group"], []))[1].append(r["empirical"])
            return result

        columns = [series(k, None) for k in range(len(VARIANTS))] + [series(0, b) for b in BASELINES]
        for g in groups:
            cells = []
            for col in columns:
                slopes = [fit_slope(ns, vs)[0] for group, vs in col.values() if group == g and min(vs) > 0]
                cells.append("%.2f" % statistics.median(slopes) if slopes else "-")
            w("| %s | %s |" % (g, " | ".join(cells)))
        w("")
    rates.write_generated_doc(args.o, out, "joint-study-notes.md")


if __name__ == "__main__":
    main()
