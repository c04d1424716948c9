"""The design path through the bindings: c2d against SciPy's expm of the Van Loan block, dlqr
against python-control and SciPy's DARE with the cross term, the full design against the
committed reference fixture, the gain schedule, and thread safety."""

import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import control
import numpy as np
import pytest
import scipy.linalg

import switchblade as sb

P = sb.Params()
FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
HORIZONTAL = sb.horizontal_equilibrium(P)


def rel(a, b):
    """max |a - b| / max |b|."""
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(np.asarray(b)))


def same_spectrum(a, b, tol):
    a, b = list(a), list(b)
    assert len(a) == len(b)
    for z in a:
        i = int(np.argmin([abs(z - y) for y in b]))
        assert abs(z - b[i]) <= tol, (z, b[i])
        b.pop(i)


def van_loan(a, b, qc, rc, h):
    """The block exponential of section III-E, with scipy.linalg.expm."""
    n, m = b.shape
    at = np.zeros((n + m, n + m))
    at[:n, :n], at[:n, n:] = a, b
    qt = np.zeros((n + m, n + m))
    qt[:n, :n] = qc
    big = np.block([[-at.T, qt], [np.zeros_like(at), at]]) * h
    e = scipy.linalg.expm(big)
    e22, e12 = e[n + m :, n + m :], e[: n + m, n + m :]
    w = e22.T @ e12
    return e22[:n, :n], e22[:n, n:], w[:n, :n], w[n:, n:] + rc * h, w[:n, n:]


def random_stable_system(rng, n):
    a = rng.normal(size=(n, n)) * 0.8
    b = rng.normal(size=(n, 2))
    return a, b


def test_c2d_matches_scipy_expm_of_the_block_matrix():
    rng = np.random.default_rng(1)
    a_lin, b_lin = sb.linearize(P, equilibrium=HORIZONTAL)
    cases = [sb.augment(a_lin, b_lin) + sb.bryson_weights() + (0.01,)]
    for _ in range(3):
        a, b = random_stable_system(rng, 8)
        m = rng.normal(size=(8, 8))
        cases.append((a, b, m @ m.T, np.diag(rng.uniform(0.5, 2.0, 2)), float(rng.uniform(0.005, 0.05))))
    for a, b, qc, rc, h in cases:
        got = sb.c2d(a, b, qc, rc, h)
        want = van_loan(a, b, qc, rc, h)
        for name, g, w in zip("F G Qd Rd Nd".split(), got, want):
            assert g.shape == w.shape, name
            assert rel(g, w) <= 1e-10, (name, rel(g, w))
        # The zero-order hold itself: [F G; 0 I] = expm([A B; 0 0] h).
        blk = scipy.linalg.expm(np.block([[a, b], [np.zeros((2, 10))]]) * h)
        assert rel(got[0], blk[:8, :8]) <= 1e-10 and rel(got[1], blk[:8, 8:]) <= 1e-10


def dlqr_cases():
    d = sb.design(P, equilibrium=HORIZONTAL)
    yield "design 8", d.F, d.G, d.Qd, d.Rd, d.Nd
    rng = np.random.default_rng(7)
    # Six states: the reduced plant without integrators, discretized by SciPy.
    a, b = d.A, d.B
    blk = scipy.linalg.expm(np.block([[a, b], [np.zeros((2, 8))]]) * 0.01)
    f6, g6 = blk[:6, :6], blk[:6, 6:]
    q6 = np.diag(1.0 / np.array([1 / 8, 1 / 8, 1 / 8, math.pi, 3.5, 3.5]) ** 2)
    r2 = np.diag([1 / 0.4**2, 1 / 0.25**2])
    yield "reduced 6", f6, g6, q6, r2, np.zeros((6, 2))
    for n in (6, 8):
        a, b = random_stable_system(rng, n)
        f = scipy.linalg.expm(a * 0.05)
        g = b * 0.05
        l = rng.normal(size=(n + 2, n + 2))
        w = l @ l.T + 0.5 * np.eye(n + 2)  # [Q N; N' R] positive definite
        yield f"random {n}", f, g, w[:n, :n], w[n:, n:], w[:n, n:]


@pytest.mark.parametrize("case", list(dlqr_cases()), ids=lambda c: c[0])
def test_dlqr_matches_python_control_and_scipy(case):
    _, f, g, q, r, n = case
    k, s, e = sb.dlqr(f, g, q, r, n)
    k_ctl, s_ctl, e_ctl = control.dlqr(f, g, q, r, n)
    assert k.shape == k_ctl.shape and s.shape == s_ctl.shape and e.dtype == np.complex128
    assert rel(k, k_ctl) <= 1e-8
    assert rel(s, s_ctl) <= 1e-8
    same_spectrum(e, e_ctl, 1e-8)
    p = scipy.linalg.solve_discrete_are(f, g, q, r, s=n)
    k_scipy = np.linalg.solve(r + g.T @ p @ g, g.T @ p @ f + n.T)
    assert rel(k, k_scipy) <= 1e-8 and rel(s, p) <= 1e-8
    assert np.max(np.abs(e)) < 1.0
    # The plain recursion agrees with the doubling (looser: it converges linearly).
    k_rec, _, _ = sb.dlqr(f, g, q, r, n, method="recursion")
    assert rel(k_rec, k) <= 1e-6


def test_dlqr_without_cross_term_equals_zero_cross_term():
    d = sb.design(P, equilibrium=HORIZONTAL)
    k0, _, _ = sb.dlqr(d.F, d.G, d.Qd, d.Rd)
    k1, _, _ = sb.dlqr(d.F, d.G, d.Qd, d.Rd, np.zeros((8, 2)))
    np.testing.assert_array_equal(k0, k1)


@pytest.mark.parametrize("variant", ["consistent", "paper"])
def test_design_reproduces_the_reference_fixture(variant):
    ref = json.loads((FIXTURES / "design_reference.json").read_text())
    tag = variant.upper()
    d = sb.design(P, equilibrium=HORIZONTAL, variant=variant)
    assert rel(d.A, ref[f"A_{tag}"]) <= 1e-7
    assert rel(d.B, ref[f"B_{tag}"]) <= 1e-9
    for attr, key in (("F", "F"), ("G", "G"), ("Qd", "QD"), ("Rd", "RD"), ("Nd", "ND"), ("P", "P")):
        assert rel(getattr(d, attr), ref[f"{key}_{tag}"]) <= 1e-6, attr
    assert rel(d.K_lqr, ref[f"K_{tag}"]) <= 1e-6
    np.testing.assert_array_equal(d.K, -d.K_lqr)
    np.testing.assert_allclose(np.sort(np.abs(d.closed_loop_eigenvalues)), np.sort(ref[f"EIG_ABS_{tag}"]), rtol=1e-6)
    assert d.spectral_radius == pytest.approx(np.max(np.abs(d.closed_loop_eigenvalues)), rel=1e-12)
    assert d.dare_residual < 1e-10 and d.h == 0.01


def test_design_by_phi_alpha_equals_design_by_equilibrium():
    alpha = math.radians(120)
    phi = sb.equilibrium_at_w(P, 0.05, alpha).phi
    eq = sb.equilibrium(P, phi, alpha)
    a = sb.design(P, phi, alpha)
    b = sb.design(P, equilibrium=eq)
    np.testing.assert_array_equal(a.K, b.K)
    a_lin, b_lin = sb.linearize(P, phi, alpha)
    np.testing.assert_array_equal(a_lin, a.A)
    np.testing.assert_array_equal(b_lin, a.B)
    qc, rc = sb.bryson_weights()
    np.testing.assert_array_equal(qc, a.Qc)
    np.testing.assert_array_equal(rc, a.Rc)
    aa, bb = sb.augment(a.A, a.B)
    np.testing.assert_array_equal(aa, a.A_aug)
    # Keywords as the stub (and python-control) spell them.
    aa_kw, _ = sb.augment(A=a.A, B=a.B)
    np.testing.assert_array_equal(aa_kw, aa)
    np.testing.assert_array_equal(aa[6:, :6], sb.integral_output())


def test_r_scale_scales_rc():
    a = sb.design(P, equilibrium=HORIZONTAL, r_scale=4.0)
    np.testing.assert_allclose(a.Rc, 4.0 * sb.bryson_weights()[1], rtol=1e-15)
    assert np.linalg.norm(a.K) < np.linalg.norm(sb.design(P, equilibrium=HORIZONTAL).K)


def test_schedule_keeps_the_gain_norm_and_interpolates():
    alpha = math.radians(150)
    s = sb.schedule(P, alpha, norm="constant")
    assert len(s) == 5 and s.K.shape == (5, 2, 8) and s.phi.shape == (5,)
    assert np.all(np.diff(s.phi) > 0)
    norms = np.linalg.norm(s.K, axis=(1, 2))
    np.testing.assert_allclose(norms, norms[2], rtol=1e-8)
    phi_s, phi_f = sb.climb_phi_range(P, alpha)
    assert sorted([phi_s, phi_f]) == pytest.approx([s.phi[0], s.phi[-1]])
    for i in range(5):
        np.testing.assert_allclose(s.gain_at(s.phi[i]), s.K[i], rtol=0, atol=1e-15)
    mid = 0.5 * (s.phi[1] + s.phi[2])
    np.testing.assert_allclose(s.gain_at(mid), 0.5 * (s.K[1] + s.K[2]), rtol=1e-12)
    np.testing.assert_array_equal(s.gain_at(s.phi[0] - 1), s.K[0])
    assert [d.equilibrium.alpha for d in s.designs] == [alpha] * 5
    fixed = sb.schedule(P, alpha, norm="none", points=3)
    assert len(fixed) == 3
    # The default is the scenarios' rule: the same weights everywhere (no norm scaling).
    default = sb.schedule(P, alpha, points=3)
    np.testing.assert_array_equal(default.K, fixed.K)
    assert np.ptp(np.linalg.norm(default.K, axis=(1, 2))) > 1.0


def test_climb_reference_follows_the_manifold():
    alpha = math.radians(150)
    t = np.linspace(0, 10, 11)
    x, u = sb.climb_reference(P, alpha, t, 10.0)
    assert x.shape == (11, 6) and u.shape == (11, 2)
    start = sb.equilibrium_at_w(P, 0.0, alpha)
    end = sb.equilibrium_at_w(P, P.tread_length, alpha)
    np.testing.assert_allclose(x[0], start.x, atol=1e-12)
    np.testing.assert_allclose(x[-1], end.x, atol=1e-12)
    np.testing.assert_allclose(u[-1], end.u, atol=1e-12)


def test_designs_from_a_thread_pool_equal_serial_designs():
    alphas = np.radians(np.linspace(95, 155, 8))
    eqs = [sb.equilibrium_at_w(P, 0.05, a) for a in alphas]
    serial = [sb.design(P, equilibrium=e).K for e in eqs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda e: sb.design(P, equilibrium=e).K, eqs))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)


def test_the_readme_example_runs():
    readme = Path(__file__).resolve().parents[2] / "crates" / "sb-py" / "README.md"
    text = readme.read_text()
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    namespace = {}
    exec(compile(code, str(readme), "exec"), namespace)  # noqa: S102 - our own documentation
    np.testing.assert_allclose(namespace["d"].K, -namespace["K"], rtol=1e-12)
