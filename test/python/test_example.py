"""data/examples/python/compare_methods.py runs, writes its figure, and says what the paper's
analysis implies: Bessel-Legendre certifies the same gain further than Theorem 1, and never beyond
the delay where the gain's true norm reaches gamma."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_compare_methods_example(tmp_path):
    script = os.path.join(SOURCE_DIR, "data", "examples", "python", "compare_methods.py")
    import tausynth
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(os.path.dirname(tausynth.__file__)))
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path)], capture_output=True, text=True, env=env,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    png = tmp_path / "norm_vs_tau.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
    t1 = float(re.search(r"theorem1 certifies K up to tau_bar = ([0-9.]+) ms", r.stdout).group(1))
    bl = float(re.search(r"bessel_legendre \(order 2\) certifies K up to tau_bar = ([0-9.]+) ms", r.stdout).group(1))
    reach = float(re.search(r"true norm reaches gamma = 11 at tau = ([0-9.]+) ms", r.stdout).group(1))
    assert 26.0 <= t1 < bl <= reach + 0.01
    # The hierarchy at order 2 is within 1 % of the exact bound here (the grid point is above it).
    assert bl > 0.97 * reach


def test_output_feedback_example(tmp_path):
    script = os.path.join(SOURCE_DIR, "data", "examples", "python", "output_feedback.py")
    import tausynth
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(tausynth.__file__)))
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path)], capture_output=True, text=True, env=env,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "CERTIFIED" in r.stdout and "check: 1 passed, 0 failed" in r.stdout
    assert (tmp_path / "output_feedback.json").exists()
    worst = float(re.search(r"output feedback: delay margin [0-9.]+ ms, worst true norm on \[0, 26 ms\] ([0-9.]+)",
                            r.stdout).group(1))
    margin = float(re.search(r"output feedback: delay margin ([0-9.]+) ms", r.stdout).group(1))
    # Certified at gamma = 6 on [0, 26 ms]: the true norm there is below 6, and the loop is stable beyond 26 ms.
    assert worst < 6.0 and margin > 26.0
