#!/usr/bin/env python3
"""A noise-free look at dofnet's generator-matrix seeds: the exact Owen-scrambled variance
(`anisamp gains ... --factor`, docs/owen-gains.md) of every seed 1..K, with x, y searched and with
x, y Sobol's (`xy=sobol`), against Owen-scrambled Sobol' on a panel of separable integrands that
stand for the battery's groups (sheared periodic textures inside the wedge, outside it, in
focus, XY-only and UV-only factors) and on the battery's own pixels that are products (square
lens, checker or blob: `gains --integrand`). One `gains` call per (N, integrand) scores every seed on the same
energies. Writes a Markdown table per N: each candidate's geometric mean ratio to Sobol' over the
in-wedge integrands, its worst ratio elsewhere (the issue's "lose by no more than 20 %"), and
the seeds that meet it best. Exact values: no trials, no intervals.

Usage: scripts/owen_seed_search.py [--seeds K] [--n 256,512,...] [-o FILE.md]
"""
import argparse, datetime, json, math, os, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))


def exact_panel(occluders=False):
    """(group, label, specs) of the exact defocus panel (src/evaluation/exact_panel.cpp), read from
    a design-net report (a 4-point design with no walk: milliseconds); both wedge groups are
    "in-wedge" here, the terms a net must win, and so are the occluder stand-ins with `occluders`."""
    with tempfile.TemporaryDirectory() as tmp:
        report = os.path.join(tmp, "panel.json")
        subprocess.run([EXE, "design-net", "-n", "4", "--iterations", "0", "--start-seeds", "1", "-q", "-o", report] +
                       (["--occluder-terms"] if occluders else []), check=True, capture_output=True)
        with open(report) as f:
            terms = json.load(f)["terms"]
    return [("in-wedge" if t["improve"] else t["group"], t["label"], t["specs"]) for t in terms]


def geo(values):
    return math.exp(sum(math.log(v) for v in values) / len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=16, help="matrix seeds 1..K (default 16)")
    ap.add_argument("--n", default="256,512,1024,2048,4096", help="point counts, powers of two up to 8192")
    ap.add_argument("-o", "--output", help="write the Markdown here (default: standard output)")
    args = ap.parse_args()
    ns = [int(x) for x in args.n.split(",")]
    panel = exact_panel()
    # The old default: what `dofnet` (matrices=auto) was before the designed tables (docs/net-design.md).
    candidates = ["dofnet:matrices=seeded"] + [f"dofnet:matrices={k}" for k in range(1, args.seeds + 1)] + \
                 [f"dofnet:xy=sobol,matrices={k}" for k in range(1, args.seeds + 1)]
    samplers = ["sobol"] + candidates
    started = time.time()
    lines = [f"Machine: {rates.cpu_model()}, {os.cpu_count()} cores, {datetime.date.today().isoformat()}; "
             f"`scripts/owen_seed_search.py --seeds {args.seeds} --n {args.n}`", ""]
    for n in ns:
        ratios = {c: {} for c in candidates}
        for group, label, factors in panel:
            cmd = [EXE, "gains"] + samplers + ["-n", str(n), "-d", "4", "--json"]
            for f in factors:
                cmd += ["--integrand", f] if f.startswith("pixel:") else ["--factor", f]
            out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            v = {r["sampler"]: r["owen_scrambled_variance"]["variance"] for r in out}
            for c in candidates:
                ratios[c][(group, label)] = v[c] / v["sobol"]
            print(f"N={n} {label}: done ({time.time() - started:.0f} s)", file=sys.stderr)
        rows = []
        for c in candidates:
            inside = [r for (g, _), r in ratios[c].items() if g == "in-wedge"]
            others = [r for (g, _), r in ratios[c].items() if g != "in-wedge"]
            rows.append((geo(inside), max(inside), max(others), c))
        meets = sorted(r for r in rows if r[2] <= 1.2)
        lines += [f"#### N = {n}", "",
                  "| candidate | in-wedge, geometric mean | in-wedge, worst | elsewhere, worst | " +
                  " | ".join(label for _, label, _ in panel) + " |",
                  "|---|---|---|---|" + "---|" * len(panel)]
        # The issue's criteria: beat Sobol' on every in-wedge integrand, lose by <= 20 % elsewhere.
        by_worst = sorted(meets, key=lambda r: (r[1], r[0]))
        shown = [r for r in rows if r[3] == "dofnet:matrices=seeded"] + by_worst[:3] + meets[:3] + sorted(rows)[:2]
        seen = set()
        for g, wi, wo, c in shown:
            if c in seen:
                continue
            seen.add(c)
            lines.append(f"| `{c}` | {g:.3g} | {wi:.3g} | {wo:.3g} | " +
                         " | ".join(f"{ratios[c][(grp, label)]:.3g}" for grp, label, _ in panel) + " |")
        beating = [r for r in meets if r[1] < 1]
        lines += ["", f"{len(meets)} of {len(candidates)} candidates lose by no more than 20 % outside the wedge, "
                  f"{len(beating)} of those also beat Sobol' on every in-wedge integrand; rows: the old default "
                  "(`dofnet:matrices=seeded`), the three of those with the smallest in-wedge worst, the three with the smallest "
                  "in-wedge geometric mean, the two best in the wedge whatever they lose elsewhere.", ""]
    lines.append(f"Wall time {time.time() - started:.0f} s.")
    rates.write_or_print(args.output, lines)


if __name__ == "__main__":
    main()
