#!/usr/bin/env bash
# CTest: a tiny sweep under `mpirun -np 3` (rank 0 hands out runs to 2 workers) gives the
# serial sweep's results_deterministic.csv; rerunning it on the same directory skips every run.
# Usage: sweep_mpi_test.sh VSSGA MPIEXEC HAVE_MPI SWEEP_FILE WORK_DIR
set -euo pipefail
vssga=$1 mpiexec=$2 have_mpi=$3 sweep=$4 work=$5
if [ "$have_mpi" != "ON" ] && [ "$have_mpi" != "1" ] && [ "$have_mpi" != "TRUE" ]; then
  echo "skipped: this build has no MPI (VSSGA_MPI=OFF or no MPI found; scripts/bootstrap.sh installs OpenMPI)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/bin"
# Plots are not what this test checks: a stand-in gnuplot that renders nothing keeps it fast.
printf '#!/bin/sh\n/bin/cat > /dev/null\nexit 1\n' > "$work/bin/gnuplot"
chmod +x "$work/bin/gnuplot"
export PATH="$work/bin:$PATH"
# Open MPI keeps some allocations until exit: not this project's leaks (sanitizer builds).
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"

"$vssga" sweep --config "$sweep" --out "$work/serial" --mpi off --threads 1 --quiet > "$work/serial.log" 2>&1
"$mpiexec" --allow-run-as-root --oversubscribe -np 3 "$vssga" sweep --config "$sweep" --out "$work/mpi" \
  --threads 1 --quiet > "$work/mpi.log" 2>&1 || { cat "$work/mpi.log"; exit 1; }

if ! cmp "$work/serial/results_deterministic.csv" "$work/mpi/results_deterministic.csv"; then
  diff "$work/serial/results_deterministic.csv" "$work/mpi/results_deterministic.csv" || true
  echo "FAIL: the MPI sweep's results differ from the serial sweep's"
  exit 1
fi
rows=$(($(wc -l < "$work/mpi/results_deterministic.csv") - 1))
if [ "$rows" -ne 8 ]; then echo "FAIL: expected 8 result rows, found $rows"; exit 1; fi

# Resume: every run is finished, nothing is rerun, the results stay the same.
before=$(stat -c %Y "$work/mpi/runs/0000-case1-seed1-vss_on/case1/best.json")
"$mpiexec" --allow-run-as-root --oversubscribe -np 3 "$vssga" sweep --config "$sweep" --out "$work/mpi" \
  --threads 1 > "$work/mpi-resume.log" 2>&1 || { cat "$work/mpi-resume.log"; exit 1; }
grep -q "8 finished earlier" "$work/mpi-resume.log" || { cat "$work/mpi-resume.log"; echo "FAIL: runs not skipped"; exit 1; }
after=$(stat -c %Y "$work/mpi/runs/0000-case1-seed1-vss_on/case1/best.json")
[ "$before" = "$after" ] || { echo "FAIL: a finished run was rerun"; exit 1; }
cmp "$work/serial/results_deterministic.csv" "$work/mpi/results_deterministic.csv"
rm -rf "$work"
echo "MPI sweep (3 ranks) == serial sweep: 8 runs; resume skipped all 8"
