#!/usr/bin/env python3
"""Which PMJ02 tables were drawn: the two cells where goal 3(c) of issue #11 failed, each a
rotated PMJ02 table against an Owen-scrambled net on a smooth term, with PMJ02 as a sampler (its
expected variance over table draws) instead of four particular tables. Exact values, no trials:

- terms: the centred lens Gaussian (`gauss:d=2,sigma=0.1`, the battery's uv-only smooth term;
  docs/lens-study.md) and the smooth in-focus pixel (`pixel:d=2,tex=gauss,tex.sigma=0.15` at the
  battery's 8 alignments, draw k at alignment k mod 8; docs/infocus-study.md);
- PMJ02 tables: the exact Cranley-Patterson variance of one set per seed K = 1..D (`anisamp
  variance --sampler pmj02 -d 2 -m 1 --seed K --method exact`), which is what a renderer that
  ships that table and rotates it per pixel gets;
- Owen-Sobol' tables: the same for fixed Owen-scrambled Sobol' realizations (`--sampler sobol
  --param randomize=owen`), whose mean over draws is `randomize=owen-cp`'s variance;
- Owen: every Owen-scrambled (0,m,2)-net, no rotation (`anisamp gains`), what dofnet's XY and UV
  projections get (the battery's Owen-Sobol' and dofnet entrants).

Per cell: each kind's mean over the D draws with its 95 % interval (2 standard errors), the 10 /
50 / 90 % quantiles of the single tables, Owen against the PMJ02 mean, and how often a renderer's
collection of 4 tables (4 draws of the D, the size the studies above used) would make Owen lose by
more than 20 % (the issue's bound): the chance that the earlier verdicts were a draw, not the sampler.

Writes docs/table-draws.md (machine, date, wall time), or for other --n table-draws-N.md in docs (N joined by -)
(docs/table-draws-16384.md, docs/table-draws-32768.md).
Usage: scripts/table_draws.py [--draws D] [--n 256,1024,4096] [--quick] [-o FILE.md]   (repository root, after a build)
"""
import argparse, concurrent.futures, datetime, os, random, statistics, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, write_generated_doc)
from alignment_study import battery_offsets, run_json, translated  # noqa: E402
from lens_study import owen  # noqa: E402  (every Owen-scrambled (0,m,2)-net on a 2D integrand)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLES = {"PMJ02": ["--sampler", "pmj02"], "Owen-Sobol'": ["--sampler", "sobol", "--param", "randomize=owen"]}
COLLECTION = 4          # tables per renderer collection in the earlier studies (seeds 1..4)
BOUND = 1.2             # the "lose by no more than 20 %"
RESAMPLES = 20000       # collections drawn from the D tables for the chance of a false loss
DEFAULT_NS = "256,1024,4096"


def table_variance(kind, n, seed, spec):
    """N Var of one fixed table under a Cranley-Patterson rotation (exact), and its remainder bound."""
    j = run_json(["variance"] + TABLES[kind] + ["-n", str(n), "-d", "2", "-m", "1", "--seed", str(seed),
                                                "--integrand", spec, "--method", "exact", "-q", "--json"])
    return n * j["exact"]["variance"], n * j["exact"].get("truncation_bound", 0.0)


def mean_interval(values):
    m = statistics.mean(values)
    return m, 2.0 * statistics.stdev(values) / len(values) ** 0.5


def quantile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def false_loss_chance(owen_value, draws, rng):
    """How often the mean of COLLECTION tables drawn from `draws` makes Owen lose by more than BOUND."""
    hits = sum(owen_value > BOUND * statistics.mean(rng.sample(draws, COLLECTION)) for _ in range(RESAMPLES))
    return hits / RESAMPLES


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--draws", type=int, default=256,
                    help="tables per kind and cell (default 256; half at N = 4096, a quarter past it)")
    ap.add_argument("--n", default=DEFAULT_NS, help="point counts (default 256,1024,4096; one set's exact CP "
                                                         "variance takes about 10 s at 16384 on 2 cores)")
    ap.add_argument("--quick", action="store_true", help="N = 256 and 1024, 64 draws")
    ap.add_argument("-o", "--output", help="the page to write (default docs/table-draws.md for the default N, "
                                            "table-draws-N.md in docs for other N (N joined by -), so that a page's own command remakes it)")
    a = ap.parse_args()
    if not a.output:
        suffix = "" if a.quick or a.n == DEFAULT_NS else "-" + a.n.replace(",", "-")
        a.output = os.path.join(ROOT, "docs", f"table-draws{suffix}.md")
    ns = [256, 1024] if a.quick else [int(x) for x in a.n.split(",")]
    draws_at = (lambda n: 64) if a.quick else (lambda n: a.draws if n < 4096 else max(2, a.draws // (2 if n == 4096 else 4)))
    al = battery_offsets()
    terms = {"lens Gaussian (gauss:d=2,sigma=0.1)": lambda k: "gauss:d=2,sigma=0.1",
             "smooth in-focus pixel (tex=gauss,tex.sigma=0.15)":
                 lambda k: translated("pixel:d=2,tex=gauss,tex.sigma=0.15", *al[k % len(al)])}
    rng = random.Random(1)
    start = time.time()
    lines = ["# PMJ02 as a sampler, not four tables: the smooth terms where 3(c) failed (generated)", "",
             f"`scripts/table_draws.py{' --quick' if a.quick else f' --draws {a.draws}'}"
             f"{f' --n {a.n}' if a.n != DEFAULT_NS and not a.quick else ''}`; machine: {rates.cpu_model()}, "
             f"{os.cpu_count()} cores, {datetime.date.today().isoformat()}. N Var throughout, exact (remainder bounds below "
             "1 % of each value where the row does not say). Tables: one fixed 2D set per seed, Cranley-Patterson rotated (its exact CP variance); "
             "in-focus pixel: draw k at the battery's alignment k mod 8, Owen averaged over the 8. What it means: "
             "[battery-notes.md](battery-notes.md), \"Which tables were drawn\".", "",
             "| term | N | draws | Owen (no rotation) | PMJ02 tables: mean (95 %) | 10 / 50 / 90 % | "
             "Owen-Sobol' tables: mean (95 %) | 10 / 50 / 90 % | Owen / PMJ02 mean (95 %) | "
             f"chance {COLLECTION} PMJ02 tables make Owen lose > 20 % |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for name, spec_of in terms.items():
            for n in ns:
                t0 = time.time()
                d = draws_at(n)
                o = statistics.mean(owen(n, spec_of(k)) for k in range(len(al) if "pixel" in name else 1))
                cells, worst = {}, 0.0
                for kind in TABLES:
                    runs = list(pool.map(lambda k: table_variance(kind, n, k + 1, spec_of(k)), range(d)))
                    cells[kind] = [v for v, _ in runs]
                    worst = max(worst, max(b / v for v, b in runs))
                p = cells["PMJ02"]
                pm, ph = mean_interval(p)
                qm, qh = mean_interval(cells["Owen-Sobol'"])
                # Owen / mean: the interval from the mean's (a ratio of a constant to a mean).
                ratio, lo, hi = o / pm, o / (pm + ph), o / (pm - ph)
                chance = false_loss_chance(o, p, rng)
                q = lambda v: " / ".join(f"{quantile(v, x):.3g}" for x in (0.1, 0.5, 0.9))
                owen_tables = q(cells["Owen-Sobol'"])
                bound = f" (largest remainder bound {worst:.3f} of a value)" if worst > 0.01 else ""
                lines.append(f"| {name} | {n} | {d} | {o:.4g} | {pm:.4g} ({ph:.2g}) | {q(p)} | {qm:.4g} ({qh:.2g}) | "
                             f"{owen_tables} | {ratio:.2f} ({lo:.2f}-{hi:.2f}) | {chance:.2f}{bound} |")
                print(f"{name} N = {n} done in {time.time() - t0:.0f} s", file=sys.stderr)
    lines += ["", f"({time.time() - start:.0f} s of measurements.)", ""]
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
