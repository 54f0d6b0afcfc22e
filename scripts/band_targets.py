#!/usr/bin/env python3
"""Per-depth-band targets: does a narrower wedge buy what the counting argument of
docs/optimizer.md predicts? The dof-wedge preset with its slopes narrowed from [0.25, 1] to
[0.55, 0.7] (a band of depths around s = 0.625) and the radius of its joint XYUV sheared-plane
term raised from 0.6 N^(1/4) to RHO N^(1/4) (a five times narrower band has five times fewer
plane modes, so the realizable zero radius grows by about 5^(1/3) = 1.7). Each table is
optimized from Owen-scrambled Sobol' (the default start), and its variance taken by the pair sum
(no truncation) on a defocused disk texture inside the band (s = 0.625) and outside it (0.3),
against Owen-scrambled Sobol' (4 realizations, +- its standard error).

Usage: scripts/band_targets.py [--quick]   (from the repository root, after a build)
Prints the Markdown table of docs/optimizer.md.
"""
import argparse, datetime, json, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model)

EXE = os.path.join(ROOT, "build", "anisamp")
OUT = os.path.join(ROOT, "out", "band-targets")
SLOPES = [0.625, 0.3]


def band_target(rho):
    t = json.load(open(os.path.join(ROOT, "targets", "presets", "dof-wedge.json")))
    t["name"] = "dof-band-0.55-0.7-rho-{}".format(rho)
    for p in t["projections"]:
        shape = p["shape"]
        parts = shape["shapes"] if shape["type"] == "union" else [shape]
        for s in parts:
            if s["type"] in ("wedge", "sheared_planes"):
                s["smin"], s["smax"] = 0.55, 0.7
            if s["type"] == "sheared_planes":
                s["rho"] = rho
    return t


def pairs(source, n, slope):
    cmd = [EXE, "variance"] + source + ["--integrand", "lightfield:d=4,tex=disk,tex.r=0.3,s={}".format(slope),
                                        "--method", "pairs", "--json", "-q"]
    if source[0] == "--sampler":
        cmd += ["-n", str(n), "-d", "4", "-m", "4"]
    p = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["pairs"]
    return p["variance"], p["standard_error"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N = 4096 only")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    ns = [4096] if a.quick else [4096, 16384]
    targets = [("dof-wedge (slopes 0.25..1, planes to 0.6 N^(1/4))", "dof-wedge")]
    for rho in [0.6, 1.0, 1.4, 2.0]:
        path = os.path.join(OUT, "band-{}.json".format(rho))
        with open(path, "w") as f:
            json.dump(band_target(rho), f, indent=1)
        targets.append(("band 0.55..0.7, planes to {} N^(1/4)".format(rho), path))
    rows = []
    for n in ns:
        sob = {s: pairs(["--sampler", "sobol", "--randomize", "owen"], n, s) for s in SLOPES}
        rows.append("| {} | Owen-Sobol' (4 realizations) | {} |".format(
            n, " | ".join("{:.3g} +- {:.2g}".format(*sob[s]) for s in SLOPES)))
        for label, target in targets:
            pts = os.path.join(OUT, "{}-{}.npy".format(os.path.basename(target).replace(".json", ""), n))
            subprocess.run([EXE, "optimize", "--target", target, "-n", str(n), "-q", "--no-report", "-o", pts],
                           check=True, capture_output=True)
            cells = []
            for s in SLOPES:
                v, _ = pairs([pts], n, s)
                cells.append("{:.3g} ({:+.0f} %)".format(v, 100 * (v / sob[s][0] - 1)))
            rows.append("| {} | {} | {} |".format(n, label, " | ".join(cells)))
            print(rows[-1], file=sys.stderr, flush=True)
    print("Machine: {}, {} cores, {}.\n".format(rates.cpu_model(), os.cpu_count(), datetime.date.today().isoformat()))
    print("| N | table | s = 0.625 (in the band) | s = 0.3 (outside it) |")
    print("|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    sys.exit(main())
