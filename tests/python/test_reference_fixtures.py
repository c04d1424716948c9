"""Checks of the committed reference fixtures that the Rust tests compare against.

The fixtures come from tools/derive_model.py (sympy) and tools/reference_design.py
(numpy/scipy/python-control). These tests re-derive properties of them by other means, so a
fixture that was edited by hand or produced by a broken script fails here.
"""

import json
from pathlib import Path

import numpy as np
import scipy.linalg

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def load(name):
    return json.loads((FIXTURES / name).read_text())


def test_model_cases_are_spd_and_energy_consistent():
    data = load("model_reference.json")
    assert len(data["cases"]) >= 8
    for case in data["cases"]:
        m = np.array(case["m"])
        qd = np.array(case["qd"])
        assert np.array_equal(m, m.T)
        assert np.linalg.eigvalsh(m).min() > 0
        # T = 1/2 qd' M qd: the fixture's T and M come from separate sympy expressions.
        assert abs(0.5 * qd @ m @ qd - case["kinetic"]) <= 1e-12 * max(1.0, case["kinetic"])


def test_design_gains_solve_the_dare_with_cross_term():
    data = load("design_reference.json")
    for variant in ("CONSISTENT", "PAPER"):
        f = np.array(data[f"F_{variant}"])
        g = np.array(data[f"G_{variant}"])
        q = np.array(data[f"QD_{variant}"])
        r = np.array(data[f"RD_{variant}"])
        n = np.array(data[f"ND_{variant}"])
        k = np.array(data[f"K_{variant}"])
        p = scipy.linalg.solve_discrete_are(f, g, q, r, s=n)
        k_scipy = np.linalg.solve(r + g.T @ p @ g, g.T @ p @ f + n.T)
        assert np.max(np.abs(k - k_scipy)) <= 1e-8 * np.max(np.abs(k))
        eig = np.abs(np.linalg.eigvals(f - g @ k))
        assert eig.max() < 1.0
        assert np.allclose(np.sort(eig), np.sort(data[f"EIG_ABS_{variant}"]), rtol=1e-9, atol=0)


def test_discretised_weights_match_van_loan():
    """Qd, Nd, Rd by quadrature in the fixture vs. one block exponential here."""
    data = load("design_reference.json")
    h = data["h"]
    a_full = np.zeros((8, 8))
    a = np.array(data["A_CONSISTENT"])
    a_full[:6, :6] = a
    a_full[6, :6] = [1, -1, 0, 0, 0, 0]
    a_full[7, :6] = [0, 1, -1, 0, 0, 0]
    b_full = np.zeros((8, 2))
    b_full[:6] = np.array(data["B_CONSISTENT"])
    qc = np.diag(data["QC"])
    rc = np.diag(data["RC"])
    at = np.zeros((10, 10))
    at[:8, :8] = a_full
    at[:8, 8:] = b_full
    qt = scipy.linalg.block_diag(qc, np.zeros((2, 2)))
    big = np.zeros((20, 20))
    big[:10, :10] = -at.T
    big[:10, 10:] = qt
    big[10:, 10:] = at
    e = scipy.linalg.expm(big * h)
    phi = e[10:, 10:]
    w = phi.T @ e[:10, 10:]
    assert np.allclose(phi[:8, :8], data["F_CONSISTENT"], rtol=1e-12, atol=1e-15)
    assert np.allclose(phi[:8, 8:], data["G_CONSISTENT"], rtol=1e-12, atol=1e-15)
    for got, key in ((w[:8, :8], "QD_CONSISTENT"), (w[:8, 8:], "ND_CONSISTENT"), (w[8:, 8:] + h * rc, "RD_CONSISTENT")):
        ref = np.array(data[key])
        assert np.max(np.abs(got - ref)) <= 1e-10 * np.max(np.abs(ref)), key


def test_floating_base_fixture_is_what_its_derivation_writes():
    """tools/derive_floating_base.py derives the floating-base model from its energies, checks
    symbolically that it is the edge model on the edge, and regenerates the fixture the Rust test
    reads; a hand-edited or stale fixture fails here (the script's --check)."""
    import subprocess
    import sys

    script = Path(__file__).resolve().parents[2] / "tools" / "derive_floating_base.py"
    out = subprocess.run([sys.executable, str(script), "--check"], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "J^T M J = M_edge" in out.stdout and "fixture current" in out.stdout, out.stdout
