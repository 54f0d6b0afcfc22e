#!/usr/bin/env python3
"""Regenerates docs/net-study.md: what a generator-matrix search buys a 4D digital net used as
renderers use Owen-scrambled Sobol' (a fresh Owen scramble per pixel and trial).

Candidates: `dofnet` (XY, UV, XU, YV all (0,m,2)-nets, 4D t <= 2; docs in
src/samplers/dofnet.cpp) with matrix seeds 1..S, both with all four matrices searched
(`xy=search`, the default) and with x, y fixed to Sobol's first two (`xy=sobol`). Each is judged
on the evaluation battery's integrands (taken from one `anisamp evaluate` report) by
`anisamp variance --sampler SPEC --method empirical --randomize owen --trials T`, against
Owen-scrambled Sobol' under the same command: the ratio of empirical variances per integrand,
the geometric mean per battery group, and whether the seed that is best at one N stays best at
the others (the search is only worth shipping if it does).

A last section measures the candidate defaults once more over the whole range renderers use
(--validate-n, default 256..65536) with trials that no selection saw (--validate-seed), against
Owen-scrambled Sobol' under the same trials: a default must be no worse than the old one at every N.
With --select-n, a seed per m: seeds 1..--select-seeds compared at those sizes on one set of
trials, the choice measured again on another (--confirm-n, --confirm-seed); dofnet's per-m
defaults (src/samplers/dofnet.cpp) come from that section.

Usage: scripts/net_study.py [--n 1024,4096,16384] [--seeds 8] [--trials 200] [--reuse]
       [--validate-n 256,1024,4096,16384,65536] [--validate-nets dofnet:matrices=1,dofnet:matrices=3]
       [--validate-seed 3] [--only-validate]
       [--select-n 512,2048,8192 --select-seeds 8 --select-seed 1 --confirm-n 512,2048,8192,32768 --confirm-seed 4]
       (repository root, after a build; ANISAMP=/path/to/anisamp to use another binary, e.g. a
       copy, so that rebuilding during the ~20 minutes does not pull the binary away)
"""
import argparse, concurrent.futures, datetime, json, math, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model, write_generated_doc)

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
OUT = os.path.join(ROOT, "out", "net-study")


def battery_integrands():
    """(group, spec) of the 4D battery, in report order, from a small evaluate run."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([EXE, "evaluate", "--sampler", "random", "-n", "64", "-d", "4", "--trials", "2",
                        "--battery-trials", "2", "--baseline-sets", "1", "-q", "-o", os.path.join(tmp, "ev")],
                       check=True, capture_output=True, text=True)
        with open(os.path.join(tmp, "ev", "report.json")) as f:
            rows = json.load(f)["battery"]["rows"]
    return [(r["group"], r["spec"]) for r in rows[0]["results"]]


def variance(sampler, spec, n, trials, seed=1):
    return rates.empirical_variance(EXE, ["--sampler", sampler, "-n", n, "-d", 4], spec, trials,
                                    ["--randomize", "owen", "-s", seed])


def geo(values):
    logs = [math.log(v) for v in values if v > 0 and math.isfinite(v)]
    return math.exp(sum(logs) / len(logs)) if logs else float("nan")


def validation_key(n, s, spec, seed):
    return f"{n}|{s}|{spec}|seed{seed}"


def measure_validation(a, integrands, results, cache):
    """Measures the validation nets and Owen-Sobol' at every --validate-n with --validate-seed's
    trials; returns (ns, nets). Interrupted runs keep what they measured."""
    ns = [int(x) for x in a.validate_n.split(",") if x]
    nets = [x for x in a.validate_nets.split(",") if x]
    # Specs hold commas ("dofnet:matrices=3,xy=sobol"): a net is a name followed by its keys.
    merged = []
    for x in nets:
        if merged and "=" in x and ":" not in x:
            merged[-1] += "," + x
        else:
            merged.append(x)
    nets = merged
    measure_nets(a, integrands, results, cache, ns, nets, a.validate_seed, "_validate_seconds")
    return ns, nets, results


def measure_nets(a, integrands, results, cache, ns, nets, trial_seed, seconds_key="_select_seconds"):
    """Measures nets and Owen-Sobol' at every N of ns with trial seed `trial_seed` (cached under
    validation keys, the measuring time added to results[seconds_key]; an interrupted run keeps
    what it measured)."""
    start = time.time()
    jobs = {}
    try:
        with concurrent.futures.ThreadPoolExecutor(a.workers) as ex:
            for n in ns:
                for s in ["sobol"] + nets:
                    for _, spec in integrands:
                        key = validation_key(n, s, spec, trial_seed)
                        if key not in results:
                            jobs[key] = ex.submit(variance, s, spec, n, a.trials, trial_seed)
            for i, (key, job) in enumerate(jobs.items()):
                results[key] = job.result()
                if i % 28 == 27:
                    rates.save_json_cache(cache, results)
    finally:
        results[seconds_key] = results.get(seconds_key, 0.0) + (time.time() - start if jobs else 0.0)
        rates.save_json_cache(cache, results)


def select_per_m(a, integrands, results, cache):
    """dofnet's seed per m where the validation found the global default weak: seeds 1..S measured
    at --select-n on trial seed --select-seed (the choice), then the chosen seed, 1 and 3 measured
    again at --confirm-n on trial seed --confirm-seed (what the choice is worth on fresh trials).
    Returns the page's lines and {N: chosen seed}."""
    sel_n = [int(x) for x in a.select_n.split(",") if x]
    conf_n = [int(x) for x in a.confirm_n.split(",") if x]
    if not sel_n and not conf_n:
        return [], {}
    seeds = list(range(1, a.select_seeds + 1))
    measure_nets(a, integrands, results, cache, sel_n, [f"dofnet:matrices={k}" for k in seeds], a.select_seed)
    overall = lambda n, net, ts: geo([results[validation_key(n, net, spec, ts)] /
                                      results[validation_key(n, "sobol", spec, ts)] for _, spec in integrands])
    chosen = {}
    lines = ["## A seed per m", "",
             f"Every seed 1..{a.select_seeds} at N = {a.select_n} on trials with seed {a.select_seed} (the choice: "
             "the lowest overall geometric mean against Owen-scrambled Sobol'):", "",
             "| N | " + " | ".join(f"`matrices={k}`" for k in seeds) + " | chosen |", "|---|" + "---|" * (len(seeds) + 1)]
    for n in sel_n:
        vals = {k: overall(n, f"dofnet:matrices={k}", a.select_seed) for k in seeds}
        chosen[n] = min(vals, key=vals.get)
        lines.append(f"| {n} | " + " | ".join(f"{vals[k]:.3g}" for k in seeds) + f" | {chosen[n]} |")
    # Sizes confirmed without a search of their own choose between the two validated candidates
    # on the validation's trials.
    for n in conf_n:
        if n not in chosen:
            vals = {k: overall(n, f"dofnet:matrices={k}", a.validate_seed) for k in (1, 3)}
            chosen[n] = min(vals, key=vals.get)
    nets = sorted({f"dofnet:matrices={k}" for k in [1, 3] + [chosen[n] for n in conf_n]})
    measure_nets(a, integrands, results, cache, conf_n, nets, a.confirm_seed)
    lines += ["", f"The choice measured again on trials with seed {a.confirm_seed}, which neither choice saw "
              f"(sizes not in --select-n chose between seeds 1 and 3 on the validation's seed-{a.validate_seed} "
              "trials above); overall geometric mean against Owen-scrambled Sobol' and, in brackets, the "
              "in-wedge groups':", "",
              "| N | chosen | `matrices=1` | `matrices=3` | chosen seed |", "|---|---|---|---|---|"]
    inWedge = {"wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder"}
    def cell(n, k):
        net = f"dofnet:matrices={k}"
        wedge = geo([results[validation_key(n, net, spec, a.confirm_seed)] /
                     results[validation_key(n, "sobol", spec, a.confirm_seed)] for g, spec in integrands if g in inWedge])
        return f"{overall(n, net, a.confirm_seed):.3g} ({wedge:.3g})"
    for n in conf_n:
        lines.append(f"| {n} | {cell(n, chosen[n])} | {cell(n, 1)} | {cell(n, 3)} | {chosen[n]} |")
    lines.append("")
    return lines, chosen


def validation_page(a, integrands, groups, validation):
    ns, nets, results = validation
    ratio = lambda n, s, spec: results[validation_key(n, s, spec, a.validate_seed)] / \
        results[validation_key(n, "sobol", spec, a.validate_seed)]
    lines = ["# dofnet's matrix seed: the candidate defaults over N, with trials no selection saw", "",
             f"Generated by `scripts/net_study.py --only-validate --validate-n {a.validate_n} --validate-nets "
             f"{a.validate_nets} --validate-seed {a.validate_seed} --trials {a.trials}` on "
             f"{datetime.date.today().isoformat()}, {rates.cpu_model()}, {results['_validate_seconds']:.0f} s of "
             "measurements. The seeds were chosen in [net-study.md](net-study.md) on trials with seeds 1 and 2; "
             f"here every net and Owen-scrambled Sobol' run `anisamp variance --sampler SPEC -n N -d 4 --method "
             f"empirical --randomize owen --trials {a.trials} -s {a.validate_seed}` on the evaluation battery's "
             f"{len(integrands)} integrands. A cell is the geometric mean over the group of the variance ratio to "
             "Owen-scrambled Sobol' (below 1: the net is better); `worst` is the largest single ratio.", "",
             "| N | net | " + " | ".join(groups) + " | all | worst |", "|---|---|" + "---|" * (len(groups) + 2)]
    for n in ns:
        for s in nets:
            cells = [geo([ratio(n, s, spec) for g2, spec in integrands if g2 == g]) for g in groups]
            allr = [ratio(n, s, spec) for _, spec in integrands]
            lines.append(f"| {n} | `{s}` | " + " | ".join(f"{c:.3g}" for c in cells) +
                         f" | {geo(allr):.3g} | {max(allr):.3g} |")
    lines.append("")
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", default="1024,4096,16384")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--reuse", action="store_true", help="reuse out/net-study/results.json")
    ap.add_argument("--validate-n", default="256,1024,4096,16384,65536")
    ap.add_argument("--validate-nets", default="dofnet:matrices=1,dofnet:matrices=3")
    ap.add_argument("--validate-seed", type=int, default=3)
    ap.add_argument("--only-validate", action="store_true",
                    help="measure the validation only (a later --reuse run writes the page)")
    ap.add_argument("--select-n", default="", help="sizes at which seeds 1..--select-seeds are compared")
    ap.add_argument("--select-seeds", type=int, default=8)
    ap.add_argument("--select-seed", type=int, default=1, help="trial seed of the per-m choice")
    ap.add_argument("--confirm-n", default="", help="sizes at which the per-m choice is measured again")
    ap.add_argument("--confirm-seed", type=int, default=4, help="trial seed of the confirmation")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    a = ap.parse_args()
    ns = [int(x) for x in a.n.split(",")]
    os.makedirs(OUT, exist_ok=True)
    cache = os.path.join(OUT, "results.json")
    integrands = battery_integrands()
    samplers = ["sobol"] + [f"dofnet:matrices={k}" for k in range(1, a.seeds + 1)] + \
               [f"dofnet:matrices={k},xy=sobol" for k in range(1, a.seeds + 1)]
    results = rates.load_json_cache(cache, a.reuse or a.only_validate)
    validation = measure_validation(a, integrands, results, cache)
    groups = list(dict.fromkeys(g for g, _ in integrands))
    per_m, chosen = select_per_m(a, integrands, results, cache)
    page = validation_page(a, integrands, groups, validation)
    if per_m:
        page[2] = page[2].replace("--validate-seed", f"--select-n {a.select_n} --select-seeds {a.select_seeds} "
                                  f"--select-seed {a.select_seed} --confirm-n {a.confirm_n} "
                                  f"--confirm-seed {a.confirm_seed} --validate-seed", 1)
        page[2] = page[2].replace(" s of measurements", f" s of measurements (and {results['_select_seconds']:.0f} s "
                                  "for the per-m choice)", 1)
        print("chosen seeds per N: " + json.dumps(chosen), file=sys.stderr)
    rates.write_generated_doc(os.path.join(ROOT, "docs", "net-validation.md"), page + per_m, "net-validation-notes.md")
    if a.only_validate:
        return
    start = time.time()
    jobs = {}
    try:
        with concurrent.futures.ThreadPoolExecutor(a.workers) as ex:
            for n in ns:
                for s in samplers:
                    for _, spec in integrands:
                        key = f"{n}|{s}|{spec}"
                        if key not in results:
                            jobs[key] = ex.submit(variance, s, spec, n, a.trials)
            for key, job in jobs.items():
                results[key] = job.result()
    finally:  # what was measured survives an interruption (--reuse continues from it)
        # The measuring time of every run that added results, so a --reuse run reports it too.
        results["_seconds"] = results.get("_seconds", 0.0) + (time.time() - start if jobs else 0.0)
        rates.save_json_cache(cache, results)

    groups = []
    for g, _ in integrands:
        if g not in groups:
            groups.append(g)
    ratio = lambda n, s, spec: results[f"{n}|{s}|{spec}"] / results[f"{n}|sobol|{spec}"] \
        if results[f"{n}|sobol|{spec}"] > 0 else float("nan")
    lines = [
        "# Generator-matrix search: what choosing a 4D net's matrices buys against Owen-scrambled Sobol'",
        "",
        f"Generated by `scripts/net_study.py --n {a.n} --seeds {a.seeds} --trials {a.trials}` on "
        f"{datetime.date.today().isoformat()}, {rates.cpu_model()}, SECONDS s of measurements. Every row is "
        "a digital net used as renderers use Owen-scrambled Sobol' (a fresh Owen scramble per trial, "
        "`anisamp variance --sampler SPEC --method empirical --randomize owen --trials "
        f"{a.trials}`), on the evaluation battery's {len(integrands)} integrands "
        "([src/evaluation/battery.h](../src/evaluation/battery.h)); a cell is the geometric mean over the "
        "group of the variance ratio to Owen-scrambled Sobol' at the same N (below 1: the net is better). "
        "`dofnet:matrices=K` searches all four matrices with seed K (K = 1 was the default when this was measured; 3 is now, [net-validation.md](net-validation.md)); `xy=sobol` "
        "fixes x and y to Sobol's first two matrices and searches u and v only, so in-focus and "
        "XY-only integrands see exactly Sobol's XY (their ratio is 1 by construction). One ratio of "
        f"two {a.trials}-trial variances has a 95 % interval of about x/{math.exp(1.96 * math.sqrt(4 / (a.trials - 1))):.2f}; "
        "a group mean of k integrands about the k-th root of that when they are independent.",
        "",
    ]
    for n in ns:
        lines += [f"## N = {n}", "", "| net | " + " | ".join(groups) + " | all |", "|---|" + "---|" * (len(groups) + 1)]
        for s in samplers[1:]:
            cells = [geo([ratio(n, s, spec) for g2, spec in integrands if g2 == g]) for g in groups]
            overall = geo([ratio(n, s, spec) for _, spec in integrands])
            lines.append(f"| `{s}` | " + " | ".join(f"{c:.3g}" for c in cells) + f" | {overall:.3g} |")
        lines.append("")
    # Does the best seed at one N stay good at the others?
    lines += ["## Is the best net at one N good at the others?", "",
              "Rank (1 = lowest overall geometric mean among the " + str(len(samplers) - 1) + " nets) of each net at each N:", "",
              "| net | " + " | ".join(f"N = {n}" for n in ns) + " |", "|---|" + "---|" * len(ns)]
    ranks = {}
    for n in ns:
        order = sorted(samplers[1:], key=lambda s: geo([ratio(n, s, spec) for _, spec in integrands]))
        for r, s in enumerate(order):
            ranks[(n, s)] = r + 1
    for s in samplers[1:]:
        lines.append(f"| `{s}` | " + " | ".join(str(ranks[(n, s)]) for n in ns) + " |")
    lines.append("")
    # The best net of each N was chosen on the measurements above, so its ratio is optimistic by
    # their noise: measure it again, and the default, and Owen-Sobol', with other trials (seed 2).
    checks = {}
    check_start = time.time()
    with concurrent.futures.ThreadPoolExecutor(a.workers) as ex:
        for n in ns:
            best = min(samplers[1:], key=lambda s: ranks[(n, s)])
            for s in dict.fromkeys(["sobol", best, "dofnet:matrices=1"]):
                for _, spec in integrands:
                    key = f"{n}|{s}|{spec}|seed2"
                    if key not in results:
                        checks[key] = ex.submit(variance, s, spec, n, a.trials, 2)
        for key, job in checks.items():
            results[key] = job.result()
    if checks:
        results["_seconds"] += time.time() - check_start
    rates.save_json_cache(cache, results)
    again = lambda n, s, spec: results[f"{n}|{s}|{spec}|seed2"] / results[f"{n}|sobol|{spec}|seed2"]
    lines += ["## The best net of each N, measured again", "",
              f"Each N's best net (rank 1 above) and the default, with {a.trials} other trials per integrand "
              "(`variance ... -s 2`, Owen-Sobol' too): the overall geometric mean against Owen-Sobol' in the "
              "first measurement and in the second.", "",
              "| N | net | first | again | in-wedge groups again | outside-wedge again |", "|---|---|---|---|---|---|"]
    inWedge = {"wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder"}
    for n in ns:
        best = min(samplers[1:], key=lambda s: ranks[(n, s)])
        for s in dict.fromkeys([best, "dofnet:matrices=1"]):
            first = geo([ratio(n, s, spec) for _, spec in integrands])
            second = geo([again(n, s, spec) for _, spec in integrands])
            wedge = geo([again(n, s, spec) for g, spec in integrands if g in inWedge])
            outside = geo([again(n, s, spec) for g, spec in integrands if g == "outside-wedge"])
            lines.append(f"| {n} | `{s}` | {first:.3g} | {second:.3g} | {wedge:.3g} | {outside:.3g} |")
    lines.append("")
    lines += ["The candidate defaults measured once more from N = 256 to 65536 with trials no selection saw: "
              "[net-validation.md](net-validation.md).", ""]
    lines = [l.replace("SECONDS", f"{results['_seconds']:.0f}") for l in lines]
    rates.write_generated_doc(os.path.join(ROOT, "docs", "net-study.md"), lines, "net-study-notes.md")


if __name__ == "__main__":
    main()
