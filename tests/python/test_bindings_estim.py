"""Estimators and the friction compensator through the bindings."""

import math

import numpy as np
import pytest

import switchblade as sb


def shaft(v, duration=2.0, h=0.01, samples_per_step=100, cpr=360):
    t = np.linspace(0.0, duration, int(round(duration / h)) * samples_per_step + 1)
    angle = 0.123 * 2 * math.pi / cpr + v * t
    return t, angle


@pytest.mark.parametrize("v", [2.0, 20.0, -5.0])
def test_like_edge_is_exact_at_constant_speed(v):
    t, angle = shaft(v)
    edges = sb.generate_edges(t, angle)
    assert edges["tick"].dtype == np.uint64 and edges["channel"].dtype == np.uint8
    est = sb.EncoderEstimator("like-edge", levels=edges["levels"])
    update_ticks = np.arange(1, 201, dtype=np.uint64) * 400_000  # every 10 ms at 40 MHz
    out = est.run(edges["channel"], edges["rising"], edges["tick"], update_ticks)
    assert out["velocity"].shape == (200,)
    assert np.all(out["faults"] == 0)
    np.testing.assert_allclose(out["velocity"][50:], v, rtol=1e-5)
    # Position is exact to one count.
    expected_counts = (angle[-1] - angle[0]) * 4 * 360 / (2 * math.pi)
    assert abs(out["counts"][-1] - expected_counts) <= 1.0
    assert out["angle"][-1] == pytest.approx(out["counts"][-1] * 2 * math.pi / (4 * 360))


def test_push_edges_then_update_equals_run():
    t, angle = shaft(3.0, duration=0.5)
    e = sb.generate_edges(t, angle, duty_a=0.55, duty_b=0.45, phase_b_deg=100.0)
    a = sb.EncoderEstimator("any-edge", levels=e["levels"])
    b = sb.EncoderEstimator("any-edge", levels=e["levels"])
    last = int(e["tick"][-1]) + 1
    assert a.push_edges(e["channel"], e["rising"], e["tick"]) == 0
    r = a.update(last)
    out = b.run(e["channel"], e["rising"], e["tick"], [last])
    assert r["counts"] == out["counts"][0] and r["velocity"] == out["velocity"][0]
    assert r["fault_names"] == [] and r["edges"] == len(e["tick"])


def test_rejected_edges_are_counted_and_flagged():
    enc = sb.EncoderEstimator("like-edge")
    rejected = enc.push_edges([0, 1, 1], [True, True, True], [10, 20, 30])  # B rising twice
    assert rejected == 1
    r = enc.update(100)
    assert "INVALID_TRANSITION" in r["fault_names"]
    assert set(sb.encoder_fault_names()) >= {"INVALID_TRANSITION", "TIMESTAMP_BACKWARDS"}


def test_every_estimator_kind_runs():
    t, angle = shaft(20.0, duration=0.5)
    e = sb.generate_edges(t, angle)
    ticks = np.arange(1, 51, dtype=np.uint64) * 400_000
    for kind in ("like-edge", "any-edge", "counts-per-step", "mt", "pll"):
        out = sb.EncoderEstimator(kind, levels=e["levels"]).run(e["channel"], e["rising"], e["tick"], ticks)
        assert abs(np.mean(out["velocity"][-10:]) - 20.0) < 2.0, kind


def test_complementary_filter_and_low_pass():
    f = sb.ComplementaryFilter()
    assert f.mu_ghp + f.mu_alp == pytest.approx(1.0)
    assert f.mu_ghp == pytest.approx(2.0 / 2.01)
    theta = f.run(np.zeros(2000), np.full(2000, 0.3))
    assert theta[-1] == pytest.approx(0.3) and f.theta == theta[-1]
    lp = sb.LowPass(60.0, 0.01)
    y = lp.run(np.ones(50))
    assert y[-1] == pytest.approx(1.0) and lp.mu == pytest.approx(0.01 / (1 / 60 + 0.01))
    imu = sb.InertialEstimator()
    th, thd, faults = imu.update(0.0, 9.81 * math.sin(1.2), 9.81 * math.cos(1.2))
    assert th == pytest.approx(1.2) and faults == 0
    out = imu.run([math.nan], [0.0], [9.81])
    assert out["faults"][0] != 0 and "GYRO_NOT_FINITE" in sb.InertialEstimator.fault_names()


def test_friction_compensator_is_eq_20():
    c = sb.FrictionCompensator.paper()
    assert (c.a_S, c.b_S, c.a_T, c.b_T) == (0.06, 0.04, 0.0, 0.04)
    np.testing.assert_allclose(c.compensate([0.01, 0.3], math.pi / 2), [0.015, 0.0])
    np.testing.assert_allclose(c.compensate([1.0, 0.0], math.radians(150)), [0.06 / 0.5, 0.0])
    u = np.column_stack([np.linspace(-1, 1, 11), np.zeros(11)])
    out = c.compensate(u, np.full(11, math.pi / 2))
    assert out.shape == (11, 2) and out[0, 0] == -0.06 and out[-1, 0] == 0.06
    p = sb.Params()
    a_s, a_t = sb.FrictionCompensator.paper_bounds(p)
    assert a_s == pytest.approx(p.mu_k * p.m * p.g * p.r / p.sigma_S)
    assert c.within_paper_bounds(p)
    assert not sb.FrictionCompensator(a_S=1.0).within_paper_bounds(p)
    assert sb.FrictionCompensator.off().a_S == 0.0
