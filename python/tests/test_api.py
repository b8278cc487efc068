"""The Python API beyond the twins: constructors, zero-copy results, errors, transform, files,
docstrings kept in step with the C++ headers."""

import importlib.util
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import lpvbox

SOURCE_DIR = Path(__file__).resolve().parents[2]
MODELS = SOURCE_DIR / "examples" / "models"


def motivating_system(**overrides):
    arguments = dict(A0=[[-1.5]], vertices=[[[0.0]], [[1.0]]], B=[[1.0]], d_lower=[-0.1],
                     d_upper=[0.1], x0_lower=[1.0], x0_upper=[1.1])
    arguments.update(overrides)
    return lpvbox.System(**arguments)


def test_polytope_constructor_matches_the_builtin_example():
    a = lpvbox.predict(motivating_system(), dt=0.01, horizon=2.0)
    b = lpvbox.predict(lpvbox.motivating_example(), dt=0.01, horizon=2.0)
    np.testing.assert_array_equal(a.lower, b.lower)
    np.testing.assert_array_equal(a.upper, b.upper)
    assert a.method == "novel" and a.integrator == "guaranteed" and a.steps == 200
    tube_lower, tube_upper = a.tube
    assert tube_lower.shape == tube_upper.shape == (200, 1)
    assert (tube_lower[:, 0] <= np.minimum(a.lower[:-1, 0], a.lower[1:, 0])).all()
    assert (tube_upper[:, 0] >= np.maximum(a.upper[:-1, 0], a.upper[1:, 0])).all()
    assert a.aggregation == "max-lemma1"
    assert lpvbox.predict(motivating_system(), integrator="euler", horizon=1.0).tube is None
    assert a.transform.method == "identity" and a.transform.is_metzler


def test_interval_and_affine_forms_agree_with_the_polytope():
    reference = lpvbox.predict(motivating_system(), dt=0.01, horizon=3.0)
    box = dict(B=[[1.0]], d_lower=[-0.1], d_upper=[0.1], x0_lower=[1.0], x0_upper=[1.1])
    interval = lpvbox.System.interval(A_lower=[[-1.5]], A_upper=[[-0.5]], **box)
    affine = lpvbox.System.affine(A=[[0.0]], terms=[("theta", 0.5, 1.5, [[-1.0]])],
                                  A0=[[-1.5]], **box)
    assert interval.form == "interval" and affine.form == "affine"
    for system in (interval, affine):
        p = lpvbox.predict(system, dt=0.01, horizon=3.0)
        np.testing.assert_allclose(p.lower, reference.lower, rtol=0, atol=1e-14)
        np.testing.assert_allclose(p.upper, reference.upper, rtol=0, atol=1e-14)


def test_load_model_and_system_defaults():
    system = lpvbox.load_model(MODELS / "motivating-example.json")
    assert system.name == "motivating-example" and system.state_names == ["x"]
    assert system.dt == 0.01 and system.horizon == 10.0
    p = lpvbox.predict(system)  # the model's dt and horizon
    assert p.t.shape == (1001,) and p.t[-1] == pytest.approx(10.0)
    system.horizon = 1.0
    assert lpvbox.predict(system).steps == 100


def test_time_varying_input_bounds():
    system = motivating_system(d_lower=[[-0.1], [-0.2]], d_upper=[[0.1], [0.2]],
                               input_times=[0.0, 1.0])
    p = lpvbox.predict(system, dt=0.01, horizon=2.0)
    constant = lpvbox.predict(motivating_system(), dt=0.01, horizon=2.0)
    assert (p.upper[-1] > constant.upper[-1]).all()


def test_results_view_the_prediction_without_copies():
    p = lpvbox.predict(lpvbox.motivating_example(), dt=0.01, horizon=1.0)
    lower = p.lower
    assert lower.shape == (101, 1) and lower.dtype == np.float64
    assert lower.flags["C_CONTIGUOUS"] and not lower.flags["WRITEABLE"]
    # Two views of the same storage, and the array keeps the result alive.
    assert np.shares_memory(lower, p.lower)
    assert lower.base is not None
    upper = p.upper
    del p
    assert upper[0, 0] == pytest.approx(1.1)


def test_bad_shapes_raise_value_error_naming_the_quantity():
    with pytest.raises(ValueError, match="x0"):
        motivating_system(x0_lower=[1.0, 2.0])
    with pytest.raises(ValueError, match="d_lower, d_upper: expected both or neither"):
        motivating_system(d_upper=None)
    with pytest.raises(ValueError, match="method: expected one of novel, naive, subdivision"):
        lpvbox.predict(motivating_system(), method="exact")
    with pytest.raises(ValueError):
        lpvbox.predict(motivating_system(), dt=-1.0)
    with pytest.raises(ValueError, match="nonexistent.json"):
        lpvbox.load_model(MODELS / "nonexistent.json")


def test_numerical_error_is_a_runtime_error():
    assert issubclass(lpvbox.NumericalError, RuntimeError)
    # A defective, non-Metzler A0 whose direct split is unstable: no change of coordinates.
    with pytest.raises(lpvbox.NumericalError):
        lpvbox.transform(np.array([[1.0, -1.0], [0.0, 1.0]]))


def test_transform_of_a_system_and_of_a_matrix():
    system = lpvbox.load_model(MODELS / "complex-eigenvalues.json")
    t = lpvbox.transform(system)
    assert t.method == lpvbox.transform(system.A0).method
    assert t.S.shape == t.S_inverse.shape == system.A0.shape
    np.testing.assert_allclose(t.S_inverse @ system.A0 @ t.S, t.transformed_A0, atol=1e-12)
    np.testing.assert_allclose(t.metzler_part - t.remainder, t.transformed_A0, atol=1e-12)
    assert t.rationale
    assert lpvbox.predict(system).transform.method == t.method
    assert lpvbox.predict(system, method="naive").transform is None


def test_rotating_transform_reports_what_turns():
    # -1 +- 3i: no static basis is stable (a + |b| = 2), the rotating one is; with
    # time_varying=False the least unstable static one, as before issue 18.
    A0 = np.array([[-1.0, 3.0], [-3.0, -1.0]])
    t = lpvbox.transform(A0)
    assert t.method == "rotating" and t.is_time_varying
    assert t.frequencies == pytest.approx([3.0], abs=1e-12)
    assert t.blocks[0]["size"] == 2 and t.blocks[0]["real_part"] == pytest.approx(-1.0, abs=1e-12)
    assert t.symmetric_mode_abscissa == pytest.approx(-1.0, abs=1e-12)
    static = lpvbox.transform(A0, time_varying=False)
    assert static.method == "real-jordan" and not static.is_time_varying
    assert static.frequencies == []


@pytest.mark.skipif("LPVBOX_CLI" not in os.environ, reason="LPVBOX_CLI not set (ctest sets it)")
def test_messages_match_the_command_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "lpvbox/2"}')
    cases = [
        ([str(bad)], lambda: lpvbox.load_model(bad)),
    ]
    for arguments, call in cases:
        cli = subprocess.run([os.environ["LPVBOX_CLI"], "predict", *arguments],
                             capture_output=True, text=True, check=False)
        assert cli.returncode == 2
        with pytest.raises(ValueError) as error:
            call()
        assert cli.stderr.strip() == f"lpvbox: error: {error.value}"


def test_certify_the_motivating_example():
    result = lpvbox.certify(lpvbox.motivating_example())
    assert result.feasible, result.diagnosis
    assert result.status in ("optimal", "reduced_accuracy") and result.margin > 1e-6
    assert result.check["passes"] and result.check["max_eig_upsilon"] < 0
    assert sorted(result.certificate) == sorted(
        ["P", "Q", "Q_plus", "Q_minus", "Z_plus", "Z_minus", "Psi_plus", "Psi_minus", "Psi",
         "Gamma"])
    assert result.certificate["P"].shape == (2,) and (result.certificate["P"] > 0).all()
    assert result.linear.shape == result.R_plus.shape == result.R_minus.shape == (2, 2)
    assert result.transform.method == "identity"


@pytest.mark.skipif("LPVBOX_CLI" not in os.environ, reason="LPVBOX_CLI not set (ctest sets it)")
def test_certify_agrees_with_the_command_line():
    for model in ("motivating-example.json", "complex-eigenvalues.json"):
        cli = subprocess.run([os.environ["LPVBOX_CLI"], "certify", str(MODELS / model)],
                             capture_output=True, text=True, check=False)
        result = lpvbox.certify(lpvbox.load_model(MODELS / model))
        assert cli.returncode == (0 if result.feasible else 1), (model, cli.stderr)
        assert json.loads(cli.stdout)["feasible"] == result.feasible


def load_generator():
    spec = importlib.util.spec_from_file_location(
        "generate_docstrings", SOURCE_DIR / "python" / "tools" / "generate_docstrings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_docstrings_follow_the_cpp_headers():
    texts = load_generator().extract_all(SOURCE_DIR / "include")
    documented = {
        "predict": lpvbox.predict, "method_novel": lpvbox.predict, "method_naive": lpvbox.predict,
        "integrator_euler": lpvbox.predict, "option_dt": lpvbox.predict,
        "option_horizon": lpvbox.predict, "polytopic_predictor": lpvbox.predict,
        "naive_predictor": lpvbox.predict, "system": lpvbox.System,
        "dynamics_polytope": lpvbox.System.__init__, "dynamics_affine": lpvbox.System.affine,
        "dynamics_interval": lpvbox.System.interval, "transform": lpvbox.transform,
        "transform_result": lpvbox.Transform, "prediction": lpvbox.Prediction,
        "read_model_file": lpvbox.load_model, "parse_model": lpvbox.parse_model,
        "motivating_example": lpvbox.motivating_example,
        "numerical_error": lpvbox.NumericalError, "certify": lpvbox.certify,
        "certification_result": lpvbox.Certification,
    }
    for name, target in documented.items():
        assert texts[name] in target.__doc__, name


def test_help_of_predict_shows_the_math_and_the_units():
    text = lpvbox.predict.__doc__
    for needle in ("IP_main", "IP_direct", "Lemma 1", "seconds", "[s]", "S^{-1}(x - x_c)",
                   "d(x_lo)/dt = Mx_lo - Nx_hi", "d(x_hi)/dt", "guaranteed", "max-lemma1"):
        assert needle in text, needle
