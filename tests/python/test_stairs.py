"""`simulate("stairs")`: one step of the staircase on the floating base (issue 16), as
`switchblade stairs` flies it.

- The sigma_S = 8 robot with ideal sensors goes from perched on the idler short of the step to
  perched on its top face, each phase entered once and in order; the log reads back with the
  same states, the floating base's own sprocket position (from the lower floor to the top face)
  and the Foxglove frames placed by it, and animates.
- The paper's normal force (ten times the static one at the touch) tips it in the swing: the
  sequence stops there, motors off, and says so.
- A stair the planner refuses is a ValueError before the run; bad settings are ValueError /
  TypeError.
"""

import numpy as np
import pytest

import switchblade as sb
from switchblade.animate import animate


def test_one_step_from_the_floor_to_the_top_face(tmp_path):
    out = tmp_path / "stairs.mcap"
    r = sb.simulate("stairs", params=sb.Params(sigma_S=8.0), ideal_sensors=True, out=out)
    assert r["completed"] and r["progress"] == "Running { phase: 5 }", r["end"]
    entered = r["entered"]
    assert r["phase_names"] == ["drive", "swing", "unload", "climb", "arc", "top"]
    assert all(t is not None for t in entered) and entered[0] == 0.0
    assert all(a < b for a, b in zip(entered, entered[1:])) and entered[-1] < r["t"][-1], entered
    assert tuple(r["hand_overs"]) == (1, 1)
    assert (np.abs(r["u"]) <= 1.0 + 1e-12).all() and np.allclose(r["peak_u"], np.abs(r["u"]).max(axis=0))
    # The climb's path is the planner's from the transfer's touch (alpha* 162 deg) down to the
    # run's end at >= 146 deg, the tread's far end on the floor at its start.
    plan = r["plan"]
    assert abs(np.degrees(plan["alpha"][0]) - 162.0) < 1e-9 and np.degrees(plan["alpha"][-1]) >= 146.0 - 1e-9
    assert plan["worst_margin"] > 0.0
    # Ideal sensors: the estimate is the state, x = (phi, alpha, theta, rates), q = (w, phi, alpha, theta).
    on_edge = r["t"] >= entered[3]
    assert np.allclose(r["x_hat"][on_edge, 1:3], r["q"][on_edge, 2:4], atol=1e-9)
    log = sb.read_log(out)
    assert np.allclose(log["/state"]["q"], r["q"]) and len(log["/state"]["t"]) == len(r["t"])
    meta = log["metadata"]["switchblade"]
    assert meta["scenario"] == "stairs" and meta["normal_force"] == "static"
    assert abs(float(meta["phase.5.top_s"]) - entered[5]) < 1e-12
    # Where the floating base is (its own p_S, not q's edge-model placement): the idler's axis
    # r above the lower floor at the start and r above the top face, over it, at the end; the
    # Foxglove frames follow p_S.
    p = sb.Params(sigma_S=8.0)
    p_s = log["/state"]["p_S"]
    assert p_s.shape == (len(r["t"]), 2)
    alpha = r["q"][:, 2]
    idler = p_s + p.tread_length * np.column_stack([np.sin(alpha), np.cos(alpha)])
    assert abs(idler[0, 1] - (p.rho - 0.178 + p.r)) < 1e-6, idler[0]
    assert abs(idler[-1, 1] - (p.rho + p.r)) < 1e-4 and idler[-1, 0] < 0.0, idler[-1]
    last = {f["child_frame_id"]: f["translation"] for f in log["/tf"]["transforms"][-1]}
    assert np.allclose([last["tread_assembly"]["x"], last["tread_assembly"]["z"]], p_s[-1], atol=1e-12)
    gif = animate(out, tmp_path / "stairs.gif", fps=1, speed=20, width_px=160, height_px=100)
    assert (tmp_path / "stairs.gif").stat().st_size > 0 and gif["frames"] >= 3, gif


def test_the_papers_normal_force_tips_it_in_the_swing_and_the_sequence_stops():
    r = sb.simulate("stairs", params=sb.Params(sigma_S=8.0), ideal_sensors=True, normal_force="paper")
    assert not r["completed"] and r["progress"].startswith("Safe(Tracking { phase: 1"), r["progress"]
    assert r["entered"][1] is not None and r["entered"][3] is None
    assert r["end"].startswith("the sequence stopped"), r["end"]
    stopped = np.flatnonzero((r["u"] == 0.0).all(axis=1))
    assert stopped.size > 0 and (r["u"][stopped[0]:] == 0.0).all()


def test_a_stair_the_robot_cannot_climb_and_bad_settings():
    with pytest.raises(ValueError, match="cannot climb this stair: worst torque margin -"):
        sb.simulate("stairs", ideal_sensors=True)
    with pytest.raises(ValueError, match="steps must be 1 to 20"):
        sb.simulate("stairs", params=sb.Params(sigma_S=8.0), steps=21)
    with pytest.raises(ValueError):
        sb.simulate("stairs", params=sb.Params(sigma_S=8.0), approach=float("nan"))
    with pytest.raises(ValueError, match="normal_force"):
        sb.simulate("stairs", normal_force="dynamic")
    with pytest.raises(TypeError, match="unexpected setting 'swing'"):
        sb.simulate("stairs", swing=3.0)
    with pytest.raises(TypeError):
        sb.simulate("stairs", rise="tall")
    with pytest.raises(TypeError):
        sb.simulate("stairs", ideal_sensors=True, seed=-1)


def test_steps_one_after_the_other(tmp_path):
    """Two steps in one run, the stair repeating: the first done, the second's drive over the
    top face reaches the next edge (its touch detected 18.5 s after the switch: 13.5 cm at 1 cm/s,
    the eases and a 3 s hold), and the second step done too, every phase in order."""
    p = sb.Params(sigma_S=8.0)
    r = sb.simulate("stairs", params=p, ideal_sensors=True, steps=2, out=tmp_path / "two.mcap")
    assert r["completed"] and r["completed_steps"] == 2, r["end"]
    first, second = r["steps"]
    assert first["on_the_face"] and first["entered"] == r["entered"]
    assert second["start"] > first["entered"][5] and second["entered"][0] == second["start"]
    assert second["on_the_face"] and second["progress"] == "Running { phase: 5 }", second
    assert first["relands"] == 0 and second["relands"] == 0, r["steps"]  # ideal sensors: no landing
    assert all(a < b for a, b in zip(second["entered"], second["entered"][1:])), second
    assert 16.0 < second["entered"][1] - second["start"] < 20.0, second
    # In the log's p_S (the first step's frame) the second touch is a run on and a rise up.
    log = sb.read_log(tmp_path / "two.mcap")
    t, p_s = log["/state"]["t"], log["/state"]["p_S"]
    i1, i2 = (int(np.searchsorted(t, e - 1e-9)) for e in (first["entered"][1], second["entered"][1]))
    assert np.allclose(p_s[i2] - p_s[i1], [-0.279, 0.178], atol=2e-3), p_s[i2] - p_s[i1]
    gif = animate(tmp_path / "two.mcap", tmp_path / "two.gif", fps=1, speed=40, width_px=160, height_px=100)
    assert gif["frames"] >= 3, gif
    assert r["end"] == "completed", r["end"]


def test_times_too_long_for_memory_are_refused():
    with pytest.raises(ValueError, match="control instants in memory"):
        sb.simulate("stairs", params=sb.Params(sigma_S=8.0), climb=1e300)
    with pytest.raises(ValueError, match="control instants in memory"):
        sb.simulate("stairs", params=sb.Params(sigma_S=8.0), arc=1e7, ideal_sensors=True)
