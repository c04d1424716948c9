"""Independent reference implementation of the paper's design path at the horizontal equilibrium.

Produces
  * tests/fixtures/design_reference.rs   -- generated Rust source with pub consts (row-major):
        X_STAR [f64;6], U_STAR [f64;2], W_STAR f64, and for V in {CONSISTENT, PAPER}:
        A_V [[f64;6];6], B_V [[f64;2];6], F_V [[f64;8];8], G_V [[f64;2];8],
        QD_V [[f64;8];8], RD_V [[f64;2];2], ND_V [[f64;2];8], K_V [[f64;8];2]
        (python-control convention, u~ = -K x-bar), P_V [[f64;8];8] (DARE solution),
        EIG_ABS_V [f64;8] (closed-loop eigenvalue moduli of F - G K, ascending);
  * tests/fixtures/design_reference.json -- the same data (plus complex eigenvalues, weights,
        method cross-check figures) for the Python tests.

The lead's Rust tests `include!` the .rs fixture and compare the Rust linearisation,
integral augmentation, Van Loan discretisation and DLQR against these numbers.

Pipeline (paper Sec. III, friction left out as in eq. 19):
  x = (phi, alpha, theta, phid, alphad, thetad); no-slip (7): w = -r(phi-alpha) - rho(pi/2-alpha).
  f_l(x) = [qd_r; S'(S^T M S)^-1 S^T(-B Z(qd) - F)],  Gamma(x) = [0; S'(S^T M S)^-1 S^T B Sigma],
  S = no-slip null-space basis with columns (-r,1,0,0), (r+rho,0,1,0), (0,0,0,1) (so S' = I).
  M and F come from the independent sympy derivation in tools/derive_model.py.
  Linearisation variants at x*: "consistent" A = d[f_l + Gamma u*]/dx, "paper" A = d f_l/dx;
  B = Gamma(x*). Jacobians: exact product rule on sympy-differentiated M, F, cross-checked
  with complex-step differentiation. Integral augmentation (21), Bryson weights (Sec. III-D),
  discretisation at h = 0.01 by adaptive quadrature (scipy quad_vec over scipy expm),
  cross-checked with the Van Loan block exponential; DLQR by python-control, cross-checked
  with scipy solve_discrete_are.

Run:  /work/main/.venv/bin/python tools/reference_design.py   (deterministic, < 1 minute)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import control
import numpy as np
import scipy.linalg as sla
import sympy as sp
from scipy.integrate import quad_vec

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, str(Path(__file__).resolve().parent))
import derive_model as dm  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FIXTURE_RS = ROOT / "tests" / "fixtures" / "design_reference.rs"
FIXTURE_JSON = ROOT / "tests" / "fixtures" / "design_reference.json"

H = 0.01
QUAD_TOL = dict(epsabs=1e-14, epsrel=1e-13)
P = dm.TABLE_I


# --------------------------------------------------------------------------- model
class Model:
    """Numeric M(q), F(q, qd) and their derivatives, lambdified from the sympy derivation."""

    def __init__(self, params=P):
        q, qd, p = dm.make_symbols()
        M, F, _T, _V = dm.derive_M_F(q, qd, p)
        subs = {p[n]: params[n] for n in dm.MECH_PARAMS}
        M, F = M.subs(subs), F.subs(subs)
        args = list(q) + list(qd)
        self._M = sp.lambdify(args, M, "numpy")
        self._F = sp.lambdify(args, F, "numpy")
        self._dM = [sp.lambdify(args, sp.diff(M, c), "numpy") for c in q]
        self._dFdq = sp.lambdify(args, F.jacobian(q), "numpy")
        self._dFdqd = sp.lambdify(args, F.jacobian(qd), "numpy")
        self.r, self.rho = params["r"], params["rho"]
        self.m = params["m_S"] + params["m_T"] + params["m_C"]
        self.p = params
        self.S = np.array([[-self.r, self.r + self.rho, 0.0],
                           [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        self.Bm = np.array([[0.0, 0.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 1.0]])
        self.Sigma = np.diag([params["sigma_S"], params["sigma_T"]])
        # Z(qd) = Zmat qd = (zeta_S (thetad - phid), zeta_T (thetad - alphad))
        self.Zmat = np.array([[0.0, -params["zeta_S"], 0.0, params["zeta_S"]],
                              [0.0, 0.0, -params["zeta_T"], params["zeta_T"]]])

    @staticmethod
    def _call(f, q, qd):
        return np.array(f(*q, *qd), dtype=complex if np.iscomplexobj(np.r_[q, qd]) else float)

    def M(self, q):
        return self._call(self._M, q, np.zeros(4))

    def F(self, q, qd):
        return self._call(self._F, q, qd).reshape(4)

    def full_coords(self, x):
        """(q, qd) from the reduced state via the no-slip constraint (7)."""
        phi, alpha, theta, phid, alphad, thetad = x
        w = -self.r * (phi - alpha) - self.rho * (np.pi / 2 - alpha)
        wd = -self.r * phid + (self.r + self.rho) * alphad
        return np.array([w, phi, alpha, theta]), np.array([wd, phid, alphad, thetad])

    def accel(self, x, u, S=None):
        """Reduced accelerations qdd_r = S'(S^T M S)^-1 S^T (B Sigma u - B Z - F)."""
        S = self.S if S is None else S
        q, qd = self.full_coords(x)
        rhs = self.Bm @ (self.Sigma @ u - self.Zmat @ qd) - self.F(q, qd)
        nu_dot = np.linalg.solve(S.T @ self.M(q) @ S, S.T @ rhs)
        return S[1:, :] @ nu_dot

    def xdot(self, x, u, S=None):
        return np.concatenate([x[3:], self.accel(x, u, S)])

    def gamma(self, x):
        q, _ = self.full_coords(x)
        N = self.S.T @ self.M(q) @ self.S
        return np.vstack([np.zeros((3, 2)),
                          np.linalg.solve(N, self.S.T @ self.Bm @ self.Sigma)])

    def jacobian_exact(self, x, u):
        """d xdot / dx by the product rule on the symbolic dM/dq, dF/dq, dF/dqd."""
        S = self.S
        q, qd = self.full_coords(x)
        N = S.T @ self.M(q) @ S
        rhs = self.Bm @ (self.Sigma @ u - self.Zmat @ qd) - self.F(q, qd)
        nu_dot = np.linalg.solve(N, S.T @ rhs)
        dFdq = self._call(self._dFdq, q, qd)
        dFdqd = self._call(self._dFdqd, q, qd)
        dM = [self._call(f, q, qd) for f in self._dM]
        # dq/dq_r = S and dqd/dqd_r = S (eq. 7 is linear in phi, alpha)
        J_pos = np.empty((3, 3))
        for k in range(3):
            dM_k = sum(dM[i] * S[i, k] for i in range(4))
            d_rhs = -(dFdq @ S[:, k])
            J_pos[:, k] = np.linalg.solve(N, S.T @ d_rhs - S.T @ dM_k @ S @ nu_dot)
        J_vel = np.linalg.solve(N, S.T @ (-self.Bm @ self.Zmat @ S - dFdqd @ S))
        A = np.zeros((6, 6))
        A[:3, 3:] = np.eye(3)
        A[3:, :3] = S[1:, :] @ J_pos
        A[3:, 3:] = S[1:, :] @ J_vel
        return A

    def jacobian_complex_step(self, x, u, step=1e-30):
        A = np.zeros((6, 6))
        for j in range(6):
            xc = x.astype(complex)
            xc[j] += 1j * step
            A[:, j] = self.xdot(xc, u.astype(complex)).imag / step
        return A


# ---------------------------------------------------------------------- equilibrium
def horizontal_equilibrium(model):
    p, m = model.p, model.m
    alpha = theta = np.pi / 2
    w = (p["m_C"] * p["L_C"] + p["m_T"] * p["L_T"]) / m
    phi = alpha - (w + model.rho * (np.pi / 2 - alpha)) / model.r
    u1 = -m * p["g"] * model.r * np.cos(alpha) / p["sigma_S"]
    u2 = p["g"] * (p["m_T"] * p["L_T"] - m * w) * np.sin(alpha) / p["sigma_T"]
    return np.array([phi, alpha, theta, 0.0, 0.0, 0.0]), np.array([u1, u2]), w


# --------------------------------------------------------------------- design steps
def augment(A, B):
    C = np.array([[1.0, -1, 0, 0, 0, 0], [0, 1, -1, 0, 0, 0]])
    Abar = np.block([[A, np.zeros((6, 2))], [C, np.zeros((2, 2))]])
    Bbar = np.vstack([B, np.zeros((2, 2))])
    return Abar, Bbar


def bryson_weights():
    k, l = 1 / 8, 7 / 2
    Qc = np.diag([1 / k**2, 1 / k**2, 1 / k**2, 1 / np.pi**2, 1 / l**2, 1 / l**2,
                  1 / (4 / 5)**2, 1 / (7 / 5)**2])
    Rc = np.diag([1 / (2 / 5)**2, 1 / (1 / 4)**2])
    return Qc, Rc


def discretize_quad(Abar, Bbar, Qc, Rc, h=H):
    """F, G, Qd, Rd, Nd by adaptive quadrature of integrands built from scipy expm."""
    n, nu = Bbar.shape

    def theta(s):
        if s == 0.0:
            return np.zeros((n, nu))
        return quad_vec(lambda e: sla.expm(Abar * e) @ Bbar, 0.0, s, **QUAD_TOL)[0]

    def integrand(s):
        Ph = sla.expm(Abar * s)
        Th = theta(s)
        return np.concatenate([(Ph.T @ Qc @ Ph).ravel(), (Ph.T @ Qc @ Th).ravel(),
                               (Th.T @ Qc @ Th).ravel()])

    Fd = sla.expm(Abar * h)
    G = theta(h)
    v = quad_vec(integrand, 0.0, h, **QUAD_TOL)[0]
    Qd = v[:n * n].reshape(n, n)
    Nd = v[n * n:n * n + n * nu].reshape(n, nu)
    Rd = v[n * n + n * nu:].reshape(nu, nu) + h * Rc
    return Fd, G, Qd, Rd, Nd


def discretize_van_loan(Abar, Bbar, Qc, Rc, h=H):
    """Same quantities by block-matrix exponentials (Van Loan 1978)."""
    n, nu = Bbar.shape
    Ahat = np.block([[Abar, Bbar], [np.zeros((nu, n + nu))]])
    E = sla.expm(Ahat * h)
    Fd, G = E[:n, :n], E[:n, n:]
    Qhat = sla.block_diag(Qc, np.zeros((nu, nu)))
    C = np.block([[-Ahat.T, Qhat], [np.zeros_like(Ahat), Ahat]])
    EC = sla.expm(C * h)
    k = n + nu
    W = EC[k:, k:].T @ EC[:k, k:]          # int_0^h e^{Ahat^T s} Qhat e^{Ahat s} ds
    W = 0.5 * (W + W.T)
    return Fd, G, W[:n, :n], W[n:, n:] + h * Rc, W[:n, n:]


def dare_sda(Fd, G, Qd, Rd, Nd, tol=1e-15, max_iter=100):
    """Independent DARE solver: structure-preserving doubling (quadratically convergent)."""
    Rinv = np.linalg.inv(Rd)
    Ak = Fd - G @ Rinv @ Nd.T
    Gk = G @ Rinv @ G.T
    Hk = Qd - Nd @ Rinv @ Nd.T
    I = np.eye(Fd.shape[0])
    for _ in range(max_iter):
        Winv = np.linalg.inv(I + Gk @ Hk)
        A1 = Ak @ Winv @ Ak
        G1 = Gk + Ak @ Winv @ Gk @ Ak.T
        H1 = Hk + Ak.T @ Hk @ Winv @ Ak
        done = np.max(np.abs(H1 - Hk)) <= tol * np.max(np.abs(H1))
        Ak, Gk, Hk = A1, 0.5 * (G1 + G1.T), 0.5 * (H1 + H1.T)
        if done:
            break
    return Hk


def riccati_checks(Fd, G, Qd, Rd, Nd, K, Pm):
    """Checks of (K, P) that do not rely on the solver that produced them."""
    def residual(P):
        S_ = Rd + G.T @ P @ G
        L_ = G.T @ P @ Fd + Nd.T
        return Fd.T @ P @ Fd - P - L_.T @ np.linalg.solve(S_, L_) + Qd

    S = Rd + G.T @ Pm @ G
    L = G.T @ Pm @ Fd + Nd.T
    P_sda = dare_sda(Fd, G, Qd, Rd, Nd)
    K_sda = np.linalg.solve(Rd + G.T @ P_sda @ G, G.T @ P_sda @ Fd + Nd.T)
    Fc = Fd - G @ K
    # cost-to-go identity: P = Fc^T P Fc + [I; -K]^T W [I; -K] (direct Bartels-Stewart solve)
    W = np.block([[Qd, Nd], [Nd.T, Rd]])
    IK = np.vstack([np.eye(Fd.shape[0]), -K])
    P_lyap = sla.solve_discrete_lyapunov(Fc.T, IK.T @ W @ IK)
    return {
        "dare_residual_rel": float(np.max(np.abs(residual(Pm))) / np.max(np.abs(Pm))),
        "dare_residual_rel_doubling": float(np.max(np.abs(residual(P_sda)))
                                            / np.max(np.abs(P_sda))),
        "K_from_P_formula_rel": rel_diff(np.linalg.solve(S, L), K),
        "P_lyapunov_identity_rel": rel_diff(P_lyap, Pm),
        "P_doubling_vs_control_rel": rel_diff(P_sda, Pm),
        "K_doubling_vs_control_rel": rel_diff(K_sda, K),
        "P_lyapunov_identity_vs_doubling_rel": rel_diff(P_lyap, P_sda),
        "P_min_eig": float(np.min(np.linalg.eigvalsh(0.5 * (Pm + Pm.T)))),
        "max_closed_loop_modulus": float(np.max(np.abs(np.linalg.eigvals(Fc)))),
    }


def rel_diff(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def design_variant(model, x_star, u_star, variant):
    u_lin = u_star if variant == "consistent" else np.zeros(2)
    A = model.jacobian_exact(x_star, u_lin)
    A_cs = model.jacobian_complex_step(x_star, u_lin)
    jac_check = rel_diff(A_cs, A)
    assert jac_check < 1e-9, jac_check
    B = model.gamma(x_star)
    Abar, Bbar = augment(A, B)
    Qc, Rc = bryson_weights()
    Fd, G, Qd, Rd, Nd = discretize_quad(Abar, Bbar, Qc, Rc)
    vl = discretize_van_loan(Abar, Bbar, Qc, Rc)
    vl_diff = {name: rel_diff(a, b) for name, a, b in
               zip(["F", "G", "Qd", "Rd", "Nd"], (Fd, G, Qd, Rd, Nd), vl)}
    K, Pm, E = control.dlqr(Fd, G, Qd, Rd, Nd)
    K, Pm = np.asarray(K), np.asarray(Pm)
    P2 = sla.solve_discrete_are(Fd, G, Qd, Rd, s=Nd)
    K2 = np.linalg.solve(Rd + G.T @ P2 @ G, G.T @ P2 @ Fd + Nd.T)
    K_vl = np.asarray(control.dlqr(*vl[:2], vl[2], vl[3], vl[4])[0])
    eig = np.linalg.eigvals(Fd - G @ K)
    checks = {
        "jacobian_exact_vs_complex_step": jac_check,
        "quad_vs_van_loan": vl_diff,
        "P_control_vs_scipy": rel_diff(Pm, P2),
        "K_control_vs_scipy": rel_diff(K, K2),
        "K_quad_vs_van_loan": rel_diff(K_vl, K),
        "eig_E_vs_F_minus_GK": float(np.max(np.abs(np.sort_complex(np.asarray(E))
                                                   - np.sort_complex(eig)))),
        # Rd is dominated by h Rc; scale its difference by the integral part instead
        "Rd_diff_over_integral_part": float(np.max(np.abs(Rd - vl[3]))
                                            / np.max(np.abs(vl[3] - H * Rc))),
        **riccati_checks(Fd, G, Qd, Rd, Nd, K, Pm),
    }
    return {"A": A, "B": B, "F": Fd, "G": G, "QD": Qd, "RD": Rd, "ND": Nd, "K": K, "P": Pm,
            "EIG": np.sort_complex(eig), "EIG_ABS": np.sort(np.abs(eig)), "checks": checks}


# ------------------------------------------------------------------------ output
def rs_value(v):
    v = np.asarray(v, dtype=float)
    if v.ndim == 0:
        return repr(float(v))
    if v.ndim == 1:
        return "[" + ", ".join(repr(float(e)) for e in v) + "]"
    return "[\n" + "".join(f"    {rs_value(row)},\n" for row in v) + "]"


def rs_type(v):
    v = np.asarray(v)
    t = "f64"
    for d in reversed(v.shape):
        t = f"[{t}; {d}]"
    return t


def write_rust(path, consts):
    lines = ["// generated by tools/reference_design.py; do not edit", "//",
             "// Reference design at the horizontal equilibrium alpha* = theta* = pi/2 (paper",
             "// Sec. III): linearisation (CONSISTENT: A = d[f_l + Gamma u*]/dx; PAPER: A = d f_l/dx),",
             "// integral augmentation, Bryson weights, discretisation h = 0.01 (quadrature),",
             "// DLQR (python-control convention u~ = -K x-bar). Row-major nested arrays.",
             "// x = (phi, alpha, theta, phid, alphad, thetad); x-bar = (x - x*, xi).", ""]
    for name, val in consts.items():
        lines += ["#[rustfmt::skip]",
                  "#[allow(clippy::approx_constant, clippy::excessive_precision, "
                  "clippy::unreadable_literal)]",
                  f"pub const {name}: {rs_type(val)} = {rs_value(val)};", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))


def main():
    np.set_printoptions(precision=6, suppress=False, linewidth=150)
    model = Model()
    x_star, u_star, w_star = horizontal_equilibrium(model)
    q_star, _ = model.full_coords(x_star)
    assert abs(q_star[0] - w_star) < 1e-15
    resid = model.xdot(x_star, np.zeros(2)) + model.gamma(x_star) @ u_star
    print(f"x* = {x_star}\nu* = {u_star}, w* = {w_star!r}")
    print(f"|f_l(x*) + Gamma(x*) u*|_inf = {np.max(np.abs(resid)):.3e}")
    # basis independence: the paper's normalised (non-orthogonal) S_NS gives the same dynamics
    r, rho = model.r, model.rho
    S_paper = np.array([[-r / np.hypot(r, 1), (r + rho) / np.hypot(r + rho, 1), 0],
                        [1 / np.hypot(r, 1), 0, 0], [0, 1 / np.hypot(r + rho, 1), 0],
                        [0, 0, 1]])
    xt = x_star + np.array([0.1, -0.2, 0.3, 0.5, -0.4, 0.7])
    basis_diff = float(np.max(np.abs(model.accel(xt, u_star, S_paper)
                                     - model.accel(xt, u_star))))
    print(f"basis independence (printed S_NS vs unnormalised), max |dqdd_r| = {basis_diff:.3e}")

    consts = {"X_STAR": x_star, "U_STAR": u_star, "W_STAR": w_star}
    out = {"generator": "tools/reference_design.py", "h": H, "parameters": P,
           "X_STAR": x_star.tolist(), "U_STAR": u_star.tolist(), "W_STAR": w_star,
           "equilibrium_residual_inf": float(np.max(np.abs(resid))),
           "basis_independence_max_diff": basis_diff}
    Qc, Rc = bryson_weights()
    out["QC"], out["RC"] = np.diag(Qc).tolist(), np.diag(Rc).tolist()
    results = {}
    for variant in ("consistent", "paper"):
        res = design_variant(model, x_star, u_star, variant)
        results[variant] = res
        V = variant.upper()
        for key in ("A", "B", "F", "G", "QD", "RD", "ND", "K", "P", "EIG_ABS"):
            consts[f"{key}_{V}"] = res[key]
            out[f"{key}_{V}"] = np.asarray(res[key]).tolist()
        out[f"EIG_{V}"] = [[float(z.real), float(z.imag)] for z in res["EIG"]]
        out[f"CHECKS_{V}"] = res["checks"]
        print(f"\n=== {variant} ===")
        print("A (lower half):\n", res["A"][3:])
        print("B (lower half):\n", res["B"][3:])
        print("K (u~ = -K x-bar):\n", res["K"])
        print("closed-loop eigenvalues:", res["EIG"])
        print("moduli:", res["EIG_ABS"])
        print("checks:", json.dumps(res["checks"], indent=1))
    dA = results["consistent"]["A"] - results["paper"]["A"]
    print("\nA_consistent - A_paper (lower half):\n", dA[3:])
    out["A_CONSISTENT_MINUS_PAPER_MAX"] = float(np.max(np.abs(dA)))
    write_rust(FIXTURE_RS, consts)
    FIXTURE_JSON.write_text(json.dumps(out, indent=1) + "\n")
    print(f"\nwrote {FIXTURE_RS.relative_to(ROOT)}, {FIXTURE_JSON.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
