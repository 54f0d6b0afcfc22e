#!/usr/bin/env python3
"""Regenerates docs/scenes.md and its figures (docs/img/scenes/): the talk's pixel experiments.

Pixel A sees one depth (the defocused wall, a line in XU/YV); pixel B sees the occluder's edge
over the wall (a double wedge). Each is measured by the empirical variance of the pixel estimate
over --trials randomized trials at N = 256 .. 65536, for the samplers of the talk and of
production renderers, unsheared and sheared by the depth oracle (the footprint warp, and the
torus shear for comparison); an oracle error study puts 1 %, 5 % and 20 % errors on the slope;
renders of the stock scene (48 x 32) and of its 384 x 256 version at equal spp give per-pixel
variance maps and the RMSE against a reference render.

Usage: scripts/scene_study.py [--trials T] [--sets M] [--reuse]
  (from the repository root, after bash scripts/build.sh; --reuse keeps the measurements cached
  in out/scene-study/results.json and only rewrites the document and figures)
"""
import argparse, datetime, json, math, os, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "anisamp")
SCENE = "scenes/dof-occluder.json"
SCENE_LARGE = "scenes/dof-occluder-384.json"
PIXEL_A, PIXEL_B = (40, 10), (25, 10)
NS = [256, 1024, 4096, 16384, 65536]
ERRORS = [0.01, 0.05, 0.20]
WORK = os.path.join(ROOT, "out", "scene-study")
IMG = os.path.join(ROOT, "docs", "img", "scenes")
SPP = 64
MAP_TRIALS = 16
REF_SPP, REF_TRIALS = 4096, 4
RENDERS = [
    ("random", "random", "cp", "none"),
    ("padded-mj", "padded:pairs=mj", "cp", "none"),
    ("padded-mj-torus", "padded:pairs=mj", "cp", "oracle-torus"),
    ("padded-mj-oracle", "padded:pairs=mj", "cp", "oracle"),
    ("sobol-owen", "sobol:randomize=owen", "sampler", "none"),
    ("sobol-owen-oracle", "sobol:randomize=owen", "sampler", "oracle"),
]
MAPS = [("padded-mj", "uncorrelated multi-jitter"), ("padded-mj-oracle", "uncorrelated multi-jitter, footprint oracle shear"),
        ("sobol-owen", "Owen-scrambled Sobol'"), ("sobol-owen-oracle", "Owen-scrambled Sobol', footprint oracle shear")]


def sh(*args):
    return subprocess.run([EXE] + [str(a) for a in args], check=True, capture_output=True, text=True, cwd=ROOT).stdout


def integrand(pixel):
    return "scene:%s,px=%d,py=%d" % (SCENE, pixel[0], pixel[1])


def footprint(slope, base):
    """The footprint-sheared sampler over `base` ("NAME" or "NAME:KEY=V,...")."""
    name, _, keys = base.partition(":")
    spec = "sheared:shear=%.17g,wrap=footprint,base=%s" % (slope, name)
    for kv in filter(None, keys.split(",")):
        spec += ",base." + kv
    return spec


def converge(sampler, pixel, randomize, trials):
    t0 = time.time()
    out = sh("converge", "--sampler", sampler, "--integrand", integrand(pixel), "-n", ",".join(map(str, NS)),
             "--trials", trials, "--method", "empirical", "--randomize", randomize, "--fit-from", NS[0], "--json", "-q")
    s = json.loads(out)[0]
    return {"sampler": sampler, "randomize": randomize, "n": [p["n"] for p in s["points"]],
            "variance": [p["variance"] for p in s["points"]], "low": [p["low"] for p in s["points"]],
            "high": [p["high"] for p in s["points"]], "slope": s["slope"], "se": s["slope_standard_error"],
            "seconds": time.time() - t0}


def fit(ns, vs):
    xs, ys = [math.log(n) for n in ns], [math.log(v) for v in vs]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    rss = sum((y - (my + slope * (x - mx))) ** 2 for x, y in zip(xs, ys))
    return slope, math.sqrt(rss / (len(xs) - 2) / sxx) if len(xs) > 2 else 0.0


def optimized_series(pixel, trials, sets):
    target = os.path.join(WORK, "target.json")
    sh("scene", SCENE, "target", "-o", target)
    vs, lows, highs, secs = [], [], [], []
    for n in NS:
        pts = os.path.join(WORK, "opt-%d.npy" % n)
        t0 = time.time()
        sh("optimize", "--target", target, "-n", n, "-m", sets, "--iters", 100, "-o", pts, "--no-report", "-q")
        secs.append(time.time() - t0)
        v = json.loads(sh("variance", pts, "--integrand", integrand(pixel), "--method", "empirical", "--trials", trials,
                          "--json", "-q"))["empirical"]
        vs.append(v["variance"])
        lows.append(v["ci95"][0])
        highs.append(v["ci95"][1])
    slope, se = fit(NS, vs)
    return {"sampler": "optimized toward the scene's target (%d sets per N, 100 iterations)" % sets, "randomize": "cp",
            "n": NS, "variance": vs, "low": lows, "high": highs, "slope": slope, "se": se, "optimize_seconds": secs}


def measure(args):
    os.makedirs(WORK, exist_ok=True)
    oa = json.loads(sh("scene", SCENE, "oracle", "--at", "%d,%d" % PIXEL_A))
    ob = json.loads(sh("scene", SCENE, "oracle", "--at", "%d,%d" % PIXEL_B))
    sa, sb = oa["shear_slope"], ob["shear_slope"]
    middle = 0.5 * (ob["slope_min"] + ob["slope_max"])
    T = args.trials
    r = {"oracle_a": oa, "oracle_b": ob, "trials": T, "sets": args.sets}
    mj = "padded:pairs=mj"
    torus = "sheared:shear=%.17g,wrap=torus,base=padded,base.pairs=mj" % sa
    r["a"] = [
        ("random", converge("random", PIXEL_A, "cp", T)),
        ("uncorrelated multi-jitter (padded mj)", converge(mj, PIXEL_A, "cp", T)),
        ("uncorrelated multi-jitter, torus shear by the oracle", converge(torus, PIXEL_A, "base-cp", T)),
        ("uncorrelated multi-jitter, footprint shear by the oracle", converge(footprint(sa, mj), PIXEL_A, "base-cp", T)),
        ("Halton (CP)", converge("halton", PIXEL_A, "cp", T)),
        ("Halton, footprint shear by the oracle", converge(footprint(sa, "halton"), PIXEL_A, "base-cp", T)),
        ("Owen-scrambled Sobol'", converge("sobol", PIXEL_A, "owen", T)),
        ("Owen-scrambled Sobol', footprint shear by the oracle", converge(footprint(sa, "sobol"), PIXEL_A, "owen", T)),
    ]
    r["b"] = [
        ("random", converge("random", PIXEL_B, "cp", T)),
        ("padded mj (hairline)", converge(mj, PIXEL_B, "cp", T)),
        ("xuyv (mj, mj)", converge("xuyv:xu=mj,yv=mj", PIXEL_B, "cp", T)),
        ("Owen-scrambled Sobol'", converge("sobol", PIXEL_B, "owen", T)),
        ("padded mj, footprint shear by the wedge's middle %.2g" % middle,
         converge(footprint(middle, mj), PIXEL_B, "base-cp", T)),
        ("padded mj, footprint shear by the oracle (the wall's %.2g)" % sb,
         converge(footprint(sb, mj), PIXEL_B, "base-cp", T)),
        ("Halton, footprint shear by the oracle", converge(footprint(sb, "halton"), PIXEL_B, "base-cp", T)),
        ("Owen-scrambled Sobol', footprint shear by the oracle",
         converge(footprint(sb, "sobol"), PIXEL_B, "owen", T)),
        ("optimized toward the scene's target", optimized_series(PIXEL_B, T, args.sets)),
    ]
    r["errors"] = []
    for base, rnd, label in [(mj, "base-cp", "uncorrelated multi-jitter"), ("sobol", "owen", "Owen-scrambled Sobol'")]:
        for e in ERRORS:
            r["errors"].append((label, e, converge(footprint(sa * (1 + e), base), PIXEL_A, rnd, T)))
    # Renders at equal spp: the stock scene (the pixels above; maps drawn upscaled) and its
    # 384 x 256 version.
    r["scenes"] = {}
    for scene, tag in [(SCENE, "48"), (SCENE_LARGE, "384")]:
        r["scenes"][tag] = render_study(scene, tag)
    return r


def render_study(scene, tag):
    out = {"scene": scene}
    ref = os.path.join(WORK, "reference-%s.exr" % tag)
    t0 = time.time()
    refrun = json.loads(sh("scene", scene, "render", "--sampler", "padded:pairs=mj", "--spp", REF_SPP, "--shear",
                           "oracle", "--variance-map", os.path.join(WORK, "var-reference-" + tag), "--trials", REF_TRIALS,
                           "-o", ref, "--plot", os.path.join(WORK, "reference-%s.png" % tag), "--json", "-q", "--seed", 99))
    out["reference_seconds"] = time.time() - t0
    # The reference is the mean of REF_TRIALS renders: its own RMSE is sqrt(mean variance / trials).
    out["reference_rmse"] = math.sqrt(refrun["mean_pixel_variance"] / REF_TRIALS)
    out["renders"] = []
    for key, sampler, rnd, shear in RENDERS:
        t0 = time.time()
        single = json.loads(sh("scene", scene, "render", "--sampler", sampler, "--randomize", rnd, "--spp", SPP,
                               "--shear", shear, "--compare", ref, "--json", "-q"))
        seconds = time.time() - t0
        maps = json.loads(sh("scene", scene, "render", "--sampler", sampler, "--randomize", rnd, "--spp", SPP,
                             "--shear", shear, "--variance-map", os.path.join(WORK, "var-%s-%s" % (tag, key)),
                             "--trials", MAP_TRIALS, "--json", "-q", "--seed", 7))
        out["renders"].append({"key": key, "sampler": sampler, "randomize": rnd, "shear": shear, "rmse": single["rmse"],
                               "mean_pixel_variance": maps["mean_pixel_variance"], "seconds": seconds})
    return out


def gnuplot_convergence(path, title, series):
    """Log-log plot with 95 % intervals as error bars and the full label with the fitted slope."""
    script = ["set terminal pngcairo size 1000,%d enhanced font ',10'" % (620 + 20 * len(series)), "set output '%s.tmp'" % path,
              "set logscale xy", "set format y '10^{%L}'", "set grid", "set xlabel 'N (samples per pixel)'",
              "set ylabel 'variance of the pixel estimate (95 % interval)'", "set title '%s'" % title.replace("'", "''"),
              "set key outside bottom center vertical maxrows %d font ',9'" % len(series)]
    colours = ["#000000", "#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628", "#f781bf", "#999999", "#17becf"]
    plots = []
    for i, (name, s) in enumerate(series):
        label = ("%s: slope %.2f +- %.2f" % (name, s["slope"], s["se"])).replace("'", "''").replace("_", "\\\\_")
        plots.append("'-' using 1:2:3:4 with yerrorlines lw 2 lc rgb '%s' pt %d title '%s'" % (colours[i % len(colours)], i + 1, label))
    script.append("plot " + ", ".join(plots))
    for _, s in series:
        for n, v, lo, hi in zip(s["n"], s["variance"], s["low"], s["high"]):
            script.append("%g %g %g %g" % (n, v, lo, hi))
        script.append("e")
    subprocess.run(["gnuplot"], input="\n".join(script) + "\n", text=True, check=True)
    os.replace(path + ".tmp", path)


def table(series):
    out = "| sampler | " + " | ".join("N = %d" % n for n in NS) + " | slope |\n|---|" + "---|" * (len(NS) + 1) + "\n"
    for name, s in series:
        out += "| %s | %s | %.2f +- %.2f |\n" % (name, " | ".join("%.3g" % v for v in s["variance"]), s["slope"], s["se"])
    return out


def write(r):
    os.makedirs(IMG, exist_ok=True)
    gnuplot_convergence(os.path.join(IMG, "pixel-a.png"), "Pixel A (40, 10): one depth, slope %.2f" % r["oracle_a"]["shear_slope"], r["a"])
    gnuplot_convergence(os.path.join(IMG, "pixel-b.png"), "Pixel B (25, 10): double wedge, slopes %.2f .. %.2f" %
                        (r["oracle_b"]["slope_min"], r["oracle_b"]["slope_max"]), r["b"])
    figures = ["reference-%s.png" % t for t in ("48", "384")]
    figures += ["var-%s-%s/variance.png" % (t, k) for t in ("48", "384") for k, _ in MAPS]
    for f in figures:
        dst = os.path.join(IMG, f.replace("/variance", ""))
        with open(os.path.join(WORK, f), "rb") as src, open(dst + ".tmp", "wb") as out:
            out.write(src.read())
        os.replace(dst + ".tmp", dst)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    info = sh("scene", SCENE, "info")
    a = dict(r["a"])
    b = dict(r["b"])
    doc = []
    doc.append("# Scenes: the talk's pixels, measured\n")
    doc.append("Regenerate with `scripts/scene_study.py` (after `bash scripts/build.sh`; about %d minutes). Machine: %s, "
               "%d cores, %s. Empirical variance of the pixel estimate over %d randomized trials per N (`anisamp converge "
               "--method empirical`); slopes are least-squares fits over all five N with the fit's standard error.\n"
               % (r.get("minutes", 0) or 1, cpu, os.cpu_count(), r.get("date", datetime.date.today().isoformat()), r["trials"]))
    doc.append("Stock scene `%s` (`anisamp scene %s info`):\n\n```\n%s```\n" % (SCENE, SCENE, info))
    doc.append(open(os.path.join(ROOT, "docs", "scenes-construction.md")).read())
    doc.append("## Pixel A (40, 10): one depth, the defocused wall\n")
    doc.append("The oracle (`anisamp scene %s oracle --at 40,10`) sees one depth, %g: slope %.3g in the pixel's sample "
               "coordinates, a line in XU and YV.\n" % (SCENE, r["oracle_a"]["depth_min"], r["oracle_a"]["shear_slope"]))
    doc.append(table(r["a"]))
    doc.append("\n![pixel A](img/scenes/pixel-a.png)\n")
    doc.append("## Pixel B (25, 10): the occluder's edge over the wall\n")
    doc.append("The oracle sees depths %g and %g: a double wedge of slopes %.3g .. %.3g. Its shear is the depth that "
               "carries the radiance's variation over the footprint (src/scenes/oracle.h): the wall (depth %g, slope %.3g), "
               "whose stripes vary, not the constant occluder.\n"
               % (r["oracle_b"]["depth_min"], r["oracle_b"]["depth_max"], r["oracle_b"]["slope_min"],
                  r["oracle_b"]["slope_max"], r["oracle_b"]["shear_depth"], r["oracle_b"]["shear_slope"]))
    doc.append(table(r["b"]))
    opt = b["optimized toward the scene's target"]
    doc.append("\nOptimizing the %d sets per N took %s s (N = %s).\n" % (
        r["sets"], " / ".join("%.0f" % s for s in opt["optimize_seconds"]), " / ".join(map(str, NS))))
    doc.append("\n![pixel B](img/scenes/pixel-b.png)\n")
    doc.append("## Oracle error (pixel A)\n")
    doc.append("The footprint shear with the oracle's slope multiplied by 1 + e (a slope that is e too steep):\n\n")
    doc.append("| base | slope error | " + " | ".join("N = %d" % n for n in NS) + " | slope |\n|---|---|" + "---|" * (len(NS) + 1) + "\n")
    for label, key in [("uncorrelated multi-jitter", "uncorrelated multi-jitter, footprint shear by the oracle"),
                       ("Owen-scrambled Sobol'", "Owen-scrambled Sobol', footprint shear by the oracle")]:
        rows = [(0.0, a[key])] + [(e, s) for (l, e, s) in r["errors"] if l == label]
        for e, s in rows:
            doc.append("| %s | %g %% | %s | %.2f +- %.2f |\n" % (label, 100 * e, " | ".join("%.3g" % v for v in s["variance"]), s["slope"], s["se"]))
        plain = a["uncorrelated multi-jitter (padded mj)"] if label.startswith("unc") else a["Owen-scrambled Sobol'"]
        doc.append("| %s | unsheared | %s | %.2f +- %.2f |\n" % (label, " | ".join("%.3g" % v for v in plain["variance"]), plain["slope"], plain["se"]))
    doc.append("\n## Renders at equal samples per pixel\n")
    doc.append("%d samples per pixel; per-pixel variance over %d trials (`--variance-map`); RMSE of one render against a "
               "reference, the mean of %d renders of %d samples per pixel (padded mj, footprint oracle shear), whose own "
               "RMSE (from its per-pixel variance over those renders) is given. `anisamp scene FILE render --sampler S "
               "--spp %d [--shear oracle] --compare reference.exr [--variance-map DIR --trials %d]`.\n"
               % (SPP, MAP_TRIALS, REF_TRIALS, REF_SPP, SPP, MAP_TRIALS))
    for tag, title in [("48", "The stock scene, 48 x 32 (the pixels above; maps upscaled)"),
                       ("384", "The same cards at 384 x 256 (`%s`: slopes 8x larger, wall -9.6, occluder 12.8)" % SCENE_LARGE)]:
        sc = r["scenes"][tag]
        doc.append("### %s\n" % title)
        doc.append("Reference: %.0f s, its RMSE %.2g.\n" % (sc["reference_seconds"], sc["reference_rmse"]))
        doc.append("| sampler | shear | mean per-pixel variance | RMSE against the reference | render time (s) |\n|---|---|---|---|---|\n")
        for x in sc["renders"]:
            doc.append("| %s | %s | %.3g | %.4g | %.1f |\n" % (x["sampler"], x["shear"], x["mean_pixel_variance"], x["rmse"], x["seconds"]))
        doc.append("\n(Render time: one render of the whole image, the command's wall time, oracle included.)\n")
        doc.append("\nReference render, and per-pixel variance maps (log colour scale, one scale per map):\n\n")
        doc.append("![reference](img/scenes/reference-%s.png)\n\n" % tag)
        for k, t in MAPS:
            doc.append("%s:\n\n![%s](img/scenes/var-%s-%s.png)\n\n" % (t, t, tag, k))
    doc.append(open(os.path.join(ROOT, "docs", "scenes-notes.md")).read())
    tmp = os.path.join(ROOT, "docs", "scenes.md.tmp")
    with open(tmp, "w") as f:
        f.write("".join(x if x.endswith("\n") else x + "\n" for x in doc))
    os.replace(tmp, os.path.join(ROOT, "docs", "scenes.md"))
    print("wrote docs/scenes.md and docs/img/scenes/")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=2000)
    ap.add_argument("--sets", type=int, default=8, help="optimized sets per N at pixel B")
    ap.add_argument("--reuse", action="store_true", help="reuse out/scene-study/results.json")
    ap.add_argument("--renders-only", action="store_true", help="reuse the pixel measurements, redo the renders")
    args = ap.parse_args()
    cache = os.path.join(WORK, "results.json")
    if (args.reuse or args.renders_only) and os.path.exists(cache):
        r = json.load(open(cache))
        if args.renders_only:
            r["scenes"] = {tag: render_study(scene, tag) for scene, tag in [(SCENE, "48"), (SCENE_LARGE, "384")]}
            with open(cache + ".tmp", "w") as f:
                json.dump(r, f, indent=1)
            os.replace(cache + ".tmp", cache)
    else:
        t0 = time.time()
        r = measure(args)
        r["minutes"] = round((time.time() - t0) / 60)
        r["date"] = datetime.date.today().isoformat()
        os.makedirs(WORK, exist_ok=True)
        with open(cache + ".tmp", "w") as f:
            json.dump(r, f, indent=1)
        os.replace(cache + ".tmp", cache)
    write(r)


if __name__ == "__main__":
    sys.exit(main())
