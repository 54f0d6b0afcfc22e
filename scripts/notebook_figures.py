#!/usr/bin/env python3
"""The figures a researcher makes in a notebook, with the Python module (`import anisamp`) and
Debian's matplotlib: what a few lines of Python give without the CLI.

  spectra.png      expected power spectra (dB of white noise) of XY and XU for jitter, N-rooks
                   sheared and dofnet, with frequency axes, a colour bar and DC marked
  radial.png       radial mean power and anisotropy (psa-style) of the same projections
  convergence.png  empirical variance against N on a defocused lightfield, 95 % intervals as
                   error bars, and each sampler's fitted slope in the legend

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/notebook_figures.py [OUT_DIR] [--quick]
(--quick: fewer sets, sizes and trials, for the test that runs it)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import anisamp  # noqa: E402


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    out = args[0] if args else "notebook-figures"
    os.makedirs(out, exist_ok=True)
    n, sets, radius = (256, 4, 24) if quick else (1024, 16, 48)
    samplers = {"jitter (padded)": "padded:pairs=jitter", "N-rooks sheared s = 0.5": "sheared:base=nrooks,shear=0.5",
                "dofnet": "dofnet"}
    points = {label: anisamp.sample(spec, n, 4, sets=sets, seed=1) for label, spec in samplers.items()}

    fig, axes = plt.subplots(2, len(points), figsize=(4.2 * len(points), 7.5), constrained_layout=True)
    for col, (label, p) in enumerate(points.items()):
        for row, proj in enumerate(("xy", "xu")):
            s = anisamp.spectrum(p, proj, radius=radius)
            s[radius, radius] = np.nan  # DC holds N: marked, not drawn
            ax = axes[row, col]
            im = ax.imshow(10 * np.log10(np.maximum(s.T, 1e-6)), origin="lower", cmap="magma", vmin=-30, vmax=6,
                           extent=(-radius - 0.5, radius + 0.5, -radius - 0.5, radius + 0.5))
            ax.plot(0, 0, "+", color="#00c0ff", ms=9)
            ax.set_title(f"{label}: {proj.upper()}")
            ax.set_xlabel(f"nu_{proj[0]}")
            ax.set_ylabel(f"nu_{proj[1]}")
    fig.colorbar(im, ax=axes, label="power, dB of white noise (10 log10 P)", shrink=0.8)
    fig.savefig(os.path.join(out, "spectra.png"), dpi=110)
    plt.close(fig)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, constrained_layout=True)
    for label, p in points.items():
        for proj, style in (("xy", "-"), ("xu", "--")):
            r = anisamp.radial_profile(p, proj, radius=radius)
            top.plot(r["radius"], r["mean"], style, label=f"{label} {proj.upper()}")
            bottom.plot(r["radius"], r["anisotropy_db"], style, label=f"{label} {proj.upper()}")
    top.set_yscale("log")
    top.axhline(1.0, color="gray", lw=0.8)
    top.set_ylabel("radial mean power (white noise = 1)")
    bottom.set_ylabel("anisotropy (dB)")
    bottom.set_xlabel("|nu| (integer frequency)")
    top.legend(fontsize=7)
    fig.savefig(os.path.join(out, "radial.png"), dpi=110)
    plt.close(fig)

    sizes = [64, 256, 1024] if quick else [256, 1024, 4096, 16384]
    trials = 64 if quick else 400
    integrand = "lightfield:d=4,tex=disk,tex.r=0.3,s=0.5"
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    for label, spec in (("random", "random"), ("padded jitter", "padded:pairs=jitter"),
                        ("Owen-scrambled Sobol'", "sobol:randomize=owen"), ("dofnet (Owen)", "dofnet:randomize=owen")):
        v = [anisamp.empirical_variance(spec, integrand, m, 4, trials=trials, seed=1, randomize="none"
                                        if "owen" in spec else "cp") for m in sizes]
        var = np.array([x["variance"] for x in v])
        low = np.array([x["ci95"][0] for x in v])
        high = np.array([x["ci95"][1] for x in v])
        slope, _ = np.polyfit(np.log(sizes), np.log(var), 1)
        ax.errorbar(sizes, var, yerr=[var - low, high - var], marker="o", capsize=3,
                    label=f"{label}: slope {slope:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("N (points)")
    ax.set_ylabel("variance of the estimate")
    ax.set_title(f"{integrand}, {trials} trials per point (95 % intervals)")
    ax.legend()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=110)
    plt.close(fig)
    print("wrote " + ", ".join(os.path.join(out, f) for f in ("spectra.png", "radial.png", "convergence.png")))


if __name__ == "__main__":
    main()
