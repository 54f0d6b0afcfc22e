#!/usr/bin/env python3
"""What each part of the dof-wedge target buys: optimizes 49152 4D points (padded
multi-jitter start, the default before 2026-12-14, and 200 L-BFGS iterations) toward three
targets that add the parts of the preset one at a time, and prints the variance of each result
from its evaluation report (exact identity at the report's K, and empirical over 400 CP trials)
beside the baselines, as the Markdown table of docs/optimizer.md.

  wedges        double wedges in XU and YV (slopes 0.25..1, width 0.5 frequency), blue XY/UV
  + low modes   the wedges widened to one frequency (the lens box's sinc), joined to a zero
                disk of 0.25 sqrt(N), the lowest modes weighted up (low_frequency_boost)
  + joint XYUV  the preset: also zero power on the 4D sheared planes (sheared_planes, xyuv)

Usage: scripts/dof_ablation.py [-n N] [--iters K]   (from the repository root, after a build;
about 4-5 minutes on 2 cores at the default N)
"""
import argparse, json, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "anisamp")
OUT = os.path.join(ROOT, "out", "ablation")


def preset():
    with open(os.path.join(ROOT, "targets", "presets", "dof-wedge.json")) as f:
        return json.load(f)


def variants():
    full = preset()
    plane = [p for p in full["projections"] if len(p["axes"]) == 2]
    blue = [p for p in plane if p["axes"] in ("xy", "uv")]
    wedge = {"type": "wedge", "smin": 0.25, "smax": 1.0, "rho": 0.9}
    wedges = {"name": "wedges", "dims": 4, "tolerances": full["tolerances"],
              "projections": [{"axes": a, "shape": wedge} for a in ("xu", "yv")] + blue}
    low = {"name": "low-modes", "dims": 4, "tolerances": full["tolerances"], "projections": plane}
    return [("wedges only", wedges), ("+ low modes (width, disk, boost)", low), ("+ joint XYUV (the preset)", full)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("-n", type=int, default=49152)
    ap.add_argument("--iters", type=int, default=200)
    args = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    rows, baselines, integrands = [], None, None
    for i, (label, target) in enumerate(variants()):
        tfile = os.path.join(OUT, "target-%d.json" % i)
        with open(tfile, "w") as f:
            json.dump(target, f, indent=1)
        rdir = os.path.join(OUT, "report-%d" % i)
        cmd = [EXE, "optimize", "--target", tfile, "--init", "padded:pairs=mj", "-n", str(args.n), "--iters", str(args.iters), "-q",
               "-o", os.path.join(OUT, "points-%d.npy" % i), "--report", rdir]
        print("+", " ".join(cmd), file=sys.stderr, flush=True)
        subprocess.run(cmd, check=True)
        with open(os.path.join(rdir, "report.json")) as f:
            rep = json.load(f)
        var = rep["variance"]
        if integrands is None:
            integrands = list(dict.fromkeys(v["integrand"] for v in var))
        rows.append((label, {v["integrand"]: v for v in var if v["sampler"] == "optimized"}))
        if baselines is None:
            baselines = {}
            for v in var:
                if v["sampler"] != "optimized":
                    baselines.setdefault(v["sampler"], {})[v["integrand"]] = v
    short = ["lightfield s = 0.625 (in the wedge)", "lightfield s = 2.5 (outside)", "occluder spanning the wedge"]
    names = short if len(integrands) == 3 else integrands
    print("| pattern (N = %d) | %s |" % (args.n, " | ".join(names)))
    print("|---|" + "---|" * len(names))
    for label, vals in rows + [(b, v) for b, v in baselines.items()]:
        cells = ["%.3g / %.3g" % (vals[i]["exact"], vals[i]["empirical"]) for i in integrands]
        print("| %s | %s |" % (label, " | ".join(cells)))
    print("\n(exact / empirical variance; integrands: %s)" % "; ".join(integrands))


if __name__ == "__main__":
    main()
