#!/usr/bin/env bash
# Sweep throughput against a single run (issue 5): evaluations per second of wall time for
#   (s) one `vssga tune` run on one thread (the serial baseline),
#   (a) one `vssga tune` run on all cores (--threads = cores),
#   (b) a sweep of 4 such runs, --jobs 1 --threads <cores> (runs one after another),
#   (c) the same sweep, --jobs <cores> --threads 1 (the default: one single-threaded run per core),
#   (d) the same sweep, --jobs <cores> --threads <cores> (nested: every run may use every core).
# Each run: case 1, population 100, 4 generations (about 470 evaluations of the full 5 s case).
# Plots are switched off (a stand-in gnuplot) so the numbers are the engine's, not gnuplot's.
# Usage: bench/sweep_throughput.sh [path/to/vssga]   (Release build; run on an idle machine)
set -euo pipefail
vssga=${1:-build/default/app/vssga}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"
printf '#!/bin/sh\n/bin/cat > /dev/null\nexit 1\n' > "$work/bin/gnuplot"
chmod +x "$work/bin/gnuplot"
export PATH="$work/bin:$PATH"
cores=$(nproc)
cat > "$work/sweep.toml" <<TOML
[base.ga]
generations = 4
[axes]
case = [1]
seed = [1, 2, 3, 4]
TOML

evals_of() {  # total evaluations in a directory's best.json files
  find "$1" -name best.json -exec grep -h '"evaluations"' {} + | tr -dc '0-9\n' | awk '{s += $1} END {print s}'
}
measure() {  # label, output dir, command...
  local label=$1 out=$2; shift 2
  local start end
  start=$(date +%s.%N)
  "$@" > /dev/null 2>&1
  end=$(date +%s.%N)
  local evals
  evals=$(evals_of "$out")
  awk -v l="$label" -v e="$evals" -v a="$start" -v b="$end" \
    'BEGIN {printf "%-50s %6d evaluations %7.2f s %8.1f evaluations/s\n", l, e, b - a, e / (b - a)}'
}
echo "cores: $cores; $("$vssga" --version)"
measure "(s) one tune run, --threads 1 (serial baseline)" "$work/s" \
  "$vssga" tune --case 1 --generations 4 --threads 1 --out "$work/s" --quiet
measure "(a) one tune run, --threads $cores" "$work/a" \
  "$vssga" tune --case 1 --generations 4 --threads "$cores" --out "$work/a" --quiet
measure "(b) sweep of 4, --jobs 1 --threads $cores" "$work/b" \
  "$vssga" sweep --config "$work/sweep.toml" --out "$work/b" --jobs 1 --threads "$cores" --quiet
measure "(c) sweep of 4, --jobs $cores --threads 1 (default)" "$work/c" \
  "$vssga" sweep --config "$work/sweep.toml" --out "$work/c" --jobs "$cores" --threads 1 --quiet
measure "(d) sweep of 4, --jobs $cores --threads $cores" "$work/d" \
  "$vssga" sweep --config "$work/sweep.toml" --out "$work/d" --jobs "$cores" --threads "$cores" --quiet
