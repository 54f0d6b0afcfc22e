#!/usr/bin/env python3
"""One Owen scramble chosen for dofnet, then XORed per pixel (`randomize=owen-xor,scramble=S`):
what choosing the scramble buys on the evaluation battery's smooth XY-only and UV-only terms,
where goal 3(c) of issue #11 failed, exactly, and what it costs elsewhere, on trials.

1. Exact (`anisamp variance --method xor`: each set's variance under a random digital shift,
   variance/digital_shift_variance.h): K Owen realizations of dofnet (seed 1, sets 0..K-1) on
   the selection panel (smooth terms: the lens Gaussian on UV, centred as the battery has it;
   the smooth in-focus pixel and the XY-only Gaussian at the battery's 8 alignments) and on guard
   terms (the lens disk, the in-focus disk edge at 2 alignments). The realizations' mean is the
   Owen-scrambled variance (checked against `anisamp gains`, which every (0,m,2)-net shares); the
   chosen scramble is the realization with the least geometric mean over the panel's terms
   (each term's value divided by its mean over the K) among those no worse than that mean on
   any guard term (all of them, if none is). The tables have 2^11 cells per axis, exact for nets
   of N <= 2048 (variance/digital_shift_variance.h); at N = 4096 the ranking is approximate and
   the chosen scramble's values come from trials (20000 per term and alignment) instead.
2. Trials: `anisamp evaluate --sampler dofnet --judge dofnet:randomize=owen-xor,scramble=S`, the
   battery's groups (8 alignments) against the best baseline, Owen's dofnet beside it.
3. The in-wedge price, on trials (N <= 1024): the panel's best 8 candidates (guards kept) judged
   in one battery run (seed 101); the one with the least geometric mean over the four in-wedge
   groups is judged again on fresh trials (seed 202), so that the verdict is not the choice's noise.

Part 1's exact values are kept in out/scramble-selection/exact.json between runs (--reuse).

Writes docs/scramble-selection.md (machine, date, wall time).
Usage: scripts/scramble_selection.py [--quick] [--candidates K] [--reuse] [-o FILE.md]   (repository root, after a build)
"""
import argparse, datetime, math, os, statistics, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, write_generated_doc)
from alignment_study import battery_offsets, dofnet_battery, run_json  # noqa: E402
from lens_study import owen  # noqa: E402  (every Owen-scrambled (0,m,2)-net on a 2D term, exact)
from owen_seed_search import geo  # noqa: E402
from table_draws import quantile  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LEVELS = 11        # dyadic levels per axis of the 2D tables: exact for nets of N <= 2^(LEVELS - 1)
CHECK_TRIALS = 20000


def embed(axes, spec):
    """A 2D term read on two axes of the 4D points: `embed:axes=..,d=4,g=NAME,g.KEY=V,...` (the
    term's own d key goes: the embedding fixes it)."""
    name, _, keys = spec.partition(":")
    inner = "".join(f",g.{k}" for k in keys.split(",") if k and not k.startswith("d="))
    return f"embed:axes={axes},d=4,g={name}{inner}"


def terms(al):
    """(name, role, axes, [2D specs]): a term's value is the mean over its specs (alignments)."""
    pixel = lambda tex, dx, dy: f"pixel:d=2,{tex},tex.dx={dx:.9f},tex.dy={dy:.9f}"
    gauss = lambda dx, dy: f"gauss:sigma=0.1,cx={0.5 + dx:.9f},cy={0.5 + dy:.9f}"
    return [("lens Gaussian (uv-only, sigma 0.1)", "panel", "uv", ["gauss:sigma=0.1"]),
            ("smooth in-focus pixel (tex=gauss,tex.sigma=0.15)", "panel", "xy",
             [pixel("tex=gauss,tex.sigma=0.15", dx, dy) for dx, dy in al]),
            ("xy-only Gaussian (sigma 0.1)", "panel", "xy", [gauss(dx, dy) for dx, dy in al]),
            ("lens disk (uv-only, r 0.3)", "guard", "uv", ["disk:r=0.3"]),
            ("in-focus disk edge (tex=disk,tex.r=0.3)", "guard", "xy",
             [pixel("tex=disk,tex.r=0.3", dx, dy) for dx, dy in al[:2]])]


def xor_values(sampler, n, sets, spec, levels):
    j = run_json(["variance", "--sampler", sampler, "-n", str(n), "-d", "4", "-m", str(sets), "--seed", "1",
                  "--integrand", spec, "--method", "xor", "--xor-levels", str(levels), "-q", "--json"])
    return [n * v for v in j["xor"]["per_set"]], j["xor"]["set_seeds"], n * j["xor"]["resolution"]


def trials_value(sampler, n, spec):
    """N Var of the sampler on fresh realizations (its own randomization) and the 95 % half-width."""
    j = run_json(["variance", "--sampler", sampler, "-n", str(n), "-d", "4", "--integrand", spec, "--method", "empirical",
                  "--trials", str(CHECK_TRIALS), "--randomize", "none", "-q", "--json"])
    e = j["empirical"]
    return n * e["variance"], n * 0.5 * (e["ci95"][1] - e["ci95"][0])


IN_WEDGE = ["wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder"]


def battery(n, scrambles, trials, seed=1):
    """The battery's report with dofnet (Owen) as the sampler and each scramble's owen-xor judged."""
    return dofnet_battery(n, [f"dofnet:randomize=owen-xor,scramble={sc}" for sc in scrambles], trials, seed)


def group_means(judged):
    return {g["group"]: g["geometric_mean_ratio"] for g in judged["groups"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N = 256 and 1024, 32 candidates, 100 battery trials")
    ap.add_argument("--candidates", type=int, default=128, help="Owen realizations to choose from (default 128)")
    ap.add_argument("--reuse", action="store_true", help="reuse part 1's exact values from out/scramble-selection")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "scramble-selection.md"))
    a = ap.parse_args()
    os.makedirs(os.path.join(ROOT, "out", "scramble-selection"), exist_ok=True)
    cache_path = os.path.join(ROOT, "out", "scramble-selection", "exact-quick.json" if a.quick else "exact.json")
    cache = rates.load_json_cache(cache_path, a.reuse)
    ns = [256, 1024] if a.quick else [256, 1024, 4096]
    k = 32 if a.quick else a.candidates
    candidates_at = lambda n: k if n <= 1024 else max(2, k // 2)
    trials = 100 if a.quick else 200
    al = battery_offsets()
    start = time.time()
    lines = ["# One Owen scramble chosen, then XORed per pixel: dofnet's smooth XY and UV terms (generated)", "",
             f"`scripts/scramble_selection.py{' --quick' if a.quick else f' --candidates {k}'}`; machine: "
             f"{rates.cpu_model()}, {os.cpu_count()} cores, {datetime.date.today().isoformat()}. N Var throughout. "
             "What it means: [battery-notes.md](battery-notes.md), \"A chosen scramble\".", "",
             f"## 1. Exact: {k} Owen realizations of dofnet, each under a random digital shift", "",
             "| N | candidates | term | role | Owen (gains) | realizations: mean (95 %) | 10 / 50 / 90 % | chosen scramble | "
             "chosen / Owen | resolution / value, or trials' 95 % half-width / value |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    chosen, top = {}, {}
    for n in ns:
        t0 = time.time()
        key = f"{n} {candidates_at(n)}"
        if key not in cache:
            values, resolution, seeds = {}, {}, None
            for name, role, axes, specs in terms(al):
                per_spec = []
                for spec in specs:
                    v, seeds, res = xor_values("dofnet:randomize=owen", n, candidates_at(n), embed(axes, spec), LEVELS)
                    per_spec.append(v)
                    resolution[name] = max(resolution.get(name, 0.0), res)
                values[name] = [statistics.mean(col) for col in zip(*per_spec)]
            cache[key] = {"values": values, "resolution": resolution, "seeds": seeds, "checks": {}}
            rates.save_json_cache(cache_path, cache)
        values, resolution, seeds = cache[key]["values"], cache[key]["resolution"], cache[key]["seeds"]
        panel = [name for name, role, _, _ in terms(al) if role == "panel"]
        guards = [name for name, role, _, _ in terms(al) if role == "guard"]
        means = {name: statistics.mean(v) for name, v in values.items()}
        kn = candidates_at(n)
        score = [sum(math.log(values[t][c] / means[t]) for t in panel) / len(panel) for c in range(kn)]
        allowed = [c for c in range(kn) if all(values[t][c] <= means[t] for t in guards)] or list(range(kn))
        best = min(allowed, key=lambda c: score[c])
        chosen[n] = seeds[best]
        top[n] = [seeds[c] for c in sorted(allowed, key=lambda c: score[c])[:8]]
        for name, role, axes, specs in terms(al):
            v = values[name]
            owen_value = statistics.mean(owen(n, s) for s in specs)
            if n <= 1 << (LEVELS - 1):
                value, res = v[best], resolution[name]
            else:
                if name not in cache[key]["checks"]:
                    cache[key]["checks"][name] = [trials_value(f"dofnet:randomize=owen-xor,scramble={seeds[best]}", n,
                                                               embed(axes, s)) for s in specs]
                    rates.save_json_cache(cache_path, cache)
                checks = cache[key]["checks"][name]
                value = statistics.mean(c[0] for c in checks)
                res = statistics.mean(c[1] for c in checks) / len(checks) ** 0.5
            half = 2 * statistics.stdev(v) / len(v) ** 0.5
            quant = " / ".join(f"{quantile(v, p):.3g}" for p in (0.1, 0.5, 0.9))
            lines.append(f"| {n} | {kn} | {name} | {role} | {owen_value:.4g} | {means[name]:.4g} ({half:.2g}) | {quant} | "
                         f"{value:.4g} | {value / owen_value:.2f} | {res / value:.3f} |")
        print(f"N = {n}: exact part in {time.time() - t0:.0f} s, scramble {chosen[n]}", file=sys.stderr)
    lines += ["", "Chosen scrambles (`dofnet:randomize=owen-xor,scramble=S`): " +
              ", ".join(f"N = {n}: {s}" for n, s in chosen.items()) + ".", "",
              f"## 2. The battery: dofnet (Owen) and the chosen scramble XORed, {trials} trials per integrand", "",
              "Per group: wins / ties / losses against the best baseline, and the geometric mean of the variance "
              "ratios (below 1: better than every baseline).", "",
              "| group | " + " | ".join(f"N = {n}: owen | owen-xor" for n in ns) + " |",
              "|---|" + "---|---|" * len(ns)]
    rows = {}
    for n in ns:
        t0 = time.time()
        b = battery(n, [chosen[n]], trials)
        for judged in b["judgements"]:
            if judged["label"].endswith("+ warp"):
                continue  # the footprint-warped rows: a depth oracle's, not the table's
            kind = "owen-xor" if "owen-xor" in judged["label"] else "owen"
            for g in judged["groups"]:
                cell = f"{g['wins']} / {g['ties']} / {g['losses']} ({g['geometric_mean_ratio']:.3g})"
                rows.setdefault(g["group"], {})[(n, kind)] = cell
        print(f"N = {n}: battery in {time.time() - t0:.0f} s", file=sys.stderr)
    for group, cells in rows.items():
        lines.append(f"| {group} | " + " | ".join(cells.get((n, kind), "-") for n in ns for kind in ("owen", "owen-xor")) + " |")
    small = [n for n in ns if n <= 1024]
    lines += ["", f"## 3. The in-wedge price: the panel's best 8 scrambles judged on the in-wedge groups ({trials} trials)", "",
              "Group means against the best baseline (below 1: better than every baseline). Choice: seed 101, the "
              "least geometric mean over the four in-wedge groups; verdict: the chosen one again on fresh trials "
              "(seed 202), dofnet (Owen) beside it on the same trials.", "",
              "| N | scramble | rank on the panel | " + " | ".join(IN_WEDGE) + " | in-focus | xy-only | uv-only | "
              "in-wedge mean |", "|---|---|---|" + "---|" * (len(IN_WEDGE) + 4)]
    for n in small:
        t0 = time.time()
        trial = battery(n, top[n], trials, seed=101)
        judged = {j["label"].split("scramble=")[1]: group_means(j) for j in trial["judgements"]
                  if "owen-xor" in j["label"] and not j["label"].endswith("+ warp")}
        pick = min(top[n], key=lambda sc: geo([judged[str(sc)][g] for g in IN_WEDGE]))
        fresh = battery(n, [pick], trials, seed=202)
        rows3 = {("owen-xor" if "owen-xor" in j["label"] else "owen"): group_means(j) for j in fresh["judgements"]
                 if not j["label"].endswith("+ warp")}
        for kind, label in (("owen", "dofnet (Owen)"), ("owen-xor", str(pick))):
            gm = rows3[kind]
            rank = top[n].index(pick) + 1 if kind == "owen-xor" else "-"
            lines.append(f"| {n} | {label} | {rank} | " + " | ".join(f"{gm[g]:.3g}" for g in IN_WEDGE) + " | " +
                         " | ".join(f"{gm[g]:.3g}" for g in ("in-focus", "xy-only", "uv-only")) +
                         f" | {geo([gm[g] for g in IN_WEDGE]):.3g} |")
        print(f"N = {n}: in-wedge check in {time.time() - t0:.0f} s", file=sys.stderr)
    lines += ["", f"({time.time() - start:.0f} s of measurements.)", ""]
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
