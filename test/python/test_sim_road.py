"""simulate, rms and the roads equal the command line's on the same inputs."""

import csv
import io
import json

import numpy as np
import pytest

import tausynth as ts
from conftest import cli_json, run_cli

K1 = [[-3292.0, -6361.0, -10125.0, -20.0]]
GAIN_TEXT = "-3292,-6361,-10125,-20"


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array(rows[1:], dtype=float)


def test_simulate_bump_equals_cli():
    r = run_cli("simulate", "-q", "--gain", GAIN_TEXT, "--road", "bump", "--tau", "0.02", "--t-end", "1.5")
    head, data = read_csv(r.stdout)
    car = ts.Plant.quarter_car()
    s = ts.simulate(car, K1, tau=0.02, road=ts.Bump(), t_end=1.5, dt=1e-3)
    assert s.termination == "completed" and s.stable
    assert s.t.shape == (data.shape[0],) and s.x.shape == (4, data.shape[0]) and s.u.shape == (1, data.shape[0])
    np.testing.assert_allclose(s.t, data[:, 0], rtol=1e-9, atol=1e-12)
    for i, name in enumerate(s.y_names):
        col = data[:, head.index(name)]
        # The CLI's CSV has 10 significant digits.
        np.testing.assert_allclose(s.y[i], col, rtol=1e-8, atol=1e-9 * np.max(np.abs(col)))
    # z = C1 x + D12 u(t - tau) (Eq. 5): z2 = alpha x1, z3 = beta x2; u is the force row.
    np.testing.assert_allclose(s.z[1], 21.0 * s.x[0], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(s.z[2], 42.0 * s.x[1], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(s.u[0], s.y[s.y_names.index("force")], rtol=1e-12, atol=1e-12)
    # The delayed input is zero for t < tau.
    assert np.all(s.u[0, s.t < 0.02] == 0.0) and np.max(np.abs(s.u[0])) > 100.0


def test_rms_exact_equals_cli():
    j = cli_json("rms", "--gain", GAIN_TEXT, "--tau", "0,0.02,0.04")
    r = ts.rms(ts.Plant.quarter_car(), K1, taus=[0, 0.02, 0.04], method="exact")
    np.testing.assert_array_equal(r.tau, [0, 0.02, 0.04])
    for k, res in enumerate(j["results"]):
        for name, v in res["closed_loop"].items():
            assert r.rms[name][k] == pytest.approx(v, rel=1e-12), (name, k)


def test_road_generate_equals_cli_and_fit_finds_its_class():
    r = run_cli("road", "generate", "--iso", "C", "--length", "400", "--dx", "0.1", "--seed", "3", "-q")
    _, data = read_csv(r.stdout)
    p = ts.road.generate(iso="C", length=400.0, dx=0.1, seed=3)
    assert p.iso8608_class == "C" and p.z.shape == (data.shape[0],)
    np.testing.assert_allclose(p.x, data[:, 0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(p.z, data[:, 1], rtol=1e-12, atol=1e-15)
    long = ts.road.generate(iso="C", length=2000.0, dx=0.1, seed=1)
    fit = ts.road.fit(long)
    assert fit.iso8608_class == "C" and fit.termination == "converged"
    # ISO 8608 class C: G_d(n0) = 256e-6 m^3, waviness 2 (n1 = n2 = 2 in Omega).
    assert fit.n1 == pytest.approx(2.0, abs=0.2) and fit.n2 == pytest.approx(2.0, abs=0.1)
    with pytest.raises(ValueError, match="iso: expected 'A' or 'B'"):
        ts.road.generate(iso="Z")
    with pytest.raises(ValueError, match="Sg0, n1, n2: not with iso="):
        ts.road.generate(iso="C", n1=2.0)


def test_sweep_lines_equal_the_clis(tmp_path):
    cfg = tmp_path / "sweep.toml"
    cfg.write_text('[plant]\ntype = "quarter_car"\n[design]\nmethod = "theorem1"\n'
                   '[sweep]\ngamma = [9.0, 11.0]\ntau_bar = [0.026]\n')
    cli_out = tmp_path / "cli.jsonl"
    run_cli("sweep", "-c", cfg, "-o", cli_out, "--jobs", "2", "-q")
    py_out = tmp_path / "py.jsonl"
    r = ts.sweep(cfg, out=py_out, jobs=2)
    assert r.points == 2 and r.run == 2 and r.resumed == 0

    def by_index(path):
        lines = [json.loads(l) for l in path.read_text().splitlines()]
        for l in lines:
            l.pop("timing")
        return {l["point"]["index"]: l for l in lines}

    a, b = by_index(cli_out), by_index(py_out)
    assert a.keys() == b.keys() == {0, 1}
    for i in a:
        assert a[i] == b[i], i  # every field, the envelope included: the same engine
    assert r.certified == sum(l["certified"] for l in a.values())
    # Without out=, the lines come back.
    mem = ts.sweep(cfg, jobs=1, validate=False)
    assert len(mem.lines) == 2


def test_rms_monte_carlo_equals_cli(tmp_path):
    cfg = tmp_path / "short.toml"
    cfg.write_text('[plant]\ntype = "quarter_car"\n[road]\ntype = "random"\nT = 5.0\nl = 100.0\nv0 = 20.0\n')
    j = cli_json("rms", "-c", cfg, "--gain", GAIN_TEXT, "--tau", "0.02", "--method", "monte_carlo", "--runs", "3",
                 "--seed", "7", "--threads", "1")
    r = ts.rms(ts.Plant.from_config(cfg), K1, taus=[0.02], method="monte_carlo", runs=3, seed=7)
    for name, v in j["results"][0]["closed_loop"].items():
        assert r.rms[name][0] == pytest.approx(v, rel=1e-12), name
