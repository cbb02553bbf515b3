"""dynamics() == `vssga dynamics` (its JSON), bit for bit."""

import numpy as np

import vssga
from conftest import cli_json, per_axis

Q = [0.1, -0.4, 0.3, 0.2, -0.5, 0.7]
QD = [0.5, -0.2, 0.1, 0.3, 0.0, -0.6]
QDD = [1.0, 0.5, -0.5, 0.2, 0.1, 0.0]


def check_equal(py, cli):
    assert set(py) == set(cli)
    for key, value in cli.items():
        expected = np.array(value, dtype=float)
        assert py[key].shape == expected.shape, key
        assert np.array_equal(py[key], expected), key


def test_dynamics_equals_cli():
    py = vssga.dynamics(np.array(Q), QD, QDD)
    cli = cli_json("dynamics", "--q", per_axis(Q), "--qd", per_axis(QD), "--qdd", per_axis(QDD))
    check_equal(py, cli)
    assert py["M"].shape == (6, 6) and py["pose"].shape == (4, 4)


def test_dynamics_options_and_named_pose():
    py = vssga.dynamics("qn", QD, friction=False, motor=False)
    cli = cli_json("dynamics", "--pose", "qn", "--qd", per_axis(QD), "--no-friction",
                   "--no-motor")
    check_equal(py, cli)
