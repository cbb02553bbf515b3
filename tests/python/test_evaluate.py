"""evaluate() == simulate() == `vssga simulate --json`, bit for bit, for any threads/lanes."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import vssga
from conftest import cli_json, per_axis

# Kv_1..Kv_6, Kp_1..Kp_6: the manual gains, a tuned-looking set, and one that diverges.
GAINS = np.array([
    [200.0] * 6 + [10000.0] * 6,
    [150.5, 120.25, 180.0, 90.0, 60.0, 75.0, 12000.0, 9000.0, 15000.0, 3000.0, 2500.0, 4000.0],
    [1.0] * 6 + [1.0] * 6,
])


def test_evaluate_equals_simulate_and_cli():
    ev, diverged = vssga.evaluate(GAINS, 1, threads=2)
    assert ev.shape == (3,) and ev.dtype == np.float64
    assert diverged.shape == (3,) and diverged.dtype == np.bool_
    for i, row in enumerate(GAINS):
        out = vssga.simulate(1, kp=row[6:], kv=row[:6])
        cli = cli_json("simulate", "--case", "1", "--kp", per_axis(row[6:]), "--kv",
                       per_axis(row[:6]), "--json")
        assert ev[i] == out["Ev"] == cli["Ev"]
        assert diverged[i] == out["diverged"] == cli["diverged"]
        assert out["max_error_m"] == cli["max_error_m"]
        assert out["rms_error_m"] == cli["rms_error_m"]
        assert out["steps"] == cli["steps"]
        assert out == cli  # the same keys and values (one mapping: for_each_outcome_field)
    assert diverged[2] and ev[2] == 1000.0


def test_threads_and_lanes_do_not_change_a_bit():
    rng = np.random.default_rng(7)
    gains = np.hstack([rng.uniform(50, 220, (9, 6)), rng.uniform(1000, 35000, (9, 6))])
    ev1, d1 = vssga.evaluate(gains, 2, threads=1, lanes=1)
    ev2, d2 = vssga.evaluate(gains, 2, threads=2)
    assert np.array_equal(ev1.view(np.uint64), ev2.view(np.uint64))
    assert np.array_equal(d1, d2)
    ev3, _ = vssga.evaluate(gains[:3].tolist(), 2, threads=1)  # nested lists work too
    assert np.array_equal(ev3, ev1[:3])


def test_settings_reach_the_simulator():
    row = GAINS[1]
    for kwargs, flags in [
        ({"friction": "none"}, ["--friction", "none"]),
        ({"integrator": "euler", "servo_period_s": 2e-3}, ["--integrator", "euler",
                                                          "--servo-period", "0.002"]),
    ]:
        ev, _ = vssga.evaluate(row[None, :], 3, threads=1, **kwargs)
        cli = cli_json("simulate", "--case", "3", "--kp", per_axis(row[6:]), "--kv",
                       per_axis(row[:6]), "--json", *flags)
        assert ev[0] == cli["Ev"]


def test_simulate_trace():
    out = vssga.simulate(1, 10000, 200, trace=True)
    k = out["t"].shape[0]
    assert k == 501 and out["t"][0] == 0.0
    assert out["desired_m"].shape == (k, 3) and out["actual_m"].shape == (k, 3)
    for name in ("q", "qd", "tau"):
        assert out[name].shape == (k, 6)
    assert out["Ev"] == vssga.simulate(1, 10000, 200)["Ev"]


def test_empty_batch():
    ev, diverged = vssga.evaluate(np.zeros((0, 12)), 1)
    assert ev.shape == (0,) and diverged.shape == (0,)


def test_sigint_stops_a_long_batch_within_a_chunk():
    # 6000 rows take about 25 s on one thread; Ctrl-C is honoured within a chunk (one
    # simulation a thread), for one thread and scalar lanes as for two threads.
    gains = np.tile([200.0] * 6 + [10000.0] * 6, (6000, 1))
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        for kwargs in ({"threads": 1, "lanes": 1}, {"threads": 2}):
            timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
            start = time.monotonic()
            timer.start()
            try:
                with pytest.raises(KeyboardInterrupt):
                    vssga.evaluate(gains, 1, **kwargs)
            finally:
                timer.join()
            assert time.monotonic() - start < 5, kwargs
        # The module is usable afterwards, its results unchanged.
        ev, _ = vssga.evaluate(GAINS, 1, threads=1)
        assert np.array_equal(ev, vssga.evaluate(GAINS, 1, threads=2)[0])
    finally:
        signal.signal(signal.SIGINT, previous)


def test_an_array_too_large_to_copy_is_a_memory_error_naming_gains():
    # Broadcast views take no memory; their float64 copies would (89 GiB and 894 GiB).
    for view in (np.broadcast_to(np.ones(12), (10**9, 12)),
                 np.broadcast_to(np.ones(12, dtype=np.int64), (10**10, 12))):
        with pytest.raises(MemoryError, match=r"^gains: expected an array whose float64 copy "
                                              r"fits in memory, found shape \(10+, 12\)"):
            vssga.evaluate(view, 1)
