#!/usr/bin/env python3
"""Regenerates the agreement table of docs/variance.md: the default-settings `exact` method (the
support-shaped frequency set, docs/theory.md section 4) against the pair sum `pairs` (no
truncation) on the SAME sets, for every sampler on closed-form integrands, in 2D and 4D, over N.

For each case it prints exact, pairs, their difference with its standard error over the sets,
exact's remainder bound, whether |exact - pairs| <= bound + 3 se (the bound holds), and the
wall time of each method (fresh processes, `anisamp variance --json`).

Usage: scripts/variance_agreement.py [--quick] [--samplers 'S1;S2'] [-o table.md]
       (ANISAMP=path/to/anisamp to time another binary; default build/anisamp)
"""
import argparse, datetime, json, os, platform, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))

SAMPLERS_2D = ["random", "jitter", "nrooks", "mj", "cmj", "poisson", "ccvt", "halton:randomize=owen",
               "sobol:randomize=owen", "sobol:randomize=xor", "padded", "sheared:shear=0.5,base=nrooks,randomize=none"]
INTEGRANDS_2D = ["step:theta=0,c=0.37", "step:theta=30,c=0.6", "box:w=0.2,h=0.3", "box:angle=20,w=0.2",
                 "disk:r=0.3", "gauss:sigma=0.1", "cosine:k=5;3",
                 "lightfield:d=2,tex=step,tex.c=0.37,s=0.625", "lightfield:d=2,tex=disk,tex.r=0.3,s=0.625"]
SAMPLERS_4D = ["random", "padded:pairs=mj", "xuyv:xu=mj,yv=mj", "sobol:randomize=owen", "nrooks"]
INTEGRANDS_4D = ["lightfield:d=4,tex=disk,tex.r=0.3,s=0.625", "lightfield:d=4,tex=step,tex.theta=30,tex.c=0.6,s=0.3",
                 "lightfield:d=4,tex=box,tex.w=0.2,tex.h=0.3,s=-0.4", "cosine:k=1;2;-3;5"]


# At the largest N (pairs there takes N^2/2 evaluations per set) the grid is cut to the samplers
# a renderer would compare and the integrands that stress them most.
LARGE_2D = (["jitter", "nrooks", "sobol:randomize=owen"],
            ["step:theta=0,c=0.37", "disk:r=0.3", "lightfield:d=2,tex=disk,tex.r=0.3,s=0.625"])
LARGE_4D = (["xuyv:xu=mj,yv=mj", "sobol:randomize=owen"], ["lightfield:d=4,tex=disk,tex.r=0.3,s=0.625"])


def valid_n(sampler, n, d):
    name = sampler.split(":")[0]
    if name == "jitter":
        m = round(n ** (1.0 / d))
        return m ** d
    if name == "ccvt" and n > 1024:
        return None  # point swapping takes about a minute a set at 4096 points
    if name == "poisson" and n > 16384:
        return None
    return n


def run(sampler, integrand, n, d, sets, method):
    name, _, params = sampler.partition(":")
    cmd = [EXE, "variance", "--sampler", name, "-n", str(n), "-d", str(d), "-m", str(sets),
           "--integrand", integrand, "--method", method, "--json", "-q"]
    for kv in filter(None, params.split(",")):
        cmd += ["--param", kv]
    t = time.time()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out), time.time() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N up to 4096 only")
    ap.add_argument("-o", default=None)
    ap.add_argument("--dims", default=None, help="2, 4 or 2,4 (default)")
    ap.add_argument("--sets", type=int, default=16, help="realizations per case up to N = 4096 (2 beyond)")
    ap.add_argument("--no-large", action="store_true", help="skip the largest N")
    ap.add_argument("--samplers", default=None,
                    help="semicolon list: only these samplers (to finish a table in parts)")
    a = ap.parse_args()
    ap_dims = a.dims.split(",") if a.dims else ["2", "4"]
    only = set(a.samplers.split(";")) if a.samplers else None
    n2 = [256, 1024, 4096] if a.quick else [256, 4096, 65536]
    n4 = [256, 1024, 4096] if a.quick else [256, 4096, 16384]
    lines = ["Machine: %s, %s; %s; `scripts/variance_agreement.py%s`\n" % (
        platform.processor() or platform.machine(), "%d cores" % os.cpu_count(),
        datetime.date.today().isoformat(), " --quick" if a.quick else ""),
        "| d | sampler | integrand | N | sets | exact | pairs | exact - pairs (se) | remainder bound | bound holds | rel. diff | exact s | pairs s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    fails = 0
    for d, samplers, integrands, ns in ((2, SAMPLERS_2D, INTEGRANDS_2D, n2), (4, SAMPLERS_4D, INTEGRANDS_4D, n4)):
        if str(d) not in ap_dims:
            continue
        for s in samplers:
            if only is not None and s not in only:
                continue
            for f in integrands:
                for n in ns:
                    nn = valid_n(s, n, d)
                    if nn is None:
                        continue
                    if n == ns[-1] and not a.quick and a.no_large:
                        continue
                    if n == ns[-1] and not a.quick:
                        large = LARGE_2D if d == 2 else LARGE_4D
                        if s not in large[0] or f not in large[1]:
                            continue
                    sets = a.sets if nn <= 4096 else 2
                    ex, te = run(s, f, nn, d, sets, "exact")
                    pr, tp = run(s, f, nn, d, sets, "exact,pairs")
                    e, p = ex["exact"], pr["pairs"]["variance"]
                    diff = pr["exact_minus_pairs"]
                    holds = abs(diff["mean"]) <= e["truncation_bound"] + 3 * diff["standard_error"] + 1e-15 * abs(p)
                    rel = abs(e["variance"] - p) / abs(p) if p else 0.0
                    fails += not holds
                    lines.append("| %d | %s | %s | %d | %d | %.4g | %.4g | %.2g (%.1g) | %.2g | %s | %.2g%% | %.1f | %.1f |" % (
                        d, s, f, nn, sets, e["variance"], p, diff["mean"], diff["standard_error"],
                        e["truncation_bound"], "yes" if holds else "**no**", 100 * rel, te, max(tp - te, 0.0)))
                    print(lines[-1], flush=True)
    lines.append("\nBound failures: %d\n" % fails)
    text = "\n".join(lines) + "\n"
    if a.o:
        with open(a.o + ".tmp", "w") as fh:
            fh.write(text)
        os.replace(a.o + ".tmp", a.o)
    print(text)


if __name__ == "__main__":
    main()
