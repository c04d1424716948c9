#!/usr/bin/env python3
"""The Switchblade robot as a planar floating base (issue 16, its first part), derived with sympy
from its energies, checked against the edge model, and written as a Rust test fixture.

Coordinates z = (x, y, alpha, phi, theta): (x, y) the sprocket axis in the inertial frame (Y up),
alpha, phi, theta the tread-assembly, sprocket and chassis angles from vertical, as sb-model.
Bodies (sb-model's kinematics.rs): p_T = p_S + L_T (sin a, cos a), p_C = p_S + L_C (sin t, cos t);
T = 1/2 [m_S |p_S'|^2 + m_T |p_T'|^2 + m_C |p_C'|^2 + J_S phi'^2 + J_T a'^2 + J_C t'^2
         + J_SM (phi' - t')^2 + J_TM (a' - t')^2],  V = g (m_S y_S + m_T y_T + m_C y_C).

Lagrange's equations give M(z) z'' + h(z, z') = Q. The script then checks symbolically that on the
edge -- p_S = (r + rho) n(a) - w d(a), n = (-cos a, sin a), d = (sin a, cos a) -- J^T M J and
J^T (M J' q' + h) are the edge model's M(q) and F(q, q') derived from the same bodies in the edge
coordinates q = (w, phi, alpha, theta), and writes M, h, T, V at fixed pseudo-random states
(Table I, rho per case) to tests/fixtures/floating_base_reference.rs, which
crates/sb-model/tests/floating_base.rs compares with sb_model::floating_base to 1e-12.

    .venv/bin/python tools/derive_floating_base.py [--check]

--check regenerates the fixture in memory and exits 1 if the committed file differs.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
FIXTURE = ROOT / "tests" / "fixtures" / "floating_base_reference.rs"
TABLE_I = {
    "m_C": 3.662, "m_T": 1.828, "m_S": 0.090, "L_C": 0.122, "L_T": 0.126, "r": 0.066, "rho": 0.011,
    "J_SM": 0.002, "J_TM": 0.645, "J_C": 0.065, "J_T": 0.022, "J_S": 0.001, "g": 9.81,
}
SEED = 20261215
N_CASES = 8


def symbols():
    p = {k: sp.Symbol(k, positive=True) for k in TABLE_I}
    p["rho"] = sp.Symbol("rho", nonnegative=True)
    return p


def lagrange(coords, rates, T, V):
    """M and h of M q'' + h = Q for the Lagrangian T - V (T quadratic in the rates)."""
    M = sp.hessian(T, rates)
    n = len(coords)
    h = []
    for i in range(n):
        dT_dqd = sp.diff(T, rates[i])
        # d/dt of dT/dq'_i without the q'' terms: sum_j d(dT/dq'_i)/dq_j q'_j.
        dt = sum(sp.diff(dT_dqd, coords[j]) * rates[j] for j in range(n))
        h.append(sp.simplify(dt - sp.diff(T, coords[i]) + sp.diff(V, coords[i])))
    return sp.simplify(M), sp.Matrix(h)


def bodies_energy(p, p_s, v_s, a, ad, th, thd, phid):
    d = sp.Matrix([sp.sin(a), sp.cos(a)])
    dd = sp.Matrix([sp.cos(a), -sp.sin(a)]) * ad
    e = sp.Matrix([sp.sin(th), sp.cos(th)])
    ed = sp.Matrix([sp.cos(th), -sp.sin(th)]) * thd
    v_t, v_c = v_s + p["L_T"] * dd, v_s + p["L_C"] * ed
    p_t, p_c = p_s + p["L_T"] * d, p_s + p["L_C"] * e
    T = sp.Rational(1, 2) * (
        p["m_S"] * v_s.dot(v_s) + p["m_T"] * v_t.dot(v_t) + p["m_C"] * v_c.dot(v_c)
        + p["J_S"] * phid**2 + p["J_T"] * ad**2 + p["J_C"] * thd**2
        + p["J_SM"] * (phid - thd) ** 2 + p["J_TM"] * (ad - thd) ** 2
    )
    V = p["g"] * (p["m_S"] * p_s[1] + p["m_T"] * p_t[1] + p["m_C"] * p_c[1])
    return T, V


def floating_base(p):
    z = sp.Matrix(sp.symbols("x y alpha phi theta", real=True))
    zd = sp.Matrix(sp.symbols("xd yd alphad phid thetad", real=True))
    T, V = bodies_energy(p, sp.Matrix([z[0], z[1]]), sp.Matrix([zd[0], zd[1]]), z[2], zd[2], z[4], zd[4], zd[3])
    M, h = lagrange(list(z), list(zd), T, V)
    return z, zd, M, h, T, V


def edge_check(p, z, zd, M_fb, h_fb):
    """On the edge, J^T M_fb J = M_edge and J^T (M_fb J' q' + h_fb) = F_edge, symbolically."""
    q = sp.Matrix(sp.symbols("w phi_e alpha_e theta_e", real=True))
    qd = sp.Matrix(sp.symbols("wd phid_e alphad_e thetad_e", real=True))
    w, ph, a, th = q
    R = p["r"] + p["rho"]
    p_s = R * sp.Matrix([-sp.cos(a), sp.sin(a)]) - w * sp.Matrix([sp.sin(a), sp.cos(a)])
    z_of_q = sp.Matrix([p_s[0], p_s[1], a, ph, th])
    J = z_of_q.jacobian(q)
    zd_of_q = J * qd
    jd_qd = sp.Matrix([sum(sp.diff(zd_of_q[i], q[j]) * qd[j] for j in range(4)) for i in range(5)])
    subs = dict(zip(list(z) + list(zd), list(z_of_q) + list(zd_of_q)))
    M_on = sp.simplify(J.T * M_fb.subs(subs) * J)
    F_on = sp.simplify(J.T * (M_fb.subs(subs) * jd_qd + h_fb.subs(subs)))
    v_s = p_s.jacobian(q) * qd
    T_e, V_e = bodies_energy(p, p_s, v_s, a, qd[2], th, qd[3], qd[1])
    M_e, F_e = lagrange(list(q), list(qd), T_e, V_e)
    dM = sp.simplify(M_on - M_e)
    dF = sp.simplify(F_on - F_e)
    return all(sp.simplify(x) == 0 for x in dM) and all(sp.simplify(x) == 0 for x in dF)


def cases(rng):
    out = []
    for k in range(N_CASES):
        z = [rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.4), rng.uniform(0.2, 2.9), rng.uniform(-20, 20), rng.uniform(-1, 4)]
        zd = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-5, 5), rng.uniform(-30, 30), rng.uniform(-5, 5)]
        rho = 0.0 if k == N_CASES - 1 else TABLE_I["rho"]
        out.append((rho, z, zd))
    return out


def evaluate(p, z, zd, M, h, T, V, case):
    rho, zv, zdv = case
    vals = {p[k]: sp.Float(v, 30) for k, v in TABLE_I.items()}
    vals[p["rho"]] = sp.Float(rho, 30)
    vals.update({s: sp.Float(v, 30) for s, v in zip(list(z) + list(zd), zv + zdv)})
    num = lambda e: float(sp.N(e.subs(vals), 30))
    return {
        "rho": rho, "z": zv, "zd": zdv,
        "m": [[num(M[r, c]) for c in range(5)] for r in range(5)],
        "h": [num(x) for x in h], "t": num(T), "v": num(V),
    }


def rs(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def fixture_text(rows):
    lines = [
        "// generated by tools/derive_floating_base.py; do not edit",
        "//",
        "// The floating-base model (z = x, y, alpha, phi, theta) at fixed pseudo-random states:",
        "// M(z), h(z, zd) (centrifugal + gravity), T and V, from a sympy derivation of Lagrange's",
        "// equations from the energies, in 30-digit arithmetic. Table I (g = 9.81), rho per case.",
        "",
        "#[derive(Debug, Clone, Copy)]",
        "pub struct FbCase {",
        "    pub rho: f64,",
        "    pub z: [f64; 5],",
        "    pub zd: [f64; 5],",
        "    pub m: [[f64; 5]; 5],",
        "    pub h: [f64; 5],",
        "    pub kinetic: f64,",
        "    pub potential: f64,",
        "}",
        "",
        "#[rustfmt::skip]",
        "#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]",
        "pub const FB_CASES: &[FbCase] = &[",
    ]
    for r in rows:
        lines += [
            "    FbCase {",
            f"        rho: {float(r['rho'])!r},",
            f"        z: {rs(r['z'])},",
            f"        zd: {rs(r['zd'])},",
            "        m: [" + ", ".join(rs(row) for row in r["m"]) + "],",
            f"        h: {rs(r['h'])},",
            f"        kinetic: {r['t']!r},",
            f"        potential: {r['v']!r},",
            "    },",
        ]
    lines.append("];")
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed fixture differs")
    args = ap.parse_args()
    p = symbols()
    z, zd, M, h, T, V = floating_base(p)
    assert sp.simplify(T - sp.Rational(1, 2) * (zd.T * M * zd)[0]) == 0, "T = 1/2 zd^T M zd"
    if not edge_check(p, z, zd, M, h):
        print("FAIL: the floating base on the edge is not the edge model", file=sys.stderr)
        return 1
    print("on the edge: J^T M J = M_edge and J^T (M J' q' + h) = F_edge (symbolic)")
    print("M =", M)
    print("h =", h.T)
    rows = [evaluate(p, z, zd, M, h, T, V, c) for c in cases(np.random.default_rng(SEED))]
    text = fixture_text(rows)
    if args.check:
        same = FIXTURE.exists() and FIXTURE.read_text() == text
        print("fixture", "current" if same else "differs")
        return 0 if same else 1
    FIXTURE.write_text(text)
    print(f"wrote {FIXTURE.relative_to(ROOT)} ({len(rows)} cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
