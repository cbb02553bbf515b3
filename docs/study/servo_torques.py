#!/usr/bin/env python3
"""Per case and arm of a servo study (docs/study/servo.toml): how many runs' best gains leave
Table 1's box, and the best gains' peak torque ratio and saturated fraction (best.json's
peak_torque_ratio and saturated_fraction, written under a non-ideal servo loop).

    python3 docs/study/servo_torques.py docs/study/servo [VSSGA]

Prints a Markdown table. Reads results.csv and runs/<id>/case<N>/best.json; where a best.json
has no torque keys (written by a binary before they existed), runs `VSSGA simulate --plant puma
--json` of its gains instead (the default simulation settings, as the study's: the same bits)."""
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path

KV_BOX, KP_BOX = (50.0, 220.0), (1000.0, 35000.0)


def arm_of(row):
    if row["vss"] == "false":
        return "VSS off"
    return row["vss_space"]


def torques(best, case, vssga):
    if "peak_torque_ratio" in best:
        return best["peak_torque_ratio"], best["saturated_fraction"]
    out = subprocess.run([vssga, "simulate", "--case", str(case), "--plant", "puma", "--json",
                          "--kp", ",".join(repr(v) for v in best["kp"]),
                          "--kv", ",".join(repr(v) for v in best["kv"])],
                         check=True, capture_output=True, text=True).stdout
    outcome = json.loads(out)
    assert outcome["Ev"] == best["Ev"], (outcome["Ev"], best["Ev"])  # the same simulation
    return outcome["peak_torque_ratio"], outcome["saturated_fraction"]


def main(directory, vssga):
    root = Path(directory)
    groups = {}
    with open(root / "results.csv", newline="") as f:
        for row in csv.DictReader(f):
            case = int(row["case"])
            best = json.loads((root / "runs" / row["run_id"] / f"case{case}" / "best.json").read_text())
            outside = any(not (KV_BOX[0] <= v <= KV_BOX[1]) for v in best["kv"]) or any(
                not (KP_BOX[0] <= v <= KP_BOX[1]) for v in best["kp"])
            ratio, saturated = torques(best, case, vssga)
            groups.setdefault((case, arm_of(row)), []).append(
                (float(row["best_ev"]), outside, max(ratio), max(saturated), max(best["kp"])))
    print("| case | arm | runs | median Ev | best gains outside Table 1's box | median max_j peak torque ratio | "
          "median max_j saturated fraction | median max_i Kp_i |")
    print("|---|---|---|---|---|---|---|---|")
    for (case, arm), runs in sorted(groups.items()):
        print(f"| {case} | {arm} | {len(runs)} | {statistics.median(r[0] for r in runs):.4f} | "
              f"{sum(r[1] for r in runs)} of {len(runs)} | {statistics.median(r[2] for r in runs):.2f} | "
              f"{statistics.median(r[3] for r in runs):.4f} | {statistics.median(r[4] for r in runs):.0f} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/study/servo",
         sys.argv[2] if len(sys.argv) > 2 else "build/default/app/vssga")
