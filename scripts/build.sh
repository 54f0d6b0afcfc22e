#!/usr/bin/env bash
# Configures and builds anisamp in build/ (Release); the executable is build/anisamp.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
