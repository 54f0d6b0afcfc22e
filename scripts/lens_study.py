#!/usr/bin/env python3
"""The lens-only terms of the evaluation battery, exactly: why Owen-scrambled nets (dofnet's UV,
Owen-Sobol''s) lose the centred smooth lens term to Cranley-Patterson rotated PMJ02 tables at
small N, and what a shift after the scramble (`randomize=owen-cp`) buys there and costs on the
pixels.

1. Exact N Var on the battery's two lens-only integrands (`gauss:d=2,sigma=0.1` and
   `disk:d=2,r=0.3`, both periodic and centred at (0.5, 0.5); the battery's `embed:axes=uv`):
   - Owen: every Owen-scrambled base-2 (0,m,2)-net (`anisamp gains sobol -d 2 --factor xy=...`;
     they all have the same gains, so this is dofnet's UV and Owen-Sobol's first pair alike);
   - Owen + shift: the same, averaged over translations of the integrand (the centre moved by S
     points of an R2 sequence on the torus), which is what `randomize=owen-cp` has exactly;
   - PMJ02: the exact CP variance of one PMJ02 set per seed (`anisamp variance --sampler pmj02
     -d 2 -m 1 --method exact`), min / median / mean / max over the seeds.
2. The evaluation battery (trials) with dofnet against dofnet:randomize=owen-cp (`anisamp
   evaluate --sampler dofnet --judge dofnet:randomize=owen-cp`): the group means against the best
   baseline.

Measurements are kept in out/lens-study/results.json (--reuse keeps them). Writes docs/lens-study.md.
Usage: scripts/lens_study.py [--quick] [--reuse] [-o FILE.md]   (repository root, after a build)
"""
import argparse, datetime, os, statistics, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, JSON cache)
import alignment_study  # noqa: E402  (pmj02_cp)
from alignment_study import run_json  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
OUT = os.path.join(ROOT, "out", "lens-study")
ENERGIES = os.path.join(ROOT, "out", "owen-rates", "energies")  # shared with scripts/owen_rates.py
LENS_TERMS = {"gauss": "gauss:d=2,sigma=0.1", "disk": "disk:d=2,r=0.3"}
GROUPS = ["wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder", "outside-wedge", "in-focus", "xy-only",
          "uv-only"]


def owen(n, term):
    """N Var of every Owen-scrambled (0,m,2)-net on a 2D integrand (exact)."""
    o = run_json(["gains", "sobol", "-n", str(n), "-d", "2", "--factor", "xy=" + term, "--variance-only", "--json",
                  "--energies-cache", ENERGIES])
    return (o[0] if isinstance(o, list) else o)["owen_scrambled_variance"]["variance"] * n


def shifts(count):
    """R2-sequence translations of the torus (the plastic number's generalized golden ratio)."""
    g = 1.32471795724474602596
    return [((0.5 + k / g) % 1.0, (0.5 + k / (g * g)) % 1.0) for k in range(count)]


def moved(term, dx, dy):
    return f"{term},cx={(0.5 + dx) % 1.0:.9f},cy={(0.5 + dy) % 1.0:.9f}"


def pmj02_cp(n, seed, term):
    """N Var of one CP-rotated PMJ02 set on a periodic 2D integrand (the exact CP identity)."""
    value, bound = alignment_study.pmj02_cp(n, seed, term, "exact")
    if bound > 0.01 * value:  # not converged at exact's default --remainder
        raise SystemExit(f"lens_study: the exact CP variance of pmj02 N = {n} seed {seed} on {term} did not converge")
    return value


def battery_groups(n):
    """Group means of dofnet and dofnet:randomize=owen-cp against the best baseline at N."""
    judgements = alignment_study.dofnet_battery(n, ["dofnet:randomize=owen-cp"], 200)["judgements"]
    return {j["label"]: {g["group"]: [g["wins"], g["ties"], g["losses"], g["geometric_mean_ratio"]] for g in j["groups"]}
            for j in judgements}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N = 256 and 1024, fewer seeds and shifts")
    ap.add_argument("--reuse", action="store_true", help="keep the measurements in out/lens-study/results.json")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "lens-study.md"))
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    cache_path = os.path.join(OUT, "results.json")
    cache = rates.load_json_cache(cache_path, a.reuse)
    ns = [256, 1024] if a.quick else [256, 1024, 4096, 16384, 65536]
    # Seeds and shifts per N: at 65536 one exact CP variance takes about 20 s; the Walsh energies of
    # each translated integrand take 2.4 s at 1024, 38 s at 4096 and over 2 minutes from 16384 on,
    # so the shifted column has 4 translations at 4096 and stops there.
    seeds = {n: (4 if a.quick else (8 if n >= 65536 else 16)) for n in ns}
    shift_count = {n: (4 if a.quick or n == 4096 else (0 if n > 4096 else 16)) for n in ns}
    battery_ns = [256] if a.quick else [256, 1024, 4096]

    def cached(key, compute):
        if key not in cache:
            t0 = time.time()
            cache[key] = compute()
            # The measuring time travels with the measurements, so a --reuse run reports it too.
            cache["seconds"] = cache.get("seconds", 0.0) + time.time() - t0
            rates.save_json_cache(cache_path, cache)
        return cache[key]

    lines = ["# The lens-only terms: Owen scrambling against rotated PMJ02 tables (generated)", "",
             f"`scripts/lens_study.py{' --quick' if a.quick else ''}`; machine: {rates.cpu_model()}, "
             f"{os.cpu_count()} cores, {datetime.date.today().isoformat()}. N Var throughout. What it means: "
             "[battery-notes.md](battery-notes.md), \"The lens-only terms\".", ""]
    lines += ["## 1. Exact values", "",
              "Owen: every Owen-scrambled base-2 (0,m,2)-net, dofnet's UV and Owen-Sobol's first pair alike "
              "(`anisamp gains sobol -d 2 --factor xy=TERM`). Owen + shift: the same averaged over S translations "
              "of the integrand (an R2 sequence on the torus), which is `randomize=owen-cp`'s variance. PMJ02: the "
              "exact Cranley-Patterson variance of one set per seed (`anisamp variance --sampler pmj02 -d 2 -m 1 "
              "--seed K --method exact`), over seeds 1..K. Ratios against the PMJ02 mean: above 1, the nets lose.", "",
              "| term | N | Owen | Owen + shift (S) | PMJ02 sets: min | median | mean | max | Owen / PMJ02 mean | "
              "Owen + shift / PMJ02 mean |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, term in LENS_TERMS.items():
        for n in ns:
            t0 = time.time()
            o = cached(f"owen {term} {n}", lambda: owen(n, term))
            s = shift_count[n]
            shifted = (statistics.mean(cached(f"owen {moved(term, dx, dy)} {n}", lambda: owen(n, moved(term, dx, dy)))
                                       for dx, dy in shifts(s)) if s else None)
            sets = [cached(f"pmj02 {term} {n} {k}", lambda: pmj02_cp(n, k, term)) for k in range(1, seeds[n] + 1)]
            mean = statistics.mean(sets)
            sh = f"{shifted:.4g} ({s})" if shifted else "-"
            shr = f"{shifted / mean:.2f}" if shifted else "-"
            lines.append(f"| {name} | {n} | {o:.4g} | {sh} | {min(sets):.4g} | {statistics.median(sets):.4g} | "
                         f"{mean:.4g} | {max(sets):.4g} | {o / mean:.2f} | {shr} |")
            print(f"{name} N = {n} done in {time.time() - t0:.0f} s", file=sys.stderr)
    lines += ["", "(Owen + shift stops at 4096: the Walsh energies of each translated integrand take 38 s there and "
              "over two minutes from 16384 on.)", ""]

    lines += ["## 2. The battery: dofnet against dofnet:randomize=owen-cp", "",
              "`anisamp evaluate --sampler dofnet -n N -d 4 --judge dofnet:randomize=owen-cp --target dof-wedge "
              "--battery-trials 200 --baseline-sets 8` (8 alignments): per group, wins / ties / losses against the "
              "best baseline and the geometric mean of the variance ratios (below 1: better than every baseline).", "",
              "| group | " + " | ".join(f"N = {n}: owen | owen-cp" for n in battery_ns) + " |",
              "|---|" + "---|---|" * len(battery_ns)]
    results = {n: cached(f"battery {n}", lambda: battery_groups(n)) for n in battery_ns}
    for g in GROUPS:
        cells = []
        for n in battery_ns:
            for label in ["dofnet:randomize=owen", "dofnet:randomize=owen-cp"]:
                w, t, l, r = results[n][label][g]
                cells.append(f"{w} / {t} / {l} ({r:.3g})")
        lines.append(f"| {g} | " + " | ".join(cells) + " |")
    lines += ["", f"({cache.get('seconds', 0.0):.0f} s of measurements.)", ""]
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
