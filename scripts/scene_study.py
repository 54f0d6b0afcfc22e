#!/usr/bin/env python3
"""Regenerates docs/scenes.md: the stock scene's two pixels of the talk, measured.

Pixel A sees one depth (the defocused wall, a line in XU/YV): multi-jitter padded sets against
the same sets sheared by the oracle's slope (randomized before the shear). Pixel B sees the
occluder's edge over the wall (a double wedge): hairline padded multi-jitter, the oracle-sheared
sets, and point sets optimized toward the scene's own target (anisamp scene FILE target).

Usage: scripts/scene_study.py [--trials T]   (from the repository root, after a build)
"""
import argparse, datetime, json, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "anisamp")
SCENE = "scenes/dof-occluder.json"
A = "scene:%s,px=40,py=10" % SCENE
B = "scene:%s,px=25,py=10" % SCENE
NS = [256, 1024, 4096, 16384]


def sh(*args):
    return subprocess.run([EXE] + list(args), check=True, capture_output=True, text=True, cwd=ROOT).stdout


def converge(sampler, integrand, randomize, trials):
    out = sh("converge", "--sampler", sampler, "--integrand", integrand, "--n", ",".join(map(str, NS)),
             "--trials", str(trials), "--method", "empirical", "--randomize", randomize, "--fit-from", "1024", "--json", "-q")
    s = json.loads(out)[0]
    return [p["variance"] for p in s["points"]], s["slope"], s["slope_standard_error"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=2000)
    args = ap.parse_args()
    oracle = sh("scene", SCENE, "info")
    rows = []
    a_random = converge("random", A, "cp", args.trials)
    b_random = converge("random", B, "cp", args.trials)
    a_plain = converge("padded:pairs=mj", A, "cp", args.trials)
    a_shear = converge("sheared:shear=-1.2,base=padded,base.pairs=mj", A, "base-cp", args.trials)
    b_plain = converge("padded:pairs=mj", B, "cp", args.trials)
    b_shear = converge("sheared:shear=0.2,base=padded,base.pairs=mj", B, "base-cp", args.trials)
    b_xuyv = converge("xuyv:xu=mj,yv=mj", B, "cp", args.trials)
    os.makedirs("/tmp/anisamp-scene-study", exist_ok=True)
    target = "/tmp/anisamp-scene-study/target.json"
    sh("scene", SCENE, "target", "-o", target)
    b_opt = []
    for n in NS:
        pts = "/tmp/anisamp-scene-study/opt-%d.npy" % n
        sh("optimize", "--target", target, "-n", str(n), "-m", "8", "--iters", "100", "-o", pts, "--no-report", "-q")
        v = json.loads(sh("variance", pts, "--integrand", B, "--method", "empirical", "--trials", str(args.trials), "--json", "-q"))
        b_opt.append(v["empirical"]["variance"])
    import math
    xs = [math.log(n) for n in NS[1:]]
    ys = [math.log(v) for v in b_opt[1:]]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    opt_slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    def table(series):
        out = "| sampler | " + " | ".join("N = %d" % n for n in NS) + " | slope (N >= 1024) |\n|---|" + "---|" * (len(NS) + 1) + "\n"
        for name, (vals, slope, se) in series:
            out += "| %s | %s | %+.2f%s |\n" % (name, " | ".join("%.3g" % v for v in vals), slope, "" if se is None else " +- %.2f" % se)
        return out
    with open(os.path.join(ROOT, "docs", "scenes.md.tmp"), "w") as f:
        f.write("# Scenes: the talk's pixels, measured\n\n")
        f.write("Regenerate with `scripts/scene_study.py` (after `bash scripts/build.sh`). Machine: %s, %d cores, %s. "
                "Empirical variance of the pixel estimate over %d randomized trials per N (`anisamp converge --method "
                "empirical`); slopes fitted for N >= 1024.\n\n" % (cpu, os.cpu_count(), datetime.date.today().isoformat(), args.trials))
        f.write("Stock scene `scenes/dof-occluder.json` (`anisamp scene scenes/dof-occluder.json info`):\n\n```\n" + oracle + "```\n\n")
        f.write("## Pixel A (40, 10): one depth, the defocused wall\n\nThe oracle gives one depth, slope -1.2 in the "
                "pixel's sample coordinates (a line in XU and YV).\n\n")
        f.write(table([("random", a_random), ("padded (mj pairs), CP", a_plain), ("sheared by the oracle's -1.2, base padded mj, randomized before the shear", a_shear)]))
        f.write("\n## Pixel B (25, 10): the occluder's edge over the wall\n\nThe oracle gives depths 1.2 and 4: a double wedge "
                "of slopes -1.2 .. 1.6.\n\n")
        f.write(table([("random", b_random), ("padded (mj pairs): hairline", b_plain), ("sheared by the wedge's middle 0.2", b_shear),
                       ("xuyv (mj, mj)", b_xuyv), ("optimized toward the scene's wedge target (8 sets, 100 iterations each)", (b_opt, opt_slope, None))]))
        f.write("\n" + open(os.path.join(ROOT, "docs", "scenes-notes.md")).read())
    os.replace(os.path.join(ROOT, "docs", "scenes.md.tmp"), os.path.join(ROOT, "docs", "scenes.md"))
    print("wrote docs/scenes.md")


if __name__ == "__main__":
    sys.exit(main())
