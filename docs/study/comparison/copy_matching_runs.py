#!/usr/bin/env python3
"""Copies the finished runs of earlier studies into a comparison sweep's runs/ folder, under the
plan's run ids, where their config_hash equals the plan's: the same configuration, so the sweep
counts them as finished instead of running them again (comparison/README.md).

    python3 copy_matching_runs.py SWEEP.toml SWEEP_DIR [--dry-run]

SWEEP_DIR must already be a sweep directory (run `vssga sweep` on it once; a stopped sweep is
enough). Sources: every docs/study/*/results.csv outside comparison/ whose run folder holds a
summary.csv (a finished run). A run folder that exists in SWEEP_DIR is never touched. VSSGA
names the binary (default build/default/app/vssga)."""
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
dry = "--dry-run" in sys.argv[3:]
if not os.path.exists(os.path.join(sweep_dir, "plan.csv")):
    sys.exit(f"{sweep_dir}: expected a sweep directory (plan.csv); run vssga sweep on it first")

finished = {}
for path in sorted(glob.glob(os.path.join(study, "*", "results.csv"))):
    if os.path.dirname(path) == here or os.path.dirname(os.path.dirname(path)) == here:
        continue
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
    if source is None or os.path.exists(target):
        continue
    print(f"{run['run_id']} <- {os.path.relpath(source, study)}")
    copied += 1
    if not dry:
        shutil.copytree(source, target)
print(f"{copied} runs {'to copy' if dry else 'copied'}")
