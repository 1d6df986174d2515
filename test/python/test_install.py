"""`cmake --install` puts the package where Debian's python3 finds it under the prefix
(lib/python3.X/dist-packages), and the installed copy imports and designs outside the build."""

import os
import subprocess
import sys

import pytest


def test_cmake_install_puts_an_importable_package(tmp_path):
    build = os.environ.get("TAUSYNTH_BUILD_DIR")
    if not build:
        pytest.fail("TAUSYNTH_BUILD_DIR is not set (ctest sets it)")
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    prefix = tmp_path / "prefix"
    r = subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    site = prefix / "lib" / ("python%d.%d" % sys.version_info[:2]) / "dist-packages"
    assert (site / "tausynth" / "__init__.py").exists() and (site / "tausynth" / "__init__.pyi").exists()
    code = ("import tausynth as ts; d = ts.design(ts.Plant.quarter_car(), method='brl', validate=False); "
            "print(ts.__file__); print(d.certified)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.split()
    assert lines[0].startswith(str(site)) and lines[1] == "True"
