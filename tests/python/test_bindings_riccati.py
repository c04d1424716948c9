"""dlqr, dare and dlqe at any size against python-control (random stabilizable systems of 1-12
states and 1-4 inputs, to 1e-8), and each named error raised for its cause."""

import control
import numpy as np
import pytest

import switchblade as sb


def rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(1.0, np.max(np.abs(b)))


def same_spectrum(e, ec, tol):
    e, ec = np.sort_complex(np.asarray(e)), np.sort_complex(np.asarray(ec))
    assert np.max(np.abs(e - ec)) < tol


def problem(rng, n, m):
    a = rng.normal(size=(n, n))
    a *= 1.2 / np.max(np.abs(np.linalg.eigvals(a)))  # unstable: the design must stabilize it
    b = rng.normal(size=(n, m))
    h = rng.normal(size=(n, n))
    q = h.T @ h + 0.1 * np.eye(n)
    k = rng.normal(size=(m, m))
    r = k.T @ k + np.eye(m)
    s = 0.05 * rng.normal(size=(n, m))
    return a, b, q, r, s


@pytest.mark.parametrize("n", range(1, 13))
def test_dlqr_and_dare_match_python_control_at_every_size(n):
    rng = np.random.default_rng(100 + n)
    for m in range(1, 5):
        a, b, q, r, s = problem(rng, n, m)
        K, S, E = sb.dlqr(a, b, q, r, s)
        Kc, Sc, Ec = control.dlqr(a, b, q, r, s)
        assert rel(K, Kc) < 1e-8 and rel(S, Sc) < 1e-8, (n, m)
        same_spectrum(E, Ec, 1e-8)
        X, L, G = sb.dare(a, b, q, r, s)
        Xc, Lc, Gc = control.dare(a, b, q, r, s)
        assert rel(X, Xc) < 1e-8 and rel(G, Gc) < 1e-8, (n, m)
        same_spectrum(L, Lc, 1e-8)


@pytest.mark.parametrize("n, nw, ny", [(1, 1, 1), (9, 3, 2), (12, 4, 4), (10, 10, 9)])
def test_dlqe_matches_python_control_beyond_eight_states(n, nw, ny):
    rng = np.random.default_rng(n * 100 + ny)
    a = rng.normal(size=(n, n))
    a *= 1.1 / np.max(np.abs(np.linalg.eigvals(a)))
    g = rng.normal(size=(n, nw))
    c = rng.normal(size=(ny, n))
    qn = np.eye(nw)
    mm = rng.normal(size=(ny, ny))
    rn = mm @ mm.T + ny * np.eye(ny)
    L, P, E = sb.dlqe(a, g, c, qn, rn)
    Lc, Pc, Ec = control.dlqe(a, g, c, qn, rn)
    assert rel(L, Lc) < 1e-8 and rel(P, Pc) < 1e-8
    same_spectrum(E, Ec, 1e-8)


def test_each_cause_has_its_error():
    a = np.diag([2.0, 0.5])
    b = np.array([[1.0], [1.0]])
    eye = np.eye
    five = problem(np.random.default_rng(5), 5, 2)
    cases = [
        (lambda: sb.dlqr(np.zeros((2, 3)), b, eye(2), eye(1)), TypeError, r"A must have shape \(2, 2\), got \(2, 3\)"),
        (lambda: sb.dlqr(a, np.zeros((3, 1)), eye(2), eye(1)), TypeError, r"B must have shape \(2, 1\), got \(3, 1\)"),
        (lambda: sb.dlqr(a, b, eye(2), eye(2)), TypeError, r"R must have shape \(1, 1\), got \(2, 2\)"),
        (lambda: sb.dlqr(a, b, np.diag([1.0, np.nan]), eye(1)), sb.DesignError, "Q has a NaN or infinite entry"),
        (lambda: sb.dlqr(a, b, eye(2), -eye(1)), sb.DesignError, "R must be symmetric positive definite"),
        (lambda: sb.dlqr(a, b, np.diag([1.0, -0.5]), eye(1)), sb.DesignError, "positive semidefinite"),
        (lambda: sb.dlqr(a, np.array([[0.0], [1.0]]), eye(2), eye(1)), sb.DesignError, r"\(A, B\) is not stabilizable: the eigenvalue 2\.0+"),
        (lambda: sb.dlqr(a, b, np.diag([0.0, 1.0]), eye(1)), sb.DesignError, r"\(Q, A\) is not detectable"),
        (lambda: sb.dare(a, b, eye(2), eye(1), E=2 * eye(2)), sb.DesignError, "generalized DARE is not supported"),
        (lambda: sb.dlqe(a, eye(2), np.array([[0.0, 1.0]]), eye(2), eye(1)), sb.DesignError, r"\(C, A\) is not detectable"),
        (lambda: sb.dlqe(a, np.array([[0.0], [1.0]]), np.array([[1.0, 1.0]]), eye(1), eye(1)), sb.DesignError, "does not excite"),
        (lambda: sb.dlqr(*five[:4], method="recursion"), sb.DesignError, "method 'recursion' is available for 6 or 8 states"),
    ]
    for call, kind, message in cases:
        with pytest.raises(kind, match=message):
            call()
    # DesignError is a ValueError: python-control users catch it as such.
    assert issubclass(sb.DesignError, ValueError)
