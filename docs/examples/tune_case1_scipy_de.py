#!/usr/bin/env python3
"""Tune case 1 with scipy's differential evolution on vssga.evaluate, beside the VSS-GA.

Both optimisers get the VSS-GA's budget (population 100 x (200 generations + 1) = 20 100
evaluations, docs/METHOD.md Table 1) in the same search space (Kv_i in [50, 220] 1/s, Kp_i in
[1000, 35000] 1/s^2). differential_evolution(vectorized=True) hands a whole population to one
vssga.evaluate call, which runs it on the batch evaluator with the GIL released.

    PYTHONPATH=build/default/app/python /usr/bin/python3 docs/examples/tune_case1_scipy_de.py
    ... --scale 0.05     # a 20x smaller budget for both, to try it out (about 20 s on 2 cores)

Needs Debian's python3-scipy.
"""

import argparse
import time

import numpy as np
from scipy.optimize import differential_evolution

import vssga


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0,
                        help="fraction of the VSS-GA budget (generations) for both optimisers")
    parser.add_argument("--threads", type=int, default=0, help="evaluator threads (0: all)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    population, generations = 100, max(1, round(200 * args.scale))
    budget = population * (generations + 1)
    bounds = [(50.0, 220.0)] * 6 + [(1000.0, 35000.0)] * 6

    evaluations = 0

    def cost(x):  # x: (12, S) in vectorized mode; returns (S,)
        nonlocal evaluations
        ev, _ = vssga.evaluate(np.ascontiguousarray(x.T), 1, threads=args.threads)
        evaluations += ev.shape[0]
        return ev

    # scipy's population is popsize * 12; maxiter generations after the initial one.
    popsize = 8  # 96 individuals, the nearest multiple of 12 to the VSS-GA's 100
    maxiter = max(1, budget // (popsize * 12) - 1)
    start = time.perf_counter()
    de = differential_evolution(cost, bounds, popsize=popsize, maxiter=maxiter, tol=0, atol=0,
                                seed=args.seed, polish=False, vectorized=True,
                                updating="deferred", init="latinhypercube")
    de_time = time.perf_counter() - start

    start = time.perf_counter()
    ga = vssga.tune(cases=[1], seed=args.seed, generations=generations, threads=args.threads,
                    progress=False)[1]
    ga_time = time.perf_counter() - start

    np.set_printoptions(precision=1, suppress=True, linewidth=120)
    print(f"budget: {budget} evaluations (VSS-GA: population {population}, "
          f"{generations} generations)")
    print(f"scipy differential_evolution: Ev = {de.fun:.6f} after {evaluations} evaluations "
          f"({de_time:.1f} s)")
    print(f"  Kv = {de.x[:6]}\n  Kp = {de.x[6:]}")
    print(f"vssga VSS-GA:                 Ev = {ga['Ev']:.6f} after {ga['evaluations']} "
          f"evaluations ({ga['cache_hits']} cache hits, {ga_time:.1f} s)")
    print(f"  Kv = {ga['kv']}\n  Kp = {ga['kp']}")


if __name__ == "__main__":
    main()
