#!/usr/bin/env python3
"""Where an integrand sits against the dyadic grid, and which PMJ02 table a renderer ships: the two
things besides the sampler that moved the evaluation battery's in-focus and lens-only verdicts.
Exact values, no trials:

1. The in-focus checkerboard pixel (`pixel:s=0,tex=checker,tex.scale=5`) at its own alignment
   (edges at multiples of 1/5, the pixel box holding five squares exactly) and at the battery's 8
   alignments (translations under 1/8 of the pixel, src/evaluation/battery.h): Owen-scrambled
   (0,m,2)-nets (`anisamp gains`: every base-2 (0,m,2)-net in XY has the same variance, Sobol''s
   and dofnet's alike) against Cranley-Patterson rotated PMJ02 tables (`anisamp variance
   --method pairs`: the CP identity over one set's point pairs, per set).
2. The designed tables against Owen-Sobol' on the in-wedge pixels of the exact panel, at the
   battery's alignments and at the one the tables were designed on: is the design tied to it?
3. The lens-only smooth term (`gauss:d=2,sigma=0.1`, periodic; the battery's `embed:axes=uv`):
   the exact CP variance of single PMJ02 sets, one per seed, against every Owen-scrambled
   (0,m,2)-net's.

Writes docs/alignment-study.md (machine, date, each part's wall time).
Usage: scripts/alignment_study.py [--quick] [-o FILE.md]   (repository root, after a build)
"""
import argparse, datetime, json, os, statistics, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
CACHE = os.path.join(ROOT, "out", "owen-rates", "energies")


def small_battery_report():
    """The battery part of a small evaluate run's report (64 random points, 16 trials): what the
    battery holds (its integrands, groups and alignments) without measuring anything that matters."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([EXE, "evaluate", "--sampler", "random", "-n", "64", "-d", "4", "--trials", "2",
                        "--battery-trials", "16", "--battery-alignments", "8", "--baseline-sets", "1", "-q",
                        "-o", os.path.join(tmp, "ev")], check=True, capture_output=True)
        with open(os.path.join(tmp, "ev", "report.json")) as f:
            return json.load(f)["battery"]


def dofnet_battery(n, judges, trials, seed=1, out=None):
    """The battery part of `anisamp evaluate --sampler dofnet:randomize=owen -n N --judge J...` with
    the studies' settings (target dof-wedge, 20 trials for the prediction, 8 baseline sets, T
    battery trials, `seed`): Owen's dofnet and each judged sampler against the baselines. The report
    goes to the folder `out` (kept) or a temporary one."""
    def run(folder):
        args = [EXE, "evaluate", "--sampler", "dofnet:randomize=owen", "-n", str(n), "-d", "4"]
        for j in judges:
            args += ["--judge", j]
        subprocess.run(args + ["--target", "dof-wedge", "--trials", "20", "--battery-trials", str(trials), "--baseline-sets",
                               "8", "--seed", str(seed), "-q", "-o", folder], check=True, capture_output=True)
        with open(os.path.join(folder, "report.json")) as f:
            return json.load(f)["battery"]
    if out:
        return run(out)
    with tempfile.TemporaryDirectory() as tmp:
        return run(os.path.join(tmp, "ev"))


def battery_offsets():
    """The battery's 8 alignments (batteryAlignmentOffset)."""
    return [tuple(o) for o in small_battery_report()["alignment_offsets"]]


def translated(spec, dx, dy):
    return f"{spec},tex.dx={dx:.9f},tex.dy={dy:.9f}"


def run_json(args):
    return json.loads(subprocess.run([EXE] + args, check=True, capture_output=True, text=True).stdout)


def owen(samplers, n, spec):
    """N Var of each Owen-scrambled sampler on a 4D product (exact): a product pixel spec, or a list
    of factor specs (AXES=INTEGRAND, or one pixel: spec)."""
    factors = []
    for f in [spec] if isinstance(spec, str) else spec:
        factors += ["--integrand", f] if f.startswith("pixel:") else ["--factor", f]
    out = run_json(["gains"] + samplers + ["-n", str(n), "-d", "4"] + factors + ["--variance-only", "--json",
                                                                                 "--energies-cache", CACHE])
    out = out if isinstance(out, list) else [out]
    return {r["sampler"]: n * r["owen_scrambled_variance"]["variance"] for r in out}


def pmj02_cp(n, seed, integrand, method):
    """N Var of one CP-rotated PMJ02 set (2D) on a 2D integrand (exact identity or pair sum), and
    the method's own error (N times: exact's remainder bound, the pair sum's resolution error)."""
    # The pair sum's grid table: its resolution error falls with the grid (about 5 % of the value
    # at N = 4096 with 2048 lags a side, 10 % at 16384 with 8192); the table reports the largest.
    extra = ["--pairs-grid", "8192" if n >= 16384 else "4096"] if method == "pairs" else []
    j = run_json(["variance", "--sampler", "pmj02", "-n", str(n), "-d", "2", "-m", "1", "--seed", str(seed),
                  "--integrand", integrand, "--method", method, "-q", "--json"] + extra)
    r = j[method]
    return n * r["variance"], n * r.get("resolution_error", r.get("truncation_bound", 0.0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N = 1024 only, fewer sets")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "alignment-study.md"))
    a = ap.parse_args()
    ns = [1024] if a.quick else [1024, 4096, 16384]
    seeds = [1, 2] if a.quick else [1, 2, 3, 4]
    al = battery_offsets()
    lines = ["# Alignment and table luck: exact variances behind the battery's in-focus and lens-only verdicts (generated)", "",
             f"`scripts/alignment_study.py{' --quick' if a.quick else ''}`; machine: {rates.cpu_model()}, "
             f"{os.cpu_count()} cores, {datetime.date.today().isoformat()}. N Var throughout. What it means: "
             "[battery-notes.md](battery-notes.md).", ""]

    # 1. The in-focus checkerboard.
    t0 = time.time()
    checker = "pixel:s=0,tex=checker,tex.scale=5"
    lines += ["## 1. The in-focus checkerboard: its own alignment against the battery's eight", "",
              f"Owen: every Owen-scrambled (0,m,2)-net in XY (`anisamp gains sobol -n N --integrand {checker}`, then "
              "with `tex.dx`, `tex.dy` at each of the battery's 8 alignments, mean). PMJ02: one CP-rotated 2D set per "
              f"seed {seeds[0]}..{seeds[-1]} (`anisamp variance --sampler pmj02 -d 2 -m 1 --method pairs --pairs-grid G`, "
              "G = 4096, 8192 from N = 16384 "
              "on `pixel:d=2,...`), mean over the seeds, and at the alignments the mean over seeds and alignments "
              "(alignment k with the seed of index k mod the seed count); the last column is the largest resolution "
              "error the pair sum reports in the row, as a fraction of its value.", "",
              "| N | Owen, own alignment | Owen, 8 alignments | PMJ02 table, own alignment | PMJ02 table, 8 alignments | "
              "Owen / PMJ02, own | Owen / PMJ02, 8 alignments | pair-sum resolution |", "|---|---|---|---|---|---|---|---|"]
    for n in ns:
        own = owen(["sobol"], n, checker)["sobol"]
        aligned = statistics.mean(owen(["sobol"], n, translated(checker, dx, dy))["sobol"] for dx, dy in al)
        flat = checker.replace("pixel:s=0,", "pixel:d=2,")
        own_sets = [pmj02_cp(n, s, flat, "pairs") for s in seeds]
        al_sets = [pmj02_cp(n, seeds[k % len(seeds)], translated(flat, dx, dy), "pairs") for k, (dx, dy) in enumerate(al)]
        p_own = statistics.mean(v for v, _ in own_sets)
        p_al = statistics.mean(v for v, _ in al_sets)
        resolution = max(err / v for v, err in own_sets + al_sets)
        lines.append(f"| {n} | {own:.4g} | {aligned:.4g} | {p_own:.4g} | {p_al:.4g} | {own / p_own:.2f} | {aligned / p_al:.2f} | "
                     f"{resolution:.3f} |")
        print(f"checker N = {n} done at {time.time() - t0:.0f} s", file=sys.stderr)
    lines += ["", f"({time.time() - t0:.0f} s.)", ""]

    # 2. The designs at the battery's alignments.
    t0 = time.time()
    lines += ["## 2. The designed tables at the battery's alignments", "",
              "dofnet / Owen-Sobol' (exact, `anisamp gains sobol dofnet`) at the alignment the tables were designed "
              "on and the mean of each over the 8 alignments.", "",
              "| integrand | N | own alignment | 8 alignments |", "|---|---|---|---|"]
    for spec in ["pixel:s=0.625,tex=checker,tex.scale=5", "pixel:s=1,tex=checker,tex.scale=5",
                 "pixel:s=0.625,tex=gauss,tex.sigma=0.15"]:
        for n in ns:
            own = owen(["sobol", "dofnet"], n, spec)
            rows = [owen(["sobol", "dofnet"], n, translated(spec, dx, dy)) for dx, dy in al]
            ms, md = statistics.mean(r["sobol"] for r in rows), statistics.mean(r["dofnet"] for r in rows)
            lines.append(f"| `{spec}` | {n} | {own['dofnet'] / own['sobol']:.3f} | {md / ms:.3f} |")
    lines += ["", f"({time.time() - t0:.0f} s.)", ""]

    # 3. The lens-only smooth term: which PMJ02 set.
    t0 = time.time()
    gauss = "gauss:d=2,sigma=0.1"
    spread_seeds = range(1, 5 if a.quick else 13)
    lines += ["## 3. The lens-only smooth term: one PMJ02 set against another", "",
              f"`{gauss}` (periodic: the battery's `embed:axes=uv,g=gauss,g.sigma=0.1`, which alignments leave alone). "
              f"PMJ02: the exact CP variance of one set per seed {spread_seeds[0]}..{spread_seeds[-1]} (`anisamp "
              "variance --sampler pmj02 -d 2 -m 1 --method exact`); Owen: every Owen-scrambled (0,m,2)-net "
              f"(`anisamp gains sobol -d 2 --factor xy={gauss}`).", "",
              "| N | Owen | PMJ02 sets: min | median | mean | max | Owen / PMJ02 mean |", "|---|---|---|---|---|---|---|"]
    for n in ns:
        o = run_json(["gains", "sobol", "-n", str(n), "-d", "2", "--factor", f"xy={gauss}", "--variance-only", "--json",
                      "--energies-cache", CACHE])
        o = (o[0] if isinstance(o, list) else o)["owen_scrambled_variance"]["variance"] * n
        sets = [pmj02_cp(n, s, gauss, "exact")[0] for s in spread_seeds]
        lines.append(f"| {n} | {o:.4g} | {min(sets):.4g} | {statistics.median(sets):.4g} | {statistics.mean(sets):.4g} | "
                     f"{max(sets):.4g} | {o / statistics.mean(sets):.2f} |")
        print(f"gauss N = {n} done at {time.time() - t0:.0f} s", file=sys.stderr)
    lines += ["", f"({time.time() - t0:.0f} s.)", ""]
    tmp = a.output + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, a.output)
    print("wrote " + a.output, file=sys.stderr)


if __name__ == "__main__":
    main()
