#!/usr/bin/env python3
"""The 10 s `balance` scenario written plainly in Python: what a user would write instead.

Same plant, same controller, same scenario as `switchblade balance --ideal-sensors` (the Rust
crates sb-model, sb-control, sb-sim), but with NumPy for the model and SciPy's `solve_ivp`
(RK45, rtol 1e-8, atol 1e-11, the Rust simulation defaults) for the integration, its `events` for the
contact switches. Nothing is vectorised or compiled: one function per equation, as in the paper.

- Plant: q = (w, phi, alpha, theta); M(q) q'' = B tau - F(q, q') + friction (+ constraint forces),
  projected onto the null space S of the active constraints (eq 12). The four contact modes NS, T,
  C, TC; a stuck contact breaks away when its constraint force |lambda| reaches the static bound
  (tread: mu_s m g r / max(|sin alpha|, 0.05), chassis: c_s) and then slides the way lambda was
  holding back, s = -sgn(lambda), against kinetic friction -bound*s; a sliding contact sticks when
  s*(relative rate) falls through zero, as an inelastic impact q'+ = S (S^T M S)^-1 S^T M q'-,
  unless the stuck contact could not hold (then its slip direction flips). The integrated state
  also carries the three work integrals (motor input, friction, back-EMF) like the Rust plant, so
  that the integrator's error norm sees the same 11 components.
- Controller (every h = 0.01 s, zero-order hold): u_fb = K_paper [x - x*; xi] with
  K_paper = -K (python-control's K from tests/fixtures/design_reference.json), the friction
  compensator of eq 20 (a_S = 0.06, b_S = b_T = 0.04, a_T = 0), u = sat(u_fb + u* + u_F), and
  xi <- clamp(xi + h C (x - x*), +-10) only when no command saturated.
- Scenario: horizontal equilibrium, at rest in mode TC, chassis pitched +0.05 rad, ideal sensors.

Then it checks that it reproduces the Rust trajectory (the /state channel of the Rust MCAP log,
q and q' at every control instant, and the mode sequence) and times itself.

Usage:
  .venv/bin/python benches/python/reference_balance.py [--mcap RUST.mcap] [--repeat 3] [--json OUT]

Without --mcap it runs `cargo run --release --bin switchblade -- balance --ideal-sensors --quiet
--out <tmp>.mcap` first. Exit code 0 when the trajectories agree within the tolerances below,
1 when they do not.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURE = os.path.join(ROOT, "tests", "fixtures", "design_reference.json")

# ---------------------------------------------------------------------------------------------
# Tolerances of the trajectory comparison.
# Both integrators are Dormand-Prince 5(4) at rtol 1e-8, atol 1e-11, but with different
# step-size controllers (SciPy: I controller, growth <= 10, its own starting step; Rust: PI
# controller, growth <= 5, the step carried across control periods) and different event root
# finders (SciPy: brentq to 4 eps; Rust: Illinois to a 1e-12 s bracket, far side). They take
# different steps, so the two trajectories may differ by the global integration error, and a
# stick-slip event can amplify a difference (a breakaway located at a slightly different time
# changes the rates by ~ accel * dt). Measured (rtol 1e-8): 2.5e-10 rad on the angles, 3.1e-11 m
# on w, 3.3e-9 rad/s on the rates over the whole 10 s run, with the same 36 switches in the same
# order (event times within 3.7e-9 s). The tolerances are ~30-40x above that, so that a different
# machine's libm or SciPy version does not trip them, and still far below the effect of any modelling
# difference (dropping the 1/sin(alpha) of eq 20, a 0.05 % change of u_F here, moves the angles
# by 5e-4 rad and shifts four mode switches by one control period).
# ---------------------------------------------------------------------------------------------
TOL_ANGLE = 1e-8  # rad, on phi, alpha, theta
TOL_W = 1e-9  # m, on w
TOL_RATE = 1e-7  # rad/s on phi', alpha', theta' (m/s on w')

# ---------------------------------------------------------------------------------------------
# Parameters (Table I, as in the design fixture) and the scenario
# ---------------------------------------------------------------------------------------------
with open(FIXTURE) as f:
    REF = json.load(f)
PAR = REF["parameters"]

m_C, m_T, m_S = PAR["m_C"], PAR["m_T"], PAR["m_S"]
L_C, L_T, r, rho = PAR["L_C"], PAR["L_T"], PAR["r"], PAR["rho"]
mu_k = PAR["mu_k"]
mu_s = mu_k  # static tread coefficient: defaults to mu_k
c_T = PAR["c_T"]
c_s = c_T  # static chassis friction: defaults to c_T
sigma_S, zeta_S, sigma_T, zeta_T = PAR["sigma_S"], PAR["zeta_S"], PAR["sigma_T"], PAR["zeta_T"]
J_SM, J_TM, J_C, J_T, J_S = PAR["J_SM"], PAR["J_TM"], PAR["J_C"], PAR["J_T"], PAR["J_S"]
g = PAR["g"]
m = m_S + m_T + m_C
R = r + rho
TREAD_LENGTH = 2 * L_T
MIN_SIN_ALPHA = 0.05

H = REF["h"]  # control period, 0.01 s
DURATION = 10.0
PITCH0 = 0.05
RTOL, ATOL = 1e-8, 1e-11  # sb-sim's closed_loop::simulation_tolerances
MAX_EVENTS_PER_STEP = 200

K_PAPER = -np.array(REF["K_CONSISTENT"])  # u_fb = K_paper x_bar (python-control: u = -K x)
X_STAR = np.array(REF["X_STAR"])
U_STAR = np.array(REF["U_STAR"])
W_STAR = REF["W_STAR"]
C_INT = np.array([[1.0, -1.0, 0, 0, 0, 0], [0, 1.0, -1.0, 0, 0, 0]])  # eq 21
A_S, B_S, A_T, B_T = 0.06, 0.04, 0.0, 0.04  # friction compensator, eq 20
INTEGRAL_LIMIT = 10.0

B_IN = np.array([[0.0, 0.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 1.0]])  # eq 4
A_NO_SLIP = np.array([1.0, r, -R, 0.0])  # eq 7
A_TREAD = np.array([0.0, 1.0, -1.0, 0.0])  # phi' = alpha'
A_CHASSIS = np.array([0.0, 0.0, 1.0, -1.0])  # alpha' = theta'

# ---------------------------------------------------------------------------------------------
# Model (sb-model)
# ---------------------------------------------------------------------------------------------


def mass_matrix(q):
    w, alpha, theta = q[0], q[2], q[3]
    sd, cd = math.sin(alpha - theta), math.cos(alpha - theta)
    a = m_C * L_C
    m13 = -R * m
    m14 = -a * sd
    m22 = J_S + J_SM
    m24 = -J_SM
    m33 = J_T + J_TM + m_T * L_T * (L_T - 2 * w) + m * (R * R + w * w)
    m34 = a * (R * sd - w * cd) - J_TM
    m44 = m_C * L_C * L_C + J_C + J_SM + J_TM
    return np.array([
        [m, 0.0, m13, m14],
        [0.0, m22, 0.0, m24],
        [m13, 0.0, m33, m34],
        [m14, m24, m34, m44],
    ])


def bias_vector(q, qd):
    w, alpha, theta = q[0], q[2], q[3]
    wd, alphad, thetad = qd[0], qd[2], qd[3]
    sd, cd = math.sin(alpha - theta), math.cos(alpha - theta)
    sa, ca = math.sin(alpha), math.cos(alpha)
    a = m_C * L_C
    tread_moment = m_T * L_T - m * w
    f1 = tread_moment * alphad**2 + a * thetad**2 * cd - m * g * ca
    f3 = (-2 * tread_moment * wd * alphad - a * thetad**2 * (R * cd + w * sd)
          + m * g * R * ca - g * tread_moment * sa)
    f4 = a * (R * alphad**2 * cd - 2 * alphad * wd * cd + alphad**2 * w * sd - g * math.sin(theta))
    return np.array([f1, 0.0, f3, f4])


def tread_friction_bound(alpha, mu):
    """mu m g r / sin(alpha), with |sin alpha| guarded at 0.05 (eq 2)."""
    return mu * m * g * r / max(abs(math.sin(alpha)), MIN_SIN_ALPHA)


def basis(tread_stuck, chassis_stuck):
    """Null-space basis S of the active constraints (columns), as sb-model's default basis."""
    if not tread_stuck and not chassis_stuck:  # NS
        cols = [[-r, 1, 0, 0], [R, 0, 1, 0], [0, 0, 0, 1]]
    elif tread_stuck and not chassis_stuck:  # T
        cols = [[rho, 1, 1, 0], [0, 0, 0, 1]]
    elif chassis_stuck and not tread_stuck:  # C
        cols = [[-r, 1, 0, 0], [R, 0, 1, 1]]
    else:  # TC
        cols = [[rho, 1, 1, 1]]
    return np.array(cols, dtype=float).T


def constraint_rows(tread_stuck, chassis_stuck):
    rows = [A_NO_SLIP]
    if tread_stuck:
        rows.append(A_TREAD)
    if chassis_stuck:
        rows.append(A_CHASSIS)
    return np.array(rows)


def kinetic_energy(q, qd):
    return 0.5 * qd @ mass_matrix(q) @ qd


def potential_energy(q):
    w, alpha, theta = q[0], q[2], q[3]
    return g * (m * (R * math.sin(alpha) - w * math.cos(alpha)) + m_T * L_T * math.cos(alpha)
                + m_C * L_C * math.cos(theta))


# ---------------------------------------------------------------------------------------------
# Hybrid plant (sb-sim plant.rs, hybrid.rs)
# ---------------------------------------------------------------------------------------------


class Contacts:
    """Which contacts are stuck, the slip directions of the sliding ones, impact losses."""

    def __init__(self, tread_stuck, chassis_stuck, tread_slip=0.0, chassis_slip=0.0, impact_loss=0.0):
        self.tread_stuck = tread_stuck
        self.chassis_stuck = chassis_stuck
        self.tread_slip = tread_slip
        self.chassis_slip = chassis_slip
        self.impact_loss = impact_loss

    def copy(self):
        return Contacts(self.tread_stuck, self.chassis_stuck, self.tread_slip, self.chassis_slip,
                        self.impact_loss)

    def mode(self):
        return {(False, False): "NS", (True, False): "T", (False, True): "C",
                (True, True): "TC"}[(self.tread_stuck, self.chassis_stuck)]


def evaluate(c, q, qd, u):
    """q'', the stiction forces (lambda_2, lambda_3) and the powers, with held command u."""
    drive = B_IN @ np.array([sigma_S * u[0], sigma_T * u[1]])
    emf = B_IN @ np.array([-zeta_S * (qd[3] - qd[1]), -zeta_T * (qd[3] - qd[2])])
    friction = np.zeros(4)
    if not c.tread_stuck:
        f = tread_friction_bound(q[2], mu_k) * c.tread_slip
        friction += np.array([0.0, -f, f, 0.0])
    if not c.chassis_stuck:
        f = c_T * c.chassis_slip
        friction += np.array([0.0, 0.0, -f, f])
    force = drive + emf + friction - bias_vector(q, qd)
    M = mass_matrix(q)
    S = basis(c.tread_stuck, c.chassis_stuck)
    qdd = S @ np.linalg.solve(S.T @ M @ S, S.T @ force)  # eq 12
    A = constraint_rows(c.tread_stuck, c.chassis_stuck)
    lam = np.linalg.solve(A @ A.T, A @ (M @ qdd - force))  # A^T lambda = M q'' - Q (eq 8)
    lam_tread = lam[1] if c.tread_stuck else 0.0
    lam_chassis = lam[-1] if c.chassis_stuck else 0.0
    powers = (drive @ qd, -friction @ qd, -emf @ qd)
    return qdd, lam_tread, lam_chassis, powers


def rhs(t, y, c, u):
    q, qd = y[0:4], y[4:8]
    qdd, _, _, (p_in, p_fric, p_emf) = evaluate(c, q, qd, u)
    return np.concatenate([qd, qdd, [p_in, p_fric, p_emf]])


def contact_events(c, q, qd, u):
    """[tread, chassis]: stuck: static bound - |lambda|; sliding: s * relative rate."""
    if c.tread_stuck or c.chassis_stuck:
        _, lam_t, lam_c, _ = evaluate(c, q, qd, u)
    else:
        lam_t, lam_c = 0.0, 0.0
    if c.tread_stuck:
        tread = tread_friction_bound(q[2], mu_s) - abs(lam_t)
    else:
        tread = c.tread_slip * (qd[1] - qd[2])
    if c.chassis_stuck:
        chassis = c_s - abs(lam_c)
    else:
        chassis = c.chassis_slip * (qd[2] - qd[3])
    return tread, chassis


def tread_event(t, y, c, u):
    return contact_events(c, y[0:4], y[4:8], u)[0]


def chassis_event(t, y, c, u):
    return contact_events(c, y[0:4], y[4:8], u)[1]


for _event in (tread_event, chassis_event):
    _event.terminal = True
    _event.direction = -1  # only falling crossings switch


def impact(tread_stuck, chassis_stuck, q, qd):
    """Inelastic re-entry: q'+ = S (S^T M S)^-1 S^T M q'-."""
    M = mass_matrix(q)
    S = basis(tread_stuck, chassis_stuck)
    return S @ np.linalg.solve(S.T @ M @ S, S.T @ M @ qd)


def transition(c, index, y, u):
    """Breakaway or sticking of contact `index` (0 tread, 1 chassis) at state y."""
    q, qd = y[0:4], y[4:8]
    tread = index == 0
    nxt = c.copy()
    y_next = y.copy()
    if (c.tread_stuck if tread else c.chassis_stuck):
        # Breakaway: slide the way the constraint force was holding back.
        _, lam_t, lam_c, _ = evaluate(c, q, qd, u)
        lam = lam_t if tread else lam_c
        slip = -1.0 if lam > 0.0 else 1.0
        if tread:
            nxt.tread_slip, nxt.tread_stuck = slip, False
        else:
            nxt.chassis_slip, nxt.chassis_stuck = slip, False
        return nxt, y_next
    # The relative rate crossed zero: stick (inelastic impact), unless it cannot hold.
    cand = c.copy()
    if tread:
        cand.tread_stuck = True
    else:
        cand.chassis_stuck = True
    qd_after = impact(cand.tread_stuck, cand.chassis_stuck, q, qd)
    _, lam_t, lam_c, _ = evaluate(cand, q, qd_after, u)
    holds = abs(lam_t) <= tread_friction_bound(q[2], mu_s) if tread else abs(lam_c) <= c_s
    if holds:
        nxt.tread_stuck, nxt.chassis_stuck = cand.tread_stuck, cand.chassis_stuck
        nxt.impact_loss += max(kinetic_energy(q, qd) - kinetic_energy(q, qd_after), 0.0)
        y_next[4:8] = qd_after
        if tread:
            nxt.tread_slip = 0.0
        else:
            nxt.chassis_slip = 0.0
    elif tread:
        nxt.tread_slip = -c.tread_slip
    else:
        nxt.chassis_slip = -c.chassis_slip
    return nxt, y_next


def settle(c, y, u):
    """Before integrating: a stuck contact whose force already exceeds its bound breaks away."""
    changes = 0
    while changes < 4:
        g_tread, g_chassis = contact_events(c, y[0:4], y[4:8], u)
        if c.tread_stuck and g_tread < 0.0:
            c, y = transition(c, 0, y, u)
        elif c.chassis_stuck and g_chassis < 0.0:
            c, y = transition(c, 1, y, u)
        else:
            break
        changes += 1
    return c, y, changes


def advance(c, t, y, u, t_stop, events):
    """Integrate to t_stop with u held, switching contact modes at the located events."""
    c, y, changes = settle(c, y, u)
    if changes > 0:
        events.append((t, "breakaway", c.mode()))
    count = 0
    while t < t_stop:
        sol = solve_ivp(rhs, (t, t_stop), y, method="RK45", rtol=RTOL, atol=ATOL,
                        events=[tread_event, chassis_event], args=(c, u))
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed at t = {t}: {sol.message}")
        if sol.status == 0:  # reached t_stop
            t, y = t_stop, sol.y[:, -1]
            break
        # A terminal event: the earliest of the two (ties: the tread).
        hits = [(te[0], i, ye[0]) for i, (te, ye) in enumerate(zip(sol.t_events, sol.y_events)) if len(te)]
        t, index, y_hit = min(hits, key=lambda hit: (hit[0], hit[1]))
        before = c.copy()
        c, y = transition(c, index, y_hit, u)
        c, y, _ = settle(c, y, u)
        if (before.tread_stuck and not c.tread_stuck) or (before.chassis_stuck and not c.chassis_stuck):
            kind = "breakaway"
        elif c.mode() != before.mode():
            kind = "stick"
        else:
            kind = "reversal"
        events.append((t, kind, c.mode()))
        count += 1
        if count > MAX_EVENTS_PER_STEP:
            raise RuntimeError(f"chattering at t = {t}")
    return c, t, y


# ---------------------------------------------------------------------------------------------
# Controller (sb-control controller.rs, friction_comp.rs)
# ---------------------------------------------------------------------------------------------


def compensator_line(v, a, b):
    return min(max(v * a / b, -a), a)


def controller_step(x, xi):
    """One 100 Hz step: returns the saturated command and the next integral state."""
    x_tilde = x - X_STAR
    u_fb = K_PAPER @ np.concatenate([x_tilde, xi])
    u_f = np.array([
        compensator_line(u_fb[0], A_S, B_S) / max(abs(math.sin(x[1])), MIN_SIN_ALPHA),
        compensator_line(u_fb[1], A_T, B_T),
    ])
    raw = u_fb + U_STAR + u_f
    u = np.clip(raw, -1.0, 1.0)
    saturated = np.any(np.abs(raw) > 1.0)
    if not saturated:  # conditional integration (anti-windup)
        xi = np.clip(xi + H * (C_INT @ x_tilde), -INTEGRAL_LIMIT, INTEGRAL_LIMIT)
    return u, xi


# ---------------------------------------------------------------------------------------------
# The closed loop (sb-sim closed_loop.rs)
# ---------------------------------------------------------------------------------------------


def fallen(q):
    w = q[0]
    if w < -0.02 or w > TREAD_LENGTH + 0.02:
        return f"left the tread (w = {w})"
    if abs(q[3] - X_STAR[2]) > 1.0 or abs(q[2] - X_STAR[1]) > 0.8:
        return "tipped"
    return None


def simulate():
    """The balance run. Returns per control instant (t, q, q', mode), the events, the end."""
    q0 = np.array([W_STAR, X_STAR[0], X_STAR[1], X_STAR[2] + PITCH0])
    y = np.concatenate([q0, np.zeros(4), np.zeros(3)])
    c = Contacts(True, True)  # both stuck
    xi = np.zeros(2)
    steps = round(DURATION / H)
    samples, events, end = [], [], "completed"
    for k in range(steps + 1):
        t = k * H
        q, qd = y[0:4], y[4:8]
        x = np.concatenate([q[1:4], qd[1:4]])
        u, xi = controller_step(x, xi)
        samples.append((t, q.copy(), qd.copy(), c.mode(), kinetic_energy(q, qd) + potential_energy(q)))
        reason = fallen(q)
        if reason:
            end = reason
            break
        if k == steps:
            break
        c, _, y = advance(c, t, y, u, (k + 1) * H, events)
    return samples, events, end, c, y


# ---------------------------------------------------------------------------------------------
# Comparison with the Rust run
# ---------------------------------------------------------------------------------------------


def read_rust_log(path):
    from mcap.reader import make_reader

    states, events = [], []
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(topics=["/state", "/events"]):
            d = json.loads(message.data)
            if channel.topic == "/state":
                states.append((d["t"], np.array(d["q"]), np.array(d["qd"]), d["mode"]))
            elif d["kind"] != "end":
                events.append((d["t"], d["kind"], d["mode"]))
    return states, events


def run_rust(out_path):
    cmd = ["cargo", "run", "--release", "--quiet", "--bin", "switchblade", "--",
           "balance", "--ideal-sensors", "--quiet", "--out", out_path]
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def time_rust_cli(repeat):
    """Wall time of the release CLI process (`--quiet`, no log), best of `repeat`."""
    target = os.environ.get("CARGO_TARGET_DIR") or os.path.join(ROOT, "target")
    exe = os.path.join(target, "release", "switchblade")
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run([exe, "balance", "--ideal-sensors", "--quiet"], check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t0)
    return best


def compare(samples, rust_states):
    """Max deviations over the run and the first control instant beyond the tolerances."""
    n = min(len(samples), len(rust_states))
    angle = w = rate = 0.0
    first_bad = None
    mode_mismatch = []
    per_instant = []
    for i in range(n):
        t, q, qd, mode, _ = samples[i]
        tr, qr, qdr, mode_r = rust_states[i]
        if abs(t - tr) > 1e-9:
            raise RuntimeError(f"control instants differ: {t} vs {tr}")
        d_angle = np.max(np.abs(q[1:4] - qr[1:4]))
        d_w = abs(q[0] - qr[0])
        d_rate = np.max(np.abs(qd - qdr))
        per_instant.append((t, d_angle, d_w, d_rate))
        angle, w, rate = max(angle, d_angle), max(w, d_w), max(rate, d_rate)
        if first_bad is None and (d_angle > TOL_ANGLE or d_w > TOL_W or d_rate > TOL_RATE):
            first_bad = t
        if mode != mode_r:
            mode_mismatch.append(t)
    return {"instants": n, "max_angle": angle, "max_w": w, "max_rate": rate,
            "first_beyond_tolerance": first_bad, "mode_mismatches": mode_mismatch,
            "per_instant": per_instant}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mcap", help="the Rust run's MCAP log (default: run the CLI to make one)")
    ap.add_argument("--repeat", type=int, default=3, help="timed Python runs (best of); default 3")
    ap.add_argument("--rust-repeat", type=int, default=10, help="timed Rust CLI runs (best of)")
    ap.add_argument("--json", help="write the figures to this JSON file")
    args = ap.parse_args()

    mcap_path = args.mcap
    if mcap_path is None:
        mcap_path = os.path.join(tempfile.mkdtemp(prefix="sb-ref-"), "balance.mcap")
        run_rust(mcap_path)
    rust_states, rust_events = read_rust_log(mcap_path)

    times = []
    for _ in range(max(args.repeat, 1)):
        t0 = time.perf_counter()
        samples, events, end, c, y = simulate()
        times.append(time.perf_counter() - t0)
    py_time = min(times)

    cmp = compare(samples, rust_states)
    q, qd = y[0:4], y[4:8]
    energy_residual = ((kinetic_energy(q, qd) + potential_energy(q)) - samples[0][4]) - (
        y[8] - y[9] - y[10] - c.impact_loss)
    switches = sum(1 for e in events if e[1] != "reversal")
    rust_switches = sum(1 for e in rust_events if e[1] != "reversal")
    seq_py = [(kind, mode) for _, kind, mode in events]
    seq_rs = [(kind, mode) for _, kind, mode in rust_events]
    seq_same = seq_py == seq_rs
    event_dt = max((abs(a[0] - b[0]) for a, b in zip(events, rust_events)), default=0.0) if seq_same else math.nan
    rust_cli = time_rust_cli(args.rust_repeat)

    print("reference_balance.py: the 10 s balance scenario, ideal sensors, NumPy + SciPy solve_ivp "
          f"(RK45, rtol {RTOL:g}, atol {ATOL:g})")
    print(f"  end                        {end}, {len(samples)} control instants (Rust: {len(rust_states)})")
    print(f"  mode switches              {switches} (Rust: {rust_switches}); event sequence "
          f"{'identical' if seq_same else 'DIFFERENT'}" + (f", event times within {event_dt:.1e} s" if seq_same else ""))
    print(f"  mode at control instants   {cmp['instants'] - len(cmp['mode_mismatches'])}/{cmp['instants']} agree")
    print(f"  energy balance             {energy_residual:.2e} J (dE - work + losses)")
    print(f"  max |dq| angles            {cmp['max_angle']:.3e} rad   (tolerance {TOL_ANGLE:g})")
    print(f"  max |dw|                   {cmp['max_w']:.3e} m     (tolerance {TOL_W:g})")
    print(f"  max |dq'|                  {cmp['max_rate']:.3e} rad/s (tolerance {TOL_RATE:g})")
    worst = max(cmp["per_instant"], key=lambda p: p[1])
    print(f"  largest angle deviation at t = {worst[0]:.2f} s")
    print(f"  Python wall time           {py_time:.3f} s (best of {len(times)}: "
          + ", ".join(f"{x:.3f}" for x in times) + ")")
    print(f"  Rust CLI process           {rust_cli * 1e3:.2f} ms (release, --quiet, best of {args.rust_repeat})")
    print(f"  ratio Python / Rust CLI    {py_time / rust_cli:.0f}x")

    ok = (cmp["first_beyond_tolerance"] is None and not cmp["mode_mismatches"]
          and len(samples) == len(rust_states) and seq_same)
    if not ok:
        print(f"  DISAGREE: first instant beyond tolerance {cmp['first_beyond_tolerance']}, "
              f"mode mismatches at {cmp['mode_mismatches'][:5]}", file=sys.stderr)
    else:
        print("  trajectories agree within tolerance at every control instant")

    if args.json:
        with open(args.json, "w") as f:
            json.dump({"python_s": py_time, "python_runs_s": times, "rust_cli_s": rust_cli,
                       "max_angle_rad": cmp["max_angle"], "max_w_m": cmp["max_w"],
                       "max_rate": cmp["max_rate"], "tol_angle_rad": TOL_ANGLE, "tol_w_m": TOL_W,
                       "tol_rate": TOL_RATE, "switches": switches, "rust_switches": rust_switches,
                       "event_sequence_identical": seq_same, "mode_mismatches": len(cmp["mode_mismatches"]),
                       "first_beyond_tolerance": cmp["first_beyond_tolerance"],
                       "energy_residual_J": energy_residual, "agree": ok}, f, indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
