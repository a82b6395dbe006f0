"""Fig 6.6 from a take-off: the climbing target, the scenario, and the transient's end."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.reproduce.derived import derived_metrics, settled_rms, tracking_start
from navstack.robots.quad.assumptions import check_quad
from navstack.robots.quad.laws import CircleTarget
from navstack.robots.quad.scenario import FIG6_6_CLIMB, FIG6_6_GROUND, run_quad, scenario
from navstack.robots.quad.targets import TakeoffCircle
from navstack.sim.status import ExitStatus

CIRCLE = CircleTarget(center=(0.0, 0.0, 0.5), radius=1.0, omega=0.4)


def test_takeoff_climbs_smoothly_then_follows_the_circle() -> None:
    tgt = TakeoffCircle(circle=CIRCLE, ground=0.07, climb=2.5)
    t = np.arange(0.0, 4.0, 1e-3)
    refs = [tgt(float(x)) for x in t]
    pos = np.array([r.position for r in refs])
    vel = np.array([r.velocity for r in refs])
    acc = np.array([r.acceleration for r in refs])
    assert np.allclose(pos[0], [1.0, 0.0, 0.07]) and np.allclose(vel[0], 0.0)
    climbing = t < 2.5
    assert np.allclose(pos[climbing, :2], [1.0, 0.0])  # straight up below the circle's start
    assert np.all(np.diff(pos[climbing, 2]) >= 0.0)
    # velocity and acceleration are the derivatives of position (central differences)
    np.testing.assert_allclose(
        np.gradient(pos[climbing, 2], t[climbing]), vel[climbing, 2], atol=2e-3
    )
    np.testing.assert_allclose(
        np.gradient(vel[climbing, 2], t[climbing]), acc[climbing, 2], atol=5e-3
    )
    assert vel[climbing, 2].max() == pytest.approx(tgt.climb_peak_speed, rel=1e-4)
    assert np.abs(acc[climbing, 2]).max() == pytest.approx(tgt.climb_peak_acceleration, rel=1e-3)
    # the circle takes over where the climb ends: position continuous, its own time from 0
    end = tgt(2.5)
    np.testing.assert_allclose(end.position, CIRCLE(0.0).position)
    np.testing.assert_allclose(tgt(3.7).position, CIRCLE(1.2).position)
    with pytest.raises(ConfigError, match="climb must last > 0 s"):
        TakeoffCircle(circle=CIRCLE, ground=0.0, climb=0.0)
    with pytest.raises(ConfigError, match="below the circle's height"):
        TakeoffCircle(circle=CIRCLE, ground=0.6, climb=2.0)


def test_fig6_6_takeoff_starts_on_the_ground_and_stays_within_the_assumptions() -> None:
    spec, run = scenario("fig6_6_takeoff", duration=FIG6_6_CLIMB + 6.0)
    assert spec.start == (1.0, 0.0, FIG6_6_GROUND) and isinstance(run.target, TakeoffCircle)
    assert check_quad(spec, run) == []
    # a climb too steep for u_z,max is named by the acceleration assumption
    steep = TakeoffCircle(circle=CIRCLE, ground=FIG6_6_GROUND, climb=0.6)
    assert any("u_z,max" in m for m in check_quad(spec, replace(run, target=steep)))
    res = run_quad(spec, run)  # 6 s of circle: the first detour round the sphere included
    assert res.status in (ExitStatus.REACHED_GOAL, ExitStatus.TIMEOUT)
    assert res.metrics().min_clearance_minus_r >= -1e-3 and res.switches >= 1
    assert float(res.position[:, 2].min()) >= FIG6_6_GROUND - 1e-3  # it never sinks
    m = derived_metrics(res)
    assert m["tracking_starts_at"] == pytest.approx(FIG6_6_CLIMB, abs=0.011)
    assert m["takeoff_error_max"] <= 0.1
    assert m["settled_at"] >= m["tracking_starts_at"]
    # the transient's end is taken after the climb: the error before it does not count
    err = np.linalg.norm(res.position - res.reference, axis=1)
    rms, _, at = settled_rms(res.t, err, after=m["tracking_starts_at"])
    assert rms == pytest.approx(m["tracking_error_rms_settled"]) and at == m["settled_at"]


def test_tracking_start_of_a_target_that_moves_from_the_first_tick() -> None:
    t = np.arange(0.0, 1.0, 0.1)
    ref = np.array([CIRCLE(float(x)).position for x in t])
    assert tracking_start(t, ref) == 0.0
    assert np.isnan(tracking_start(t, np.zeros((t.size, 3))))
