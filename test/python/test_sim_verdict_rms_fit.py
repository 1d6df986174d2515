"""simulate on a measured profile and the command line's verdicts on a run (diverging, unresolved),
the open-loop RMS figures, and the road fit's options: each equal to the command line's on the
same input."""

import json

import numpy as np
import pytest

import tausynth as ts
from conftest import cli_json, rel_close, run_cli

K1 = [[-3292.0, -6361.0, -10125.0, -20.0]]
GAIN_TEXT = "-3292,-6361,-10125,-20"
# x' = -1e5 x - 1e3 x(t - tau) + w: stable for every delay, but dt = 1 ms does not resolve it.
STIFF = dict(A=[[-100000.0]], B1=[[1.0]], B2=[[1.0]], C1=[[1.0]], D12=[[0.0]])
STIFF_TOML = '[plant]\ntype = "matrices"\nA = [[-100000.0]]\nB1 = [[1.0]]\nB2 = [[1.0]]\nC1 = [[1.0]]\nD12 = [[0.0]]\n'


def simulate_cli(*args):
    """The CLI's simulate JSON and its exit code."""
    r = run_cli("simulate", *args, "--json", "-q", "-o", "/dev/null", expect=(0, 1, 4))
    return json.loads(r.stdout), r.returncode


def assert_same_run(s, j, code):
    assert s.termination == j["termination"] and s.message == j["message"]
    assert s.exit_code == code and s.ok == (code == 0)
    assert s.stable == j["stable"] and s.integrator == j["integrator"]
    assert s.response_growth.growing == j["response_growth"]["growing"]
    for k in ("spectral_abscissa", "fastest_rate_per_s", "rk4_step_limit_s"):
        assert (s[k] is None and j[k] is None) or rel_close(s[k], j[k]), k
    for name, m in j["metrics"].items():
        for k in ("rms", "peak_abs"):
            assert (s.metrics[name][k] is None and m[k] is None) or rel_close(s.metrics[name][k], m[k]), (name, k)


def test_simulate_verdicts_diverging_and_unresolved_equal_cli(tmp_path):
    # Beyond Controller I's delay margin (0.149 s) the run reaches its end but diverges.
    j, code = simulate_cli("--gain", GAIN_TEXT, "--road", "bump", "--tau", "0.16", "--t-end", "3")
    s = ts.simulate(ts.Plant.quarter_car(), K1, tau=0.16, road=ts.Bump(), t_end=3.0)
    assert j["termination"] == "diverging" and code == 1 and "unstable at this delay" in j["message"]
    assert_same_run(s, j, code)
    # The stiff loop with a delay: the step cannot resolve it (exit 4).
    cfg = tmp_path / "stiff.toml"
    cfg.write_text(STIFF_TOML)
    j, code = simulate_cli("-c", cfg, "--gain", "-1000", "--road", "bump", "--tau", "0.002")
    s = ts.simulate(ts.Plant(**STIFF), [[-1000.0]], tau=0.002, road=ts.Bump())
    assert j["termination"] == "unresolved" and code == 4
    assert_same_run(s, j, code)
    # A step that resolves it completes.
    s = ts.simulate(ts.Plant(**STIFF), [[-1000.0]], tau=0.002, road=ts.Bump(), dt=5e-6, t_end=0.2)
    assert s.termination == "completed" and s.ok


def test_simulate_profile_road_equals_cli(tmp_path):
    # A spacing that binary floating point holds exactly, so that the CSV's distances are the
    # profile's to the last bit (the CLI takes the median step of the file's distances).
    prof = ts.road.generate(iso="C", length=60.0, dx=0.0625, seed=4)
    csv = tmp_path / "profile.csv"
    csv.write_text("distance_m,elevation_m\n" + "".join("%r,%r\n" % (float(x), float(z)) for x, z in zip(prof.x, prof.z)))
    cfg = tmp_path / "profile.toml"
    cfg.write_text('[plant]\ntype = "quarter_car"\n[road]\ntype = "profile"\nfile = "profile.csv"\nv0 = 15\n')
    j, code = simulate_cli("-c", cfg, "--gain", GAIN_TEXT, "--tau", "0.02")
    s = ts.simulate(ts.Plant.quarter_car(), K1, tau=0.02, road=ts.ProfileRoad(prof, speed=15.0))
    assert code == 0 and j["road"] == "profile" and s.road == "profile"
    assert rel_close(s.duration, j["duration_s"]) and rel_close(s.duration, 60.0 / 15.0)
    assert_same_run(s, j, code)
    # The road's elevation is the profile's, driven at v0.
    assert rel_close(s.zr[150], np.interp(15.0 * s.t[150], prof.x, prof.z), 1e-12)
    with pytest.raises(ValueError, match="speed: must be > 0"):
        ts.ProfileRoad(prof, speed=0.0)
    with pytest.raises(TypeError, match="dx: required"):
        ts.ProfileRoad(prof.z)


def test_rms_open_loop_equals_cli():
    j = cli_json("rms", "--gain", GAIN_TEXT, "--tau", "0,0.02")
    r = ts.rms(ts.Plant.quarter_car(), K1, taus=[0, 0.02])
    assert r.open_loop_stable == j["open_loop_stable"] is True
    assert set(r.open_loop) == set(j["open_loop"])
    for name, v in j["open_loop"].items():
        assert rel_close(r.open_loop[name], v, 1e-12), name
    for k, row in enumerate(j["results"]):
        assert rel_close(r.points[k].spectral_abscissa, row["spectral_abscissa"])
        assert rel_close(r.points[k].delay_margin, row["delay_margin_s"])
    # The controller lowers the body acceleration below the passive suspension's.
    assert r.rms["accel"][0] < 0.9 * r.open_loop["accel"]


def test_road_fit_options_equal_cli(tmp_path):
    prof = ts.road.generate(iso="B", length=1500.0, dx=0.1, seed=2)
    csv = tmp_path / "profile.csv"
    csv.write_text("distance_m,elevation_m\n" + "".join("%r,%r\n" % (float(x), float(z)) for x, z in zip(prof.x, prof.z)))
    for flags, kw in ((["--loss", "cauchy", "--segment", "500"], dict(loss="cauchy", segment=500.0)),
                      (["--loss", "none", "--band", "0.05,3"], dict(loss="none", band=(0.05, 3.0))),
                      (["--Omega0", "0.2", "--no-despike"], dict(Omega0=0.2, despike=False))):
        j = cli_json("road", "fit", csv, *flags, expect=(0, 1))
        f = ts.road.fit(prof, **kw)
        assert f.termination == j["termination"] and f.iso8608_class == j["iso8608_class"], flags
        for k in ("Sg0", "n1", "n2", "Omega0"):
            assert rel_close(f[k], j[k]), (flags, k)
        assert list(f.band) == pytest.approx(j["band"], rel=1e-12) and f.bins.total == j["bins"]["total"]
        assert f.residuals.loss == j["residuals"]["loss"] and f.despike.applied == j["despike"]["applied"]
        assert rel_close(f.psd.S_m3, np.array(j["psd"]["S_m3"]))
    with pytest.raises(ValueError, match="despike: not with loss='none'"):
        ts.road.fit(prof, loss="none", despike=False)
    with pytest.raises(ValueError, match=r"band: expected \(lo, hi\) in rad/m with 0 < lo < hi"):
        ts.road.fit(prof, band=(3.0, 0.05))
    with pytest.raises(ValueError, match="road: too short for the fit"):
        ts.road.fit(ts.road.generate(iso="B", length=100.0, dx=0.1, seed=2))
