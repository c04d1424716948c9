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

The second part is the contact of the treads' straight run with a step-edge cylinder (radius rho,
centre e), sb_model::edge_contact: the gap g = n.(p_S - e) - (r + rho), the contact position
w = -d.(p_S - e), the normal row J_n = dg/dz, the rolling row J_t from the velocity of the belt's
material point at the contact (carried by the tread assembly, driven along the run by the
sprocket's rim), and both rows' rate terms J' z'. It checks symbolically that the normal velocity
of that belt point is g', and that on the edge g = 0, J_n J = 0 and J_t J = -a1 (the no-slip row
(1, r, -(r + rho), 0) of eq 9), and writes the contact at fixed states to the same fixture
(crates/sb-model/tests/edge_contact.rs compares).

The third part is the whole belt against the edge (sb_model::edge_contact::belt_contact): the
capsule around the segment from p_S to the idler's axis p_F = p_S + 2 L_T d, radius r, made of
the lower run (the edge contact above), the upper run and the two end arcs wrapped on the
sprockets. Each part's gap is its own distance function (a run's line, a sprocket's circle), its
J_t the slip of the belt's material point (on an arc it moves with the rim, v_c + phi' r perp(u));
the script checks that each part's normal velocity is g', that the lower run is the edge contact,
and that at the run's ends the arcs' gap, J_n and J_t equal the run's (the capsule's gap is C^1:
a contact passes from the run onto an arc without an impact; only the rate terms jump, with the
curvature), and writes every part at fixed states to the same fixture.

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


def edge_contact(p, z, zd):
    """The straight run on the edge cylinder centred at e: gap, w, w', J_n, J_t, J_n' z', J_t' z',
    from the geometry and the belt point's velocity; and the symbols of e."""
    ex, ey = sp.symbols("e_x e_y", real=True)
    a, ad, phid = z[2], zd[2], zd[3]
    d = sp.Matrix([sp.sin(a), sp.cos(a)])
    n = sp.Matrix([-sp.cos(a), sp.sin(a)])
    rel = sp.Matrix([z[0] - ex, z[1] - ey])
    v_s = sp.Matrix([zd[0], zd[1]])
    gap = n.dot(rel) - (p["r"] + p["rho"])
    w = -d.dot(rel)
    # d/dt along the motion (z' only: no z'' appears in a position or rate function here).
    dt = lambda e: e.jacobian(z) * zd if isinstance(e, sp.MatrixBase) else sum(sp.diff(e, z[j]) * zd[j] for j in range(5))
    # A point of the tread assembly at fixed local coordinates (a_n, b_d) from p_S moves at
    # v_s + a_n n' + b_d d'; the sprocket's rim point at -r n moves at v_s + r phi' (cos, -sin)
    # (phi + pi/2): the rim drives the belt, so the belt's speed along the run relative to the
    # assembly is d.(v_rim - v_assembly(-r, 0)).
    v_assembly = lambda a_n, b_d: v_s + a_n * dt(n) + b_d * dt(d)
    v_rim = v_s + p["r"] * phid * sp.Matrix([sp.cos(a + sp.pi / 2), -sp.sin(a + sp.pi / 2)])
    belt = d.dot(v_rim - v_assembly(-p["r"], 0))
    v_point = v_assembly(-p["r"], w) + belt * d
    v_t = sp.simplify(d.dot(v_point))
    v_n = sp.simplify(n.dot(v_point))
    assert sp.simplify(v_n - dt(gap)) == 0, "the belt point's normal velocity is g'"
    J_n = sp.Matrix([[sp.diff(gap, zi) for zi in z]])
    J_t = sp.Matrix([[sp.diff(v_t, zdi) for zdi in zd]])
    assert sp.simplify(v_t - (J_t * zd)[0]) == 0, "the slip rate is linear in z'"
    rate = lambda J: sp.simplify(sum(sp.diff((J * zd)[0], z[j]) * zd[j] for j in range(5)))
    out = {"gap": gap, "w": w, "w_rate": sp.simplify(dt(w)), "normal": J_n, "tangent": J_t,
           "normal_rate": rate(J_n), "tangent_rate": rate(J_t)}
    return (ex, ey), out


def edge_contact_check(p, z, zd, c, e_syms):
    """On the edge (e = 0): g = 0, J_n J = 0, J_t J = -a1."""
    q = sp.Matrix(sp.symbols("w phi_e alpha_e theta_e", real=True))
    w, ph, a, th = q
    R = p["r"] + p["rho"]
    p_s = R * sp.Matrix([-sp.cos(a), sp.sin(a)]) - w * sp.Matrix([sp.sin(a), sp.cos(a)])
    z_of_q = sp.Matrix([p_s[0], p_s[1], a, ph, th])
    J = z_of_q.jacobian(q)
    subs = dict(zip(list(z), list(z_of_q)))
    subs.update({e_syms[0]: 0, e_syms[1]: 0})
    a1 = sp.Matrix([[1, p["r"], -R, 0]])
    ok = sp.simplify(c["gap"].subs(subs)) == 0 and sp.simplify(c["w"].subs(subs) - w) == 0
    ok &= all(sp.simplify(x) == 0 for x in c["normal"].subs(subs) * J)
    ok &= all(sp.simplify(x) == 0 for x in c["tangent"].subs(subs) * J + a1)
    return ok


def belt_contact(p, z, zd, e_syms):
    """The whole belt against the edge cylinder: the belt is the capsule around the segment from
    the drive sprocket's axis p_S to the idler's p_F = p_S + l d (l = 2 L_T), radius r. Its parts:
    the lower run (the edge model's, `edge_contact` above), the upper run, and the two end arcs
    wrapped on the sprockets. For each part: the gap, J_n, J_t and their rate terms, from the
    part's own distance function and the velocity of the belt's material point at the contact
    (on an arc the belt moves with the sprocket's rim, which turns at phi' like the drive
    sprocket's: same radius, same belt). Returns {part: dict} (unsimplified: the arcs' square
    roots make sympy's simplify slow; `belt_check` tests the identities at random points)."""
    ex, ey = e_syms
    a, ad, phid = z[2], zd[2], zd[3]
    l = 2 * p["L_T"]
    R = p["r"] + p["rho"]
    d = sp.Matrix([sp.sin(a), sp.cos(a)])
    n = sp.Matrix([-sp.cos(a), sp.sin(a)])
    dt = lambda e: sum(sp.diff(e, z[j]) * zd[j] for j in range(5))
    perp_cw = lambda u: sp.Matrix([u[1], -u[0]])  # omega x (u) for a clockwise-positive angle
    rate = lambda J: sum(sp.diff((J * zd)[0], z[j]) * zd[j] for j in range(5))
    e = sp.Matrix([ex, ey])
    p_s = sp.Matrix([z[0], z[1]])
    s_sym = sp.Symbol("s")
    out = {}
    # The runs: the contact point slides along the assembly; the belt point there moves with the
    # assembly (its point at c = p_S + w d, w frozen) plus the belt's drive along the run, i.e. at
    # that point's velocity plus phi' r perp(u), u the unit vector from the run's line to the edge.
    for name, u in (("lower_run", -n), ("upper_run", n)):
        gap = u.dot(e - p_s) - R  # distance from the run's line (on u's side) less r + rho
        w = d.dot(e - p_s)
        v_c = sp.Matrix([dt(p_s[i] + s_sym * d[i]) for i in range(2)]).subs(s_sym, w)
        v_point = v_c + ad * p["r"] * perp_cw(u) + (phid - ad) * p["r"] * perp_cw(u)
        t = sp.Matrix([-u[1], u[0]])
        v_t = sp.expand(t.dot(v_point))
        J_n = sp.Matrix([[sp.diff(gap, zi) for zi in z]])
        J_t = sp.Matrix([[sp.diff(v_t, zdi) for zdi in zd]])
        out[name] = {"gap": gap, "normal": J_n, "tangent": J_t, "normal_rate": rate(J_n), "tangent_rate": rate(J_t),
                     "v_t": v_t, "v_n": -u.dot(v_point), "gap_rate": dt(gap)}
    # The arcs: the belt is wrapped on the sprocket centred at c = p_S + s d (s = l or 0), so the
    # gap is |e - c| - (r + rho) and the belt point at c + r u moves with the rim: c' + phi' r perp(u).
    for name, s in (("idler", l), ("drive", 0)):
        c = p_s + s * d
        D = sp.sqrt((e - c).dot(e - c))
        u = (e - c) / D
        gap = D - R
        v_c = sp.Matrix([dt(c[0]), dt(c[1])])
        v_point = v_c + phid * p["r"] * perp_cw(u)
        t = sp.Matrix([-u[1], u[0]])
        v_t = t.dot(v_point)
        J_n = sp.Matrix([[sp.diff(gap, zi) for zi in z]])
        J_t = sp.Matrix([[sp.diff(v_t, zdi) for zdi in zd]])
        out[name] = {"gap": gap, "normal": J_n, "tangent": J_t, "normal_rate": rate(J_n), "tangent_rate": rate(J_t),
                     "v_t": v_t, "v_n": -u.dot(v_point), "gap_rate": dt(gap)}
    return out


def belt_check(p, z, zd, belt, lower_run_contact, e_syms, rng):
    """At 20 random points (30 digits; an identity of these analytic functions that holds there
    holds everywhere but on a null set): each part's normal velocity of the belt point is g' and
    its slip is J_t z'; the lower run is the edge contact above; at the run's ends (w = l and
    w = 0, the edge on the run's side) the arcs' gap and both rows equal the run's: the capsule's
    gap is C^1 and the rows are continuous, so a contact passes from the run onto an arc without
    an impact."""
    syms = list(z) + list(zd) + list(e_syms)
    for _ in range(20):
        vals = {p[k]: sp.Float(v * rng.uniform(0.8, 1.2), 30) for k, v in TABLE_I.items()}
        vals[p["rho"]] = sp.Float(rng.uniform(0.0, 0.05), 30)
        vals.update({s: sp.Float(rng.uniform(-1, 1), 30) for s in syms})
        num = lambda x: sp.N(x.subs(vals), 30)
        small = lambda x: abs(num(x)) < 1e-20
        for part, c in belt.items():
            if not (small(c["v_n"] - c["gap_rate"]) and small(c["v_t"] - (c["tangent"] * zd)[0])):
                print(f"{part}: g' or J_t z' is not the belt point's", file=sys.stderr)
                return False
        lr = belt["lower_run"]
        for k in ("gap", "normal_rate", "tangent_rate"):
            if not small(lr[k] - lower_run_contact[k]):
                return False
        if not all(small(x) for x in list(lr["normal"] - lower_run_contact["normal"]) + list(lr["tangent"] - lower_run_contact["tangent"])):
            return False
        # The edge at the run's ends, r + rho + g0 from the run on the -n side.
        a = z[2]
        d = sp.Matrix([sp.sin(a), sp.cos(a)])
        n = sp.Matrix([-sp.cos(a), sp.sin(a)])
        g0 = sp.Float(rng.uniform(0.0, 0.05), 30)
        for arc, s in (("idler", 2 * p["L_T"]), ("drive", 0)):
            e_at = sp.Matrix([z[0], z[1]]) + s * d - (p["r"] + p["rho"] + g0) * n
            at = {e_syms[0]: e_at[0].subs(vals), e_syms[1]: e_at[1].subs(vals)}
            diff = [belt[arc]["gap"] - lr["gap"]] + list(belt[arc]["normal"] - lr["normal"]) + list(belt[arc]["tangent"] - lr["tangent"])
            vals_at = dict(vals)
            vals_at.update({k: sp.N(v.subs(vals), 30) for k, v in at.items()})
            if not all(abs(sp.N(x.subs(vals_at), 30)) < 1e-20 for x in diff):
                print(f"{arc}: the rows jump at the run's end", file=sys.stderr)
                return False
    return True


def edge_cases(rng):
    out = []
    for k in range(N_CASES):
        e = [rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)]
        z = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-3, 3), rng.uniform(-9, 9), rng.uniform(-3, 3)]
        zd = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-5, 5), rng.uniform(-30, 30), rng.uniform(-5, 5)]
        rho = 0.0 if k == N_CASES - 1 else TABLE_I["rho"]
        out.append((rho, e, z, zd))
    return out


def evaluate_edge(p, z, zd, e_syms, c, case):
    rho, ev, zv, zdv = case
    vals = {p[k]: sp.Float(v, 30) for k, v in TABLE_I.items()}
    vals[p["rho"]] = sp.Float(rho, 30)
    vals.update({s: sp.Float(v, 30) for s, v in zip(list(z) + list(zd) + list(e_syms), zv + zdv + ev)})
    num = lambda x: float(sp.N(x.subs(vals), 30))
    row = {k: num(c[k]) for k in ("gap", "w", "w_rate", "normal_rate", "tangent_rate")}
    row.update({"normal": [num(x) for x in c["normal"]], "tangent": [num(x) for x in c["tangent"]]})
    row.update({"rho": rho, "edge": ev, "z": zv, "zd": zdv})
    return row


BELT_PARTS = ("lower_run", "upper_run", "idler", "drive")


def belt_cases(rng):
    """States with the edge's centre placed so that each part is the nearest: on a run's side
    between the sprockets, or beyond an end in a random direction of the outer half-plane."""
    out = []
    for k in range(2 * len(BELT_PARTS)):
        part = BELT_PARTS[k % len(BELT_PARTS)]
        rho = 0.0 if k == 2 * len(BELT_PARTS) - 1 else TABLE_I["rho"]
        z = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-3, 3), rng.uniform(-9, 9), rng.uniform(-3, 3)]
        zd = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-5, 5), rng.uniform(-30, 30), rng.uniform(-5, 5)]
        a = z[2]
        d = np.array([np.sin(a), np.cos(a)])
        n = np.array([-np.cos(a), np.sin(a)])
        l = 2 * TABLE_I["L_T"]
        off = TABLE_I["r"] + rho + rng.uniform(-0.01, 0.05)
        ps = np.array(z[:2])
        if part in ("lower_run", "upper_run"):
            e = ps + rng.uniform(0.02, l - 0.02) * d + (-off if part == "lower_run" else off) * n
        else:
            psi = rng.uniform(-1.4, 1.4)  # from the axis' outward direction
            out_dir = d if part == "idler" else -d
            u = np.cos(psi) * out_dir + np.sin(psi) * n
            e = ps + (l if part == "idler" else 0.0) * d + off * u
        out.append((part, rho, list(e), z, zd))
    return out


def evaluate_belt(p, z, zd, e_syms, belt, case):
    part, rho, ev, zv, zdv = case
    vals = {p[k]: sp.Float(v, 30) for k, v in TABLE_I.items()}
    vals[p["rho"]] = sp.Float(rho, 30)
    vals.update({s: sp.Float(v, 30) for s, v in zip(list(z) + list(zd) + list(e_syms), zv + zdv + ev)})
    num = lambda x: float(sp.N(x.subs(vals), 30))
    c = belt[part]
    row = {k: num(c[k]) for k in ("gap", "normal_rate", "tangent_rate")}
    row.update({"normal": [num(x) for x in c["normal"]], "tangent": [num(x) for x in c["tangent"]]})
    row.update({"part": BELT_PARTS.index(part), "rho": rho, "edge": ev, "z": zv, "zd": zdv})
    return row


def belt_fixture_lines(rows):
    lines = struct_lines(
        ["// The whole belt (the capsule: lower run, upper run, idler arc, drive-sprocket arc; part 0-3)",
         "// against the edge cylinder at fixed states: gap, rows and rate terms of the part named",
         "// (sb_model::edge_contact::belt_contact)."],
        "BeltCase",
        [("part", "u8"), ("rho", F), ("edge", "[f64; 2]"), ("z", VEC5), ("zd", VEC5), ("gap", F),
         ("normal", VEC5), ("tangent", VEC5), ("normal_rate", F), ("tangent_rate", F)],
        "BELT_CASES",
    )
    for r in rows:
        lines += ["    BeltCase {", f"        part: {r['part']},", f"        rho: {float(r['rho'])!r},",
                  f"        edge: {rs(r['edge'])},", f"        z: {rs(r['z'])},", f"        zd: {rs(r['zd'])},",
                  f"        gap: {r['gap']!r},", f"        normal: {rs(r['normal'])},", f"        tangent: {rs(r['tangent'])},"]
        lines += [f"        {k}: {r[k]!r}," for k in ("normal_rate", "tangent_rate")]
        lines.append("    },")
    lines.append("];")
    return lines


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


def struct_lines(comment, name, fields, const):
    """The fixture's struct of `fields` (name, Rust type) and the opening of its const array."""
    lines = ["", *comment, "", "#[derive(Debug, Clone, Copy)]", f"pub struct {name} {{"]
    lines += [f"    pub {f}: {t}," for f, t in fields]
    lines += ["}", "", "#[rustfmt::skip]",
              "#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]",
              f"pub const {const}: &[{name}] = &["]
    return lines


VEC5, F = "[f64; 5]", "f64"


def edge_fixture_lines(rows):
    lines = struct_lines(
        ["// The straight run on the edge cylinder (centre edge, radius rho) at fixed states: gap, w, w',",
         "// the normal and rolling rows and their rate terms, from the geometry and the belt point's",
         "// velocity (sb_model::edge_contact)."],
        "EdgeCase",
        [("rho", F), ("edge", "[f64; 2]"), ("z", VEC5), ("zd", VEC5), ("gap", F), ("w", F), ("w_rate", F),
         ("normal", VEC5), ("tangent", VEC5), ("normal_rate", F), ("tangent_rate", F)],
        "EDGE_CASES",
    )
    for r in rows:
        lines += ["    EdgeCase {", f"        rho: {float(r['rho'])!r},", f"        edge: {rs(r['edge'])},",
                  f"        z: {rs(r['z'])},", f"        zd: {rs(r['zd'])},"]
        lines += [f"        {k}: {r[k]!r}," for k in ("gap", "w", "w_rate")]
        lines += [f"        normal: {rs(r['normal'])},", f"        tangent: {rs(r['tangent'])},"]
        lines += [f"        {k}: {r[k]!r}," for k in ("normal_rate", "tangent_rate")]
        lines.append("    },")
    lines.append("];")
    return lines


def fixture_text(rows, edge_rows, belt_rows):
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
    lines += edge_fixture_lines(edge_rows)
    lines += belt_fixture_lines(belt_rows)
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
    e_syms, contact = edge_contact(p, z, zd)
    if not edge_contact_check(p, z, zd, contact, e_syms):
        print("FAIL: the edge contact on the edge is not the edge model's rolling", file=sys.stderr)
        return 1
    print("edge contact: g' = n.v_belt; on the edge g = 0, J_n J = 0, J_t J = -a1 (symbolic)")
    print("J_n =", contact["normal"], " J_t =", contact["tangent"])
    print("J_n' z' =", contact["normal_rate"], " J_t' z' =", contact["tangent_rate"])
    belt = belt_contact(p, z, zd, e_syms)
    if not belt_check(p, z, zd, belt, contact, e_syms, np.random.default_rng(SEED + 1)):
        print("FAIL: the belt's lower run is not the edge contact, or the capsule's rows jump at the run's ends", file=sys.stderr)
        return 1
    print("belt: each part's g' = -u.v_belt, v_t = J_t z'; the lower run is the edge contact; gap, J_n, J_t continuous at both ends (20 points, 30 digits)")
    for part in BELT_PARTS[2:]:
        print(f"{part}: J_n' z' =", belt[part]["normal_rate"], " J_t' z' =", belt[part]["tangent_rate"])
    rng = np.random.default_rng(SEED)
    rows = [evaluate(p, z, zd, M, h, T, V, c) for c in cases(rng)]
    edge_rows = [evaluate_edge(p, z, zd, e_syms, contact, c) for c in edge_cases(rng)]
    belt_rows = [evaluate_belt(p, z, zd, e_syms, belt, c) for c in belt_cases(rng)]
    text = fixture_text(rows, edge_rows, belt_rows)
    if args.check:
        same = FIXTURE.exists() and FIXTURE.read_text() == text
        print("fixture", "current" if same else "differs")
        return 0 if same else 1
    FIXTURE.write_text(text)
    print(f"wrote {FIXTURE.relative_to(ROOT)} ({len(rows)} model cases, {len(edge_rows)} contact cases, {len(belt_rows)} belt cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
