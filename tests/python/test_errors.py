"""Bad input raises ValueError naming the argument (and the shape or dtype found)."""

import numpy as np
import pytest

import vssga
from conftest import tiny_config

GOOD = np.array([[200.0] * 6 + [10000.0] * 6])


@pytest.mark.parametrize("gains, found", [
    (np.ones((3, 11)), "shape (3, 11)"),
    (np.ones(12), "shape (12,)"),
    (np.ones((2, 12, 1)), "shape (2, 12, 1)"),
    (np.array([["a"] * 12]), "dtype <U1"),
    (np.ones((1, 12), dtype=bool), "dtype bool"),
])
def test_evaluate_wrong_shape_or_dtype(gains, found):
    with pytest.raises(ValueError, match=r"^gains: expected .*found " + found.replace("(", r"\(")
                       .replace(")", r"\)")):
        vssga.evaluate(gains, 1)


def test_evaluate_nan_and_negative_gains():
    bad = GOOD.copy()
    bad[0, 7] = np.nan
    with pytest.raises(ValueError, match=r"^gains: expected finite gains > 0, found nan at row 0, "
                                         r"column 7 \(Kp_2\)"):
        vssga.evaluate(bad, 1)
    bad[0, 7] = -1
    with pytest.raises(ValueError, match=r"^gains: .*found -1 at row 0"):
        vssga.evaluate(bad, 1)
    with pytest.raises(ValueError, match=r"^kp: expected finite gains > 0, found nan for axis 1"):
        vssga.simulate(1, kp=[float("nan")] + [1e4] * 5)
    with pytest.raises(ValueError, match=r"^kv: expected a number \(all axes\) or an array of "
                                         r"shape \(6,\), found shape \(5,\)"):
        vssga.simulate(1, kv=[200.0] * 5)


def test_unknown_cases_and_settings():
    with pytest.raises(ValueError, match=r"^case: expected a case number 1, 2, 3 or 4, found 5"):
        vssga.evaluate(GOOD, 5)
    with pytest.raises(ValueError, match=r"^case: "):
        vssga.simulate(0)
    with pytest.raises(ValueError, match=r"^friction: "):
        vssga.evaluate(GOOD, 1, friction="sticky")
    with pytest.raises(ValueError, match=r"^servo_period_s: "):
        vssga.simulate(1, servo_period_s=-1.0)
    with pytest.raises(ValueError, match=r"^threads: "):
        vssga.evaluate(GOOD, 1, threads=-1)
    with pytest.raises(ValueError, match=r"^cases: expected an integer in 1\.\.4, found 7"):
        vssga.tune(tiny_config(), cases=[7], progress=False)
    with pytest.raises(ValueError, match=r"^cases: expected an integer, found 'a'"):
        vssga.tune(tiny_config(), cases=["a"], progress=False)
    with pytest.raises(ValueError, match=r"^seed: expected an integer in 0\.\."):
        vssga.tune(tiny_config(), seed=-1, progress=False)


def test_out_refuses_a_used_directory(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match=r"^out: .*force=True"):
        vssga.tune(tiny_config(), out=tmp_path, progress=False)


def test_unknown_configuration_keys():
    config = tiny_config()
    config["ga"]["populaton"] = 3
    with pytest.raises(ValueError, match=r"populaton"):
        vssga.tune(config, progress=False)
    with pytest.raises(ValueError, match=r"nosuchsection"):
        vssga.tune({"nosuchsection": {"a": 1}}, progress=False)
    with pytest.raises(ValueError, match=r"^config: "):
        vssga.tune(42, progress=False)


def test_dynamics_bad_state():
    with pytest.raises(ValueError, match=r"^q: expected an array of shape \(6,\), found shape \(5,\)"):
        vssga.dynamics(np.zeros(5))
    with pytest.raises(ValueError, match=r"^qd: expected finite numbers, found nan at index 2"):
        vssga.dynamics(np.zeros(6), [0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match=r"^q: .*\"nope\""):
        vssga.dynamics("nope")


def test_dynamics_overflow_names_the_fields():
    with pytest.raises(ValueError, match=r"^q/qd/qdd: expected a state whose dynamics are finite in "
                                         r"double precision, found a non-finite tau, coriolis, "
                                         r"jdot_qd \(the values overflow\)$"):
        vssga.dynamics(np.zeros(6), [1e200, 0, 0, 0, 0, 0])


def test_numpy_values_are_accepted_and_bad_ones_named(tmp_path):
    # numpy scalars and arrays where Python's would do: seeds, cases, threads, config values.
    config = tiny_config()
    config["ga"]["population"] = np.int64(config["ga"]["population"])
    config["run"] = {"cases": np.array([1])}
    a = vssga.tune(config, seed=np.uint64(3), threads=None, progress=False)
    b = vssga.tune(tiny_config(), cases=np.array([1]), seed=3, threads=np.int64(1),
                   progress=False)
    assert a[1]["Ev"] == b[1]["Ev"]
    assert vssga.evaluate(GOOD, np.int64(1))[0][0] == vssga.evaluate(GOOD, 1)[0][0]
    # Out of range or of the wrong type: a ValueError naming the argument, no signature dump.
    with pytest.raises(ValueError, match=r"^seed: expected an integer in 0\.\.9223372036854775807, "
                                         r"found 9223372036854775808"):
        vssga.tune(tiny_config(), seed=2**63, progress=False)
    with pytest.raises(ValueError, match=r"^seed: expected an integer, found 1\.5"):
        vssga.tune(tiny_config(), seed=1.5, progress=False)
    with pytest.raises(ValueError, match=r"^threads: expected an integer, found 'x'"):
        vssga.tune(tiny_config(), threads="x", progress=False)
    # A bool is no case number, for evaluate as for tune.
    with pytest.raises(ValueError, match=r"^case: expected an integer, found True"):
        vssga.evaluate(GOOD, True)
    with pytest.raises(ValueError, match=r"^cases: expected an integer, found True"):
        vssga.tune(tiny_config(), cases=[True], progress=False)
    # The robot file is robot=, not the command line's --robot.
    with pytest.raises(ValueError, match=r"^robot"):
        vssga.simulate(1, robot=str(tmp_path / "missing.json"))
    with pytest.raises(ValueError, match=r"^robot"):
        vssga.dynamics("qz", robot=str(tmp_path / "missing.json"))


def test_read_run_names_what_it_cannot_read(tmp_path):
    with pytest.raises(ValueError, match=r"^run_dir: .*config\.toml"):
        vssga.read_run(tmp_path)  # no config.toml
    (tmp_path / "config.toml").write_text("[run\n")
    with pytest.raises(ValueError, match=r"^run_dir: .*config\.toml"):
        vssga.read_run(tmp_path)  # not TOML
    # Cases are checked before a path is built from them.
    (tmp_path / "config.toml").write_text('[run]\ncases = ["../../etc"]\n')
    with pytest.raises(ValueError, match=r"^run_dir: expected \[run\] cases of case numbers"):
        vssga.read_run(tmp_path)
    (tmp_path / "config.toml").write_text("[run]\ncases = [1]\n")
    with pytest.raises(ValueError, match=r"^run_dir: expected the finished case 1"):
        vssga.read_run(tmp_path)  # no case1/
    with pytest.raises(TypeError, match=r"^run_dir: "):
        vssga.read_run(42)
