"""Twins of tests/python_twins/test_python_twins.cpp (issue 7): the same tests, with the same
names, through the Python module."""

import re
from pathlib import Path

import numpy as np
import pytest

import lpvbox

SOURCE_DIR = Path(__file__).resolve().parents[2]
CPP_TWINS = SOURCE_DIR / "tests" / "python_twins" / "test_python_twins.cpp"


def vehicle_matrix(s):
    """A(theta) of that model with each theta_j = lo_j + s (hi_j - lo_j), written out from the
    paper's matrix (rows x_i, x_f, v_i, v_f)."""
    th1, th2, th3, thf = 0.2 + 0.2 * s, 0.1 + 0.2 * s, 0.05 + 0.1 * s, 0.2 + 0.2 * s
    return np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                     [-th3, th3, -th1 - th2 - th3, th2], [0, 0, 0, -thf]], dtype=float)


def vehicle_system():
    """The paper's two-vehicle longitudinal model, as in the C++ twin (see its comment)."""
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    M1, M2, M3, M4 = (np.zeros((4, 4)) for _ in range(4))
    M1[2, 2] = -1.0
    M2[2, 2], M2[2, 3] = -1.0, 1.0
    M3[2, 0], M3[2, 1], M3[2, 2] = -1.0, 1.0, -1.0
    M4[3, 3] = -1.0
    d = [20.0, 20.0, 0.0, 0.0]
    return lpvbox.System.affine(
        A=A,
        terms=[("theta_1", 0.2, 0.4, M1), ("theta_2", 0.1, 0.3, M2),
               ("theta_3", 0.05, 0.15, M3), ("theta_f1", 0.2, 0.4, M4)],
        B=np.eye(4), d_lower=d, d_upper=d,
        x0_lower=[0.0, 30.0, 19.0, 19.0], x0_upper=[1.0, 31.0, 21.0, 21.0],
        center=[-30.0, 0.0, 20.0, 20.0])


def test_motivating_example_novel_bounds():
    p = lpvbox.predict(lpvbox.motivating_example(), method="novel", integrator="euler",
                       dt=0.01, horizon=1.0)
    k = p.index_at(1.0)
    assert p.t[k] == pytest.approx(1.0, abs=1e-15)
    assert p.lower[k, 0] == pytest.approx(0.168650, abs=5e-7)
    assert p.upper[k, 0] == pytest.approx(0.745193, abs=5e-7)


def test_motivating_example_naive_bounds():
    p = lpvbox.predict(lpvbox.motivating_example(), method="naive", integrator="euler",
                       dt=0.01, horizon=1.0)
    k = p.index_at(1.0)
    assert p.lower[k, 0] == pytest.approx(-0.677791, abs=5e-7)
    assert p.upper[k, 0] == pytest.approx(1.235477, abs=5e-7)


def test_oscillatory_example_rotating():
    system = lpvbox.load_model(SOURCE_DIR / "examples" / "models" / "oscillatory.json")
    t = lpvbox.transform(system)
    assert t.method == "rotating"
    assert t.is_time_varying
    assert t.frequencies == pytest.approx([2.0], abs=1e-12)
    p = lpvbox.predict(system)
    k = p.index_at(10.0)
    assert p.upper[k, 0] - p.lower[k, 0] < 1.08
    assert p.upper[k, 1] - p.lower[k, 1] < 1.08
    assert lpvbox.certify(system).feasible


def test_complex_example_intersected():
    system = lpvbox.load_model(SOURCE_DIR / "examples" / "models" / "complex-eigenvalues.json")
    bases = [b.method for b in lpvbox.intersection_bases(system)]
    assert bases == ["real-jordan", "rotating"]
    both = lpvbox.predict(system)
    alone = lpvbox.predict(system, coordinates="single")
    assert both.transform.method == "real-jordan"
    assert both.intersected_with == ["rotating"]
    assert alone.intersected_with == []
    slack = 1e-9 * (1.0 + np.abs(alone.lower) + np.abs(alone.upper))
    assert np.all(both.lower >= alone.lower - slack)
    assert np.all(both.upper <= alone.upper + slack)
    with pytest.raises(ValueError, match="coordinates: expected one of intersect, single, got 'both'"):
        lpvbox.predict(system, coordinates="both")


def test_vehicle_size_system():
    system = vehicle_system()
    p = lpvbox.predict(system, method="novel", dt=0.01, horizon=2.0)
    assert p.t.shape == (201,)
    assert p.lower.shape == p.upper.shape == (201, 4)
    assert np.isfinite(p.lower).all() and np.isfinite(p.upper).all()
    assert (p.lower <= p.upper).all()
    assert (p.lower[0] <= system.x0_lower).all() and (p.upper[0] >= system.x0_upper).all()
    # True trajectories, independently of the predictor: constant theta at the lowest, middle
    # and highest corner of the parameter box, x0 at both corners of the initial box, each
    # integrated by classical RK4 (step 1e-3 s) on dz/dt = A(theta) z + d, z = x - x_c. They
    # must lie in the Euler bounds up to Euler's O(dt) error (10 dt relative).
    center = np.array([-30.0, 0.0, 20.0, 20.0])
    d = np.array([20.0, 20.0, 0.0, 0.0])
    for s in (0.0, 0.5, 1.0):
        At = vehicle_matrix(s)
        for corner in (system.x0_lower, system.x0_upper):
            z = np.asarray(corner, dtype=float) - center
            h = 1e-3
            for step in range(1, 2001):
                k1 = At @ z + d
                k2 = At @ (z + 0.5 * h * k1) + d
                k3 = At @ (z + 0.5 * h * k2) + d
                k4 = At @ (z + h * k3) + d
                z = z + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
                if step % 1000:
                    continue
                k = p.index_at(step * h)
                x = z + center
                tol = 0.1 * (1.0 + np.abs(x))
                assert (x >= p.lower[k] - tol).all(), (s, x, p.lower[k])
                assert (x <= p.upper[k] + tol).all(), (s, x, p.upper[k])


def test_bad_input_message():
    with pytest.raises(ValueError) as error:
        lpvbox.parse_model('{"format": "lpvbox/2"}', "bad.json")
    assert str(error.value) == 'bad.json: format: expected "lpvbox/1", got "lpvbox/2"'
    system = lpvbox.motivating_example()
    with pytest.raises(ValueError) as error:
        lpvbox.predict(system, method="magic")
    assert str(error.value) == ("method: expected one of novel, naive, subdivision, got "
                                "'magic'")
    with pytest.raises(ValueError) as error:
        lpvbox.predict(system, aggregation="mean")
    assert str(error.value) == ("aggregation: expected one of sum, max, max-lemma1, got "
                                "'mean'")


def test_twins_have_the_same_names():
    cpp_names = set(re.findall(r"TEST\(PythonTwins, (\w+)\)", CPP_TWINS.read_text()))
    python_names = {name for name in globals() if name.startswith("test_")}
    python_names.discard("test_twins_have_the_same_names")
    assert cpp_names == python_names
