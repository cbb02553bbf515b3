#!/usr/bin/env bash
# Rewrites tests/golden/<name>/expected/ from a fresh portable Release build. Run it only when a
# change is meant to alter results (a numerical change, a new output column), and say so in the
# commit message; `vssga verify` and the golden test then compare against the new files.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh default >/dev/null
for golden in tests/golden/*/; do
  name=$(basename "$golden")
  scratch=$(mktemp -d)
  build/default/app/vssga tune --config "$golden/config.toml" --out "$scratch/run" --force --quiet
  rm -rf "$golden/expected"
  # The deterministic files only: no timing.csv, no pictures.
  (cd "$scratch/run" && find . -name config.toml -o -name summary.csv -o -name history.csv \
     -o -name best.json -o -name transitions.csv) | while read -r f; do
    mkdir -p "$golden/expected/$(dirname "$f")"
    cp "$scratch/run/$f" "$golden/expected/$f"
  done
  rm -rf "$scratch"
  echo "regenerated $golden"
done
build/default/app/vssga verify
