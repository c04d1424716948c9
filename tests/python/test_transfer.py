"""`switchblade.transfer`: the floor -> edge transfer on the floating base (issue 16), as
`switchblade transfer` runs it.

- The sigma_S = 8 robot with the modelled sensors ends on the edge, 2 cm up it, the idler
  lifted once; the geometry of the start is the stair's climb start (the far end on the floor).
- Its log reads back with the channels of every run, and animates.
- Bad settings are ValueError / TypeError, never a crash.
"""

import math

import numpy as np
import pytest

import switchblade as sb
from switchblade.animate import animate


def test_the_sigma_s_8_robot_goes_from_the_floor_onto_the_edge(tmp_path):
    out = tmp_path / "transfer.mcap"
    r = sb.transfer(sb.Params(sigma_S=8.0), seed=3, out=out)
    assert r["held"] and r["completed"] and r["phase"] == "Balance", r["end"]
    assert r["stair_changes"] == 1, "the idler lifted once and never touched again"
    assert r["q"].shape == (1401, 4) and r["x_hat"].shape == (1401, 6)
    pose = r["pose"]
    # The start: the far end of the tread on the lower floor (sb-model's stair geometry).
    p = sb.Params(sigma_S=8.0)
    far_end = (p.r + p.rho) * math.sin(pose["alpha"]) + (p.tread_length - pose["w"]) * math.cos(pose["alpha"]) - p.r - p.rho + 0.178
    assert abs(far_end) < 1e-12, far_end
    assert abs(r["q"][0, 0] - pose["w"]) < 1e-9 and abs(r["q"][0, 3] - pose["theta_floor"]) < 1e-9
    # The end: on the edge, lifted 2 cm, at the perch's alpha.
    w_end, alpha_end = r["q"][-1, 0], r["q"][-1, 2]
    assert abs(w_end - (pose["w"] + 0.02)) < 0.005 and abs(alpha_end - pose["alpha"]) < math.radians(1.5), (w_end, alpha_end)
    assert r["idler_max_friction_ratio"] < 0.8 and r["edge_min_normal_force"] > 0.0
    log = sb.read_log(out)
    assert len(log["/state"]["t"]) == 1401 and np.allclose(log["/state"]["q"], r["q"])
    assert log["metadata"]["switchblade"]["scenario"] == "transfer"
    gif = animate(out, tmp_path / "transfer.gif", fps=2, speed=7, width_px=160, height_px=100)
    assert (tmp_path / "transfer.gif").stat().st_size > 0 and gif["frames"] >= 4, gif


def test_a_swing_too_fast_gives_up_with_its_reason():
    r = sb.transfer(sb.Params(sigma_S=8.0), swing=0.3, ideal_sensors=True, duration=3.0)
    assert not r["held"] and r["phase"].startswith("Safe(Tracking"), r["phase"]
    assert r["end"].startswith("the transfer gave up"), r["end"]
    # Motors off from the abort on.
    stopped = np.flatnonzero((r["u"] == 0.0).all(axis=1))
    assert stopped.size > 0 and (r["u"][stopped[0]:] == 0.0).all()


def test_and_on_up_the_tread_to_its_end():
    """climb=: after the lift, 1 s at the perch, then up a path to the main job's alpha* and the
    tread's end (ideal sensors here: the modelled ones need the slow pace of the Rust tests)."""
    r = sb.transfer(sb.Params(sigma_S=8.0), climb=20.0, ideal_sensors=True)
    assert r["held"], r["end"]
    w, alpha = r["q"][-1, 0], np.degrees(r["q"][-1, 2])
    assert abs(w - 0.252) < 0.01 and abs(alpha - 150.0) < 1.0, (w, alpha)
    # The default duration: the swing, the ramp, the lift, the hold, the climb and 3 s.
    assert r["t"][-1] == pytest.approx(3 + 1 + 2 + 1 + 20 + 3, abs=0.011)
    with pytest.raises(ValueError, match="climb must be positive"):
        sb.transfer(climb=-1.0)
    with pytest.raises(ValueError, match="shorter than the transfer and the climb"):
        sb.transfer(climb=20.0, duration=10.0)


def test_the_approach_touches_and_hands_over():
    """approach=: perched on the idler 2 cm short, driving at 1 cm/s to the touch, which the
    sprocket's rate shows; then the transfer (ideal sensors, and the modelled ones)."""
    r = sb.transfer(sb.Params(sigma_S=8.0), approach=0.02, ideal_sensors=True)
    assert r["held"], r["end"]
    assert 2.0 < r["approach_handed_at"] < 3.5, r["approach_handed_at"]
    assert r["t"][-1] == pytest.approx(14.0 + 0.02 / 0.01 + 1.0, abs=0.011)
    assert sb.transfer(sb.Params(sigma_S=8.0), ideal_sensors=True, duration=1.0)["approach_handed_at"] is None
    # With the robot's own sensors (seed 1, 3 cm back; 29 of seeds 1-50 hold).
    m = sb.transfer(sb.Params(sigma_S=8.0), approach=0.03)
    assert m["held"], m["end"]
    assert m["approach_handed_at"] is not None
    with pytest.raises(ValueError, match="approach must be a positive distance"):
        sb.transfer(approach=-0.02, ideal_sensors=True)


def test_bad_settings_are_value_and_type_errors():
    with pytest.raises(ValueError, match="no balance on the idler at alpha = 130.0 deg"):
        sb.transfer(alpha_deg=130.0)
    with pytest.raises(ValueError, match="swing must be positive"):
        sb.transfer(swing=-1.0)
    with pytest.raises(ValueError, match="lift must be non-negative"):
        sb.transfer(lift=float("nan"))
    with pytest.raises(ValueError, match="rise"):
        sb.transfer(rise=2.0)
    with pytest.raises(TypeError):
        sb.transfer(swing="fast")  # type: ignore[arg-type]
