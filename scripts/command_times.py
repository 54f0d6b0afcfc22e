#!/usr/bin/env python3
"""Whole-command wall times in fresh processes (reading, planning, transform, writing included),
the median of 3 runs, for the table in docs/performance.md ("Whole commands"). Prints Markdown.

Usage: scripts/command_times.py   (repository root, after a build)
"""
import os, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rates  # noqa: E402  (cpu_model)

EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))


def wall(args, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = time.time()
        subprocess.run([EXE] + args, check=False, capture_output=True)
        times.append(time.time() - t0)
    return statistics.median(times)


def main():
    d = tempfile.mkdtemp(prefix="anisamp-times-")
    p = lambda name: os.path.join(d, name)  # noqa: E731
    subprocess.run([EXE, "sample", "random", "-n", "1000000", "-o", p("big2d.npy")], check=True, capture_output=True)
    subprocess.run([EXE, "sample", "random", "-n", "1000000", "-d", "4", "-o", p("big4d.npy")], check=True,
                   capture_output=True)
    subprocess.run([EXE, "sample", "random", "-n", "4096", "-o", p("small.npy")], check=True, capture_output=True)
    subprocess.run([EXE, "sample", "padded", "-n", "4096", "-d", "4", "-m", "8", "-o", p("tables.npy")], check=True,
                   capture_output=True)
    cases = [
        ("spectrum of 1e6 2D points, R = 512, nufft eps 1e-6, EXR out",
         ["spectrum", p("big2d.npy"), "--res", "512", "--method", "nufft", "--eps", "1e-6", "-o", p("s.exr"), "-q"]),
        ("spectrum of 4096 2D points, R = 64, --method auto",
         ["spectrum", p("small.npy"), "--res", "64", "-o", p("s.exr"), "-q"]),
        ("spectrum of 4096 2D points, R = 64, --method direct",
         ["spectrum", p("small.npy"), "--res", "64", "--method", "direct", "-o", p("s.exr"), "-q"]),
        ("spectrum of 4096 2D points, R = 64, --method nufft",
         ["spectrum", p("small.npy"), "--res", "64", "--method", "nufft", "-o", p("s.exr"), "-q"]),
        ("convert 1e6 4D points .npy -> .npy", ["convert", p("big4d.npy"), "-o", p("c.npy")]),
        ("check 8 x 4096 4D points against dof-wedge", ["check", p("tables.npy"), "--target", "dof-wedge"]),
    ]
    print("Machine: %s, %d cores, %s; `scripts/command_times.py` (median of 3 fresh processes)\n"
          % (rates.cpu_model(), os.cpu_count(), time.strftime("%Y-%m-%d")))
    print("| command | wall s |\n|---|---|")
    for label, args in cases:
        print("| %s | %.3f |" % (label, wall(args)))


if __name__ == "__main__":
    main()
