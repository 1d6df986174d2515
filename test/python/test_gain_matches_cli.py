"""The module's certificates of a given gain, its analysis and a fixed-gain search equal the
command line's on the same inputs (to 1e-9 relative)."""

import numpy as np

import tausynth as ts
from conftest import cli_json, rel_close, run_cli
from test_design_matches_cli import assert_same_design

CONTROLLER_I = [[-3292.0, -6361.0, -10125.0, -20.0]]
GAIN_TEXT = "-3292,-6361,-10125,-20"


def test_certify_equals_analyze_certify():
    j = cli_json("analyze", "--gain", GAIN_TEXT, "--certify", "--tau-bar", "0.05", "--gamma", "11",
                 "--method", "bessel_legendre", "--order", "2", "--tau", "0")
    c = ts.certify(ts.Plant.quarter_car(), CONTROLLER_I, gamma=11.0, tau_bar=0.05, method="bessel_legendre", order=2)
    assert_same_design(c, j["certify"])
    np.testing.assert_array_equal(c.K, CONTROLLER_I)
    t = cli_json("analyze", "--gain", GAIN_TEXT, "--certify", "--tau-bar", "0.026", "--gamma", "11", "--tau", "0")
    c1 = ts.certify(ts.Plant.quarter_car(), np.array(CONTROLLER_I), gamma=11.0, tau_bar=0.026)
    assert c1.method == "fixed_gain" and c1.certified and t["certify"]["certified"]
    assert_same_design(c1, t["certify"])


def test_analyze_equals_cli():
    j = cli_json("analyze", "--gain", GAIN_TEXT, "--tau", "0,0.02,0.05,0.2")
    a = ts.analyze(ts.Plant.quarter_car(), CONTROLLER_I, taus=[0, 0.02, 0.05, 0.2])
    assert rel_close(a.delay_margin, j["delay_margin_s"])
    assert rel_close(a.stable_intervals, np.array(j["stable_intervals_s"]))
    np.testing.assert_array_equal(a.taus, [0, 0.02, 0.05, 0.2])
    norms = [np.nan if r["norm"] is None else r["norm"] for r in j["hinf"]]
    assert np.isnan(a.hinf[3]) and not a.stable[3]  # 0.2 s is beyond the 149 ms margin
    assert rel_close(a.hinf[:3], norms[:3])


def test_fixed_gain_search_equals_cli(tmp_path):
    j = cli_json("search", "--max-tau-bar", "--fixed-gain", "--gain", GAIN_TEXT, "--gamma", "11", "--no-paper-seeds")
    s = ts.search_max_tau_bar(ts.Plant.quarter_car(), gamma=11.0, gain=CONTROLLER_I, paper_seeds=False)
    assert rel_close(s.best_certified, j["best_certified"]) and rel_close(s.not_found_beyond, j["not_found_beyond"])
    assert s.termination == j["termination"] and len(s.probes) == j["probe_count"]
    assert_same_design(s.design, j["design"])
    # The paper's Controller I: Theorem 1 certifies it up to about 26 ms at gamma = 11.
    assert 0.02 < s.best_certified < 0.04 < s.not_found_beyond + 0.04
    assert repr(s).startswith("largest tau_bar (fixed_gain, nlopt): best certified")
    # The search's best design is a design file of its own: `tausynth check` re-verifies it.
    path = tmp_path / "best.json"
    s.design.save(path)
    run_cli("check", path, "-q")
    assert ts.load(path).tau_bar == s.best_certified


def test_frontier_equals_cli():
    j = cli_json("search", "--frontier", "--tau-bar-max", "0.03", "--points", "2")
    f = ts.frontier(ts.Plant.quarter_car(), tau_bar_max=0.03, points=2)
    np.testing.assert_array_equal(f.tau_bar, [p["tau_bar_s"] for p in j["points"]])
    assert rel_close(f.gamma_min, [p["gamma_min"] for p in j["points"]])
    assert list(f.certified) == [p["certified"] for p in j["points"]] and all(f.certified)
    # gamma_min grows with the delay bound: the point at 0 (the BRL's optimum) is below the one at 30 ms.
    np.testing.assert_array_equal(f.tau_bar, [0.0, 0.03])
    assert f.gamma_min[0] < f.gamma_min[1]
    assert repr(f).startswith("gamma_min(tau_bar) (theorem1): 2 of 2 points certified")
