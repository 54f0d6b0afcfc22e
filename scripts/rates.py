#!/usr/bin/env python3
"""Regenerates docs/rates.md: measured convergence rates of the classic samplers against the known
ones (docs/rates-notes.md; Singh & Jarosz 2017). Runs `anisamp converge` for
each case, fits the slope on the asymptotic part (the upper two thirds of the sweep), and writes
the table with the machine and date, plus one log-log plot per group under docs/img/.

Usage: scripts/rates.py [--trials T] [--quick]   (from the repository root, after a build)
"""
import argparse, datetime, json, os, platform, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "anisamp")

N2 = "256,576,1024,2304,4096,9216,16384"        # squares: valid for jitter
N4 = "256,625,1296,2401,4096,6561,10000"        # fourth powers: valid for 4D jitter
NP2 = "256,512,1024,2048,4096,8192,16384"       # powers of two: Sobol nets
LF4 = "lightfield:d=4,tex=step,tex.c=0.37,s=0.5"  # a defocused step edge in XU
LF2 = "lightfield:d=2,tex=step,tex.c=0.8,s=0.5"   # periodic in the sheared coordinate

# (group, sampler, integrand, N list, expected slope or None, extra args)
CASES = [
    ("random", "random", "disk:r=0.3", N2, -1.0, []),
    ("random", "random", "step:theta=30,c=0.4", N2, -1.0, []),
    ("jitter", "jitter", "disk:r=0.3", N2, -1.5, []),
    ("jitter", "jitter", "gauss:sigma=0.1", N2, -2.0, []),
    ("nrooks", "nrooks", "step:theta=0,c=0.37", N2, -2.0, []),
    ("nrooks", "nrooks", "disk:r=0.3", N2, -1.0, []),
    ("nrooks", "nrooks", "step:theta=30,c=0.4", N2, -1.0, []),
    ("mj", "mj", "step:theta=0,c=0.37", N2, -2.0, []),
    ("mj", "mj", "disk:r=0.3", N2, -1.5, []),
    ("jitter4d", "jitter", "lightfield:d=4,tex=disk,tex.r=0.3,s=0.5", N4, -1.25, ["-d", "4"]),
    ("defocus", "padded", LF4, N2, -1.0, []),
    ("defocus", "xuyv", LF4, N2, -1.5, []),
    ("sheared", "sheared:shear=0.5,base=nrooks", LF2, N2, -2.0, ["--randomize", "base-cp"]),
    ("sheared", "sheared:shear=0.5,base=nrooks", LF2, N2, -1.0, ["--randomize", "cp"]),
    ("poisson", "poisson", "disk:r=0.3", N2, -1.0, ["--trials-scale", "0.25"]),
    ("qmc", "halton", "disk:r=0.3", N2, None, []),
    ("qmc", "sobol", "disk:r=0.3", NP2, None, []),
]


def load_json_cache(path, reuse):
    """A study's measurements kept between runs: the JSON at `path` when `reuse` and it exists,
    else {} (a fresh run measures everything again)."""
    if reuse and os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    return {}


def save_json_cache(path, data):
    """Writes a study's measurements atomically (temp file + rename)."""
    with open(path + ".tmp", "w") as f:
        json.dump(data, f)
    os.replace(path + ".tmp", path)


def empirical_variance(exe, source, integrand, trials, extra=()):
    """`anisamp variance SOURCE --integrand I --method empirical --trials T EXTRA --json`: the
    empirical variance (SOURCE: a point file, or ["--sampler", SPEC, "-n", N, "-d", D])."""
    cmd = [exe, "variance", *map(str, source), "--integrand", integrand, "--method", "empirical",
           "--trials", str(trials), *map(str, extra), "--json", "-q"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["empirical"]["variance"]


def write_or_print(path, lines):
    """A study's Markdown: to `path` through write_generated_doc (atomically), or to standard
    output when no path is given."""
    if path:
        write_generated_doc(path, lines)
    else:
        print("\n".join(lines))


def write_generated_doc(path, lines, notes_name=None):
    """Writes a generated docs page atomically: `lines`, then docs/NOTES_NAME (the hand-written
    reading of the numbers) if it exists."""
    text = "\n".join(lines) + "\n"
    notes = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", notes_name or "")
    if notes_name and os.path.exists(notes):
        with open(notes) as f:
            text += "\n" + f.read()
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    print("wrote " + path, file=sys.stderr)


def refresh_generated_notes(path, notes_name):
    """Re-appends docs/NOTES_NAME to a generated page, its measured part kept as it is: the part
    before the notes' first line (what write_generated_doc put there), for notes edited after the
    measurements. Exits with a message when the page holds no copy of the notes' first line."""
    notes = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", notes_name)
    with open(notes) as f:
        first = f.readline().rstrip("\n")
    with open(path) as f:
        text = f.read()
    at = text.find("\n" + first + "\n")
    if at < 0:
        sys.exit(f"{path}: no copy of {notes_name} (its first line, {first!r}) to replace")
    write_generated_doc(path, text[:at].rstrip("\n").split("\n"), notes_name)


def timed_run(cmd, sidecar, reuse, product):
    """Runs cmd (checked, output captured) unless `reuse` and both `product` and `sidecar` exist;
    returns the seconds it took, kept in the sidecar file so that a --reuse run reports the time
    of the run that computed `product`."""
    if not (reuse and os.path.exists(product) and os.path.exists(sidecar)):
        t0 = time.time()
        subprocess.run(cmd, check=True, capture_output=True)
        with open(sidecar, "w") as f:
            f.write("%.1f\n" % (time.time() - t0))
    with open(sidecar) as f:
        return float(f.read())


def group_cell(groups, name):
    """A battery group summary (report.json's judgements[].groups) as 'wins / ties / losses (ratio)'."""
    s = [x for x in groups if x["group"] == name][0]
    return "%d / %d / %d (%.3g)" % (s["wins"], s["ties"], s["losses"], s["geometric_mean_ratio"])


def cpu_model():
    """The CPU's model name, for the tables' machine line."""
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def run(case, trials, quick):
    group, sampler, integrand, ns, expected, extra = case
    extra = list(extra)
    t = trials
    if "--trials-scale" in extra:
        i = extra.index("--trials-scale")
        t = max(100, int(trials * float(extra[i + 1])))
        del extra[i:i + 2]
    if quick:
        ns = ",".join(ns.split(",")[:5])
        t = max(200, t // 4)
    cmd = [EXE, "converge", "--sampler", sampler, "--integrand", integrand, "-n", ns,
           "--trials", str(t), "--method", "empirical", "--json", "-q"] + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    series = json.loads(out)[0]
    return series, t, " ".join(cmd[1:]).replace(EXE, "anisamp")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=4000)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "rates.md"))
    args = ap.parse_args()
    rows, groups = [], {}
    for case in CASES:
        series, trials, cmd = run(case, args.trials, args.quick)
        groups.setdefault(case[0], []).append(case)
        exp = case[4]
        ok = "" if exp is None else ("yes" if abs(series["slope"] - exp) <= 0.15 else "NO")
        ns = [p["n"] for p in series["points"]]
        rows.append("| {} | {} | {} | {} | {:+.3f} +- {:.3f} | {:g}..{:g} | {} | {} |".format(
            case[1], case[2], series["randomization"], "" if exp is None else "{:+.2f}".format(exp),
            series["slope"], series["slope_standard_error"], ns[0], ns[-1], trials, ok))
        print(rows[-1], flush=True)
    for group, cases in groups.items():
        plot = os.path.join(ROOT, "docs", "img", "rates-" + group + ".png")
        c = cases[0]
        samplers = sorted({x[1] for x in cases}, key=[x[1] for x in cases].index)
        integrands = sorted({x[2] for x in cases}, key=[x[2] for x in cases].index)
        rnds = sorted({x[5][x[5].index("--randomize") + 1] if "--randomize" in x[5] else "cp" for x in cases})
        dims = ["-d", "4"] if "-d" in c[5] else []
        cmd = [EXE, "converge", "--sampler", ",".join(samplers), "--integrand", ",".join(integrands),
               "-n", c[3], "--trials", str(max(200, args.trials // 4)), "--method", "empirical",
               "--randomize", ",".join(rnds), "--plot", plot, "-q"] + dims
        subprocess.run(cmd, check=True, capture_output=True)
    cpu = cpu_model()
    with open(args.o + ".tmp", "w") as f:
        f.write("# Convergence rates: expected against measured\n\n")
        f.write("Regenerate with `scripts/rates.py` (after `bash scripts/build.sh`){}. Machine: {}, {} cores, {}.\n\n".format(
            " --quick" if args.quick else "", cpu, os.cpu_count(), datetime.date.today().isoformat()))
        f.write("Slope of log(variance) against log(N), least squares on the upper two thirds of the sweep "
                "(the asymptotic part), variance measured empirically over T independent randomized trials "
                "(`anisamp converge --method empirical`); +- is the fit's standard error. Expected slopes: "
                "derived below (\"Where the expected slopes come from\"); 'within 0.15' is the issue's acceptance rule.\n\n")
        f.write("| sampler | integrand | randomization | expected | measured | N | trials T | within 0.15 |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(rows) + "\n\n")
        f.write(open(os.path.join(ROOT, "docs", "rates-notes.md")).read())
    os.replace(args.o + ".tmp", args.o)
    print("wrote", args.o)


if __name__ == "__main__":
    sys.exit(main())
