#!/usr/bin/env python3
"""Plot a tracking run with matplotlib: desired and actual path, and the error over time.

    PYTHONPATH=build/default/app/python /usr/bin/python3 docs/examples/plot_tracking.py \
        --case 2 [--best runs/X/case2/best.json] [--out tracking.png]

Gains: the manual ones (Kv = 200 1/s, Kp = 10000 1/s^2 on every axis), or a tuned run's
best.json. Needs Debian's python3-matplotlib.
"""

import argparse
import json

import matplotlib

matplotlib.use("Agg")  # files, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vssga  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=int, default=1, help="trajectory case 1-4")
    parser.add_argument("--best", help="a best.json of `vssga tune` (default: manual gains)")
    parser.add_argument("--out", default="tracking.png", help="image file to write")
    args = parser.parse_args()

    kp, kv = 10000.0, 200.0
    if args.best:
        with open(args.best, encoding="utf-8") as f:
            best = json.load(f)
        kp, kv = best["kp"], best["kv"]
    run = vssga.simulate(args.case, kp, kv, trace=True)
    t, desired, actual = run["t"], run["desired_m"], run["actual_m"]
    error_mm = 1e3 * np.linalg.norm(desired - actual, axis=1)

    fig, (ax_path, ax_error) = plt.subplots(1, 2, figsize=(11, 4.5))
    # The cases move along x; the wave lies along whichever of y and z varies more.
    lateral = 1 if np.ptp(desired[:, 1]) >= np.ptp(desired[:, 2]) else 2
    name = "yz"[lateral - 1]
    ax_path.plot(desired[:, 0], desired[:, lateral], label="desired", lw=2)
    ax_path.plot(actual[:, 0], actual[:, lateral], "--", label="actual")
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel(f"{name} [m]")
    ax_path.set_title(f"case {args.case}: path (base frame)")
    ax_path.legend()
    ax_path.axis("equal")
    ax_error.plot(t, error_mm)
    ax_error.set_xlabel("t [s]")
    ax_error.set_ylabel("position error [mm]")
    ax_error.set_title(f"Ev = {run['Ev']:.6f}" + (" (diverged)" if run["diverged"] else ""))
    ax_error.grid(True)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"case {args.case}: Ev = {run['Ev']:.6f}, max error {error_mm.max():.3f} mm; "
          f"wrote {args.out}")


if __name__ == "__main__":
    main()
