"""Output feedback, structure masks and plant sets from Python equal the command line's on the same
input (the controller's matrices, the verdict, the certificate's margins to 1e-9 relative, the
worst case), a design saved here passes `tausynth check` and the CLI's passes ts.check, and a bad
shape raises ValueError naming the matrix and the expected shape."""

import json

import numpy as np
import pytest

import tausynth as ts
from conftest import cli_json, rel_close, run_cli

C2_CAR = [[1.0, 0, 0, 0], [0, 0, 1.0, 0]]
STATIC_CAR = ('[plant]\ntype = "quarter_car"\nC2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n[controller]\ntype = "static_output"\n'
              '[design]\nmethod = "bessel_legendre"\ntau_bar = 0.026\ngamma = 6\n')
# A two-state plant and a second vertex with a stiffer spring; y = x1.
TWO = dict(A=[[0.0, 1], [-1, -1]], B1=[[0.0], [1]], B2=[[0.0], [1]], C1=[[1.0, 0], [0, 0]], D12=[[0.0], [0.1]])
TWO_TOML = ('[plant]\ntype = "matrices"\nA = [[0, 1], [-1, -1]]\nB1 = [[0], [1]]\nB2 = [[0], [1]]\n'
            'C1 = [[1, 0], [0, 0]]\nD12 = [[0], [0.1]]\n')
DESIGN_TWO = '[design]\nmethod = "bessel_legendre"\ngamma = 5\ntau_bar = 0.1\n'
VERTEX = [[0.0, 1], [-2, -1]]


def assert_same(py, j):
    assert py.certified == j["certified"]
    assert rel_close(py.certificate_margin, j["certificate_margin"]["scaled"])
    assert rel_close(py.margin.raw, j["margin"]["raw"]) and rel_close(py.margin.relative, j["margin"]["relative"])
    assert py.controller.type == j["controller"]["type"]
    for k, M in j["controller"]["matrices"].items():
        assert rel_close(getattr(py.controller, k), np.array(M)), k
    assert set(py.matrices) == set(j["certificate"])
    for k, M in py.matrices.items():
        assert rel_close(M, np.array(j["certificate"][k])), k
    w = j["worst_case"]
    assert py.worst_case.plant == w["plant"] and rel_close(py.worst_case.norm, w["norm"])
    assert rel_close(py.worst_case.tau, w["tau_s"]) if w["tau_s"] else py.worst_case.tau == w["tau_s"]


def test_static_output_design_equals_cli_and_round_trips_through_check(tmp_path):
    cfg = tmp_path / "static.toml"
    cfg.write_text(STATIC_CAR)
    out = tmp_path / "cli.json"
    run_cli("design", "-c", cfg, "--no-validate", "-q", "-o", out)
    j = json.loads(out.read_text())
    p = ts.Plant.quarter_car(C2=C2_CAR)
    assert p.C2.shape == (2, 4) and "py=2" in repr(p)
    d = ts.design(p, gamma=6.0, tau_bar=0.026, controller=ts.Controller(type="static_output"), validate=False)
    assert d.certified and d.method == "bessel_legendre"
    assert_same(d, j)
    # K = F C2: the unmeasured states' columns are exactly zero.
    assert d.controller.F.shape == (1, 2) and d.K[0, 1] == 0.0 and d.K[0, 3] == 0.0
    assert np.array_equal(d.K, d.controller.F @ np.array(C2_CAR))
    saved = tmp_path / "py.json"
    d.save(saved)
    r = run_cli("check", saved)
    assert "1 passed, 0 failed" in r.stdout
    c = ts.check(str(out))
    assert c.passed and rel_close(c.certificate_margin, j["certificate_margin"]["scaled"])


def test_robust_vertices_static_output_from_statespace_equals_cli(tmp_path):
    cfg = tmp_path / "set.toml"
    cfg.write_text(TWO_TOML + 'C2 = [[1, 0]]\n[controller]\ntype = "static_output"\n[[robust.plant]]\n'
                   'A = [[0, 1], [-2, -1]]\n' + DESIGN_TWO)
    out = tmp_path / "cli.json"
    run_cli("design", "-c", cfg, "--no-validate", "-q", "-o", out)
    j = json.loads(out.read_text())

    class StateSpace:  # python-control's StateSpace has these four attributes
        A = np.array(TWO["A"])
        B = np.hstack([TWO["B1"], TWO["B2"]])
        C = np.vstack([TWO["C1"], [[1.0, 0]]])
        D = np.vstack([np.hstack([[[0.0], [0]], TWO["D12"]]), [[0.0, 0]]])

    p = ts.Plant.from_statespace(StateSpace(), disturbance=[0], control=[1], performance=[0, 1], measured=[2])
    assert np.array_equal(p.C2, [[1.0, 0]])
    d = ts.design(p, gamma=5.0, tau_bar=0.1, controller=ts.Controller("static_output"),
                  robust=ts.Robust(plants=[{"A": VERTEX}]), validate=False)
    assert d.certified
    assert_same(d, j)
    assert d.robust.claim == "hull" and d.robust.proved == j["robust"]["proved"]
    assert len(d.robust.vertices) == 2
    saved = tmp_path / "py.json"
    d.save(saved)
    assert "1 passed, 0 failed" in run_cli("check", saved).stdout
    # The same design from the config: its [plant] C2, [controller] and [[robust.plant]] are used,
    # and a controller= on top of its [controller] is refused.
    pc = ts.Plant.from_config(cfg)
    dc = ts.design(pc, validate=False)
    assert_same(dc, j)
    with pytest.raises(ValueError, match=r"controller: the config .* has a \[controller\] already"):
        ts.design(pc, controller=ts.Controller("static_output"))
    # The designed F analysed on the config's plant set, as `analyze -c --gain F` does.
    ja = cli_json("analyze", "-c", cfg, "--gain=%r" % float(dc.controller.F[0, 0]), "--tau", "0,0.1")
    a = ts.analyze(pc, dc, taus=[0, 0.1])
    assert rel_close(a.hinf, [r["norm"] for r in ja["hinf"]]) and rel_close(a.delay_margin, ja["delay_margin_s"])
    assert a.worst_case.plant == ja["worst_case"]["plant"] and rel_close(a.worst_case.norm, ja["worst_case"]["norm"])
    with pytest.raises(ValueError, match="controller: the config .* has a static_output \\[controller\\]; this one is"):
        ts.analyze(pc, controller=ts.Controller("dynamic_output", order=1, Ac=[[-1]], Bc=[[1]], Cc=[[1]], Dc=[[0]]))


def test_structure_mask_design_equals_cli(tmp_path):
    cfg = tmp_path / "mask.toml"
    cfg.write_text(TWO_TOML + '[controller]\nstructure = [[1, 0]]\n' + DESIGN_TWO)
    out = tmp_path / "cli.json"
    run_cli("design", "-c", cfg, "--no-validate", "-q", "-o", out)
    j = json.loads(out.read_text())
    d = ts.design(ts.Plant(**TWO), gamma=5.0, tau_bar=0.1, controller=ts.Controller(structure=[[1, 0]]), validate=False)
    assert_same(d, j)
    assert d.K[0, 1] == 0.0 and d.K[0, 0] != 0.0
    assert np.array_equal(d.controller.structure, [[1.0, 0.0]])


def test_analyze_and_certify_given_output_feedback_equal_cli(tmp_path):
    cfg = tmp_path / "static.toml"
    cfg.write_text(STATIC_CAR)
    j = cli_json("analyze", "-c", cfg, "--gain", "-56800.8,-26153.2", "--tau", "0.026")
    p = ts.Plant.quarter_car(C2=C2_CAR)
    a = ts.analyze(p, controller=ts.Controller("static_output", F=[[-56800.8, -26153.2]]), taus=[0.026])
    assert rel_close(a.delay_margin, j["delay_margin_s"]) and rel_close(a.hinf, [j["hinf"][0]["norm"]])
    assert a.controller.type == "static_output" and rel_close(a.K, np.array(j["K"]))
    # A first-order dynamic controller whose state does not act: analyzed and certified as the CLI does.
    dyn = tmp_path / "dyn.toml"
    dyn.write_text(STATIC_CAR.replace('type = "static_output"', 'type = "dynamic_output"\norder = 1\nAc = [[-50]]\n'
                                      'Bc = [[0, 1]]\nCc = [[0]]\nDc = [[-56800.8, -26153.2]]'))
    jd = cli_json("analyze", "-c", dyn, "--tau", "0,0.026", "--certify")
    c = ts.Controller("dynamic_output", order=1, Ac=[[-50]], Bc=[[0, 1]], Cc=[[0]], Dc=[[-56800.8, -26153.2]])
    ad = ts.analyze(p, controller=c, taus=[0, 0.026])
    assert rel_close(ad.hinf, [r["norm"] for r in jd["hinf"]]) and rel_close(ad.delay_margin, jd["delay_margin_s"])
    assert ad.K.shape == (1, 5)
    cd = ts.certify(p, controller=c, gamma=6.0, tau_bar=0.026, method="bessel_legendre")
    assert cd.certified and jd["certified"]
    assert rel_close(cd.certificate_margin, jd["certify"]["certificate_margin"]["scaled"])
    assert cd.controller.type == "dynamic_output" and rel_close(cd.controller.Ac, [[-50.0]])


def test_analyze_worst_case_over_mass_interval_equals_cli(tmp_path):
    cfg = tmp_path / "set.toml"
    cfg.write_text('[plant]\ntype = "quarter_car"\n[robust]\nms = { min = 900, max = 1000 }\n'
                   '[design]\nmethod = "bessel_legendre"\ntau_bar = 0.02\n')
    j = cli_json("analyze", "-c", cfg, "--gain=-3292,-6361,-10125,-20", "--tau", "0,0.02")
    a = ts.analyze(ts.Plant.quarter_car(), [[-3292.0, -6361.0, -10125.0, -20.0]], taus=[0, 0.02],
                   robust=ts.Robust(ms=(900, 1000)), tau_bar=0.02)
    w = j["worst_case"]
    assert a.worst_case.plant == w["plant"] == "ms=1000" and a.worst_case.plant_index == w["plant_index"]
    assert rel_close(a.worst_case.norm, w["norm"]) and a.worst_case.tau_bar == 0.02
    assert rel_close(a.hinf, [r["norm"] for r in j["hinf"]])


def test_output_feedback_bad_input_names_the_matrix_and_shape():
    p = ts.Plant.quarter_car(C2=C2_CAR)
    with pytest.raises(ValueError, match=r"C2: expected shape \(py, n\) = \(py, 4\), got \(1, 3\)"):
        ts.Plant.quarter_car(C2=[[1, 0, 0]])
    with pytest.raises(ValueError, match=r"C2: expected shape \(py, n\) = \(py, 2\), got \(1, 3\)"):
        ts.Plant(**TWO, C2=[[1, 0, 0]])
    with pytest.raises(ValueError, match=r"structure: expected shape \(m, py\) = \(1, 2\), got \(1, 4\)"):
        ts.design(p, controller=ts.Controller("static_output", structure=[[1, 1, 1, 1]]))
    with pytest.raises(ValueError, match=r"F: expected shape \(m, py\) = \(1, 2\), got \(2, 1\)"):
        ts.analyze(p, controller=ts.Controller("static_output", F=[[1.0], [2.0]]))
    with pytest.raises(ValueError, match=r"Bc: expected shape \(k, py\) = \(2, 2\), got \(1, 2\)"):
        ts.analyze(p, controller=ts.Controller("dynamic_output", order=2, Ac=np.eye(2), Bc=[[0, 1]], Cc=[[0, 0]],
                                               Dc=[[1, 1]]))
    with pytest.raises(ValueError, match=r"plants\[0\].A: expected shape \(2, 2\) \(the design plant's A\), got \(3, 3\)"):
        ts.design(ts.Plant(**TWO), robust=ts.Robust(plants=[{"A": np.eye(3)}]))
    with pytest.raises(ValueError, match="structure: a structure mask has entries 0"):
        ts.Controller(structure=[[0.5, 1]])
    with pytest.raises(ValueError, match="order: a dynamic_output controller needs its order"):
        ts.Controller("dynamic_output")
    with pytest.raises(ValueError, match="method: 'theorem1' designs state feedback on one plant"):
        ts.design(p, method="theorem1", controller=ts.Controller("static_output"))
    with pytest.raises(ValueError, match="controller: the plant has C2"):
        ts.design(p)
    with pytest.raises(ValueError, match="plant: has C2 .*simulate takes a state-feedback gain"):
        ts.simulate(p, [[1.0, 1, 1, 1]])
    with pytest.raises(ValueError, match="controller: a given controller"):
        ts.design(p, controller=ts.Controller("static_output", F=[[1.0, 1]]))
    with pytest.raises(ValueError, match="a static_output controller measures y = C2 x; the plant has no C2"):
        ts.design(ts.Plant.quarter_car(), controller=ts.Controller("static_output"))
    with pytest.raises(ValueError, match=r"ms: needs min < max"):
        ts.Robust(ms=(1000, 900))
    with pytest.raises(ValueError, match="ms: is also given to Plant.quarter_car"):
        ts.analyze(ts.Plant.quarter_car(ms=950.0), [[-3292.0, -6361, -10125, -20]], robust=ts.Robust(ms=(900, 1000)))
    with pytest.raises(ValueError, match="parameter intervals need a quarter-car plant"):
        ts.design(ts.Plant(**TWO), robust=ts.Robust(ms=(900, 1000)))
    with pytest.raises(ValueError, match="measured: expected indices in"):
        ts.Plant.from_statespace(type("S", (), {"A": np.eye(2), "B": np.ones((2, 2)), "C": np.eye(2),
                                                "D": np.zeros((2, 2))})(), [0], [1], measured=[5])
    # What the file contract refuses, as the command line does (named key, the file "(python)").
    with pytest.raises(ValueError, match=r"\(python\): key 'robust.ms'"):
        ts.design(ts.Plant.quarter_car(), robust=ts.Robust(ms=(-1, 900)))


def test_a_configs_fixed_parameter_is_not_an_interval(tmp_path):
    cfg = tmp_path / "car.toml"
    cfg.write_text('[plant]\ntype = "quarter_car"\nms = 950.0\n[design]\nmethod = "bessel_legendre"\ntau_bar = 0.02\n')
    with pytest.raises(ValueError, match=r"car.toml.*key 'robust.ms': is also given in \[plant\]"):
        ts.analyze(ts.Plant.from_config(cfg), [[-3292.0, -6361, -10125, -20]], robust=ts.Robust(ms=(900, 1000)))
