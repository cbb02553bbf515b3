#!/usr/bin/env python3
"""Evaluations per second of vssga.evaluate beside bench_tune's, at the same thread counts.

Not a test: a measurement (bench/README.md records it). Each round evaluates batches of 100
gain sets (a GA generation's size) drawn in the initial box of the method's GA (Kv 200 +- 20
1/s, Kp 10000 +- 5000 1/s^2, where bench_tune's generation lies too) on case 1 with default
settings for --seconds, then runs bench_tune's generation at the same thread count and SIMD
lanes; rounds alternate so that a loaded machine weighs on both alike. Prints the medians.

    PYTHONPATH=build/default/app/python /usr/bin/python3 bench/python_evaluate.py \
        [--threads 1 2] [--rounds 3] [--bench-tune build/default/bench/bench_tune]
"""

import argparse
import json
import os
import statistics
import subprocess
import time

import numpy as np

import vssga


def python_rate(threads, lanes, seconds, batch=100):
    rng = np.random.default_rng(1)
    batches = [np.hstack([rng.uniform(180, 220, (batch, 6)), rng.uniform(5000, 15000, (batch, 6))])
               for _ in range(8)]
    vssga.evaluate(batches[0][:threads], 1, threads=threads, lanes=lanes)  # warm-up
    count, diverged, start = 0, 0, time.perf_counter()
    while True:
        ev, div = vssga.evaluate(batches[count // batch % len(batches)], 1, threads=threads,
                                 lanes=lanes)
        count += ev.shape[0]
        diverged += int(div.sum())
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return count / elapsed, diverged / count


def bench_tune_rate(binary, threads, lanes):
    done = subprocess.run(
        [binary, f"--benchmark_filter=BM_TuneGeneration/threads:{threads}/lanes:{lanes}/",
         "--benchmark_format=json"], capture_output=True, text=True, check=True)
    runs = json.loads(done.stdout)["benchmarks"]
    return runs[0]["items_per_second"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--lanes", type=int, default=0, help="0: automatic (bench_tune's 0)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=5.0, help="per Python measurement")
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--bench-tune",
                        default=os.path.join(here, "..", "build", "default", "bench", "bench_tune"))
    args = parser.parse_args()
    have_bench = os.access(args.bench_tune, os.X_OK)
    print(f"vssga {vssga.__version__} ({vssga.flavour}), case 1, batches of 100, lanes "
          f"{args.lanes}, {args.rounds} rounds" + ("" if have_bench else
                                                 f"; {args.bench_tune} not found"))
    for threads in args.threads:
        py, cpp, div = [], [], []
        for _ in range(args.rounds):
            rate, diverged = python_rate(threads, args.lanes, args.seconds)
            py.append(rate)
            div.append(diverged)
            if have_bench:
                cpp.append(bench_tune_rate(args.bench_tune, threads, args.lanes))
        line = (f"threads {threads}: vssga.evaluate {statistics.median(py):.1f} evaluations/s "
                f"(diverged {100 * statistics.mean(div):.0f} %)")
        if cpp:
            ratio = statistics.median(py) / statistics.median(cpp)
            line += (f", bench_tune {statistics.median(cpp):.1f} evaluations/s: "
                     f"ratio {ratio:.3f}")
        print(line, flush=True)


if __name__ == "__main__":
    main()
