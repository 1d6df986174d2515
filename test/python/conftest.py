"""Shared helpers of the Python module's tests: the `tausynth` executable of this build and the
source tree (set by ctest: TAUSYNTH_BINARY, TAUSYNTH_SOURCE_DIR). Each test writes only into its
own pytest tmp_path."""

import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("TAUSYNTH_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("TAUSYNTH_BINARY", os.path.join(SOURCE_DIR, "build", "cli", "tausynth"))
QUARTER_CAR = os.path.join(SOURCE_DIR, "data", "quarter_car.toml")


def run_cli(*args, expect=(0,), cwd=None):
    """Run `tausynth ARGS`; returns the CompletedProcess (asserting its exit code)."""
    r = subprocess.run([BINARY] + [str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=120)
    assert r.returncode in expect, "tausynth %s: exit %d\n%s\n%s" % (" ".join(map(str, args)), r.returncode, r.stdout, r.stderr)
    return r


def cli_json(*args, expect=(0,)):
    return json.loads(run_cli(*args, "--json", "-q", expect=expect).stdout)


def rel_close(a, b, rtol=1e-9):
    """|a - b| <= rtol max(|a|, |b|), elementwise (also for arrays)."""
    import numpy as np
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return bool(np.all(np.abs(a - b) <= rtol * np.maximum(np.abs(a), np.abs(b)) + 1e-300))


@pytest.fixture
def cli():
    return run_cli
