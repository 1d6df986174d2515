"""Bad input raises ValueError or TypeError naming the argument and the accepted range; solver
trouble is a status of the result, never an exception."""

import numpy as np
import pytest

import tausynth as ts

K1 = [[-3292.0, -6361.0, -10125.0, -20.0]]


@pytest.fixture(scope="module")
def car():
    return ts.Plant.quarter_car()


def test_design_arguments(car):
    with pytest.raises(ValueError, match=r"gamma: must be in \(0, 1e\+12\]"):
        ts.design(car, gamma=-1.0)
    with pytest.raises(TypeError, match="gamma: expected a number, got str"):
        ts.design(car, gamma="11")
    with pytest.raises(ValueError, match=r"tau_bar: must be a delay in \[0, 10\] s, got 26"):
        ts.design(car, tau_bar=26.0)
    with pytest.raises(ValueError, match="tau_bar: theorem1 needs tau_bar > 0 s"):
        ts.design(car, tau_bar=0.0)
    with pytest.raises(ValueError, match="tau_bar: method 'brl' is delay-free"):
        ts.design(car, method="brl", tau_bar=0.02)
    with pytest.raises(ValueError, match="method: expected 'theorem1' or 'brl' or 'bessel_legendre', got 'lmi'"):
        ts.design(car, method="lmi")
    with pytest.raises(ValueError, match="gamma: not with min_gamma=True"):
        ts.design(car, gamma=11.0, min_gamma=True)
    with pytest.raises(ValueError, match="order, pieces: only with method='bessel_legendre'"):
        ts.design(car, order=2)
    with pytest.raises(ValueError, match=r"order: must be an integer in \[0, 12\], got 13"):
        ts.design(car, method="bessel_legendre", order=13)
    with pytest.raises(ValueError, match="time_limit: must be >= 0"):
        ts.design(car, time_limit=-1.0)
    with pytest.raises(ValueError, match="min_margin: must be >= 0"):
        ts.design(car, min_margin=-0.1)
    with pytest.raises(ValueError, match="solver: expected 'auto' or 'barrier' or 'ipopt' or 'csdp' or 'dsdp' or 'sdpa'"):
        ts.design(car, solver="mosek")
    with pytest.raises(ValueError, match="ipopt_print_level: needs solver='ipopt'"):
        ts.design(car, ipopt_print_level=3)
    with pytest.raises(TypeError, match="progress: expected a callable"):
        ts.design(car, progress=3)
    with pytest.raises(TypeError, match="plant: expected a tausynth.Plant, got ndarray"):
        ts.design(np.eye(4))
    with pytest.raises(TypeError, match="unexpected keyword argument 'tau'"):
        ts.design(car, tau=0.02)


def test_gain_arguments(car):
    with pytest.raises(ValueError, match=r"K: expected shape \(m, n\) = \(1, 4\), got \(1, 3\)"):
        ts.analyze(car, [[1.0, 2.0, 3.0]])
    with pytest.raises(ValueError, match=r"taus: every delay must be in \[0, 10\] s, got -0.01"):
        ts.analyze(car, K1, taus=[0.0, -0.01])
    with pytest.raises(ValueError, match="points: not with taus"):
        ts.analyze(car, K1, taus=[0.0], points=11)
    with pytest.raises(ValueError, match=r"tau_bar: must be a delay in \(0, 10\] s, got 0"):
        ts.certify(car, K1, gamma=11.0, tau_bar=0.0)
    with pytest.raises(ValueError, match="method: expected 'theorem1' or 'bessel_legendre', got 'brl'"):
        ts.certify(car, K1, gamma=11.0, tau_bar=0.02, method="brl")
    with pytest.raises(ValueError, match=r"dt: must be in \(0, 0.1\] s, got 0.5"):
        ts.simulate(car, K1, dt=0.5)
    with pytest.raises(TypeError, match="road: expected tausynth.Bump"):
        ts.simulate(car, K1, road="bump")
    with pytest.raises(ValueError, match="runs, seed: only with method='monte_carlo'"):
        ts.rms(car, K1, taus=[0.0], runs=10)
    with pytest.raises(ValueError, match=r"tol: must be in \(0, 1\] s, got 0"):
        ts.search_max_tau_bar(car, gamma=11.0, tol=0.0)
    with pytest.raises(ValueError, match=r"points: must be an integer in \[2, 1000\], got 1"):
        ts.frontier(car, tau_bar_max=0.04, points=1)


def test_files_and_sweeps(tmp_path):
    with pytest.raises(ValueError, match="path: cannot read"):
        ts.load(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"K": [[1, 2]],')
    with pytest.raises(ValueError, match="bad.json:1: not JSON"):
        ts.load(bad)
    with pytest.raises(ValueError, match="resume: needs out="):
        ts.sweep(tmp_path / "x.toml", resume=True)
    out = tmp_path / "s.jsonl"
    out.write_text("{}\n")
    with pytest.raises(ValueError, match="out: .* exists; give resume=True"):
        ts.sweep(tmp_path / "x.toml", out=out)
    with pytest.raises(ValueError, match=r"eps: must be in \(0, 0.1\]"):
        ts.check(bad, eps=0.5)


def test_solver_trouble_is_a_status(car):
    # gamma far below what any gain reaches at this delay: not certified, no exception.
    d = ts.design(car, gamma=0.5, tau_bar=0.026, random_starts=0, validate=False)
    assert d.certified is False
    # The solve converged to a point with a negative margin: the certificate says no.
    assert d.termination == "converged" and d.margin.raw < 0 and "no feasible point found from these starts" in d.certificate_message
    assert repr(d).startswith("theorem1 gamma=0.5 tau_bar=0.026 s: not certified")
    # A time limit ends the call with the best point so far, termination time_limit.
    t = ts.design(car, method="bessel_legendre", gamma=11.0, tau_bar=0.04, time_limit=0.3, validate=False)
    assert t.termination == "time_limit"
