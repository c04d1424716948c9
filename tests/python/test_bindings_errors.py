"""Bad inputs raise the right exception with the Rust message; nothing panics."""

import math

import numpy as np
import pytest

import switchblade as sb

P = sb.Params()


def test_negative_mass_is_a_value_error_with_the_rust_message():
    with pytest.raises(ValueError, match=r"^mass m_C must be positive, got -1 kg$") as info:
        sb.Params(m_C=-1.0)
    assert isinstance(info.value, sb.ParamError)
    with pytest.raises(sb.ParamError, match="inertia J_S must be positive"):
        P.replace(J_S=0.0)


def test_nan_parameter_is_a_value_error():
    with pytest.raises(ValueError, match=r"^parameter L_T must be finite, got NaN$"):
        sb.Params(L_T=float("nan"))
    with pytest.raises(sb.ParamError, match="parameter g must be finite, got inf"):
        sb.Params(g=math.inf)


def test_unknown_or_non_numeric_parameter_is_a_type_error():
    with pytest.raises(TypeError, match="unknown parameter name 'm_X'"):
        sb.Params(m_X=1.0)
    with pytest.raises(TypeError, match="parameter m_C must be a real number, got str"):
        sb.Params(m_C="heavy")
    with pytest.raises(TypeError, match="got bool"):
        sb.Params(rho=True)
    with pytest.raises(ValueError, match="normal_force must be"):
        sb.Params(normal_force="dynamic")


@pytest.mark.parametrize("bad, shape", [(np.zeros(3), "(3,)"), (np.zeros((4, 1)), "(4, 1)"), (np.zeros((2, 2)), "(2, 2)")])
def test_wrong_array_shape_is_a_type_error(bad, shape):
    with pytest.raises(TypeError) as info:
        sb.mass_matrix(P, bad)
    assert str(info.value) == f"q must have shape (4,), got {shape}"


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError):
        sb.mass_matrix("not params", np.zeros(4))
    with pytest.raises(TypeError, match="qd must be an array of real numbers"):
        sb.bias_vector(P, np.zeros(4), "abcd")
    with pytest.raises(TypeError):
        sb.equilibrium(P, "phi", 1.0)
    with pytest.raises(TypeError, match=r"A must have shape \(8, 8\), got \(6, 6\)"):
        sb.c2d(np.eye(6), np.zeros((8, 2)), np.eye(8), np.eye(2), 0.01)


def test_dlqr_shape_errors_name_the_shape():
    with pytest.raises(TypeError, match=r"A must have shape \(5, 5\), got \(5, 4\)"):
        sb.dlqr(np.eye(5, 4), np.zeros((5, 2)), np.eye(5), np.eye(2))
    with pytest.raises(TypeError, match=r"R must have shape \(3, 3\), got \(2, 2\)"):
        sb.dlqr(np.eye(6), np.zeros((6, 3)), np.eye(6), np.eye(2))
    with pytest.raises(TypeError, match=r"N must have shape \(8, 2\)"):
        sb.dlqr(np.eye(8), np.zeros((8, 2)), np.eye(8), np.eye(2), np.zeros((6, 2)))


def test_design_errors_are_value_errors_with_the_rust_message():
    with pytest.raises(sb.DesignError, match=r"^R must be symmetric positive definite$"):
        sb.dlqr(np.eye(8), np.ones((8, 2)), np.eye(8), -np.eye(2))
    with pytest.raises(ValueError, match=r"^invalid design setting: sample time h must be positive and finite$"):
        sb.design(P, equilibrium=sb.horizontal_equilibrium(P), h=-0.01)
    with pytest.raises(sb.DesignError, match="Bryson excursions must be positive"):
        sb.bryson_weights(input_excursions=[0.0, 1.0])
    with pytest.raises(ValueError, match="c2d needs a positive, finite h"):
        sb.c2d(np.eye(8), np.zeros((8, 2)), np.eye(8), np.eye(2), 0.0)
    with pytest.raises(sb.DesignError, match="Riccati iteration did not converge in 3 iterations"):
        d = sb.design(P, equilibrium=sb.horizontal_equilibrium(P))
        sb.dlqr(d.F, d.G, d.Qd, d.Rd, d.Nd, max_iterations=3)
    with pytest.raises(TypeError, match="give either phi and alpha, or equilibrium="):
        sb.design(P, 0.0)
    with pytest.raises(ValueError, match="variant must be"):
        sb.linearize(P, 0.0, 2.0, variant="exact")


def test_unreachable_equilibrium_is_an_equilibrium_error():
    with pytest.raises(sb.EquilibriumError, match=r"^no equilibrium: the arcsin argument of eq \(17\) is .*, outside \[-1, 1\]$"):
        sb.equilibrium_at_w(P, 0.25, math.radians(100))
    with pytest.raises(ValueError, match="equilibrium inputs must be finite"):
        sb.equilibrium(P, float("nan"), 1.0)
    with pytest.raises(sb.EquilibriumError, match="trajectory point w\\* = .* m is infeasible"):
        sb.schedule(P, math.radians(100))


def test_estimator_and_compensator_errors():
    with pytest.raises(sb.ConfigError, match="friction compensator parameter a_S must be finite, a >= 0 and b > 0"):
        sb.FrictionCompensator(a_S=-0.1)
    with pytest.raises(sb.ConfigError, match="`cutoff` must be finite and > 0"):
        sb.LowPass(0.0, 0.01)
    with pytest.raises(sb.ConfigError, match="`cpr` must be finite and > 0"):
        sb.EncoderEstimator(cpr=0)
    enc = sb.EncoderEstimator()
    enc.push_edge("A", True, 100)
    with pytest.raises(sb.EdgeError, match=r"^edge tick 50 is before the previous edge at 100$"):
        enc.push_edge("B", True, 50)
    with pytest.raises(ValueError, match="kind must be one of"):
        sb.EncoderEstimator("magic")
    with pytest.raises(TypeError, match="u_tilde must have shape"):
        sb.FrictionCompensator().compensate(np.zeros(3), 1.0)
