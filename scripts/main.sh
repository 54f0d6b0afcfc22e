#!/usr/bin/env bash
# Sets up, builds, and runs the toolkit's main job: the README's first quick-start command.
# The main job optimizes 16384 4D points toward the dof-wedge-joint target (wedges in XU and YV,
# zero power on the sheared 4D planes of defocused textures) from the best of 16 dofnet starts,
# snaps XY and UV back to the start's nets, and writes the points, their spectra before and
# after, and the evaluation report into a fresh out/optimize/<run>/ (out/optimize/latest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
build/anisamp optimize
echo "main job done: open out/optimize/latest/report.md (spectra before/after, target metrics," \
     "variance against the baselines); the points are out/optimize/latest/points.npy" >&2
