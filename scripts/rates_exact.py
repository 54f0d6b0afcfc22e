#!/usr/bin/env python3
"""Regenerates docs/rates-exact.md: the convergence rates of docs/rates.md (measured there by
independent Monte Carlo trials) reproduced by the exact spectral identity at its default settings
(`anisamp converge --method exact`, the support-shaped frequency set of docs/variance.md), over
N up to 65536 in 2D. The acceptance rule of issue #12: each exact slope within 0.1 of the
empirical one in docs/rates.md, and of the expected one where theory gives it.

Usage: scripts/rates_exact.py [--quick]   (from the repository root, after a build)
"""
import argparse, datetime, json, os, re, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (the cases and their N lists)

EXE = os.path.join(ROOT, "build", "anisamp")
N2_LARGE = "256,576,1024,2304,4096,9216,16384,36864,65536"
NP2_LARGE = "256,512,1024,2048,4096,8192,16384,32768,65536"


def empirical_slopes():
    """(sampler, integrand, randomization) -> empirical slope, from docs/rates.md."""
    out = {}
    for line in open(os.path.join(ROOT, "docs", "rates.md")):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 8 and re.match(r"^[+-]\d", cells[4]):
            out[(cells[0], cells[1], cells[2])] = float(cells[4].split()[0])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N up to 4096")
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "rates-exact.md"))
    a = ap.parse_args()
    emp = empirical_slopes()
    rows = []
    for group, sampler, integrand, ns, expected, extra in rates.CASES:
        extra = [x for i, x in enumerate(extra) if x != "--trials-scale" and (i == 0 or extra[i - 1] != "--trials-scale")]
        if ns == rates.N2:
            ns = N2_LARGE
        elif ns == rates.NP2:
            ns = NP2_LARGE
        if a.quick:
            ns = ",".join(n for n in ns.split(",") if int(n) <= 4096)
        rnd = extra[extra.index("--randomize") + 1] if "--randomize" in extra else "cp"
        cmd = [EXE, "converge", "--sampler", sampler, "--integrand", integrand, "-n", ns,
               "--method", "exact", "--json", "-q"] + extra
        t = time.time()
        series = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)[0]
        seconds = time.time() - t
        e = emp.get((sampler, integrand, rnd))
        within = "" if e is None else ("yes" if abs(series["slope"] - e) <= 0.1 else "**no**")
        ns_done = [p["n"] for p in series["points"]]
        rows.append("| {} | {} | {} | {} | {} | {:+.3f} +- {:.3f} | {:g}..{:g} | {} | {:.0f} |".format(
            sampler, integrand, rnd, "" if expected is None else "{:+.2f}".format(expected),
            "" if e is None else "{:+.3f}".format(e), series["slope"], series["slope_standard_error"],
            ns_done[0], ns_done[-1], within, seconds))
        print(rows[-1], flush=True)
    cpu = rates.cpu_model()
    with open(a.o + ".tmp", "w") as f:
        f.write("# Convergence rates from the exact identity\n\n")
        f.write("Regenerate with `scripts/rates_exact.py`{} (after `bash scripts/build.sh`). Machine: {}, {} cores, {}.\n\n".format(
            " --quick" if a.quick else "", cpu, os.cpu_count(), datetime.date.today().isoformat()))
        f.write("Slope of log(variance) against log(N) with `anisamp converge --method exact` at its defaults "
                "(16 realizations per N, the frequency set of [variance.md](variance.md) grown until its remainder "
                "bound is below 1% of the value), fitted on the upper two thirds of the sweep as in "
                "[rates.md](rates.md), whose empirical slopes (independent Monte Carlo trials) are the reference. "
                "The rule: within 0.1 of the empirical slope. Seconds: the whole sweep, one process.\n\n")
        f.write("| sampler | integrand | randomization | expected | empirical (rates.md) | exact | N | within 0.1 | s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(rows) + "\n")
    os.replace(a.o + ".tmp", a.o)
    print("wrote", a.o)


if __name__ == "__main__":
    sys.exit(main())
