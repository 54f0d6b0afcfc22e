#!/usr/bin/env bash
# Sets up, builds, and runs the toolkit's main job: the README's first quick-start command.
# The main job optimizes 49152 4D points toward the dof-wedge target (wedges in XU and YV,
# blue noise in XY and UV) and writes the points, their spectra before and after, and the
# evaluation report (variance against the baselines on defocused and occluded lightfields).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
build/anisamp optimize
echo "main job done: open out/optimize/report.md (spectra before/after, target metrics, variance" \
     "against the baselines); the points are out/optimize/points.npy" >&2
