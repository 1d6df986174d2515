"""Plant: numpy in and out, the checks naming the matrix and its expected shape, the quarter car
and its overrides, configs and state-space objects."""

import numpy as np
import pytest

import tausynth as ts
from conftest import QUARTER_CAR, SOURCE_DIR


def test_quarter_car_matrices_are_eq3_and_read_only():
    p = ts.Plant.quarter_car()
    assert p.A.shape == (4, 4) and p.B1.shape == (4, 1) and p.B2.shape == (4, 1)
    assert p.C1.shape == (3, 4) and p.D12.shape == (3, 1)
    # Eq. (3): row 4 over m_u; x3' = -(ks x1 + cs (x3 - x4) ... ) / ms. Spot entries of the paper's car.
    assert p.A[2, 0] == pytest.approx(-42719.6 / 972.2, rel=1e-12)
    # The force acts +1/ms on the sprung and -1/mu on the unsprung mass.
    np.testing.assert_allclose(p.B2.ravel(), [0.0, 0.0, 1 / 972.2, -1 / 113.6], rtol=1e-12)
    # Eq. (5): z = [x3'; alpha x1; beta x2].
    assert p.C1[1, 0] == pytest.approx(21.0) and p.C1[2, 1] == pytest.approx(42.0)
    with pytest.raises(ValueError):
        p.A[0, 0] = 1.0


def test_quarter_car_overrides_change_the_matrices():
    p = ts.Plant.quarter_car(alpha=10.0, beta=5.0, ms=500.0, ks=30000.0)
    assert p.C1[1, 0] == pytest.approx(10.0) and p.C1[2, 1] == pytest.approx(5.0)
    assert p.A[2, 0] == pytest.approx(-30000.0 / 500.0, rel=1e-12)
    d = p.to_dict()
    assert d["quarter_car"]["ms"] == 500.0 and d["weights"] == {"alpha": 10.0, "beta": 5.0}


def test_quarter_car_refuses_bad_parameters_by_name():
    with pytest.raises(ValueError, match="ms: must be > 0"):
        ts.Plant.quarter_car(ms=-1.0)
    with pytest.raises(ValueError, match="alpha: must be > 0"):
        ts.Plant.quarter_car(alpha=0.0)
    with pytest.raises(TypeError, match="unknown parameter 'mass'"):
        ts.Plant.quarter_car(mass=1.0)
    with pytest.raises(TypeError, match="cs: expected a number"):
        ts.Plant.quarter_car(cs="soft")


def test_matrices_round_trip_and_shape_messages():
    A = [[0.0, 1.0], [-2.0, -0.5]]
    p = ts.Plant(A, B1=[[0.0], [1.0]], B2=np.array([[0.0], [1.0]]), C1=np.eye(2), D12=[[0.0], [0.1]])
    np.testing.assert_array_equal(p.A, np.array(A))
    np.testing.assert_array_equal(p.D12, [[0.0], [0.1]])
    assert p.type == "matrices" and p.n == 2 and p.m == 1
    with pytest.raises(ValueError, match=r"A: expected shape \(n, n\), got \(2, 3\)"):
        ts.Plant(np.zeros((2, 3)), B2=np.zeros((2, 1)))
    with pytest.raises(ValueError, match=r"B2: expected shape \(n, m\) = \(2, m\), got \(3, 1\)"):
        ts.Plant(A, B2=np.zeros((3, 1)))
    with pytest.raises(ValueError, match=r"D12: expected shape \(q, m\) = \(2, 1\), got \(1, 1\)"):
        ts.Plant(A, B2=[[0.0], [1.0]], C1=np.eye(2), D12=[[1.0]])
    with pytest.raises(ValueError, match="B1: every entry must be finite"):
        ts.Plant(A, B1=[[np.nan], [0.0]], B2=[[0.0], [1.0]])
    with pytest.raises(TypeError, match="A: expected a float array"):
        ts.Plant("abc", B2=[[0.0], [1.0]])
    with pytest.raises(TypeError, match="B2: required"):
        ts.Plant(A)


def test_from_config_is_the_configs_plant():
    p = ts.Plant.from_config(QUARTER_CAR)
    q = ts.Plant.quarter_car()
    np.testing.assert_array_equal(p.A, q.A)
    np.testing.assert_array_equal(p.C1, q.C1)
    np.testing.assert_array_equal(p.gain, [[-3292.0, -6361.0, -10125.0, -20.0]])
    m = ts.Plant.from_config(SOURCE_DIR + "/data/examples/two_input_matrices.toml")
    assert m.type == "matrices" and m.m == 2
    with pytest.raises(ValueError, match="no_such.toml"):
        ts.Plant.from_config(SOURCE_DIR + "/no_such.toml")


class _StateSpace:
    def __init__(self, A, B, C, D):
        self.A, self.B, self.C, self.D = A, B, C, D


def test_from_statespace_splits_inputs_and_outputs():
    q = ts.Plant.quarter_car()
    B = np.hstack([q.B1, q.B2])
    D = np.hstack([np.zeros((3, 1)), q.D12])
    p = ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[0], control=[1])
    for k in ("A", "B1", "B2", "C1", "D12"):
        np.testing.assert_array_equal(getattr(p, k), getattr(q, k))
    p2 = ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[0], control=[1], performance=[0, 2])
    np.testing.assert_array_equal(p2.C1, q.C1[[0, 2], :])
    with pytest.raises(ValueError, match="disturbance, control: an input is in both"):
        ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[1], control=[1])
    with pytest.raises(ValueError, match=r"control: expected indices in \[0, 2\), got 5"):
        ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[0], control=[5])
    with pytest.raises(TypeError, match="it has no A"):
        ts.Plant.from_statespace(object(), disturbance=[0], control=[1])
    # measured= splits C2 off (y = C2 x, output feedback); a measured output with a direct
    # feedthrough (here z1, whose D12 is not zero) is refused.
    p3 = ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[0], control=[1], measured=[1])
    np.testing.assert_array_equal(p3.C2, q.C1[[1], :])
    assert p.C2 is None
    with pytest.raises(ValueError, match="sys.D: a measured output has a direct feedthrough"):
        ts.Plant.from_statespace(_StateSpace(q.A, B, q.C1, D), disturbance=[0], control=[1], measured=[0])
