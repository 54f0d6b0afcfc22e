#!/usr/bin/env python3
"""The evaluation battery at every power of two from 256 to 65536, odd m included, with more trials
than docs/battery.md: does dofnet beat what renderers ship inside the wedge at every N (goal
3(a)), converge as fast there (3(b)), and stay within 20 % of it elsewhere (3(c))?

docs/battery.md runs 200 trials at N = 4^k alone: a ratio of two variances from 200 trials has a
95 % interval of about x/ 1.3, so gains of 10-20 % read as ties, and odd m (2048, 8192, 32768)
are not seen. Here each N is the battery itself (`anisamp evaluate --sampler dofnet:randomize=owen
--judge dofnet`, its integrands, alignments, baselines and verdicts: src/evaluation/battery.h)
with T(N) trials per row and integrand (1000 up to 4096, then 1000 * 4096 / N, at least 250).
Judged: Owen-scrambled dofnet and, at the N where dofnet's default XORs a chosen scramble (asked
of the build; src/samplers/dofnet_scrambles.cpp), that default; against the battery's best
baseline per integrand (Owen-scrambled Sobol' 4D with a fresh scramble per trial, PMJ02 padded to
4D as 8 tables rotated per trial, padded multi-jitter, xuyv, random). Slopes of log Var on log N
over all nine N by least squares, with their standard errors, in the wedge.

Each N's report is kept in out/battery-rates/evaluation-N-tT (a rerun resumes; --fresh measures
again). Writes docs/battery-rates.md (machine, date, seconds of measuring).
Usage: scripts/battery_rates.py [--quick] [--fresh] [-o FILE.md]   (repository root, after a build)
"""
import argparse, datetime, json, os, statistics, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, json caches, write_generated_doc)
from alignment_study import EXE, dofnet_battery  # noqa: E402
from designed_rates import fit_slope  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IN_WEDGE = ["wedge-periodic", "wedge-pixel", "wedge-pixel-disk", "occluder"]
ELSEWHERE = ["outside-wedge", "in-focus", "xy-only", "uv-only"]
NS = [2 ** m for m in range(8, 17)]
DOFNET, DEFAULT = "dofnet:randomize=owen", "dofnet"  # the judged rows' labels
NAMES = {DOFNET: "dofnet (Owen)", DEFAULT: "dofnet (default)"}
SOBOL, PMJ02 = "sobol (owen)", "padded (pmj02 tables)"
LIMIT_ELSEWHERE = 1.2  # goal 3(c): lose by no more than 20 % outside the wedge


def trials_at(n, quick):
    base = 200 if quick else 1000
    return max(base // 4, min(base, base * 4096 // n))


def has_chosen_scramble(n):
    """Whether dofnet's default at N is a chosen scramble XORed (src/samplers/dofnet_scrambles.cpp),
    asked of the build: `scramble=chosen` is refused at every other N."""
    return subprocess.run([EXE, "sample", "dofnet:randomize=owen-xor,scramble=chosen", "-n", str(n), "-d", "4", "-m", "1"],
                          capture_output=True).returncode == 0


def battery_at(n, trials, out_dir, reuse, timing, chosen):
    """The battery's report at N with T trials: dofnet (Owen) as the sampler, the default judged
    beside it where it differs (`chosen`); a kept report without that judge is measured again."""
    ev = os.path.join(out_dir, f"evaluation-{n}-t{trials}")
    key = os.path.basename(ev)
    if reuse and os.path.exists(os.path.join(ev, "report.json")):
        with open(os.path.join(ev, "report.json")) as f:
            battery = json.load(f)["battery"]
        if not chosen or judgement(battery, DEFAULT):
            return battery
    t0 = time.time()
    battery = dofnet_battery(n, [DEFAULT] if chosen else [], trials, out=ev)
    timing[key] = time.time() - t0
    return battery


def judgement(battery, label):
    """The battery's judgement of a judged row (footprint warps aside), or None."""
    return next((j for j in battery["judgements"] if j["label"] == label), None)


def row_values(battery, label):
    """spec -> (group, N Var) of one row."""
    row = next(r for r in battery["rows"] if r["label"] == label)
    return {r["spec"]: (r["group"], r["n_times_empirical"]) for r in row["results"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N up to 4096, 200 trials")
    ap.add_argument("--fresh", action="store_true", help="measure everything again (default: resume from out/battery-rates)")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "battery-rates.md"))
    a = ap.parse_args()
    ns = [n for n in NS if not a.quick or n <= 4096]
    out_dir = os.path.join(ROOT, "out", "battery-rates")
    os.makedirs(out_dir, exist_ok=True)
    timing_path = os.path.join(out_dir, "timing.json")
    timing = rates.load_json_cache(timing_path, not a.fresh)
    reports = {}
    chosen_ns = [n for n in ns if has_chosen_scramble(n)]
    for n in ns:
        reports[n] = battery_at(n, trials_at(n, a.quick), out_dir, not a.fresh, timing, n in chosen_ns)
        rates.save_json_cache(timing_path, timing)
        print(f"N = {n} done", file=sys.stderr)
    seconds = sum(timing.get(f"evaluation-{n}-t{trials_at(n, a.quick)}", 0.0) for n in ns)

    def cell(group):
        return f"{group['geometric_mean_ratio']:.3g} ({group['wins']}/{group['ties']}/{group['losses']})"

    lines = ["# The battery at every N from 256 to 65536, with more trials: dofnet against what renderers ship (generated)", "",
             f"`scripts/battery_rates.py{' --quick' if a.quick else ''}`; machine: {rates.cpu_model()}, {os.cpu_count()} cores, "
             f"{datetime.date.today().isoformat()}; {seconds:.0f} s of measuring (the runs that filled out/battery-rates). "
             "Each N: `anisamp evaluate --sampler dofnet:randomize=owen --judge dofnet -n N --target dof-wedge --battery-trials "
             "T --baseline-sets 8` (the judge only where the default differs), T = " +
             ", ".join(f"{trials_at(n, a.quick)} at {n}" for n in ns) + " trials per row and integrand, 8 alignments. Cells: the "
             "group's geometric mean of judged / best baseline (below 1 is better) and wins / ties / losses (disjoint 95 % "
             "intervals), as in [battery.md](battery.md). What it means: [battery-notes.md](battery-notes.md), \"Every N, odd m "
             "included\".", ""]
    for label in (DOFNET, DEFAULT):
        lines += [f"## {NAMES[label]}", "",
                  "| N | trials | " + " | ".join(IN_WEDGE) + " | in-wedge: wins / ties / losses | " + " | ".join(ELSEWHERE) + " |",
                  "|---|---|" + "---|" * (len(IN_WEDGE) + 1 + len(ELSEWHERE))]
        for n in ns:
            j = judgement(reports[n], label)
            if j is None:
                continue
            groups = {g["group"]: g for g in j["groups"]}
            w = [sum(groups[g][k] for g in IN_WEDGE) for k in ("wins", "ties", "losses")]
            lines.append(f"| {n} | {trials_at(n, a.quick)} | " + " | ".join(cell(groups[g]) for g in IN_WEDGE) +
                         f" | {w[0]} / {w[1]} / {w[2]} | " + " | ".join(cell(groups[g]) for g in ELSEWHERE) + " |")
        lines.append("")
    # Goal 3(c): the worst integrand of each group outside the wedge, with its interval.
    lines += ["## Outside the wedge: each group's worst integrand", "",
              f"judged / best baseline with its 95 % interval; **bold** where the interval lies wholly above {LIMIT_ELSEWHERE} "
              "(goal 3(c) fails on the trials), with the integrand named below the table.", ""]
    for label in (DOFNET, DEFAULT):
        lines += [f"**{NAMES[label]}**", "", "| N | " + " | ".join(ELSEWHERE) + " |", "|---|" + "---|" * len(ELSEWHERE)]
        failing = []
        for n in ns:
            j = judgement(reports[n], label)
            if j is None:
                continue
            groups = {g["group"]: g for g in j["groups"]}
            cells = []
            for g in ELSEWHERE:
                h = groups[g]["highest"]
                c = f"{h['ratio']:.2f} [{h['ratio_ci95'][0]:.2f}, {h['ratio_ci95'][1]:.2f}]"
                if h["ratio_ci95"][0] > LIMIT_ELSEWHERE:
                    c = f"**{c}**"
                    failing.append(f"N = {n}, {g}: `{h['integrand']}`")
                cells.append(c)
            lines.append(f"| {n} | " + " | ".join(cells) + " |")
        lines += [""] + ([f"Past {LIMIT_ELSEWHERE} on the trials: " + "; ".join(failing) + "."] if failing else
                         [f"No integrand's interval lies wholly past {LIMIT_ELSEWHERE}."]) + [""]
    # Goal 3(b): slopes in the wedge.
    lines += ["## Slopes over every N, in the wedge", "",
              "Of log Var on log N over the nine N, against Owen-Sobol', the usual best baseline in the wedge (PMJ02's tables "
              "converge at about -1 there; the verdicts above take whichever baseline is best per integrand).", "",
              "| group | integrand | Owen-Sobol' | PMJ02 tables | dofnet (Owen) | dofnet - Owen-Sobol' | dofnet (default) | "
              "default - Owen-Sobol' |", "|---|---|---|---|---|---|---|---|"]
    # The default is the chosen scramble where one is shipped and Owen's dofnet elsewhere: its
    # curve mixes the two, as a renderer that takes the default at every N gets it.
    vals = {n: {lab: row_values(reports[n], lab) for lab in (SOBOL, PMJ02, DOFNET)} for n in ns}
    for n in ns:
        vals[n][DEFAULT] = row_values(reports[n], DEFAULT) if n in chosen_ns else vals[n][DOFNET]
    diffs = {DOFNET: [], DEFAULT: []}
    for spec, (group, _) in vals[ns[0]][SOBOL].items():
        if group not in IN_WEDGE:
            continue
        fits = {lab: fit_slope(ns, [vals[n][lab][spec][1] / n for n in ns]) for lab in (SOBOL, PMJ02, DOFNET, DEFAULT)}
        cells = []
        for lab in (DOFNET, DEFAULT):
            diffs[lab].append((fits[lab][0] - fits[SOBOL][0], (fits[SOBOL][1] ** 2 + fits[lab][1] ** 2) ** 0.5))
            cells += [f"{fits[lab][0]:.2f} +- {fits[lab][1]:.2f}", f"{diffs[lab][-1][0]:+.2f} +- {diffs[lab][-1][1]:.2f}"]
        lines.append(f"| {group} | `{spec}` | " + " | ".join(f"{b:.2f} +- {e:.2f}" for b, e in (fits[SOBOL], fits[PMJ02])) +
                     " | " + " | ".join(cells) + " |")
    lines.append("")
    for lab in (DOFNET, DEFAULT):
        d = [x for x, _ in diffs[lab]]
        slower = sum(1 for x, e in diffs[lab] if x > 2 * e)
        faster = sum(1 for x, e in diffs[lab] if x < -2 * e)
        lines.append(f"Slope difference {NAMES[lab]} - Owen-Sobol' (negative: faster): median {statistics.median(d):+.3f}, "
                     f"mean {statistics.mean(d):+.3f}; beyond two standard errors slower on {slower} and faster on {faster} "
                     f"of {len(d)}.")
    lines += ["", f"The default's leads at the N with a chosen scramble ({', '.join(map(str, chosen_ns))}) are constants "
              "that its fit reads as a shallower slope: elsewhere it is Owen's dofnet.", ""]
    rates.write_generated_doc(a.output, lines)


if __name__ == "__main__":
    main()
