#!/usr/bin/env python3
"""Regenerates docs/floor-study.md: two directions against the designed table's gap to
Owen-scrambled Sobol' in focus and on XY-only / UV-only integrands (docs/battery.md), measured at
N = 16384 with tables optimized toward dof-wedge (200 L-BFGS iterations):
- lower zero-region floors: from Owen-scrambled Sobol', the preset at the default NUFFT
  tolerance (1e-3, tightened by the optimizer as it needs), the preset at 1e-5, and the preset
  with its XY and UV terms weighted 4x and their lowest modes boosted (W times 1 + (8/|nu|)^2, as
  the XU/YV terms are) at 1e-5;
- keeping the start's strata: from dofnet (one point per cell of the 128 x 128 XY and UV grids),
  free and with --keep-strata (every point stays in its XY and UV cell);
- a per-depth-band table (slopes [0.55, 0.7]), judged by the battery on its own band (the
  battery's wedge slopes follow the target), as a renderer picking a table per pixel would use it.
Each: `anisamp check`'s zero-region means per projection and the battery's group verdicts
(`anisamp evaluate`, 200 trials).

Usage: scripts/floor_study.py [--n N] [--reuse]   (repository root, after a build)
"""
import argparse, datetime, json, os, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model)

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))  # ANISAMP: another build


def boosted_target(path):
    with open(os.path.join(ROOT, "targets", "presets", "dof-wedge.json")) as f:
        t = json.load(f)
    t["name"] = "dof-wedge-xyuv-floors"
    for p in t["projections"]:
        if p["axes"] in ("xy", "uv"):
            p["lambda"] = 4
            p["low_frequency_boost"] = {"radius": 8, "power": 2}
    with open(path, "w") as f:
        json.dump(t, f, indent=1)


def band_target(path):
    """dof-wedge narrowed to the depth band s in [0.55, 0.7] with its XYUV plane radius raised to
    1.0 N^(1/4) (scripts/band_targets.py: 42-53 % below rotated Owen-Sobol' in its band at N = 4096; 1.4 does not finish at 16384): one of a few tables a renderer would pick per
    pixel by the depth oracle."""
    with open(os.path.join(ROOT, "targets", "presets", "dof-wedge.json")) as f:
        t = json.load(f)
    t["name"] = "dof-band-0.55-0.7"
    for p in t["projections"]:
        shape = p["shape"]
        for s in (shape["shapes"] if shape["type"] == "union" else [shape]):
            if s["type"] in ("wedge", "sheared_planes"):
                s["smin"], s["smax"] = 0.55, 0.7
            if s["type"] == "sheared_planes":
                s["rho"] = 1.0
    with open(path, "w") as f:
        json.dump(t, f, indent=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=16384)
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "floor-study"))
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "floor-study.md"))
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    target_file = os.path.join(args.out_dir, "dof-wedge-xyuv-floors.json")
    boosted_target(target_file)
    band_file = os.path.join(args.out_dir, "dof-band-0.55-0.7.json")
    band_target(band_file)
    variants = [("preset, eps 1e-3", "dof-wedge", "1e-3", []), ("preset, eps 1e-5", "dof-wedge", "1e-5", []),
                ("XY, UV weighted 4x + boost, eps 1e-5", target_file, "1e-5", []),
                ("from dofnet, free", "dof-wedge", "1e-3", ["--init", "dofnet:randomize=owen"]),
                ("from dofnet, --keep-strata", "dof-wedge", "1e-3", ["--init", "dofnet:randomize=owen", "--keep-strata"]),
                ("depth band s in [0.55, 0.7], judged on its band", band_file, "1e-3", [])]
    start = time.time()
    total_seconds = 0.0  # optimize + evaluate of every variant, as recorded when computed
    results = []
    for k, (label, target, eps, extra) in enumerate(variants):
        table = os.path.join(args.out_dir, "table-%d.npy" % k)
        ev = os.path.join(args.out_dir, "evaluation-%d" % k)
        seconds = rates.timed_run([EXE, "optimize", "-n", str(args.n), "--target", target, "--eps", eps, "-o", table,
                                   "--no-report", "-q"] + extra, table + ".seconds", args.reuse, table)
        check = json.loads(subprocess.run([EXE, "check", table, "--target", "dof-wedge", "--json"],
                                          capture_output=True, text=True).stdout)
        # Judged against its own target: the battery's wedge slopes are then the target's.
        total_seconds += seconds + rates.timed_run(
            [EXE, "evaluate", table, "--target", target, "--trials", "20", "--baseline-sets", "8", "--battery-trials",
             str(args.trials), "-q", "-o", ev], ev + ".seconds", args.reuse, os.path.join(ev, "report.json"))
        with open(os.path.join(ev, "report.json")) as f:
            battery = json.load(f)["battery"]
        results.append((label, eps, seconds, check, battery))
        print("%s done at %.0f s" % (label, time.time() - start), file=sys.stderr)
    out = []
    w = out.append
    w("# Lower floors, kept strata, depth bands: what three directions buy against the XY / UV gap\n")
    w("Generated by `scripts/floor_study.py` on %s, %s (%d cores), %.0f s. N = %d; tables optimized toward "
      "`dof-wedge` (seed 1, 200 iterations) from Owen-scrambled Sobol' or, in the last two rows, dofnet; the weighted variant's target is the preset "
      "with `lambda` 4 and `low_frequency_boost` {radius 8, power 2} on its XY and UV terms (written by the script). "
      "Battery: %d trials per row and integrand; ratios are the geometric mean over each group of the table's "
      "variance over the best baseline's (Owen-scrambled Sobol' almost everywhere), as in [battery.md](battery.md).\n"
      % (datetime.date.today().isoformat(), rates.cpu_model(), os.cpu_count(), total_seconds, args.n,
         args.trials))
    w("## Zero-region mean power per projection (white noise = 1; `anisamp check --target dof-wedge`)\n")
    projections = [p["projection"] for p in results[0][3]["projections"]]
    w("| table | optimize s | " + " | ".join(projections) + " |")
    w("|---|---|" + "---|" * len(projections))
    for label, eps, seconds, check, _ in results:
        means = {p["projection"]: p["zero_mean"] for p in check["projections"]}
        w("| %s | %.0f | %s |" % (label, seconds, " | ".join("%.3g" % means[p] for p in projections)))
    w("")
    w("## Battery: wins / ties / losses (ratio) per group\n")
    groups = [g["group"] for g in results[0][4]["judgements"][0]["groups"]]
    w("| group | " + " | ".join(r[0] for r in results) + " |")
    w("|---|" + "---|" * len(results))
    for g in groups:
        cells = [rates.group_cell(r[4]["judgements"][0]["groups"], g) for r in results]
        w("| %s | %s |" % (g, " | ".join(cells)))
    w("")
    rates.write_generated_doc(args.o, out, "floor-study-notes.md")


if __name__ == "__main__":
    main()
