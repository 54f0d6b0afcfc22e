#!/usr/bin/env bash
# Fuzzes every parser harness (tests/fuzz) with clang's libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer, for SECONDS each (default 60), starting from the committed corpus.
# New inputs that libFuzzer finds interesting go to out/fuzz/NAME (not committed); a crashing
# input is copied into tests/fuzz/corpus/NAME/ as a regression (commit it with the fix: the
# Fuzz.Replay_NAME test then replays it on every build). Prints, per harness, the runs and time
# without a finding. Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(point_files target_json scene_json checkpoint specs)
command -v clang++ >/dev/null || { echo "fuzz: clang++ is missing (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DANISAMP_FUZZ=ON \
  -DANISAMP_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' "${harnesses[@]}") >/dev/null
status=0
for h in "${harnesses[@]}"; do
  mkdir -p "out/fuzz/$h" "out/fuzz/$h-crashes"
  log="out/fuzz/$h.log"
  set +e
  ASAN_OPTIONS=detect_leaks=0 "build-fuzz/tests/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=65536 -artifact_prefix="out/fuzz/$h-crashes/" "out/fuzz/$h" "tests/fuzz/corpus/$h" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -oE '^Done [0-9]+ runs' "$log" | awk '{print $2}' | tail -1 || true)
  if [ $rc -eq 0 ]; then
    echo "fuzz: $h: ${runs:-?} runs in ${seconds} s, no finding"
  else
    status=1
    echo "fuzz: $h: FINDING (exit $rc), see $log; inputs in out/fuzz/$h-crashes/ copied to tests/fuzz/corpus/$h/"
    cp out/fuzz/"$h"-crashes/* "tests/fuzz/corpus/$h/" 2>/dev/null || true
  fi
done
exit $status
