#!/usr/bin/env python3
"""Exact convergence of Owen-scrambled nets on separable defocus integrands, no trials:
`anisamp gains SAMPLER... -n N --factor xu=... --factor yv=...` gives the Owen-scrambled variance
of f(x,y,u,v) = g(x + s u) h(y + s v) exactly (periodic lightfields of 1D textures;
docs/owen-gains.md), and `--integrand` that of the battery's pixels that are such products. This script sweeps N = 256..65536 (past 8192
a 2D factor's energies are its 13-level square and deep strips, computed once for N = 16384..65536
and kept in --energies-cache), fits the slope of log Var against log N with its standard error
(least squares over every N, and over N >= 4096 alone; exact values, so the error is the misfit
of a power law, the oscillation between even and odd m included) and writes a Markdown table of N
Var per N with the machine, date and each call's wall time.

Usage: scripts/owen_rates.py [--quick] [--max-n N] [--energies-cache DIR] [-o FILE.md]
(from the repository root, after a build)
"""
import argparse, datetime, json, os, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model)
from designed_rates import fit_slope  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))  # ANISAMP: another build

# dofnet: the designed tables (matrices=auto where one exists); seeded: the per-m seeds it replaced.
SAMPLERS = ["sobol", "dofnet", "dofnet:matrices=seeded", "dofnet:xy=sobol"]
# (name, XU factor, YV factor): 1D textures through a defocus shear; a product of two 1D
# textures is a separable 2D texture (an axis-aligned box or Gaussian), as in the battery's
# wedge-periodic lightfields but separable so that the exact formula applies.
def pixel(s, tex):
    return f"pixel:s={s},{tex}"


CHECKER, BLOB = "tex=checker,tex.scale=5", "tex=gauss,tex.sigma=0.15"
# (name, factor arguments of `gains`): 1D textures through a defocus shear (a product of two 1D
# textures is a separable 2D texture, as in the battery's wedge-periodic lightfields but
# separable so that the exact formula applies), then the battery's own pixels that are products
# (square lens, checker or Gaussian texture; src/evaluation/battery.cpp, slopes 0.25..1 in the
# wedge, 2.5 and 0.0625 outside it, 0 in focus), and stand-ins for its occluders.
INTEGRANDS = [
    ("gauss texture, s = 0.625", ["--factor", "xu=lightfield:tex=gauss,tex.sigma=0.12,s=0.625",
                                  "--factor", "yv=lightfield:tex=gauss,tex.sigma=0.12,s=0.625"]),
    ("box texture (edges), s = 0.625", ["--factor", "xu=lightfield:tex=box,tex.a=0.3,tex.b=0.7,s=0.625",
                                        "--factor", "yv=lightfield:tex=box,tex.a=0.3,tex.b=0.7,s=0.625"]),
    ("step edge in XU, gauss in YV, s = 0.6 / -0.35", ["--factor", "xu=lightfield:tex=step,tex.c=0.43,s=0.6",
                                                       "--factor", "yv=lightfield:tex=gauss,tex.sigma=0.12,s=-0.35"]),
    ("battery wedge-pixel", ["--integrand", pixel(0.625, CHECKER)]),
    ("battery wedge-pixel", ["--integrand", pixel(0.625, BLOB)]),
    ("battery wedge-pixel", ["--integrand", pixel(1, CHECKER)]),
    ("battery outside-wedge", ["--integrand", pixel(2.5, CHECKER)]),
    ("battery outside-wedge", ["--integrand", pixel(0.0625, BLOB)]),
    ("battery in-focus", ["--integrand", pixel(0, CHECKER)]),
    ("battery in-focus", ["--integrand", pixel(0, BLOB)]),
    # The battery's occluders made products: a front card at s1 = 1 with a straight edge along a
    # card axis over the back card at s = 0.25, the front's radiance the texture's rest level
    # (checker: 0.5; blob: 0, black) so that f = offset + scale (1 - m) g h (separablePixel).
    ("occluder stand-in (edge in XU)", ["--integrand", pixel(0.25, CHECKER + ",mask=step,mask.offset=0.5,s1=1,front.value=0.5")]),
    ("occluder stand-in (edge in XU)", ["--integrand", pixel(0.25, BLOB + ",mask=step,mask.offset=0.5,s1=1")]),
    ("occluder stand-in (edge in YV)", ["--integrand", pixel(0.25, BLOB + ",mask=step,mask.angle=90,mask.offset=0.4,s1=1")]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N = 256..1024 only")
    ap.add_argument("--max-n", type=int, default=65536, help="largest N (a power of two; default 65536)")
    ap.add_argument("--energies-cache", default=os.path.join(ROOT, "out", "owen-rates", "energies"),
                    help="the factors' energies are kept here between calls (default out/owen-rates/energies)")
    ap.add_argument("-o", "--output", help="write the Markdown here (default: standard output)")
    args = ap.parse_args()
    ns = [256, 512, 1024] if args.quick else [1 << m for m in range(8, 17) if (1 << m) <= args.max_n]
    tail = [n for n in ns if n >= 4096]
    lines = ["# Exact rates of Owen-scrambled nets on separable defocus integrands (generated)", "",
             "`scripts/owen_rates.py" + (" --quick" if args.quick else "") + "`: N Var per N and the fitted slope of Var "
             "(exact values, no trials; docs/owen-gains.md). `dofnet` is the designed table of each N, "
             "`dofnet:matrices=seeded` the seeded search it replaced (docs/net-design.md).", "",
             f"Machine: {rates.cpu_model()}, {os.cpu_count()} cores, {datetime.date.today().isoformat()}", ""]
    for name, factors in INTEGRANDS:
        shown = ", ".join(f"`{factors[i]} {factors[i + 1]}`" for i in range(0, len(factors), 2))
        lines += [f"#### {name}: {shown}", "",
                  "| sampler | " + " | ".join(f"N Var, N = {n}" for n in ns) + " | slope of Var |" +
                  (" slope, N >= 4096 |" if len(tail) >= 3 else ""),
                  "|---|" + "---|" * (len(ns) + 1 + (len(tail) >= 3))]
        # One gains call per N scores every sampler on the same energies (the costly part).
        variances = {sampler: [] for sampler in SAMPLERS}
        seconds = []
        for n in ns:
            cmd = [EXE, "gains"] + SAMPLERS + ["-n", str(n), "-d", "4", "--json", "--energies-cache", args.energies_cache] + factors
            t0 = time.time()
            out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            seconds.append(time.time() - t0)
            for r in out:
                variances[r["sampler"]].append(r["owen_scrambled_variance"]["variance"])
            print(f"{name} N={n}: {seconds[-1]:.1f} s", file=sys.stderr)
        for sampler in SAMPLERS:
            b, se = fit_slope(ns, variances[sampler])
            row = f"| {sampler} | " + " | ".join(f"{v * n:.4g}" for v, n in zip(variances[sampler], ns)) + f" | {b:.2f} +- {se:.2f} |"
            if len(tail) >= 3:
                bt, set_ = fit_slope(tail, variances[sampler][len(ns) - len(tail):])
                row += f" {bt:.2f} +- {set_:.2f} |"
            lines.append(row)
        lines.append(f"| seconds per call (all samplers) | " + " | ".join(f"{t:.1f}" for t in seconds) + " | |" +
                     (" |" if len(tail) >= 3 else ""))
        lines.append("")
    rates.write_or_print(args.output, lines)


if __name__ == "__main__":
    main()
