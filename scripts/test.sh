#!/usr/bin/env bash
# Sets up, builds, and runs the whole test suite through CTest. This is the README's second
# quick-start command, and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
