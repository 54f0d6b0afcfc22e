#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/) and
# runs the suite under them. --fast runs what .ci/run runs: the fuzz corpus replays and the
# quick tests (ctest -L is not needed: a name filter). Tests too slow under the sanitizers (about
# 5-10x) and excluded from --fast: the optimizer acceptance and gradient tests, the variance
# scale and rates tests, the renderer example, the evaluate command tests.
# Usage: scripts/sanitize.sh [--fast]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANISAMP_SANITIZE=ON -DANISAMP_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$(nproc)" >/dev/null
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-asan
if [ "${1:-}" = "--fast" ]; then
  ctest -j"$(nproc)" --output-on-failure -R 'Fuzz\.|Hardening\.|Farm\.|FootprintWarp\.|PointIO\.|Scenes\.|Target(Shapes|Files)\.' \
    -E 'Optimizer(Acceptance|Gradient)|VarianceRates|RendererExample|EvaluateCommand'
else
  ctest -j"$(nproc)" --output-on-failure
fi
