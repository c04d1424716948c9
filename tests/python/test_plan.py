"""The climbing planner from Python: the verdict, its geometry against an independent numpy
evaluation of the stair and eq (17), flying the plan with the modelled sensors, and errors."""

import numpy as np
import pytest

import switchblade as sb

STRONG = sb.Params(sigma_S=8.0)


def far_end_clearance(p, w, alpha, rise):
    """The far end's lowest point above the lower floor (module docs of sb_model::stair)."""
    R = p.r + p.rho
    return R * np.sin(alpha) + (p.tread_length - w) * np.cos(alpha) - p.r - p.rho + rise


def test_plan_verdict_and_geometry():
    pl = sb.plan(STRONG)
    assert pl["feasible"] and pl["binding"] == "sprocket motor"
    w, a = pl["w"], pl["alpha"]
    assert w.shape == a.shape and w.size >= 10
    assert np.all(np.diff(w) > 0)
    # Starts with the far end on the floor, ends 2 cm before the end of the tread.
    assert abs(far_end_clearance(STRONG, w[0], a[0], 0.178)) < 1e-9
    assert np.all(far_end_clearance(STRONG, w, a, 0.178) >= -1e-9)
    assert w[-1] == pytest.approx(STRONG.tread_length - 0.02, abs=1e-12)
    # Every knot is on the manifold with |theta*| <= 80 deg (sin_theta_star is eq 17's argument).
    s = np.array([sb.sin_theta_star(STRONG, wi, ai) for wi, ai in zip(w, a)])
    assert np.all(np.abs(s) <= np.sin(np.radians(80)) + 1e-12)
    # The worst margin is the sprocket budget's remainder, and u1* of eq (15) at the worst point.
    b = pl["budget"]
    assert pl["worst_margin"] == pytest.approx(1 - b["feedforward"] - b["friction"] - b["reserve"], abs=1e-14)
    e = sb.equilibrium_at_w(STRONG, pl["worst_w"], pl["worst_alpha"])
    assert b["feedforward"] == pytest.approx(abs(e.u[0]), rel=1e-12)
    m, g = STRONG.m_S + STRONG.m_T + STRONG.m_C, STRONG.g
    assert abs(e.u[0]) == pytest.approx(-m * g * STRONG.r * np.cos(pl["worst_alpha"]) / STRONG.sigma_S, rel=1e-12)
    # The Table I robot is at best marginal; a weaker motor is infeasible.
    assert sb.plan()["worst_margin"] < 0.01
    assert not sb.plan(sb.Params(sigma_S=3.5))["feasible"]


def test_simulate_flies_the_plan_with_the_modelled_sensors():
    pl = sb.plan(STRONG)
    r = sb.simulate("climb", params=STRONG, plan=pl, seed=3)
    assert r["completed"], r["end"]
    # The reference starts and ends at the plan's ends (w* from eq 7 at the knots).
    w_ref = lambda x: (x[1] - x[0]) * STRONG.r + STRONG.rho * (x[1] - np.pi / 2)  # phi, alpha -> w
    assert w_ref(r["x_ref"][0]) == pytest.approx(pl["w"][0], abs=1e-9)
    assert w_ref(r["x_ref"][-1]) == pytest.approx(pl["w"][-1], abs=1e-9)
    assert r["peak_u"][0] < 1.0  # never saturates the sprocket motor


def test_a_robot_short_of_chassis_moment_flies_its_own_plan():
    """The model's plan ends where a robot 8 % short of chassis moment has no balance (eq 17's
    argument beyond 1): flown as given it falls; with the plan's "run" and "settings" the perch
    calibration measures the robot and the plan is made again for it, and the climb completes."""
    pl = sb.plan(STRONG)
    assert pl["settings"] == {"tilt_reserve": 0.05, "max_chassis_angle_deg": 80.0, "max_slope": 2.0,
                              "end_clearance": 0.02, "end_alpha_min_deg": 0.0, "alpha_steps": 161,
                              "w_steps": 45}
    short = {"L_C": 0.92 * STRONG.L_C}
    weak = sb.Params(sigma_S=8.0, **short)
    assert max(abs(sb.sin_theta_star(weak, wi, ai)) for wi, ai in zip(pl["w"], pl["alpha"])) > 1.0
    given = {k: v for k, v in pl.items() if k != "settings"}
    as_given = sb.simulate("climb", params=STRONG, plan=given, plant_params=short, seed=3)
    own = sb.simulate("climb", params=STRONG, plan=pl, plant_params=short, seed=3)
    assert not as_given["completed"], as_given["end"]
    assert own["completed"], own["end"]
    with pytest.raises(TypeError, match="unknown setting"):
        sb.simulate("climb", params=STRONG, plan={**pl, "settings": {"speed": 1.0}})
    with pytest.raises(TypeError, match="must be the dict"):
        sb.simulate("climb", params=STRONG, plan={**pl, "settings": 3})


def test_plan_errors():
    with pytest.raises(sb.PlanError, match="more than the tread can span"):
        sb.plan(rise=0.5)
    with pytest.raises(ValueError, match="run must be positive"):
        sb.plan(run=-1.0)
    with pytest.raises(sb.PlanError, match="no climb can start"):
        sb.plan(rise=0.31)
    with pytest.raises(sb.PlanError, match="max_slope"):
        sb.plan(max_slope=50.0)
    with pytest.raises(TypeError):
        sb.plan(rise="high")  # type: ignore[arg-type]
    pl = sb.plan(STRONG)
    with pytest.raises(ValueError, match="pair up"):
        sb.simulate("climb", params=STRONG, plan={"w": pl["w"], "alpha": pl["alpha"][:-1]})
    with pytest.raises(ValueError, match="strictly one way"):
        sb.simulate("climb", params=STRONG, plan={"w": pl["w"][::-1][1:] * 0 + 0.1, "alpha": pl["alpha"][1:]})
    with pytest.raises(ValueError, match="flies a climb or a descent"):
        sb.simulate("balance", plan=pl)
    with pytest.raises(TypeError, match="lacks"):
        sb.simulate("climb", plan={"w": [0.1, 0.2]})


def test_the_plan_keeps_where_the_treads_can_perch():
    """edge_friction narrows alpha* to |alpha* - 90 deg| <= atan(mu): with rubber on wood the
    Table I robot has no climb of the residential stair; with mu = 1.2 it has one, which the
    floating base flies with that grip (and a re-plan keeps the limit)."""
    with pytest.raises(sb.PlanError, match="no climb can start"):
        sb.plan(edge_friction=0.8)
    pl = sb.plan(edge_friction=1.2)
    assert pl["feasible"] and pl["settings"]["edge_friction"] == 1.2
    assert np.max(pl["alpha"]) <= np.pi / 2 + np.arctan(1.2) + 1e-12
    r = sb.simulate("climb", plan=pl, ideal_sensors=True, floating_base=True, mu_edge=1.2)
    assert r["completed"] and r["edge_load"]["max_friction_ratio"] <= 1.2


def test_the_climb_can_end_steep_for_the_step_onto_the_top_face():
    """end_alpha_min_deg holds the climb's end to alpha* >= it (issue 16: the step onto the top
    face starts where the robot balances with the edge at the run's end): free, the sigma_S = 8
    plan to the run's end ends at 142 deg; held to 146 deg, there, with less margin; the returned
    settings carry it (what simulate's re-plan reads); the plan flies; a NaN is a PlanError (a
    ValueError)."""
    free = sb.plan(STRONG, end_clearance=0.0)
    held = sb.plan(STRONG, end_clearance=0.0, end_alpha_min_deg=146.0)
    assert np.degrees(free["alpha"][-1]) == pytest.approx(142.0, abs=1e-9)
    assert np.degrees(held["alpha"][-1]) == pytest.approx(146.0, abs=1e-9)
    assert held["w"][-1] == pytest.approx(STRONG.tread_length, abs=1e-12)
    assert 0.4 < held["worst_margin"] < free["worst_margin"]
    assert held["settings"]["end_alpha_min_deg"] == 146.0
    r = sb.simulate("climb", params=STRONG, plan=held, ideal_sensors=True)
    assert r["completed"]
    with pytest.raises(ValueError):
        sb.plan(STRONG, end_alpha_min_deg=float("nan"))


def test_the_climb_can_start_at_the_transfers_touch():
    """start_alpha_deg starts the climb on the grid's row nearest it, the far end on the floor
    (issue 16: the floor -> edge transfer hands over at its touch's alpha): the sigma_S = 8
    plan from 162 deg to the run's end at >= 146 deg starts at 162 deg and, the slope limit
    allowing no more, ends at 151 deg; the settings carry it; outside the grid it is a
    PlanError (a ValueError)."""
    held = sb.plan(STRONG, end_clearance=0.0, end_alpha_min_deg=146.0, start_alpha_deg=162.0)
    assert np.degrees(held["alpha"][0]) == pytest.approx(162.0, abs=1e-9)
    assert np.degrees(held["alpha"][-1]) == pytest.approx(151.0, abs=1e-9)
    assert held["settings"]["start_alpha_deg"] == 162.0
    assert "start_alpha_deg" not in sb.plan(STRONG)["settings"]
    with pytest.raises(ValueError):
        sb.plan(STRONG, start_alpha_deg=179.0)
