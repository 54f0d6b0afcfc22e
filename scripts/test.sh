#!/usr/bin/env bash
# Sets up, builds, and runs the whole test suite through CTest, then the sanitizer subset (the
# fuzz corpus replays and the hardening tests under AddressSanitizer + UBSan: scripts/sanitize.sh
# --ci, about 5 minutes on 2 cores). This is the README's second quick-start command, and what
# CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")
bash scripts/sanitize.sh --ci
