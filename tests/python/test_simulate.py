"""The simulator from Python: simulate() returns the run as arrays, its MCAP log reads back
(read_log) to the same numbers, bad settings raise the right exceptions, the GIL is released
for thread-pool sweeps, and parameter files round-trip."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import switchblade as sb


def test_balance_run_arrays_and_physics():
    r = sb.simulate("balance", duration=2.0, ideal_sensors=True)
    n = len(r["t"])
    assert n == 201 and np.allclose(np.diff(r["t"]), 0.01)
    assert r["q"].shape == (n, 4) and r["x_hat"].shape == (n, 6) and r["u"].shape == (n, 2)
    assert r["completed"] and r["end"] == "completed"
    assert np.all(np.abs(r["u"]) <= 1.0)
    # Ideal sensors: the estimate is the true reduced state.
    assert np.array_equal(r["x_hat"][:, :3], r["q"][:, 1:])
    # Starts at rest in TC, pitched +0.05 rad from the horizontal equilibrium.
    assert r["mode_names"][r["mode"][0]] == "TC"
    assert r["q"][0, 3] == pytest.approx(np.pi / 2 + 0.05)
    assert abs(r["energy_residual"]) < 1e-6
    assert r["switches"] == len([e for e in r["events"] if e["kind"] != "reversal"])
    assert r["mode_time"].sum() == pytest.approx(2.0, abs=1e-9)


def test_log_reads_back_to_the_same_numbers(tmp_path):
    path = tmp_path / "run.mcap"
    r = sb.simulate("balance", duration=1.0, out=path)
    assert r["log"] == str(path)
    log = sb.read_log(path)
    # JSON carries the shortest round-trip repr: exact equality.
    assert np.array_equal(log["/state"]["q"], r["q"])
    assert np.array_equal(log["/command"]["u"], r["u"])
    assert np.array_equal(log["/estimate"]["x"], r["x_hat"])
    assert list(log["/state"]["mode"]) == [r["mode_names"][m] for m in r["mode"]]
    assert log["/events"]["kind"][-1] == "end"
    assert log["metadata"]["switchblade"]["scenario"] == "balance"
    assert np.all(np.diff(log["/state"]["log_time"].astype(np.int64)) == 10_000_000)
    with pytest.raises(ValueError):
        bad = tmp_path / "bad.mcap"
        bad.write_bytes(b"not an mcap file at all")
        sb.read_log(bad)


def test_friction_compensator_trend_from_python():
    off = sb.simulate("balance", compensator=False, ideal_sensors=True)["table2"]
    on = sb.simulate("balance", ideal_sensors=True)["table2"]
    assert on["rms_tread_error"] < 0.8 * off["rms_tread_error"]
    assert on["rms_tread_rate"] < 0.8 * off["rms_tread_rate"]
    assert abs(on["rms_u1"] / off["rms_u1"] - 1) < 0.2


def test_bad_settings_raise_the_right_exception():
    with pytest.raises(ValueError, match="unknown scenario"):
        sb.simulate("hover")
    with pytest.raises(ValueError, match="duration"):
        sb.simulate("balance", duration=-1.0)
    with pytest.raises(TypeError, match="unexpected setting 'wheels'"):
        sb.simulate("balance", wheels=4)
    with pytest.raises(TypeError, match="duration must be a number"):
        sb.simulate("balance", duration="long")
    with pytest.raises(TypeError, match="must be a bool"):
        sb.simulate("balance", ideal_sensors="yes")
    with pytest.raises(ValueError, match="estimator"):
        sb.simulate("balance", estimator="magic")
    with pytest.raises(ValueError, match="rise"):
        sb.simulate("climb", rise=0.5)
    with pytest.raises(ValueError, match="b_S"):
        sb.simulate("balance", b_S=0.0)


def test_climb_reports_the_fall_and_a_stronger_robot_climbs():
    weak = sb.simulate("climb", ideal_sensors=True)
    # Table I tips: the tread angle passes 180 deg, where the model ends (issue 12's fall rule).
    assert not weak["completed"] and "left the model's domain" in weak["end"]
    strong = sb.simulate("climb", params=sb.Params(sigma_S=8.0), ideal_sensors=True)
    assert strong["completed"], strong["end"]
    assert strong["held"] and not weak["held"]
    assert strong["q"][-1, 0] > 0.24  # the contact point reached the far end of the tread
    assert strong["margins"].shape == (5, 2) and np.all(strong["margins"][:, 1] > 0.5)


def test_gil_is_released_and_parallel_runs_equal_serial_ones():
    seeds = [1, 2, 3, 4]
    serial = [sb.simulate("balance", duration=1.0, seed=s)["q"] for s in seeds]
    with ThreadPoolExecutor(max_workers=2) as pool:
        parallel = list(pool.map(lambda s: sb.simulate("balance", duration=1.0, seed=s)["q"], seeds))
    for a, b in zip(serial, parallel):
        assert np.array_equal(a, b)
    assert not np.array_equal(serial[0], serial[1])  # the seed reaches the IMU noise


def test_params_file_round_trip(tmp_path):
    p = sb.Params(m_C=4.1, sigma_S=5.0, normal_force="static")
    path = tmp_path / "params.toml"
    p.to_file(path, header="test robot")
    assert path.read_text().startswith("# test robot")
    assert sb.Params.from_file(path) == p
    path.write_text("[params]\nm_C = heavy\n")
    with pytest.raises(ValueError, match="line 2"):
        sb.Params.from_file(path)
    with pytest.raises(ValueError, match="cannot read"):
        sb.Params.from_file(tmp_path / "missing.toml")
    path.write_text("[params]\nm_C = -1\n")
    with pytest.raises(ValueError, match="m_C"):
        sb.Params.from_file(path)


def test_kalman_filter_climbs_and_the_plant_can_differ_from_the_design():
    p = sb.Params(sigma_S=8.0)
    kalman = sb.simulate("climb", params=p, seed=2)
    assert kalman["completed"], kalman["end"]
    paper = sb.simulate("climb", params=p, seed=2, estimator="paper")
    assert not paper["completed"]
    assert np.all(np.isnan(paper["friction_hat"])) and np.all(np.isfinite(kalman["friction_hat"]))
    assert kalman["stuck"].shape == (len(kalman["t"]), 2)
    assert kalman["observer_radius"].shape == (5, 3) and np.all(kalman["observer_radius"][:, 1:] < 1.0)
    # The Kalman filter's rates track the truth on the climb better than the paper's chain's.
    def rate_error(r):
        n = len(r["t"])
        return np.sqrt(np.mean((r["x_hat"][:, 3:] - r["qd"][:n, 1:]) ** 2))
    assert rate_error(kalman) < rate_error(paper)
    heavy = sb.simulate("balance", plant_params={"m_C": 3.9})
    nominal = sb.simulate("balance")
    assert np.max(np.abs(heavy["q"][:, 3] - nominal["q"][:, 3])) > 1e-3
    with pytest.raises(ValueError, match="plant_params"):
        sb.simulate("balance", plant_params={"m_X": 1.0})
    with pytest.raises(TypeError):
        sb.simulate("balance", plant_params=3)
    with pytest.raises(ValueError, match="estimator"):
        sb.simulate("balance", estimator="magic")


def test_the_table_i_descent_completes_without_being_held():
    """"held" is the estimator table's count: the Table I descent ends its 2 s hold still tipping
    (completed, not held); its last instant is further than 0.1 rad from alpha*. The sigma_S = 8
    robot holds the same descent."""
    weak = sb.simulate("descend")
    assert weak["completed"] and not weak["held"]
    assert abs(weak["q"][-1, 2] - weak["x_ref"][-1, 1]) > 0.1
    strong = sb.simulate("descend", params=sb.Params(sigma_S=8.0))
    assert strong["completed"] and strong["held"]


def test_the_floating_base_flies_the_edge_models_balance():
    """Issue 16: the floating-base plant held on the edge reproduces the edge model's closed
    loop (ideal sensors), reports what the edge carried, and the edge model reports nothing."""
    edge = sb.simulate("balance", duration=3.0, ideal_sensors=True)
    floating = sb.simulate("balance", duration=3.0, ideal_sensors=True, floating_base=True)
    assert edge["completed"] and floating["completed"]
    assert np.max(np.abs(floating["q"] - edge["q"])) < 1e-6
    assert [(e["kind"], e["mode"]) for e in floating["events"]] == [(e["kind"], e["mode"]) for e in edge["events"]]
    assert edge["edge_load"] is None
    load = floating["edge_load"]
    # The edge pushes with about the robot's weight and rolling needs little friction.
    assert 0.0 < load["min_normal_force"] and 0.0 < load["max_friction_ratio"] < 0.5
    assert abs(floating["energy_residual"]) < 1e-8
    with pytest.raises(TypeError):
        sb.simulate("balance", duration=0.1, floating_base="yes")
    with pytest.raises(ValueError, match="mu_edge"):
        sb.simulate("balance", duration=0.1, floating_base=True, mu_edge=-1.0)


def test_the_paper_climb_needs_the_treads_to_grip_the_edge():
    """Issue 16: at alpha* = 150 deg the run's normal leans 60 deg from vertical, so perching
    needs mu >= |cot alpha*| = 1.73 at the edge, which the edge model's rolling (eq 9) assumes.
    On the floating base with rubber on wood (mu = 0.8) the climb slides off the edge at once;
    with mu = 3 it climbs, its friction ratio above the static need."""
    slips = sb.simulate("climb", params=sb.Params(sigma_S=8.0), ideal_sensors=True, floating_base=True, mu_edge=0.8, duration=2.0, move_time=2.0)
    assert not slips["completed"] and "left the tread" in slips["end"]
    grips = sb.simulate("climb", params=sb.Params(sigma_S=8.0), ideal_sensors=True, floating_base=True, mu_edge=3.0)
    assert grips["completed"]
    assert grips["edge_load"]["max_friction_ratio"] > abs(1.0 / np.tan(np.radians(150.0)))


def test_edge_timing_from_python(tmp_path):
    """edge_timing: "exact" (the default on the edge model: the modelled encoders' edges where
    the integrated trajectory crosses each boundary, issue 13) or "sampled" (every 0.5 ms). The
    same balance to within the seeds' spread, recorded in the log's metadata (the floating base's
    default is sampled); a bad name is a ValueError, a non-str a TypeError."""
    path = tmp_path / "exact.mcap"
    exact = sb.simulate("balance", duration=4.0, out=path)
    assert np.array_equal(exact["x_hat"], sb.simulate("balance", duration=4.0, edge_timing="exact")["x_hat"])
    sampled_path = tmp_path / "sampled.mcap"
    sampled = sb.simulate("balance", duration=4.0, edge_timing="sampled", out=sampled_path)
    assert exact["completed"] and sampled["completed"]
    # Different edge times, so a different run, but the same balance quality.
    assert not np.array_equal(exact["x_hat"], sampled["x_hat"])
    e, s = exact["table2"]["rms_tread_error"], sampled["table2"]["rms_tread_error"]
    assert abs(e / s - 1) < 0.1, (e, s)
    assert sb.read_log(path)["metadata"]["switchblade"]["edge_timing"] == "exact"
    assert sb.read_log(sampled_path)["metadata"]["switchblade"]["edge_timing"] == "sampled"
    floating_path = tmp_path / "floating.mcap"
    sb.simulate("balance", duration=0.2, floating_base=True, out=floating_path)
    assert sb.read_log(floating_path)["metadata"]["switchblade"]["edge_timing"] == "sampled"
    with pytest.raises(ValueError, match="edge timing"):
        sb.simulate("balance", edge_timing="sometimes")
    with pytest.raises(TypeError, match="edge_timing must be a str"):
        sb.simulate("balance", edge_timing=1)
    with pytest.raises(ValueError, match="floating base samples"):
        sb.simulate("balance", floating_base=True, edge_timing="exact")
