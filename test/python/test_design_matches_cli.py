"""The module's designs equal the command line's on the same inputs: the gain, the verdict, the
certificate's matrices and the margins to 1e-9 relative (the same libraries run the same
computation); the repr is the CLI's one-line summary."""

import json

import numpy as np

import tausynth as ts
from conftest import QUARTER_CAR, rel_close, run_cli

CONTROLLER_I = [[-3292.0, -6361.0, -10125.0, -20.0]]
GAIN_TEXT = "-3292,-6361,-10125,-20"


def assert_same_design(py, j):
    assert py.certified == j["certified"]
    assert py.method == j["method"]
    assert rel_close(py.K, np.array(j["K"]))
    assert rel_close(py.certificate_margin, j["certificate_margin"]["scaled"])
    assert rel_close(py.margin.raw, j["margin"]["raw"]) and rel_close(py.margin.relative, j["margin"]["relative"])
    assert set(py.matrices) == set(j["certificate"])
    for k, M in py.matrices.items():
        assert rel_close(M, np.array(j["certificate"][k])), k


def test_design_theorem1_from_config_equals_cli(tmp_path):
    out = tmp_path / "cli.json"
    r = run_cli("design", "-c", QUARTER_CAR, "-o", out)
    j = json.loads(out.read_text())
    d = ts.design(ts.Plant.from_config(QUARTER_CAR))
    assert d.certified and d.gamma == 11.0 and d.tau_bar == 0.026
    assert_same_design(d, j)
    assert rel_close(d.validation.delay_margin, j["validation"]["delay_margin_s"])
    assert rel_close(d.validation.max_hinf_norm, j["validation"]["max_hinf_norm"])
    assert d.validation.stable_on_grid == j["validation"]["stable_on_grid"]
    assert rel_close(d.conservatism.true_max_hinf_norm, j["conservatism"]["true_max_hinf_norm"])
    # repr is the line the CLI prints first.
    assert repr(d) == r.stdout.splitlines()[0]
    # to_dict has the contract's keys.
    dd = d.to_dict()
    assert "tau_bar_s" in dd and dd["schema"] == j["schema"] and dd["plant"] == j["plant"]


def test_design_brl_and_options_equal_cli(tmp_path):
    out = tmp_path / "cli.json"
    run_cli("design", "--method", "brl", "--tau-bar", "0", "--gamma", "9", "--seed", "3", "--random-starts", "1",
            "--max-iter", "200", "-o", out)
    j = json.loads(out.read_text())
    d = ts.design(ts.Plant.quarter_car(), method="brl", tau_bar=0.0, gamma=9.0, seed=3, random_starts=1, max_iter=200)
    assert d.method == "brl" and d.tau_bar == 0.0
    assert_same_design(d, j)


def test_min_gamma_equals_cli(tmp_path):
    out = tmp_path / "cli.json"
    run_cli("design", "--min-gamma", "--tau-bar", "0.02", "--no-validate", "-o", out, expect=(0, 1))
    j = json.loads(out.read_text())
    d = ts.design(ts.Plant.quarter_car(), min_gamma=True, tau_bar=0.02, validate=False)
    assert d.validation is None
    assert_same_design(d, j)
    assert rel_close(d.gamma, j["gamma"])


def test_min_margin_target_equals_cli(tmp_path):
    out2 = tmp_path / "cli2.json"
    run_cli("design", "--min-margin", "0.5", "--no-validate", "-o", out2, expect=(0, 1))
    j2 = json.loads(out2.read_text())
    d2 = ts.design(ts.Plant.quarter_car(), min_margin=0.5, validate=False)
    assert d2.to_dict()["margin_target"] == j2["margin_target"]
    assert j2["margin_target"]["met"] is False  # 0.5 is far above what gamma 11 gives


