#!/usr/bin/env bash
# Builds one sanitizer preset and runs its test preset (docs/RELIABILITY.md):
#   scripts/sanitize.sh asan-ubsan   every suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   scripts/sanitize.sh tsan         the suites that exercise our own threads (label "tsan")
# Exits non-zero on any failure or sanitizer report (reports abort the test: exit code 66).
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:?usage: scripts/sanitize.sh asan-ubsan|tsan}"
scripts/bootstrap.sh
cmake --preset "$preset" >/dev/null
if [ "$preset" = tsan ]; then
  # Only what the tsan test preset runs: our concurrency is in core, the GA and the tune runs.
  cmake --build --preset "$preset" -j "$(nproc)" --target test_core test_ga test_app
else
  cmake --build --preset "$preset" -j "$(nproc)"
fi
ctest --preset "$preset" -j "$(nproc)" "${@:2}"
