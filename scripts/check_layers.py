#!/usr/bin/env python3
"""Fails when a source file includes a header of a layer above its own (the build's layer graph,
CMakeLists.txt): core <- io <- samplers <- spectra <- integrands <- variance <- targets <-
optimizers <- scenes <- evaluation <- cli, python (src/python, the Python module: a second front end
on the same library, listed last). Files under tests/, bench/ and scripts/ are not
layers and may include anything. Prints every upward include as FILE:LINE and exits 1 if there is
one; exits 0 otherwise.

Usage: scripts/check_layers.py [REPO_ROOT]
"""
import os, re, sys

LAYERS = ["core", "io", "samplers", "spectra", "integrands", "variance", "targets", "optimizers", "scenes",
          "evaluation", "cli", "python"]
# Where each layer's files live, relative to the repository root.
DIRS = {name: os.path.join("src", name) for name in LAYERS}
DIRS["targets"] = "targets"
DIRS["optimizers"] = "optimizers"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    rank = {name: i for i, name in enumerate(LAYERS)}
    problems, checked = [], 0
    for layer in LAYERS:
        folder = os.path.join(root, DIRS[layer])
        if not os.path.isdir(folder):
            problems.append("%s: the %s layer's folder is missing" % (DIRS[layer], layer))
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".h", ".cpp", ".in")):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8") as f:
                for number, line in enumerate(f, 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    checked += 1
                    target = m.group(1)
                    if target not in rank:
                        problems.append("%s:%d: includes \"%s/...\", which is no layer (%s)" %
                                        (os.path.join(DIRS[layer], name), number, target, ", ".join(LAYERS)))
                    elif rank[target] > rank[layer]:
                        problems.append("%s:%d: the %s layer includes %s, a layer above it" %
                                        (os.path.join(DIRS[layer], name), number, layer, line.strip()))
    for p in problems:
        print(p)
    print("%d project includes checked, %d upward" % (checked, len(problems)), file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
