#!/usr/bin/env python3
"""Copies the finished runs of earlier studies into a comparison sweep's runs/ folder, under the
plan's run ids, where their config_hash equals the plan's: the same configuration, so the sweep
counts them as finished instead of running them again (comparison/README.md).

    python3 copy_matching_runs.py SWEEP.toml SWEEP_DIR [--from DIR]... [--dry-run]

SWEEP_DIR must already be a sweep directory (run `vssga sweep` on it once; a stopped sweep is
enough). Sources: every docs/study/*/results.csv outside comparison/, and the sweep directories
given with --from (a sub-sweep of some of the file's runs, say the cheap arms run first), whose
run folder holds a summary.csv (a finished run). A finished run folder in SWEEP_DIR is never
touched; one that holds only a checkpoint (a run in progress) is replaced, so run this only
while no sweep works on SWEEP_DIR. VSSGA names the binary (default build/default/app/vssga)."""
import csv
import glob
import os
import shutil
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
study = os.path.dirname(here)
binary = os.environ.get("VSSGA", os.path.join(study, "..", "..", "build/default/app/vssga"))
sweep_file, sweep_dir = sys.argv[1], sys.argv[2]
rest = sys.argv[3:]
dry = "--dry-run" in rest
extra = [rest[i + 1] for i, a in enumerate(rest) if a == "--from" and i + 1 < len(rest)]
if not os.path.exists(os.path.join(sweep_dir, "plan.csv")):
    sys.exit(f"{sweep_dir}: expected a sweep directory (plan.csv); run vssga sweep on it first")

finished = {}
sources = [p for p in sorted(glob.glob(os.path.join(study, "*", "results.csv")))
           if os.path.dirname(p) != here]
sources += [os.path.join(d, "results.csv") for d in extra]
for path in sources:
    if not os.path.exists(path):
        continue  # a sub-sweep that has finished no run yet
    for row in csv.DictReader(open(path)):
        source = os.path.join(os.path.dirname(path), "runs", row["run_id"])
        if os.path.exists(os.path.join(source, "summary.csv")):
            finished.setdefault(row["config_hash"], source)

plan = subprocess.run([binary, "sweep", "--config", sweep_file, "--out", sweep_dir,
                       "--print-plan"], check=True, capture_output=True, text=True).stdout
copied = 0
for run in csv.DictReader(plan.splitlines()):
    target = os.path.join(sweep_dir, "runs", run["run_id"])
    source = finished.get(run["config_hash"])
    if source is None or os.path.exists(os.path.join(target, "summary.csv")):
        continue
    # A folder without summary.csv is a run in progress (its checkpoint): the finished copy
    # replaces it. Run this only while no sweep works on SWEEP_DIR.
    replaces = os.path.exists(target)
    print(f"{run['run_id']} <- {os.path.relpath(source, study)}"
          + (" (replaces its checkpoint)" if replaces else ""))
    copied += 1
    if not dry:
        if replaces:
            shutil.rmtree(target)
        shutil.copytree(source, target)
print(f"{copied} runs {'to copy' if dry else 'copied'}")
