"""dlqe against python-control's dlqe (same (L, P, E), same convention) on the observer's own
problem and on random ones, with SciPy's DARE as a third opinion; bad input raises."""

import control
import numpy as np
import pytest
import scipy.linalg

import switchblade as sb


def rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(np.asarray(b)))


def same_spectrum(a, b, tol):
    b = list(b)
    for z in a:
        i = int(np.argmin([abs(z - y) for y in b]))
        assert abs(z - b[i]) <= tol, (z, b[i])
        b.pop(i)


def observer_like_problem():
    """The discretized horizontal design with four measurements (tread and chassis angles, gyro,
    and theta), process noise on the rates."""
    d = sb.design(sb.Params(), sb.horizontal_equilibrium(sb.Params()).phi, np.pi / 2)
    a = np.asarray(d.F)[:6, :6]
    g = np.zeros((6, 3))
    g[3:, :] = np.eye(3)
    c = np.array(
        [
            [1.0, -1.0, 0, 0, 0, 0],
            [0, 1.0, -1.0, 0, 0, 0],
            [0, 0, 0, 0, 0, 1.0],
            [0, 0, 1.0, 0, 0, 0],
        ]
    )
    qn = np.diag([1e-5, 1e-5, 1e-5])
    rn = np.diag([8.2e-9, 1.8e-9, 2.4e-5, 2.5e-3])
    return a, g, c, qn, rn


def test_matches_python_control_on_the_observer_problem():
    a, g, c, qn, rn = observer_like_problem()
    L, P, E = sb.dlqe(a, g, c, qn, rn)
    Lc, Pc, Ec = control.dlqe(a, g, c, qn, rn)
    assert L.shape == (6, 4) and P.shape == (6, 6) and E.shape == (6,)
    assert rel(L, Lc) < 1e-7, rel(L, Lc)
    assert rel(P, Pc) < 1e-7, rel(P, Pc)
    same_spectrum(E, Ec, 1e-7)
    # SciPy's filter DARE (the dual control DARE) agrees too.
    Ps = scipy.linalg.solve_discrete_are(a.T, c.T, g @ qn @ g.T, rn)
    assert rel(P, Ps) < 1e-7
    assert np.max(np.abs(E)) < 1.0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_matches_python_control_on_random_detectable_problems(seed):
    rng = np.random.default_rng(seed)
    n, nw, ny = [(3, 2, 1), (5, 5, 2), (8, 3, 8)][seed - 1]
    a = rng.normal(size=(n, n))
    a *= 1.1 / np.max(np.abs(np.linalg.eigvals(a)))  # mildly unstable: the filter must stabilize it
    g = rng.normal(size=(n, nw))
    c = rng.normal(size=(ny, n))
    qn = np.eye(nw)  # python-control requires G QN Gᵀ exactly symmetric; G Gᵀ is
    m = rng.normal(size=(ny, ny))
    rn = m @ m.T + ny * np.eye(ny)
    L, P, E = sb.dlqe(a, g, c, qn, rn)
    Lc, Pc, Ec = control.dlqe(a, g, c, qn, rn)
    assert rel(L, Lc) < 1e-7 and rel(P, Pc) < 1e-7
    same_spectrum(E, Ec, 1e-7)
    # The two solvers agree with each other.
    L2, P2, _ = sb.dlqe(a, g, c, qn, rn, method="recursion")
    assert rel(L2, L) < 1e-6


def test_bad_input_raises():
    a, g, c, qn, rn = observer_like_problem()
    with pytest.raises(TypeError):
        sb.dlqe(a, g, c[:, :5], qn, rn)  # C with the wrong number of columns
    with pytest.raises(ValueError, match="method 'recursion' is available up to 8 states"):
        sb.dlqe(np.eye(9) * 0.5, np.eye(9), np.eye(9), np.eye(9), np.eye(9), method="recursion")
    with pytest.raises(ValueError):
        sb.dlqe(a, g, c, qn, np.zeros((4, 4)))  # singular measurement noise
    with pytest.raises(ValueError):
        sb.dlqe(a * np.nan, g, c, qn, rn)
    with pytest.raises(TypeError):
        sb.dlqe("A", g, c, qn, rn)
