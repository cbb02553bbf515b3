#!/usr/bin/env bash
# Builds the libFuzzer targets (preset fuzz: clang, ASan + UBSan) and runs each for SECONDS
# (default 60), two at a time, on a scratch copy of its seed corpus in tests/fuzz/corpus/.
# A crash, a leak, a timeout or a sanitizer report fails the script; the input is kept under
# build/fuzz/artifacts/ and belongs in tests/fuzz/regressions/<target>/ once fixed (test_fuzz
# replays that folder in every build). Prints the executions of each target.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
targets=(tune_config robot_file checkpoint cli_values)
scripts/bootstrap.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

out=build/fuzz/runs
rm -rf "$out"
mkdir -p "$out" build/fuzz/artifacts
run_one() {
  local target=$1
  mkdir -p "$out/$target/corpus"
  cp tests/fuzz/corpus/"$target"/* "$out/$target/corpus/"
  # -timeout: an input slower than 10 s is a hang; -rss_limit_mb bounds memory per input.
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    build/fuzz/tests/fuzz/fuzz_"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/"$target"- "$out/$target/corpus" \
    > "$out/$target/log" 2>&1
}

status=0
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  pids=()
  for target in "${targets[@]:i:2}"; do
    run_one "$target" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid" || status=1; done
done

for target in "${targets[@]}"; do
  log="$out/$target/log"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  corpus=$(ls "$out/$target/corpus" | wc -l)
  if grep -qE "ERROR: |SUMMARY: |Sanitizer|fuzz target .*:" "$log"; then
    echo "fuzz $target: FAILED after ${runs:-?} executions (log: $log, input: build/fuzz/artifacts/$target-*)"
    grep -E "ERROR: |SUMMARY: |fuzz target " "$log" | head -5
    status=1
  else
    echo "fuzz $target: ${runs:-?} executions in ${seconds} s, no crash (corpus: $corpus inputs)"
  fi
done
exit $status
