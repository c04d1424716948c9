"""Independent symbolic derivation of the Switchblade perching model (paper Sec. II).

Produces
  * tools/derivation_report.md          -- term-by-term comparison of the paper's printed
                                           T_S, T_T, T_C, V, M(q), F(q, qd), the no-slip
                                           null-space basis S_NS and eqs. (14)-(17) against
                                           this derivation, with corrections;
  * tests/fixtures/model_reference.rs   -- generated Rust source (`ModelCase`, `MODEL_CASES`):
                                           M(q), the bias vector F(q, qd) (velocity terms +
                                           gravity, no friction, no motor terms), kinetic and
                                           potential energy at ~8 fixed pseudo-random states,
                                           evaluated with 30-digit mpmath arithmetic;
  * tests/fixtures/model_reference.json -- the same data (plus the parameters) for Python tests.

The lead's Rust tests `include!` (or `#[path]`-mod) the .rs fixture and compare the Rust
model's mass matrix, bias vector and energies against these values to ~1e-12 (relative),
using Table I parameters with `rho` taken from each case.

Conventions (fixed by the lead): q = (w, phi, alpha, theta); inertial frame at the centre of
the curved edge; n = (-cos a, sin a), d = (sin a, cos a);
  p_S = (r+rho) n - w d,  p_T = p_S + L_T d,  p_C = p_S + L_C (sin theta, cos theta).
Euler-Lagrange: M(q) qdd + F(q, qd) = generalized forces, F = Coriolis/centrifugal + dV/dq.

Run:  /work/main/.venv/bin/python tools/derive_model.py   (deterministic, a few seconds)
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
REPORT_PATH = ROOT / "tools" / "derivation_report.md"
FIXTURE_RS = ROOT / "tests" / "fixtures" / "model_reference.rs"
FIXTURE_JSON = ROOT / "tests" / "fixtures" / "model_reference.json"

# Table I (+ g). `m` is not a parameter: m = m_S + m_T + m_C.
TABLE_I = {
    "m_C": 3.662, "m_T": 1.828, "m_S": 0.090,
    "L_C": 0.122, "L_T": 0.126, "r": 0.066, "rho": 0.011,
    "mu_k": 0.216, "c_T": 2.261,
    "sigma_S": 4.127, "zeta_S": 0.187, "sigma_T": 31.595, "zeta_T": 13.478,
    "J_SM": 0.002, "J_TM": 0.645, "J_C": 0.065, "J_T": 0.022, "J_S": 0.001,
    "g": 9.81,
}
MECH_PARAMS = ["m_C", "m_T", "m_S", "L_C", "L_T", "r", "rho",
               "J_SM", "J_TM", "J_C", "J_T", "J_S", "g"]
SEED = 20240607
N_CASES = 8
SHARP_EDGE_CASES = (6, 7)  # indices of the cases evaluated with rho = 0


# --------------------------------------------------------------------------- symbols
def make_symbols():
    """Return (q, qd, p) where p is a dict name -> sympy Symbol (plus 'm' as an expression)."""
    q = sp.Matrix(sp.symbols("w phi alpha theta", real=True))
    qd = sp.Matrix(sp.symbols("wd phid alphad thetad", real=True))
    p = {name: sp.Symbol(name, positive=True) for name in MECH_PARAMS}
    p["rho"] = sp.Symbol("rho", nonnegative=True)
    p["m"] = p["m_S"] + p["m_T"] + p["m_C"]
    return q, qd, p


def positions(q, p):
    """Planar positions of sprocket axis, tread COM, chassis COM (inertial frame at edge centre)."""
    w, _phi, a, th = q
    n = sp.Matrix([-sp.cos(a), sp.sin(a)])
    d = sp.Matrix([sp.sin(a), sp.cos(a)])
    p_S = (p["r"] + p["rho"]) * n - w * d
    p_T = p_S + p["L_T"] * d
    p_C = p_S + p["L_C"] * sp.Matrix([sp.sin(th), sp.cos(th)])
    return p_S, p_T, p_C


def velocities(q, qd, p):
    return [pos.jacobian(q) * qd for pos in positions(q, p)]


def energies(q, qd, p):
    """Kinetic and potential energy, built from the body positions."""
    _wd, phid, alphad, thetad = qd
    v_S, v_T, v_C = velocities(q, qd, p)
    half = sp.Rational(1, 2)
    T = (half * p["m_S"] * v_S.dot(v_S) + half * p["J_S"] * phid**2
         + half * p["m_T"] * v_T.dot(v_T) + half * p["J_T"] * alphad**2
         + half * p["m_C"] * v_C.dot(v_C) + half * p["J_C"] * thetad**2
         + half * p["J_SM"] * (phid - thetad)**2
         + half * p["J_TM"] * (alphad - thetad)**2)
    p_S, p_T, p_C = positions(q, p)
    V = p["g"] * (p["m_S"] * p_S[1] + p["m_T"] * p_T[1] + p["m_C"] * p_C[1])
    return sp.expand(T), sp.expand(V)


def derive_M_F(q, qd, p):
    """Euler-Lagrange: M = d2T/dqd2; F_i = sum_j d(dT/dqd_i)/dq_j qd_j - dT/dq_i + dV/dq_i."""
    T, V = energies(q, qd, p)
    M = sp.hessian(T, qd).applyfunc(sp.simplify)
    dT_dqd = sp.Matrix([sp.diff(T, v) for v in qd])
    F = dT_dqd.jacobian(q) * qd - sp.Matrix([sp.diff(T, c) for c in q]) \
        + sp.Matrix([sp.diff(V, c) for c in q])
    F = F.applyfunc(lambda e: sp.simplify(sp.expand_trig(sp.expand(e))))
    return M, F, T, V


# --------------------------------------------------------------------- printed model
def printed_model(q, qd, p):
    """The paper's printed M, F, V and velocity components, transcribed literally.

    The printed F4 contains `q sin(theta)`; it is kept as the symbol `q_typo` here so the
    literal comparison shows it, and the corrected version substitutes q_typo -> g.
    """
    w, _phi, a, th = q
    wd, _phid, ad, thd = qd
    m, r, rho = p["m"], p["r"], p["rho"]
    mC, mT, mS, LC, LT, g = p["m_C"], p["m_T"], p["m_S"], p["L_C"], p["L_T"], p["g"]
    JS, JT, JC, JSM, JTM = p["J_S"], p["J_T"], p["J_C"], p["J_SM"], p["J_TM"]
    q_typo = sp.Symbol("q_typo")
    s, c = sp.sin, sp.cos
    M = sp.zeros(4, 4)
    M[0, 0] = m
    M[0, 1] = 0
    M[0, 2] = -(r + rho) * m
    M[0, 3] = -LC * mC * s(a - th)
    M[1, 1] = JS + JSM
    M[1, 2] = 0
    M[1, 3] = -JSM
    M[2, 2] = JT + JTM + mT * LT * (LT - 2 * w) + m * ((r + rho)**2 + w**2)
    M[2, 3] = LC * mC * ((r + rho) * s(a - th) - w * c(a - th)) - JTM
    M[3, 3] = mC * LC**2 + JC + JSM + JTM
    for i in range(4):
        for j in range(i):
            M[i, j] = M[j, i]
    F = sp.Matrix([
        mT * LT * ad**2 - m * w * ad**2 - m * g * c(a) + mC * LC * thd**2 * c(a - th),
        0,
        2 * ad * m * w * wd + m * g * (r + rho) * c(a) + g * (m * w - mT * LT) * s(a)
        - 2 * LT * ad * mT * wd
        - mC * LC * thd**2 * ((r + rho) * c(a - th) + w * s(a - th)),
        LC * mC * ((r + rho) * ad**2 * c(a - th) - 2 * ad * wd * c(a - th)
                   + ad**2 * w * s(a - th) - q_typo * s(th)),
    ])
    V = g * (mS * (r * s(a) - w * c(a) + rho * s(a))
             + mT * (LT * c(a) + r * s(a) - w * c(a) + rho * s(a))
             + mC * (LC * c(th) + r * s(a) - w * c(a) + rho * s(a)))
    # velocity components that the printed T_S, T_T, T_C square (T_C with its parenthesis
    # moved so that "+ L_C thetad cos(theta)" sits inside the second square)
    vel = {
        "S": [wd * c(a) - ad * (r * c(a) + rho * c(a) + w * s(a)),
              wd * s(a) - ad * (r * s(a) - w * c(a) + rho * s(a))],
        "T": [ad * (r * c(a) - LT * s(a) + rho * c(a) + w * s(a)) - wd * c(a),
              ad * (LT * c(a) + r * s(a) - w * c(a) + rho * s(a)) - wd * s(a)],
        "C": [wd * c(a) - ad * (r * c(a) + rho * c(a) + w * s(a)) + LC * thd * s(th),
              (ad * (r * s(a) - w * c(a) + rho * s(a)) - wd * s(a)) + LC * thd * c(th)],
    }
    return M, F, V, vel, q_typo


def is_zero(expr) -> bool:
    return sp.simplify(sp.expand_trig(sp.expand(expr))) == 0


def fmt(expr) -> str:
    return "`" + str(sp.simplify(expr)).replace("**", "^") + "`"


# -------------------------------------------------------------------- comparisons
def compare_model(q, qd, p, M, F, V):
    """Return list of markdown lines with the comparison of every printed term."""
    Mp, Fp, Vp, vel, q_typo = printed_model(q, qd, p)
    lines = ["## Mass matrix M(q)", "",
             "| entry | printed | derived | verdict |", "|---|---|---|---|"]
    for i in range(4):
        for j in range(i, 4):
            diff = M[i, j] - Mp[i, j]
            verdict = "matches" if is_zero(diff) else f"differs: derived - printed = {fmt(diff)}"
            lines.append(f"| M{i+1}{j+1} | {fmt(Mp[i, j])} | {fmt(M[i, j])} | {verdict} |")
            print(f"M{i+1}{j+1}: {verdict}")
    lines += ["", "M is symmetric; the printed upper triangle is mirrored.", "",
              "## Bias vector F(q, qd) = Coriolis/centrifugal + dV/dq", "",
              "| entry | printed | derived | derived - printed | verdict |",
              "|---|---|---|---|---|"]
    findings = []
    for i in range(4):
        diff = sp.simplify(sp.expand_trig(sp.expand(F[i] - Fp[i])))
        if diff == 0:
            verdict = "matches"
        else:
            diff_g = sp.simplify(sp.expand_trig(sp.expand(F[i] - Fp[i].subs(q_typo, p["g"]))))
            verdict = "differs" + (" (q->g typo only)" if diff_g == 0 else "")
            findings.append((i, diff, diff_g))
        lines.append(f"| F{i+1} | {fmt(Fp[i])} | {fmt(F[i])} | {fmt(diff)} | {verdict} |")
        print(f"F{i+1}: {verdict}; derived - printed = {diff}")
    lines.append("")
    # potential energy and velocity components
    vdiff = sp.simplify(V - Vp)
    lines += ["## Potential energy V", "",
              f"derived - printed = {fmt(vdiff)} -> "
              + ("**matches** the printed V exactly." if vdiff == 0 else "**differs**."), ""]
    print("V:", "matches" if vdiff == 0 else vdiff)
    v_S, v_T, v_C = velocities(q, qd, p)
    lines += ["## Velocity components squared in the printed T_S, T_T, T_C", "",
              "| body | printed component | derived equivalent |", "|---|---|---|"]
    names = {"S": v_S, "T": v_T, "C": v_C}
    comps = ["xdot", "ydot"]
    for body, pv in vel.items():
        dv = names[body]
        for k, expr in enumerate(pv):
            match = None
            for idx in range(2):
                for sgn in (1, -1):
                    if is_zero(expr - sgn * dv[idx]):
                        match = ("+" if sgn == 1 else "-") + comps[idx]
            lines.append(f"| {body} | {fmt(expr)} | {match or 'NO MATCH'} |")
            print(f"T_{body} component {k+1}: {match or 'NO MATCH'}")
    lines.append("")
    return lines, findings


# ---------------------------------------------------------------- equilibrium check
def null_space_basis(p):
    r, rho = p["r"], p["rho"]
    return sp.Matrix([[-r, r + rho, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])


def input_matrix():
    return sp.Matrix([[0, 0], [-1, 0], [0, -1], [1, 1]])


def check_equilibrium(q, qd, p, V):
    """Verify (14)-(17) from S^T (B Sigma u* - dV/dq) = 0 and check the printed S_NS."""
    r, rho, g, m = p["r"], p["rho"], p["g"], p["m"]
    mC, mT, LC, LT = p["m_C"], p["m_T"], p["L_C"], p["L_T"]
    w, _phi, a, th = q
    sS, sT = sp.symbols("sigma_S sigma_T", positive=True)
    u1, u2 = sp.symbols("u1 u2", real=True)
    S = null_space_basis(p)
    A1 = sp.Matrix([[1, r, -(r + rho), 0]])
    B = input_matrix()
    lines = ["## No-slip null-space basis S_NS (eq. 9)", ""]
    ok_null = (A1 * S).applyfunc(sp.simplify) == sp.zeros(1, 3)
    lines.append(f"Columns (-r,1,0,0), (r+rho,0,1,0), (0,0,0,1): A_1 S = 0 -> {ok_null}.")
    # printed normalised basis
    Sp_ = sp.Matrix([[-r / sp.sqrt(r**2 + 1), (r + rho) / sp.sqrt((r + rho)**2 + 1), 0],
                     [1 / sp.sqrt(r**2 + 1), 0, 0],
                     [0, 1 / sp.sqrt((r + rho)**2 + 1), 0],
                     [0, 0, 1]])
    gram = (Sp_.T * Sp_).applyfunc(sp.simplify)
    off = gram[0, 1]
    rv = {r: TABLE_I["r"], rho: TABLE_I["rho"]}
    lines.append(
        "Printed S_NS: each column has unit norm (diag of S^T S = "
        f"{[sp.simplify(gram[i, i]) for i in range(3)]}), but columns 1 and 2 are NOT "
        f"orthogonal: (S^T S)_12 = {fmt(off)} = {float(off.subs(rv)):.6f} at Table I values. "
        "It is a normalised (not orthonormal) basis. This is harmless: "
        "S (S^T M S)^-1 S^T and the equilibrium conditions do not depend on the choice of "
        "basis of the null space; the un-normalised basis above (bottom rows = I) is used "
        "throughout and gives S'_NS = I_3 in eq. (19).")
    print("S_NS printed Gram off-diagonal:", off, "=", float(off.subs(rv)))
    # equilibrium equations
    dVdq = sp.Matrix([sp.diff(V, c) for c in q])
    Sigma = sp.diag(sS, sT)
    eqs = (S.T * (B * Sigma * sp.Matrix([u1, u2]) - dVdq)).applyfunc(
        lambda e: sp.simplify(sp.expand_trig(e)))
    lines += ["", "## Equilibrium conditions (14)-(17)", "",
              "Projected static equations S^T (B Sigma u* - dV/dq) = 0 (un-normalised basis):", ""]
    for k in range(3):
        lines.append(f"- row {k+1}: {fmt(eqs[k])} = 0")
    printed14 = [-(sS * u1 + m * g * r * sp.cos(a)),
                 -(sT * u2 + g * (m * w - mT * LT) * sp.sin(a)),
                 sS * u1 + sT * u2 + mC * LC * g * sp.sin(th)]
    ok14 = [is_zero(eqs[k] - printed14[k]) for k in range(3)]
    lines.append("")
    lines.append(f"Rows equal the printed (14) (times the normalisation factors "
                 f"sqrt(r^2+1), sqrt((r+rho)^2+1), 1): {ok14}.")
    sol = sp.solve(list(eqs[:2]), [u1, u2], dict=True)[0]
    u1s = -m * g * r * sp.cos(a) / sS
    u2s = g * (mT * LT - m * w) * sp.sin(a) / sT
    ok15 = is_zero(sol[u1] - u1s)
    ok16 = is_zero(sol[u2] - u2s)
    sin_th = sp.solve(eqs[2].subs(sol).subs(sp.sin(th), sp.Symbol("s_th")),
                      sp.Symbol("s_th"))[0]
    printed17 = (m * r * sp.cos(a) - (mT * LT - m * w) * sp.sin(a)) / (mC * LC)
    ok17 = is_zero(sin_th - printed17)
    # physical check: combined COM x-coordinate relative to the contact point (rho n)
    p_S, p_T, p_C = positions(q, p)
    x_com = (p["m_S"] * p_S[0] + mT * p_T[0] + mC * p_C[0]) / m
    x_contact = -rho * sp.cos(a)
    s_th = sp.Symbol("s_th")
    com_gap = sp.simplify(sp.expand(
        (x_com - x_contact).subs(sp.sin(th), s_th).subs(s_th, printed17)))
    lines += [f"- (15) u1* = -m g r cos(alpha*)/sigma_S: {'correct' if ok15 else 'WRONG'}",
              f"- (16) u2* = g (m_T L_T - m w*) sin(alpha*)/sigma_T: "
              f"{'correct' if ok16 else 'WRONG'}",
              f"- (17) theta* = arcsin((m r cos a* - (m_T L_T - m w*) sin a*)/(m_C L_C)): "
              f"{'correct' if ok17 else 'WRONG'} (on the branch |theta*| <= pi/2; "
              "pi - arcsin(...) is the other solution)",
              f"- Static check: with sin(theta*) from (17), x_COM - x_contact = {fmt(com_gap)}, "
              "i.e. the overall COM is directly above the *contact point* rho n "
              "(not above the edge centre; the two coincide for rho = 0 or alpha* = pi/2). "
              "Note (17) has r, not r + rho.",
              ""]
    print(f"(14) rows match: {ok14}; (15) {ok15}; (16) {ok16}; (17) {ok17}; COM gap {com_gap}")
    return lines, all(ok14) and ok15 and ok16 and ok17


# -------------------------------------------------------------------- fixtures
def sample_states(rng):
    cases = []
    for k in range(N_CASES):
        w = rng.uniform(-0.05, 0.3)
        phi = rng.uniform(-2 * np.pi, 2 * np.pi)
        alpha = rng.uniform(0.0, np.pi)
        theta = rng.uniform(0.0, np.pi)
        qd = rng.uniform(-3.0, 3.0, size=4)
        rho = 0.0 if k in SHARP_EDGE_CASES else TABLE_I["rho"]
        cases.append((rho, [w, phi, alpha, theta], [float(v) for v in qd]))
    return cases


def evaluate_cases(q, qd, p, M, F, T, V, cases):
    """Evaluate M, F, T, V with 30-digit mpmath at each case; inputs are the exact doubles."""
    mpmath.mp.dps = 30
    psyms = [p[n] for n in MECH_PARAMS]
    args = list(q) + list(qd) + psyms
    fM = sp.lambdify(args, M, modules="mpmath")
    fF = sp.lambdify(args, F, modules="mpmath")
    fT = sp.lambdify(args, T, modules="mpmath")
    fV = sp.lambdify(args, V, modules="mpmath")
    out = []
    for rho, qv, qdv in cases:
        pv = [mpmath.mpf(rho if n == "rho" else TABLE_I[n]) for n in MECH_PARAMS]
        a = [mpmath.mpf(x) for x in qv] + [mpmath.mpf(x) for x in qdv] + pv
        Mv = fM(*a)
        Fv = fF(*a)
        out.append({
            "rho": rho, "q": list(qv), "qd": list(qdv),
            "m": [[float(Mv[i, j]) for j in range(4)] for i in range(4)],
            "f": [float(Fv[i, 0]) for i in range(4)],
            "kinetic": float(fT(*a)), "potential": float(fV(*a)),
        })
    return out


def crosscheck_numeric_lagrange(q, qd, p, T, V, cases, values):
    """Re-derive M and F at each case by 30-digit numerical differentiation of T and V only
    (mpmath.diff); returns the max relative deviation from the fixture values."""
    mpmath.mp.dps = 30
    psyms = [p[n] for n in MECH_PARAMS]
    fT = sp.lambdify(list(q) + list(qd) + psyms, T, modules="mpmath")
    fV = sp.lambdify(list(q) + psyms, V, modules="mpmath")
    worst = 0.0
    for (rho, qv, qdv), val in zip(cases, values):
        pv = [mpmath.mpf(rho if n == "rho" else TABLE_I[n]) for n in MECH_PARAMS]
        z = [mpmath.mpf(x) for x in qv] + [mpmath.mpf(x) for x in qdv]

        def d(f, at, orders):
            return mpmath.diff(lambda *a: f(*a, *pv), at, orders)

        for i in range(4):
            for j in range(4):
                o = [0] * 8
                o[4 + i] += 1
                o[4 + j] += 1
                ref = d(fT, z, o)
                worst = max(worst, abs(ref - val["m"][i][j]) / (abs(ref) + 1e-30))
            o_i = [0] * 8
            o_i[i] = 1
            Fi = -d(fT, z, o_i) + d(fV, z[:4], o_i[:4])
            for j in range(4):
                o = [0] * 8
                o[4 + i] += 1
                o[j] += 1
                Fi += d(fT, z, o) * z[4 + j]
            worst = max(worst, abs(Fi - val["f"][i]) / (abs(Fi) + 1e-30))
    return float(worst)


def rs_arr(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def write_rust_fixture(path, cases):
    lines = [
        "// generated by tools/derive_model.py; do not edit",
        "//",
        "// Reference values of the perching model (paper Sec. II) at fixed pseudo-random",
        "// states: mass matrix M(q), bias vector F(q, qd) = Coriolis/centrifugal + dV/dq",
        "// (no friction, no motor terms), kinetic and potential energy. Evaluated with",
        "// 30-digit arithmetic from an independent sympy derivation. Table I parameters",
        "// (g = 9.81) except `rho`, which is given per case. q = (w, phi, alpha, theta).",
        "",
        "#[derive(Debug, Clone, Copy)]",
        "pub struct ModelCase {",
        "    pub rho: f64,",
        "    pub q: [f64; 4],",
        "    pub qd: [f64; 4],",
        "    pub m: [[f64; 4]; 4],",
        "    pub f: [f64; 4],",
        "    pub kinetic: f64,",
        "    pub potential: f64,",
        "}",
        "",
        "#[rustfmt::skip]",
        "#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]",
        "pub const MODEL_CASES: &[ModelCase] = &[",
    ]
    for c in cases:
        lines += [
            "    ModelCase {",
            f"        rho: {c['rho']!r},",
            f"        q: {rs_arr(c['q'])},",
            f"        qd: {rs_arr(c['qd'])},",
            "        m: [",
            *[f"            {rs_arr(row)}," for row in c["m"]],
            "        ],",
            f"        f: {rs_arr(c['f'])},",
            f"        kinetic: {c['kinetic']!r},",
            f"        potential: {c['potential']!r},",
            "    },",
        ]
    lines += ["];", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))


def write_json_fixture(path, cases):
    data = {
        "generator": "tools/derive_model.py",
        "description": "M(q), bias F(q,qd) (Coriolis/centrifugal + gravity; no friction/motor), "
                       "kinetic and potential energy; q = (w, phi, alpha, theta)",
        "parameters": {k: v for k, v in TABLE_I.items()},
        "seed": SEED,
        "cases": cases,
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n")


# ------------------------------------------------------------------------ main
def build_report(model_lines, findings, eq_lines, check_lines):
    hdr = [
        "# Derivation report (generated by tools/derive_model.py; do not edit)", "",
        "Independent sympy derivation of the perching model of Morozovsky & Bewley, "
        "\"Stair Climbing via Successive Perching\", Sec. II-III, compared with the printed "
        "equations. Conventions: q = (w, phi, alpha, theta); n = (-cos a, sin a), "
        "d = (sin a, cos a); p_S = (r+rho) n - w d, p_T = p_S + L_T d, "
        "p_C = p_S + L_C (sin theta, cos theta); m = m_S + m_T + m_C. "
        "`derived - printed` is simplified symbolically.", "",
        "## Summary of disagreements with the printed equations", "",
    ]
    summ = []
    for i, diff, diff_g in findings:
        summ.append(f"- **F{i+1}**: derived - printed = {fmt(diff)}"
                    + ("" if diff == diff_g else f"; after q->g: {fmt(diff_g)}"))
    summ += [
        "- All ten printed entries of M (M11..M44) and F1, F2, F3 match the derivation "
        "exactly (simplified difference = 0), including every sign and factor of the velocity "
        "terms (F1: alphad^2 (m_T L_T - m w) + m_C L_C thetad^2 cos(alpha-theta); "
        "F3: 2 alphad wd (m w - m_T L_T) - m_C L_C thetad^2 ((r+rho) cos + w sin)(alpha-theta); "
        "F4: m_C L_C ((r+rho) alphad^2 cos - 2 alphad wd cos + w alphad^2 sin)(alpha-theta)). "
        "The printed V matches exactly.",
        "- **T_S**: the second squared term is printed twice (a repeated line); the "
        "components themselves are correct (they are -ydot_S and -xdot_S).",
        "- **T_C**: misplaced parenthesis; intended "
        "`m_C[(wd cos a - ad((r+rho) cos a + w sin a) + L_C thd sin th)^2 + "
        "(ad((r+rho) sin a - w cos a) - wd sin a + L_C thd cos th)^2]` "
        "(= |p_C'|^2, components -ydot_C and xdot_C).",
        "- **S_NS (9)** is called orthonormal but its first two columns are not orthogonal "
        "(only normalised); harmless for (11)-(19).",
        "- (14)-(17) are correct (see below).",
        "- Minor typography elsewhere in II-III: `delta a-dot` for `delta q-dot` in (6); "
        "`[S_NS^T M(q) S]^-1` for `[S_NS^T M(q) S_NS]^-1` in (19); `N_C = 0_{7x2}` should be "
        "`0_{8x2}`; R_D is printed as `int (Theta^T Q_C Theta + R_C) dtau`, i.e. "
        "`int Theta^T Q_C Theta dtau + h R_C`; the law `u~ = K x-bar` uses the sign "
        "convention opposite to python-control/MATLAB dlqr (u = -K x).",
        "",
    ]
    return "\n".join(hdr + summ + model_lines + eq_lines + check_lines) + "\n"


def main():
    q, qd, p = make_symbols()
    M, F, T, V = derive_M_F(q, qd, p)
    # energy consistency: T = 1/2 qd^T M qd
    assert sp.simplify(T - (qd.T * M * qd)[0] / 2) == 0
    # power identity: qd.F = 1/2 qd^T (dM/dt) qd + dV/dt (checks F's velocity terms vs M)
    Mdot = sum((sp.diff(M, c) * v for c, v in zip(q, qd)), sp.zeros(4, 4))
    dVdt = sum(sp.diff(V, c) * v for c, v in zip(q, qd))
    assert sp.simplify(sp.expand((qd.T * F)[0] - (qd.T * Mdot * qd)[0] / 2 - dVdt)) == 0
    model_lines, findings = compare_model(q, qd, p, M, F, V)
    eq_lines, eq_ok = check_equilibrium(q, qd, p, V)
    cases = sample_states(np.random.default_rng(SEED))
    values = evaluate_cases(q, qd, p, M, F, T, V, cases)
    dev = crosscheck_numeric_lagrange(q, qd, p, T, V, cases, values)
    print(f"numeric Lagrange cross-check (mpmath.diff of T, V): max rel deviation {dev:.2e}")
    assert dev < 1e-14, dev
    check_lines = [
        "## Self-checks", "",
        "- T = 1/2 qd^T M qd (symbolic): holds.",
        "- Power identity qd.F = 1/2 qd^T (dM/dt) qd + dV/dt (symbolic): holds.",
        f"- Fixture values of M and F re-derived at every case by 30-digit numerical "
        f"differentiation of T and V alone (mpmath.diff): max relative deviation {dev:.1e} "
        "(i.e. only the final rounding to f64).", ""]
    REPORT_PATH.write_text(build_report(model_lines, findings, eq_lines, check_lines))
    write_rust_fixture(FIXTURE_RS, values)
    write_json_fixture(FIXTURE_JSON, values)
    print(f"wrote {REPORT_PATH.relative_to(ROOT)}, {FIXTURE_RS.relative_to(ROOT)}, "
          f"{FIXTURE_JSON.relative_to(ROOT)} ({len(values)} cases); equilibrium ok: {eq_ok}")


if __name__ == "__main__":
    main()
