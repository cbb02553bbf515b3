"""tune() writes what `vssga tune` writes; Ctrl-C leaves a checkpoint that resume finishes."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import vssga
from conftest import config_toml, run_cli, tiny_config

# Wall time (timing.csv) is the only non-deterministic file; plots are images of the same data
# but compared by name only (a gnuplot that is missing or slow leaves them out in both).
SKIP = {"timing.csv", ".vssga.lock"}
IMAGES = (".png", ".svg")


def files_of(root):
    out = {}
    for dirpath, _, names in os.walk(root):
        for name in names:
            if name in SKIP:
                continue
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            with open(path, "rb") as f:
                out[rel] = None if name.endswith(IMAGES) else f.read()
    return out


def assert_same_results(a, b):
    assert set(a) == set(b)
    for c in a:
        ra, rb = a[c], b[c]
        for key in ("Ev", "diverged", "found_in_generation", "generations", "evaluations",
                    "cache_hits"):
            assert ra[key] == rb[key], key
        assert np.array_equal(ra["gains"], rb["gains"])
        for key, value in ra["history"].items():
            assert np.array_equal(value, rb["history"][key]), key


def test_tune_writes_the_files_of_the_cli(tmp_path):
    config = tiny_config()
    py = vssga.tune(config, out=tmp_path / "py", threads=2, progress=False)
    (tmp_path / "tiny.toml").write_text(config_toml(config))
    run_cli("tune", "--config", str(tmp_path / "tiny.toml"), "--out", str(tmp_path / "cli"),
            "--quiet", "--threads", "1")
    py_files, cli_files = files_of(tmp_path / "py"), files_of(tmp_path / "cli")
    assert "case1/best.json" in py_files and "case1/history.csv" in py_files
    assert py_files == cli_files
    memory = vssga.tune(config, progress=False, threads=1)
    assert_same_results(py, memory)
    r = py[1]
    assert r["gains"].shape == (12,) and r["history"]["best_gains"].shape == (7, 12)
    assert r["history"]["generation"].tolist() == list(range(7))
    assert r["Ev"] == r["history"]["best_ev"][-1]
    # The best gains' Ev is what evaluate() gives them on the configuration's trajectory only
    # for the full case; here the check is that the returned gains are those of best.json.
    assert np.array_equal(r["kv"], r["gains"][:6]) and np.array_equal(r["kp"], r["gains"][6:])


def test_overrides(tmp_path):
    r = vssga.tune(tiny_config(), seed=3, generations=2, progress=False)
    assert r[1]["generations"] == 2 and r[1]["history"]["generation"].shape == (3,)


def test_lanes_from_the_argument_or_the_configuration_change_no_bit():
    config = tiny_config()
    automatic = vssga.tune(config, progress=False, threads=1)
    assert_same_results(automatic, vssga.tune(config, progress=False, threads=2, lanes=1))
    with_lanes = {**config, "simulation": {**config.get("simulation", {}), "lanes": 2}}
    assert_same_results(automatic, vssga.tune(with_lanes, progress=False, threads=1))
    with pytest.raises(ValueError, match="simulation.lanes: expected 0"):
        vssga.tune({**config, "simulation": {"lanes": 3}}, progress=False)
    with pytest.raises(ValueError, match="lanes: expected 0"):
        vssga.tune(config, progress=False, lanes=3)


def test_stop_hook_then_resume(tmp_path):
    config = tiny_config(generations=8)
    with pytest.raises(KeyboardInterrupt):
        vssga.tune(config, out=tmp_path / "run", progress=False, _stop_after_generation=3)
    assert (tmp_path / "run/case1/checkpoint.vck").exists()
    assert not (tmp_path / "run/case1/best.json").exists()
    resumed = vssga.tune(resume=tmp_path / "run", progress=False)
    whole = vssga.tune(config, out=tmp_path / "whole", progress=False)
    assert_same_results(resumed, whole)
    assert files_of(tmp_path / "run") == files_of(tmp_path / "whole")


def test_sigint_stops_after_a_generation_and_resume_finishes(tmp_path):
    config = tiny_config(generations=60)
    run = tmp_path / "run"
    checkpoint = run / "case1" / "checkpoint.vck"

    def interrupt_once_running():
        deadline = time.monotonic() + 30
        while not checkpoint.exists() and time.monotonic() < deadline:
            time.sleep(0.001)
        if checkpoint.exists():  # never interrupt pytest itself
            os.kill(os.getpid(), signal.SIGINT)

    # Python's own handler (a parent that ignores SIGINT would have it inherited as ignored).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    thread = threading.Thread(target=interrupt_once_running)
    thread.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vssga.tune(config, out=run, progress=False, threads=1)
    finally:
        thread.join()
        signal.signal(signal.SIGINT, previous)
    assert checkpoint.exists(), "the interrupted run keeps its checkpoint"
    assert not (run / "case1" / "best.json").exists()
    resumed = vssga.tune(resume=run, progress=False)
    whole = vssga.tune(config, progress=False)
    assert_same_results(resumed, whole)


def test_resume_refuses_other_settings(tmp_path):
    with pytest.raises(ValueError, match=r"^resume: "):
        vssga.tune(tiny_config(), resume=tmp_path)
    with pytest.raises(ValueError, match=r"^resume: .*no config\.toml"):
        vssga.tune(resume=tmp_path)
