"""Shared fixtures of the Python module's tests (run by CTest: tests/CMakeLists.txt sets
PYTHONPATH to the built module and VSSGA_BIN to the built command line)."""

import json
import os
import subprocess

import pytest


def vssga_bin():
    path = os.environ.get("VSSGA_BIN")
    if not path:
        pytest.skip("VSSGA_BIN (the built vssga binary) is not set")
    return path


def run_cli(*args):
    """Runs the vssga binary; returns its stdout (fails the test on a non-zero exit)."""
    done = subprocess.run([vssga_bin(), *args], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def cli_json(*args):
    return json.loads(run_cli(*args))


def tiny_config(population=4, generations=6, seed=1):
    """A configuration that tunes in well under a second (tests/cli/cli_driver.cpp's)."""
    return {
        "run": {"cases": [1], "seed": seed},
        "ga": {"population": population, "generations": generations, "elites": 2},
        "vss": {"window_generations": 2, "narrowed_generations": 2},
        "trajectory": {"total_time_s": 0.5, "ramp_time_s": 0.125},
    }


def config_toml(config):
    """The TOML text of a configuration dict (flat sections of numbers and lists)."""
    lines = []
    for section, keys in config.items():
        lines.append(f"[{section}]")
        for key, value in keys.items():
            lines.append(f"{key} = {json.dumps(value)}")
        lines.append("")
    return "\n".join(lines)


def per_axis(values):
    return ",".join(repr(float(v)) for v in values)
