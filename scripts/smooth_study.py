#!/usr/bin/env python3
"""Regenerates docs/smooth-study.md: why the main job's design loses on smooth textures, and what
three changes to it buy. Variants of `anisamp optimize` (the main job's defaults unless said),
each judged by the evaluation battery (`anisamp evaluate TABLE --target dof-wedge
--battery-trials 200`), and two spectrum measurements:
  - N = 4096: a hyperbolic-cross zero region (target shape `cross`, what a (0,m,2)-net has) added
    to XU and YV (kappa 1/64, 1/16), the same without the snap, the cross in every projection
    without the snap, and two more optimize-then-snap rounds (50 iterations each) after the first;
  - N = 16384: the cross (kappa 1/64) again, a 4D zero ball of radius 0.45 N^(1/4) added to the joint term, and the sheared
    planes twice as thick (width_freq 2);
  - the XU power in the bands |nu_u| <= 3 along the nu_x axis (where a pixel's box edges put
    their energy), snapped and not;
  - the mean power on the sheared planes' lowest modes (|nu_j| <= 3), designed table against
    Owen-scrambled Sobol';
  - the N = 4096 table's variance when only x or only u is shifted, and under a shift followed by
    the tent fold, against Owen-scrambled Sobol'.

Usage: scripts/smooth_study.py [--reuse] [--out-dir DIR]   (repository root, after a build)
"""
import argparse, datetime, itertools, json, os, subprocess, sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model, group_cell, write_generated_doc)

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
PRESET = os.path.join(ROOT, "targets", "presets", "dof-wedge-joint.json")
EVALUATE = ["--target", "dof-wedge", "--trials", "20", "--baseline-sets", "8", "--battery-trials", "200", "-q"]


def run(cmd):
    subprocess.run(cmd, check=True, capture_output=True, text=True)


def preset():
    with open(PRESET) as f:
        return json.load(f)


def with_cross(kappa, axes):
    t = preset()
    t["name"] = "joint-cross-%d" % round(1 / kappa)
    for p in t["projections"]:
        if p["axes"] in axes:
            cross = {"type": "cross", "kappa": kappa, "rho": 0.9}
            if p["shape"]["type"] == "union":
                p["shape"]["shapes"].append(cross)
            else:
                p["shape"] = {"type": "union", "shapes": [p["shape"], cross]}
    return t


def with_ball():
    t = preset()
    t["name"] = "joint-ball"
    t["projections"].append({"axes": "xyuv", "lambda": 16, "shape": {"type": "blue", "rho": 0.45, "radius_max": 8}})
    return t


def with_thick_planes():
    t = preset()
    t["name"] = "joint-thick"
    for p in t["projections"]:
        if p["axes"] == "xyuv":
            p["shape"]["width_freq"] = 2
    return t


# (name, N, target JSON or None for the preset, extra optimize flags, what it is)
VARIANTS = [
    ("default-4096", 4096, None, [], "the main job's defaults"),
    ("cross64-4096", 4096, with_cross(1 / 64, ("xu", "yv")), [], "+ cross kappa 1/64 in XU, YV"),
    ("cross16-4096", 4096, with_cross(1 / 16, ("xu", "yv")), [], "+ cross kappa 1/16 in XU, YV"),
    ("cross16-free-4096", 4096, with_cross(1 / 16, ("xu", "yv")), ["--no-snap-to-start"],
     "+ cross 1/16 in XU, YV, not snapped"),
    ("crossall16-free-4096", 4096, with_cross(1 / 16, ("xu", "yv", "xy", "uv")), ["--no-snap-to-start"],
     "+ cross 1/16 in every projection, not snapped"),
    ("default-16384", 16384, None, [], "the main job's defaults"),
    ("cross64-16384", 16384, with_cross(1 / 64, ("xu", "yv")), [], "+ cross kappa 1/64 in XU, YV"),
    ("ball-16384", 16384, with_ball(), [], "+ 4D zero ball 0.45 N^(1/4)"),
    ("thick-16384", 16384, with_thick_planes(), [], "sheared planes 2 frequencies thick"),
]


def make_tables(args):
    for name, n, target, extra, _ in VARIANTS:
        table = os.path.join(args.out_dir, name + ".npy")
        if args.reuse and os.path.exists(table):
            continue
        cmd = [EXE, "optimize", "-n", str(n), "--no-report", "-q", "-o", table] + extra
        if target is not None:
            path = os.path.join(args.out_dir, name + ".json")
            with open(path, "w") as f:
                json.dump(target, f, indent=1)
            cmd += ["--target", path]
        run(cmd)
    # The net itself as a table (one realization, rotated per trial like any table): how much of
    # the smooth-pixel gap is the rotation rather than the design.
    net = os.path.join(args.out_dir, "dofnet-table-16384.npy")
    if not (args.reuse and os.path.exists(net)):
        run([EXE, "sample", "dofnet", "-n", "16384", "-d", "4", "-s", "2", "-o", net])
    # Optimize-then-snap rounds from one explicit dofnet start (the start must be known to snap to).
    start = os.path.join(args.out_dir, "rounds-start.npy")
    rounds = [os.path.join(args.out_dir, "rounds-%d.npy" % k) for k in (1, 2, 3)]
    if not (args.reuse and os.path.exists(rounds[-1])):
        target = os.path.join(args.out_dir, "cross16-4096.json")
        run([EXE, "sample", "dofnet", "-n", "4096", "-d", "4", "-s", "3", "-o", start])
        run([EXE, "optimize", "--target", target, "-n", "4096", "--init", start, "--snap-to-start", "--no-report", "-q",
             "-o", rounds[0]])
        for k in (1, 2):
            free = os.path.join(args.out_dir, "rounds-%d-free.npy" % k)
            run([EXE, "optimize", "--target", target, "-n", "4096", "--init", rounds[k - 1], "--iters", "50",
                 "--no-report", "-q", "-o", free])
            run([EXE, "convert", free, "--snap-to", start, "-o", rounds[k]])


def evaluations(args):
    tables = [v[0] for v in VARIANTS] + ["dofnet-table-16384", "rounds-1", "rounds-3"]
    out = {}
    for name in tables:
        ev = os.path.join(args.out_dir, "ev-" + name)
        if not (args.reuse and os.path.exists(os.path.join(ev, "report.json"))):
            run([EXE, "evaluate", os.path.join(args.out_dir, name + ".npy")] + EVALUATE + ["-o", ev])
        with open(os.path.join(ev, "report.json")) as f:
            out[name] = json.load(f)["battery"]
    return out


def judged(battery):
    return [j for j in battery["judgements"] if "warp" not in j["label"]][0]


def ratio_rows(battery):
    """Per integrand: (group, spec, designed / Owen-Sobol' empirical variance)."""
    rows = {r["label"]: r for r in battery["rows"]}
    label = judged(battery)["label"]
    sobol = rows["sobol (owen)"]["results"]
    return [(r["group"], r["spec"], rows[label]["results"][i]["empirical"] / r["empirical"])
            for i, r in enumerate(sobol)]


def xu_axis_bands(path):
    """Mean XU power on |nu_u| = 1..3 for 17 <= |nu_x| < 58 (both axes' bands), white noise = 1."""
    spec = path + ".xu.npy"
    run([EXE, "spectrum", path, "--proj", "xu", "--res", "128", "-o", spec, "-q"])
    P, R = np.load(spec), 128
    vals = [P[R + c, R + a] for c in (1, 2, 3) for a in range(17, 58)] + \
           [P[R + a, R + c] for c in (1, 2, 3) for a in range(17, 58)]
    return float(np.mean(vals))


def plane_low_modes(path):
    """Mean 4D power over the modes |nu_j| <= 3 within one frequency of the planes s in [0.25, 1]."""
    spec = path + ".xyuv.npy"
    run([EXE, "spectrum", path, "--axes", "all", "--res", "3", "--method", "direct", "-o", spec, "-q"])
    R = 3
    P = np.load(spec).reshape((2 * R + 1,) * 4)  # first axis fastest: P[v][u][y][x]
    vals = []
    for a, b, c, d in itertools.product(range(-R, R + 1), repeat=4):
        if (a, b) == (0, 0) or (c, d) == (0, 0):
            continue
        if any(abs(c - s * a) <= 1 and abs(d - s * b) <= 1 for s in np.linspace(0.25, 1, 31)):
            vals.append(P[d + R, c + R, b + R, a + R])
    return float(np.mean(vals))


ROTATION_INTEGRANDS = ["pixel:s=0.625,tex=gauss,tex.sigma=0.15", "pixel:s=0.0625,tex=gauss,tex.sigma=0.15",
                       "lightfield:d=4,tex=disk,tex.r=0.3,s=1"]
# How 200 copies of the N = 4096 table are randomized: a shift of every axis (the battery's
# rotation), of x alone, of u alone (diagnostics: a partial shift leaves the estimate biased, the
# variance is about the trials' own mean), and a shift followed by the tent (baker's) fold
# t -> 1 - |2t - 1| of every axis (unbiased, and the folded integrand has no jump at the box's faces).
ROTATIONS = [("every axis shifted (the battery's rotation)", [1, 1, 1, 1], False), ("x alone", [1, 0, 0, 0], False),
             ("u alone", [0, 0, 1, 0], False), ("every axis shifted, then tent-folded", [1, 1, 1, 1], True)]


def rotation_study(args):
    """Variance of the default N = 4096 table under each randomization of ROTATIONS and of
    Owen-scrambled Sobol' (fresh scrambles), on ROTATION_INTEGRANDS; 200 trials each."""
    table = np.load(os.path.join(args.out_dir, "default-4096.npy"))
    rng = np.random.default_rng(7)
    out = {}
    for k, (label, mask, fold) in enumerate(ROTATIONS):
        path = os.path.join(args.out_dir, "rotation-%d.npy" % k)
        if not (args.reuse and os.path.exists(path)):
            copies = np.empty((200,) + table.shape)
            for t in range(200):
                r = (table + rng.random(4) * np.array(mask)) % 1.0
                copies[t] = np.minimum(1 - np.abs(2 * r - 1), np.nextafter(1.0, 0.0)) if fold else r
            np.save(path, copies)
        out[label] = path
    cache = os.path.join(args.out_dir, "rotation-variances.json")
    values = rates.load_json_cache(cache, args.reuse)
    for spec in ROTATION_INTEGRANDS:
        for label, path in out.items():
            if label + "|" + spec not in values:
                values[label + "|" + spec] = rates.empirical_variance(EXE, [path], spec, 200, ["--randomize", "none"])
        if "sobol|" + spec not in values:
            values["sobol|" + spec] = rates.empirical_variance(
                EXE, ["--sampler", "sobol", "-n", 4096, "-d", 4], spec, 200, ["--randomize", "owen"])
    rates.save_json_cache(cache, values)
    return values


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reuse", action="store_true", help="keep tables and reports already in --out-dir")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "smooth-study"))
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "smooth-study.md"))
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    make_tables(args)
    reports = evaluations(args)
    sobol = {}
    for n in (4096, 16384):
        path = os.path.join(args.out_dir, "sobol-%d.npy" % n)
        if not (args.reuse and os.path.exists(path)):
            run([EXE, "sample", "sobol", "--randomize", "owen", "-n", str(n), "-d", "4", "-m", "4", "-o", path])
        sobol[n] = path

    out = []
    w = out.append
    w("# Smooth textures: where the main job's design loses, and the changes tried\n")
    w("Generated by `scripts/smooth_study.py` on %s, %s (%d cores). Tables of N 4D points by "
      "`anisamp optimize` (the main job's defaults unless the row says otherwise; targets built from "
      "`targets/presets/dof-wedge-joint.json` and kept beside the tables), each judged by `anisamp evaluate "
      "TABLE --target dof-wedge --battery-trials 200 --baseline-sets 8` (the table rotated per trial, "
      "Owen-scrambled Sobol' freshly scrambled: [battery.md](battery.md)).\n"
      % (datetime.date.today().isoformat(), rates.cpu_model(), os.cpu_count()))
    w("## Verdicts per group (wins / ties / losses against the best baseline, geometric-mean ratio)\n")
    names = [v[0] for v in VARIANTS] + ["dofnet-table-16384", "rounds-1", "rounds-3"]
    what = {v[0]: "N = %d, %s" % (v[1], v[4]) for v in VARIANTS}
    what["dofnet-table-16384"] = "N = 16384, one dofnet realization as a table (not optimized)"
    what["rounds-1"] = "N = 4096, cross 1/16, from one dofnet start, snapped (round 1)"
    what["rounds-3"] = "the same after two more rounds of 50 iterations and a snap"
    groups = [g["group"] for g in judged(reports[names[0]])["groups"]]
    w("| table | " + " | ".join(groups) + " |")
    w("|---|" + "---|" * len(groups))
    for name in names:
        summary = judged(reports[name])["groups"]
        w("| %s | %s |" % (what[name], " | ".join(rates.group_cell(summary, g) for g in groups)))
    w("")
    w("## Smooth and periodic in-wedge integrands: variance / Owen-Sobol's\n")
    specs = [(g, s) for g, s, _ in ratio_rows(reports[names[0]]) if "gauss" in s or g == "wedge-periodic"]
    w("| table | " + " | ".join("`%s`" % s for _, s in specs) + " |")
    w("|---|" + "---|" * len(specs))
    for name in names:
        r = {s: v for _, s, v in ratio_rows(reports[name])}
        w("| %s | %s |" % (what[name], " | ".join("%.2f" % r[s] for _, s in specs)))
    w("")
    w("## Spectra\n")
    w("Mean XU power on the bands 1 <= |nu_u| <= 3, 17 <= |nu_x| < 58 and the mirror bands (white noise = 1; "
      "a net's hyperbolic cross is low there):\n")
    w("| table | XU bands |")
    w("|---|---|")
    for label, table in [("dofnet (one realization, N = 4096)", "rounds-start"), (what["cross16-4096"], "cross16-4096"),
                         (what["cross16-free-4096"], "cross16-free-4096"), (what["default-4096"], "default-4096")]:
        w("| %s | %.3f |" % (label, xu_axis_bands(os.path.join(args.out_dir, table + ".npy"))))
    w("")
    w("Mean 4D power on the sheared planes' lowest modes (|nu_j| <= 3, within one frequency of a plane "
      "s in [0.25, 1]):\n")
    w("| N | designed (main job's defaults) | Owen-scrambled Sobol' (4 realizations) |")
    w("|---|---|---|")
    for n in (4096, 16384):
        w("| %d | %.3g | %.3g |" % (n, plane_low_modes(os.path.join(args.out_dir, "default-%d.npy" % n)),
                                    plane_low_modes(sobol[n])))
    w("")
    values = rotation_study(args)
    w("## Which axis's rotation costs, and a fold instead\n")
    w("The N = 4096 table (the main job's defaults) in 200 copies, each randomized as the row says, judged by "
      "`anisamp variance COPIES.npy --method empirical --randomize none --trials 200`; variance / Owen-scrambled "
      "Sobol's (`variance --sampler sobol --randomize owen --trials 200`). Shifting one axis alone is a diagnostic "
      "(biased: the variance is about the trials' mean); the fold t -> 1 - |2t - 1| after the shift is unbiased.\n")
    w("| randomization | " + " | ".join("`%s`" % s for s in ROTATION_INTEGRANDS) + " |")
    w("|---|" + "---|" * len(ROTATION_INTEGRANDS))
    for label, _, _ in ROTATIONS:
        w("| %s | %s |" % (label, " | ".join("%.2f" % (values[label + "|" + s] / values["sobol|" + s])
                                             for s in ROTATION_INTEGRANDS)))
    w("")
    rates.write_generated_doc(args.o, out, "smooth-study-notes.md")


if __name__ == "__main__":
    main()
