#!/usr/bin/env python3
"""The robust-tuning table of docs/study/README.md ("Issue 24"), from cross_eval_robust/matrix.csv
(every robust run's best gains and the servo study's per-case sets on the 36 scenarios):
per arm (objective x VSS, one row per arm over its seeds) and per per-case set, the worst Ev over
the 8 tuning scenarios (cases 1-4 x carried payload {0, 2} kg, model mass exact), the worst over
the 28 validation scenarios and over all 36, and how many times the column's best its Ev is
(median over the 36, median over the arm's runs). Arm rows give median [min, max] over the runs.
python3 robust_summary.py [cross_eval_robust/matrix.csv]"""
import csv
import re
import statistics
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "cross_eval_robust/matrix.csv"
rows = list(csv.reader(open(path)))
columns = [c for c in rows[0][1:] if c != "worst_Ev"]
ev = {r[0]: [float(x) for x in r[1 : 1 + len(columns)]] for r in rows[1:]}
best = [min(v[j] for v in ev.values()) for j in range(len(columns))]
tuning = [j for j, c in enumerate(columns)
          if c.endswith("-mass_scale1") and ("payload_kg0-" in c or "payload_kg2-" in c)]
validation = [j for j in range(len(columns)) if j not in tuning]
assert len(tuning) == 8 and len(validation) == 28, (len(tuning), len(validation))


def measures(v):
    return (max(v[j] for j in tuning), max(v[j] for j in validation), max(v),
            statistics.median(v[j] / best[j] for j in range(len(columns))))


groups = {}
for name, v in ev.items():
    m = re.match(r"\d+-seed\d+-(.*)/robust$", name)
    groups.setdefault(m.group(1) if m else name, []).append(measures(v))


def cell(values, digits):
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return (f"{statistics.median(values):.{digits}f} [{min(values):.{digits}f}, "
            f"{max(values):.{digits}f}]")


print("| gain set | runs | worst of the 8 tuning scenarios | worst of the 28 validation "
      "scenarios | worst of all 36 | median Ev / column best |")
print("|---|---|---|---|---|---|")
for arm, runs in groups.items():
    print(f"| {arm} | {len(runs)} | " + " | ".join(
        cell([r[k] for r in runs], 2 if k == 3 else 4) for k in range(4)) + " |")
