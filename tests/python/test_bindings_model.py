"""The model through the bindings: M(q) and F(q, qd) against a sympy derivation written here
from the body positions (independent of tools/derive_model.py), energies, poses, modes and the
equilibrium manifold."""

import math
import pickle

import numpy as np
import pytest
import sympy as sp

import switchblade as sb

P = sb.Params()
RNG = np.random.default_rng(20261213)


def _derivation():
    """T, V from the positions of Fig. 2 (see crates/sb-model/src/kinematics.rs), then
    M = d²T/dqd², F = Mdot qd - dT/dq + dV/dq, lambdified over (params, q, qd)."""
    w, phi, alpha, theta = sp.symbols("w phi alpha theta")
    wd, phid, alphad, thetad = sp.symbols("wd phid alphad thetad")
    names = ["m_C", "m_T", "m_S", "L_C", "L_T", "r", "rho", "J_SM", "J_TM", "J_C", "J_T", "J_S", "g"]
    m_c, m_t, m_s, l_c, l_t, r, rho, j_sm, j_tm, j_c, j_t, j_s, g = sp.symbols(names)
    q = sp.Matrix([w, phi, alpha, theta])
    qd = sp.Matrix([wd, phid, alphad, thetad])
    n = sp.Matrix([-sp.cos(alpha), sp.sin(alpha)])
    d = sp.Matrix([sp.sin(alpha), sp.cos(alpha)])
    p_s = (r + rho) * n - w * d
    p_t = p_s + l_t * d
    p_c = p_s + l_c * sp.Matrix([sp.sin(theta), sp.cos(theta)])
    vel = lambda p: p.jacobian(q) * qd  # noqa: E731
    v_s, v_t, v_c = vel(p_s), vel(p_t), vel(p_c)
    kinetic = sp.Rational(1, 2) * (
        m_s * v_s.dot(v_s)
        + m_t * v_t.dot(v_t)
        + m_c * v_c.dot(v_c)
        + j_s * phid**2
        + j_t * alphad**2
        + j_c * thetad**2
        + j_sm * (phid - thetad) ** 2
        + j_tm * (alphad - thetad) ** 2
    )
    potential = g * (m_s * p_s[1] + m_t * p_t[1] + m_c * p_c[1])
    mass = sp.hessian(kinetic, qd)
    mass_dot = sum((mass.diff(q[k]) * qd[k] for k in range(4)), sp.zeros(4, 4))
    grad = lambda f: sp.Matrix([f]).jacobian(q).T  # noqa: E731
    bias = mass_dot * qd - grad(kinetic) + grad(potential)
    args = (sp.Matrix([m_c, m_t, m_s, l_c, l_t, r, rho, j_sm, j_tm, j_c, j_t, j_s, g]), q, qd)
    m_fn = sp.lambdify(args, mass, "numpy")
    f_fn = sp.lambdify(args, bias, "numpy")
    return names, m_fn, f_fn


NAMES, M_FN, F_FN = _derivation()


def _pvec(params):
    return np.array([getattr(params, n) for n in NAMES])


def _random_state():
    q = np.array([RNG.uniform(-0.05, 0.3), RNG.uniform(-3, 3), RNG.uniform(0.2, 2.9), RNG.uniform(-1.5, 2.5)])
    qd = RNG.normal(size=4) * np.array([0.2, 3.0, 1.0, 1.0])
    return q, qd


@pytest.mark.parametrize("params", [P, sb.Params(m_C=4.2, L_C=0.15, rho=0.0, J_TM=0.5)])
def test_mass_matrix_matches_the_sympy_derivation(params):
    for _ in range(25):
        q, qd = _random_state()
        expected = np.array(M_FN(_pvec(params), q, qd), dtype=float)
        got = sb.mass_matrix(params, q)
        assert got.shape == (4, 4) and got.dtype == np.float64
        assert np.max(np.abs(got - expected)) <= 1e-13 * np.max(np.abs(expected))
        assert np.array_equal(got, got.T)
        assert np.linalg.eigvalsh(got).min() > 0


def test_bias_vector_matches_the_sympy_lagrangian():
    for _ in range(25):
        q, qd = _random_state()
        expected = np.array(F_FN(_pvec(P), q, qd), dtype=float).ravel()
        got = sb.bias_vector(P, q, qd)
        assert got.shape == (4,)
        assert np.max(np.abs(got - expected)) <= 1e-12 * max(1.0, np.max(np.abs(expected)))


def test_kinetic_energy_is_the_quadratic_form_of_m():
    for _ in range(10):
        q, qd = _random_state()
        assert sb.kinetic_energy(P, q, qd) == pytest.approx(0.5 * qd @ sb.mass_matrix(P, q) @ qd, rel=1e-13)


def test_lists_and_integer_arrays_are_accepted():
    q = [0, 0, 1, 1]
    assert np.array_equal(sb.mass_matrix(P, q), sb.mass_matrix(P, np.array(q, dtype=float)))
    assert np.array_equal(sb.mass_matrix(P, np.array(q)), sb.mass_matrix(P, np.array(q, dtype=float)))


def test_params_defaults_are_table_i_and_overrides_are_validated():
    assert P.m_C == 3.662 and P.L_T == 0.126 and P.sigma_S == 4.127 and P.g == 9.81
    assert P.tread_length == pytest.approx(2 * P.L_T)
    assert P.m == pytest.approx(5.580, abs=1e-12)
    assert P.normal_force == "paper"
    p2 = sb.Params(m_C=4.0, normal_force="static")
    assert p2.m_C == 4.0 and p2.normal_force == "static" and p2 != P
    assert p2 == sb.Params(**p2.to_dict())
    assert pickle.loads(pickle.dumps(p2)) == p2
    assert P.replace(L_C=0.2).L_C == 0.2 and P.L_C == 0.122
    assert repr(sb.Params(rho=0.0)) == "Params(rho=0.0)"
    for name in sb.Params.names():
        assert getattr(P, name) == P.to_dict()[name]


def test_pose_puts_the_com_over_the_contact_at_equilibrium():
    for alpha in np.radians([100.0, 120.0, 150.0]):
        lo, hi = sb.feasible_w_range(P, alpha)
        for w in np.linspace(lo, hi, 4):
            eq = sb.equilibrium_at_w(P, w, alpha)
            pose = sb.pose(P, eq.q)
            assert abs(pose["com"][0] - pose["contact"][0]) < 1e-12
            assert sb.com_offset(P, eq.q) == pytest.approx(0.0, abs=1e-12)
            assert np.linalg.norm(pose["contact"]) == pytest.approx(P.rho)
            assert np.linalg.norm(pose["tread_end"] - pose["tread_start"]) == pytest.approx(P.tread_length)
            assert sb.no_slip_residual(P, eq.q) == pytest.approx(0.0, abs=1e-15)


def test_equilibrium_feedforward_is_eqs_15_and_16():
    eq = sb.equilibrium(P, -1.0, math.radians(150))
    m = P.m
    assert eq.u1 == pytest.approx(-m * P.g * P.r * math.cos(eq.alpha) / P.sigma_S, rel=1e-14)
    assert eq.u2 == pytest.approx(P.g * (P.m_T * P.L_T - m * eq.w) * math.sin(eq.alpha) / P.sigma_T, rel=1e-14)
    assert eq.phi == -1.0 and eq.w == pytest.approx(sb.tread_position(P, -1.0, eq.alpha))
    np.testing.assert_array_equal(eq.x, [eq.phi, eq.alpha, eq.theta, 0, 0, 0])
    h = sb.horizontal_equilibrium(P)
    assert h.alpha == h.theta == math.pi / 2 and h.u1 == 0.0


def test_static_equilibrium_is_at_rest_in_mode_ns():
    eq = sb.horizontal_equilibrium(P)
    out = sb.projected_dynamics(P, "NS", eq.q, np.zeros(4), eq.u, law="off")
    assert np.max(np.abs(out["qdd"])) < 1e-12
    r = sb.reduced_dynamics(P, eq.x, law="off")
    assert np.max(np.abs(r["f_l"] + r["gamma"] @ eq.u)) < 1e-12


def test_projected_accelerations_respect_each_modes_constraints():
    q, qd = _random_state()
    u = np.array([0.3, -0.2])
    acc = sb.projected_accelerations(P, q, qd, u)
    assert set(acc) == {"NS", "T", "C", "TC"}
    rows = {"no_slip": np.array([1, P.r, -P.r_rho, 0]), "tread": np.array([0, 1, -1, 0]), "chassis": np.array([0, 0, 1, -1])}
    for mode, active in (("NS", ["no_slip"]), ("T", ["no_slip", "tread"]), ("C", ["no_slip", "chassis"]),
                         ("TC", ["no_slip", "tread", "chassis"])):
        for row in active:
            assert abs(rows[row] @ acc[mode]) < 1e-9
        basis = sb.null_space_basis(P, mode)
        assert basis.shape == (4, {"NS": 3, "T": 2, "C": 2, "TC": 1}[mode])
        # Same dynamics with the paper's normalised basis (eq 9).
        paper = sb.projected_dynamics(P, mode, q, qd, u, normalised=True)["qdd"]
        np.testing.assert_allclose(paper, acc[mode], rtol=1e-10, atol=1e-10)


def test_full_state_and_input_matrix():
    x = np.array([0.1, 1.2, 0.9, 0.3, -0.2, 0.5])
    q, qd = sb.full_state(P, x)
    assert q[0] == pytest.approx(sb.tread_position(P, x[0], x[1]))
    assert qd[0] == pytest.approx(-P.r * x[3] + P.r_rho * x[4])
    np.testing.assert_array_equal(sb.input_matrix(), [[0, 0], [-1, 0], [0, -1], [1, 1]])
