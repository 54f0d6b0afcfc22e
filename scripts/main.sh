#!/usr/bin/env bash
# Sets up, builds, and runs the toolkit's main job: the README's first quick-start command.
# Until the optimizer lands, the main job is a sampling demo: a batch of 4D sample tables
# (padded multi-jitter, the optimizer's default start) and 2D CMJ tables in every format.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p out
build/anisamp sample padded --pairs mj -n 1024 -d 4 -m 8 -s 1 -o out/padded-mj-4d.npy
build/anisamp sample cmj -n 256 -m 16 -s 1 -o out/cmj-256.txt
build/anisamp sample cmj -n 256 -m 16 -s 1 -o out/cmj-256.h --header-array kCmj256
echo "main job done: sample tables are in $(pwd)/out/" >&2
