"""A design saved from Python passes `tausynth check`, and a design the CLI wrote passes
ts.check and loads with the same numbers; a tampered gain fails both."""

import json

import numpy as np

import tausynth as ts
from conftest import QUARTER_CAR, rel_close, run_cli


def test_python_design_passes_cli_check(tmp_path):
    d = ts.design(ts.Plant.quarter_car(), gamma=11.0, tau_bar=0.026)
    path = tmp_path / "py_design.json"
    d.save(path)
    r = run_cli("check", path, "--json", "-q")
    j = json.loads(r.stdout)
    assert j["designs"][0]["status"] == "passed"
    assert rel_close(j["designs"][0]["certificate_margin"], d.certificate_margin, 1e-6)
    # With the config: the file's plant is the config's.
    run_cli("check", "-c", QUARTER_CAR, path, "-q")
    # The margin gate: far above the design's margin fails (exit 1).
    run_cli("check", path, "--min-margin", "0.5", "-q", expect=(1,))
    # And the module's own check agrees.
    c = ts.check(d)
    assert c.passed and rel_close(c.certificate_margin, d.certificate_margin, 1e-6) and c.failures == []
    assert not ts.check(path, min_margin=0.5).passed


def test_cli_design_passes_python_check_and_loads(tmp_path):
    path = tmp_path / "cli_design.json"
    run_cli("design", "-c", QUARTER_CAR, "-o", path, "-q")
    j = json.loads(path.read_text())
    c = ts.check(path)
    assert c.passed
    d = ts.load(path)
    assert d.certified and d.method == "theorem1" and d.tau_bar == 0.026
    np.testing.assert_array_equal(d.K, np.array(j["K"]))
    assert d.certificate_margin == j["certificate_margin"]["scaled"]
    assert repr(d).startswith("theorem1 gamma=11.0 tau_bar=0.026 s: CERTIFIED")
    # Saved again from Python, the CLI still accepts it.
    again = tmp_path / "again.json"
    d.save(again)
    run_cli("check", again, "-q")


def test_tampered_gain_fails_both(tmp_path):
    path = tmp_path / "cli_design.json"
    run_cli("design", "-o", path, "-q")
    j = json.loads(path.read_text())
    j["K"][0][0] *= 3.0
    bad = tmp_path / "tampered.json"
    bad.write_text(json.dumps(j))
    run_cli("check", bad, "-q", expect=(1,))
    c = ts.check(bad)
    assert not c.passed and len(c.failures) == 1
