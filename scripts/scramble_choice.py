#!/usr/bin/env python3
"""dofnet's fixed scramble chosen on exact values alone, in the wedge and out of it, then XORed per
pixel (`randomize=owen-xor,scramble=S`): the exact counterpart of scripts/scramble_selection.py's
part 3, which judged the in-wedge side on trials.

1. Exact (`anisamp variance --method xor`, docs/variance.md section 4): K Owen realizations of
   dofnet (seed 1, sets 0..K-1: the candidates scramble_selection.py draws) on
   - the exact defocus panel and the occluder stand-ins (src/evaluation/exact_panel.cpp), 4D
     products whose variance comes from their XU and YV factors' tables (`--factor`);
   - the terms of scramble_selection.py, each read as a product too: the smooth lens Gaussian,
     smooth in-focus pixel and XY-only Gaussian (where goal 3(c) failed against PMJ02: a
     periodized isotropic Gaussian is the product of 1D ones, the in-focus pixel the s = 0 product
     pixel) and the guard, the in-focus disk edge (a 2D factor on XY), at the battery's
     alignments (scramble_selection's lens disk guard is the panel's "disk on uv").
   Tables of 2^L cells per axis, L = max(11, m + 1) for N = 2^m: exact for nets (2^(L-1) >= N).
   From N = 4096 (SCREEN_FROM) the 2D terms are computed for every candidate and the panel for the
   SCREEN (128) of least excess over the 2D terms' limits only, each panel term read against its
   exact Owen value (`gains`) instead of the candidates' mean (within 3.5 % of each other at 256 .. 2048): at 4096 the 2D terms took 70 min and
   the panel 14 min for 2048 candidates on 2 cores (the whole panel for all would be ~3 h).
   The rule, fixed before the values were seen: each value is divided by its term's mean over the
   K realizations (the Owen-scrambled variance); a candidate is allowed when every term outside
   the wedge (panel and guards) is at most GUARD_LIMIT of its mean, every in-wedge term too (added
   after N = 2048, below), and each smooth 2D term at most
   SMOOTH_LIMIT (PMJ02 as a sampler has 1/1.34 .. 1/1.08 of Owen's variance there,
   docs/table-draws.md, so SMOOTH_LIMIT keeps those cells within goal 3(c)'s 20 %); among the
   allowed, the least geometric mean over the in-wedge stand-ins wins. The in-wedge cap came from
   N = 2048: the geometric mean alone chose a scramble 1.32x Owen's on the smooth in-wedge
   lightfield (gauss s = 0.625), and on the battery's trials it lost there and tied Owen's dofnet
   inside the wedge. Under the cap the choices at 256 / 512 / 1024 are the same scrambles, and at
   2048 no candidate is allowed (docs/scramble-choice.md).
2. Trials on fresh seeds: `anisamp evaluate --sampler dofnet --judge dofnet:randomize=owen-xor,
   scramble=S` (seed 202), the battery's groups against the best baseline, Owen's dofnet beside it
   on the same trials. The battery's integrands are not the stand-ins: this is the choice's test.

Exact values are kept in out/scramble-choice/exact.json (--reuse).
Writes docs/scramble-choice.md (machine, date, wall time), or for other --n
scramble-choice-N.md in docs (N joined by -) (N = 4096: `--n 4096 --trials 1000`, docs/scramble-choice-4096.md).
Where no candidate is allowed, the least in-wedge mean times the excess over the limits is shown
(and judged on the trials like the others): at N = 2048 that one is what dofnet ships
(src/samplers/dofnet_scrambles.cpp says why).
Usage: scripts/scramble_choice.py [--candidates K] [--n 256,512,1024,2048] [--trials T] [--trial-seed S] [--compare SEEDS]
                                  [--reuse] [-o FILE.md]
"""
import argparse, datetime, math, os, statistics, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, json caches, write_generated_doc)
from alignment_study import EXE, battery_offsets, owen, run_json  # noqa: E402
from owen_seed_search import exact_panel, geo  # noqa: E402
from scramble_selection import IN_WEDGE, battery, group_means  # noqa: E402
from table_draws import quantile  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONSTANT = "cosine:k=0,a=0,c=1"  # a 1D factor of 1
GUARD_LIMIT = 1.1
SMOOTH_LIMIT = 0.75
# From N = 4096 the panel's products of two 2D tables (2^26 cells each) cost ~0.3 s per candidate
# and term, about three hours for every candidate and all 19: the panel is computed for the
# SCREEN candidates of least excess over the 2D terms' limits alone (one table or 1D factors, one
# pass over every candidate). Exact for the rule where at most SCREEN meet those limits (61 of
# 2048 did at N = 2048, 52 at 4096), so an allowed one is never screened out.
SCREEN = 128
SCREEN_FROM = 4096
DEFAULT_NS = "256,512,1024,2048"


def levels(n):
    """Dyadic levels per axis of the tables: a net of N = 2^m points needs 2^(L-1) >= N."""
    return max(11, n.bit_length())


def smooth_terms(al):
    """(name, role, [factor specs per alignment]): scramble_selection.py's terms as products."""
    gauss = lambda axis, c: f"{axis}=gauss:d=1,sigma=0.1,cx={c % 1.0:.9f}"
    pixel = lambda tex, dx, dy: f"{tex},tex.dx={dx:.9f},tex.dy={dy:.9f}"
    return [("lens Gaussian (uv-only, sigma 0.1)", "panel",
             [[f"x={CONSTANT}", f"y={CONSTANT}", gauss("u", 0.5), gauss("v", 0.5)]]),
            ("smooth in-focus pixel (tex=gauss,tex.sigma=0.15)", "panel",
             [["pixel:s=0," + pixel("tex=gauss,tex.sigma=0.15", dx, dy)] for dx, dy in al]),
            ("xy-only Gaussian (sigma 0.1)", "panel",
             [[gauss("x", 0.5 + dx), gauss("y", 0.5 + dy), f"u={CONSTANT}", f"v={CONSTANT}"] for dx, dy in al]),
            ("in-focus disk edge (tex=disk,tex.r=0.3)", "guard",
             [["xy=pixel:d=2," + pixel("tex=disk,tex.r=0.3", dx, dy), f"u={CONSTANT}", f"v={CONSTANT}"] for dx, dy in al[:2]])]


def product_values(n, k, specs, files=None):
    """N Var of each of K Owen realizations of dofnet under a random digital shift, a 4D product;
    with `files`, of the sets in those point-set files instead (the screened candidates)."""
    source = files if files else ["--sampler", "dofnet:randomize=owen", "-n", str(n), "-d", "4", "-m", str(k), "--seed", "1"]
    args = ["variance"] + source + ["--method", "xor", "--xor-levels", str(levels(n)), "-q", "--json"]
    for f in specs:
        args += ["--factor", f]
    j = run_json(args)
    return [n * v for v in j["xor"]["per_set"]], j["xor"].get("set_seeds"), n * j["xor"]["resolution"]


def two_d_limits(two_d):
    """Each 2D term's limit on value / Owen's: the smooth terms SMOOTH_LIMIT, the guard GUARD_LIMIT."""
    return {name: SMOOTH_LIMIT if role == "panel" else GUARD_LIMIT for name, role, _ in two_d}


def excess_over_limits(ratios_and_limits):
    """The product of how far each ratio exceeds its limit: 1 exactly where every one is within."""
    return math.prod(max(1.0, r / limit) for r, limit in ratios_and_limits)


def screened(values, two_d, k, count):
    """The `count` candidates of least excess over the 2D terms' limits (each value read against
    its term's mean over all K), then of least smooth geometric mean."""
    mean = {name: statistics.mean(values[name]) for name, _, _ in two_d}
    limit = two_d_limits(two_d)
    excess = lambda c: excess_over_limits((values[t][c] / mean[t], limit[t]) for t in mean)
    smooth = lambda c: geo([values[name][c] / mean[name] for name, role, _ in two_d if role == "panel"])
    return sorted(range(k), key=lambda c: (excess(c), smooth(c)))[:count]


def screened_files(n, scrambles, folder):
    """One point-set file per scramble: `owen-xor,scramble=S` is that Owen realization under a
    digital shift, and the xor method's value does not depend on the shift."""
    files = []
    for sc in scrambles:
        path = os.path.join(folder, f"scramble-{sc}.npy")
        subprocess.run([EXE, "sample", f"dofnet:randomize=owen-xor,scramble={sc}", "-n", str(n), "-d", "4", "-m", "1",
                        "-o", path], check=True, capture_output=True)
        files.append(path)
    return files


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--candidates", type=int, default=2048,
                    help="Owen realizations to choose from at each N (default 2048)")
    ap.add_argument("--n", default=DEFAULT_NS, help="point counts, powers of two up to 4096 (2D tables of 2^13 cells per axis)")
    ap.add_argument("--trials", type=int, default=200, help="battery trials per integrand in part 2 (default 200)")
    ap.add_argument("--compare", default="",
                    help="comma-separated scramble seeds among the candidates to show beside the chosen one (e.g. "
                         "scramble_selection.py part 3's picks)")
    ap.add_argument("--trial-seed", type=int, default=202, help="seed of part 2's battery trials (default 202)")
    ap.add_argument("--screen", type=int, default=None,
                    help=f"compute the panel for this many candidates, screened on the 2D terms (default: {SCREEN} from "
                         f"N = {SCREEN_FROM}, all below; 0: all)")
    ap.add_argument("--reuse", action="store_true", help="reuse part 1's exact values from out/scramble-choice")
    ap.add_argument("-o", "--output", help="the page to write (default docs/scramble-choice.md for the default N, "
                                            "scramble-choice-N.md in docs for other N (N joined by -), so that a page's own command remakes it)")
    a = ap.parse_args()
    if not a.output:
        suffix = "" if a.n == DEFAULT_NS else "-" + a.n.replace(",", "-")
        a.output = os.path.join(ROOT, "docs", f"scramble-choice{suffix}.md")
    ns = [int(x) for x in a.n.split(",")]
    if any(n > 4096 or n & (n - 1) for n in ns):
        sys.exit("scramble_choice: --n takes powers of two up to 4096 (2D tables of at most 2^13 cells per axis)")
    os.makedirs(os.path.join(ROOT, "out", "scramble-choice"), exist_ok=True)
    cache_path = os.path.join(ROOT, "out", "scramble-choice", "exact.json")
    cache = rates.load_json_cache(cache_path, a.reuse)
    # The same number at every N: with a quarter of them at 2048 (512) only 2 were allowed and
    # the chosen one's in-wedge mean was 0.96 of Owen's (measured, 2026-12-25).
    candidates_at = lambda n: a.candidates
    al = battery_offsets()
    products = exact_panel(occluders=True)
    two_d = smooth_terms(al)
    lines = ["# dofnet's fixed scramble chosen on exact values, in the wedge and out of it (generated)", "",
             f"`scripts/scramble_choice.py --candidates {a.candidates} --n {a.n} --trials {a.trials}"
             f"{' --compare ' + a.compare if a.compare else ''}{f' --screen {a.screen}' if a.screen is not None else ''}{f' --trial-seed {a.trial_seed}' if a.trial_seed != 202 else ''}`; machine: {rates.cpu_model()}, "
             f"{os.cpu_count()} cores, {datetime.date.today().isoformat()}. N Var throughout. The rule and what it "
             "means: [battery-notes.md](battery-notes.md), \"A scramble chosen exactly\".", ""]
    picks, keys = {}, {}
    for n in ns:
        t0 = time.time()
        k = candidates_at(n)
        screen = a.screen if a.screen is not None else (SCREEN if n >= SCREEN_FROM else 0)
        key = keys[n] = f"{n} {k}" + (f" screen {screen}" if screen else "")
        if key not in cache:
            entry = {"values": {}, "resolution": {}, "owen": {}, "seeds": None, "screened": None}
            for name, role, aligned in two_d:
                per_spec = []
                for specs in aligned:
                    v, entry["seeds"], res = product_values(n, k, specs)
                    per_spec.append(v)
                    entry["resolution"][name] = max(entry["resolution"].get(name, 0.0), res)
                entry["values"][name] = [statistics.mean(col) for col in zip(*per_spec)]
                print(f"N = {n}: {name} ({time.time() - t0:.0f} s)", file=sys.stderr)
            files = None
            with tempfile.TemporaryDirectory() as folder:
                if screen:
                    entry["screened"] = screened(entry["values"], two_d, k, screen)
                    files = screened_files(n, [entry["seeds"][c] for c in entry["screened"]], folder)
                for group, label, specs in products:
                    v, seeds, res = product_values(n, k, specs, files)
                    entry["seeds"] = entry["seeds"] or seeds
                    entry["values"][label], entry["resolution"][label] = v, res
                    entry["owen"][label] = owen(["dofnet", "sobol"], n, specs)  # exact, `gains`
                    print(f"N = {n}: {label} ({time.time() - t0:.0f} s)", file=sys.stderr)
            entry["seconds"] = time.time() - t0
            cache[key] = entry
            rates.save_json_cache(cache_path, cache)
        entry = cache[key]
        values, seeds, kept = entry["values"], entry["seeds"], entry.get("screened")
        two_d_names = {name for name, _, _ in two_d}
        considered = kept if kept else list(range(k))
        at = {c: i for i, c in enumerate(considered)}
        # A term's value for candidate c: the panel's lists hold the screened candidates alone.
        value = lambda t, c: values[t][at[c]] if kept and t not in two_d_names else values[t][c]
        # The Owen-scrambled variance each value is read against: the mean over all K realizations
        # where all were computed, the exact one (`gains`) where only the screened were (their mean
        # is a chosen subset's).
        mean = {t: (entry["owen"][t]["dofnet"] if kept and t not in two_d_names else statistics.mean(v))
                for t, v in values.items()}
        ratio = lambda t, c: value(t, c) / mean[t]
        inside = [label for group, label, _ in products if group == "in-wedge"]
        outside = [label for group, label, _ in products if group != "in-wedge"] + \
                  [name for name, role, _ in two_d if role == "guard"]
        smooth = [name for name, role, _ in two_d if role == "panel"]
        limit = {**{label: GUARD_LIMIT for _, label, _ in products}, **two_d_limits(two_d)}
        excess = lambda c, terms=tuple(values): excess_over_limits((ratio(t, c), limit[t]) for t in terms)
        allowed = [c for c in considered if excess(c) == 1.0]
        score = lambda c: geo([ratio(t, c) for t in inside])
        # Where none is allowed: the least score times how far each limit is exceeded.
        best = min(allowed, key=score) if allowed else min(considered, key=lambda c: score(c) * excess(c))
        picks[n] = seeds[best]
        lines += [f"## N = {n}: {k} candidates, " + (f"{screen} screened on the 2D terms, " if kept else "") +
                  f"{len(allowed)} allowed", ""]
        if kept:
            within = sum(excess(c, two_d_names) == 1.0 for c in range(k))
            lines += [f"The 2D terms were computed for all {k} ({within} meet their limits); the panel for the {screen} of "
                      "least excess over the 2D terms' limits (then the least smooth geometric mean), each panel term "
                      "read against its exact Owen-scrambled variance (`gains`).", ""]
        if not allowed:
            lines += [f"No candidate meets every limit: the one with the least score times its excess over the limits "
                      f"({excess(best):.3f}) is shown.", ""]
        ranked = sorted(considered, key=score)
        worst = lambda c: max(ratio(t, c) for t in outside)
        worst_inside = lambda c: max(ratio(t, c) for t in inside)
        smooth_worst = lambda c: max(ratio(t, c) for t in smooth)
        compared = [int(x) for x in a.compare.split(",") if x]
        shown = [("chosen", best)] + [("compared", seeds.index(sd)) for sd in compared if sd in seeds]
        lines += ["| scramble | in-wedge geometric mean / Owen's | worst in the wedge / Owen's | worst outside the wedge / Owen's | "
                  "worst smooth 2D term / Owen's | allowed |", "|---|---|---|---|---|---|"]
        lines += [f"| {what}: {seeds[c]} | {score(c):.3f} | {worst_inside(c):.2f} | {worst(c):.2f} | {smooth_worst(c):.2f} | "
                  f"{'yes' if c in allowed else 'no'} |" for what, c in shown]
        lines.append("")
        what_it_is = "Chosen" if allowed else "Chosen by the fallback (none allowed; whether it ships is the trials' call)"
        lines += [f"{what_it_is}: `dofnet:randomize=owen-xor,scramble={seeds[best]}` (in-wedge geometric mean "
                  f"{score(best):.3f} of Owen's; the least of all {len(considered)}, allowed or not, {score(ranked[0]):.3f}; the "
                  f"median {score(ranked[len(ranked) // 2]):.3f}).", "",
                  f"| group | term | Owen-Sobol' (gains) | dofnet, Owen (gains) | realizations{' computed' if kept else ''}: mean | 10 / 50 / 90 % | "
                  "chosen | chosen / Owen's dofnet | chosen / Owen-Sobol' | resolution / value |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for group, label, _ in products:
            v, o = values[label], entry["owen"][label]
            q = " / ".join(f"{quantile(v, p):.3g}" for p in (0.1, 0.5, 0.9))
            b = value(label, best)
            lines.append(f"| {group} | {label} | {o['sobol']:.4g} | {o['dofnet']:.4g} | {statistics.mean(v):.4g} | {q} | "
                         f"{b:.4g} | {b / o['dofnet']:.2f} | {b / o['sobol']:.2f} | {entry['resolution'][label] / b:.3f} |")
        for name, role, _ in two_d:
            v = values[name]
            q = " / ".join(f"{quantile(v, p):.3g}" for p in (0.1, 0.5, 0.9))
            kind = "2D, smooth" if role == "panel" else "2D, guard"
            lines.append(f"| {kind} | {name} | - | - | {mean[name]:.4g} | {q} | {v[best]:.4g} | "
                         f"{v[best] / mean[name]:.2f} (of the mean) | - | {entry['resolution'][name] / v[best]:.3f} |")
        lines.append("")
        print(f"N = {n}: exact part in {time.time() - t0:.0f} s, scramble {picks[n]}", file=sys.stderr)
    chosen = ns
    lines += [f"## Trials: the battery on fresh seeds ({a.trial_seed}), {a.trials} trials per integrand", "",
              "Group means against the best baseline (below 1: better than every baseline); wins / ties / losses.", "",
              "| N | sampler | " + " | ".join(IN_WEDGE) + " | outside-wedge | in-focus | xy-only | uv-only | in-wedge mean |",
              "|---|---|" + "---|" * (len(IN_WEDGE) + 5)]
    others = ["outside-wedge", "in-focus", "xy-only", "uv-only"]
    trials_start = time.time()
    for n in chosen:
        t0 = time.time()
        fresh = battery(n, [picks[n]], a.trials, seed=a.trial_seed)
        for j in fresh["judgements"]:
            if j["label"].endswith("+ warp"):
                continue
            groups = {g["group"]: g for g in j["groups"]}
            gm = group_means(j)
            label = f"owen-xor, scramble={picks[n]}" if "owen-xor" in j["label"] else "dofnet (Owen)"
            cell = lambda g: f"{gm[g]:.3g} ({groups[g]['wins']}/{groups[g]['ties']}/{groups[g]['losses']})"
            lines.append(f"| {n} | {label} | " + " | ".join(cell(g) for g in IN_WEDGE + others) +
                         f" | {geo([gm[g] for g in IN_WEDGE]):.3g} |")
        print(f"N = {n}: battery in {time.time() - t0:.0f} s", file=sys.stderr)
    exact_seconds = sum(cache[keys[n]].get("seconds", 0.0) for n in ns)
    lines += ["", f"(Exact part {exact_seconds:.0f} s when measured, trials {time.time() - trials_start:.0f} s in this run.)", ""]
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
