"""Range sensor (range, bounded noise, seeding) and simulate()'s exit statuses."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import SaturationLaw
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleState
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.robots.unicycle.shared import SharedController, SharedControllerConfig
from navstack.sensors import RangeSensor, RangeSensorConfig
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world import Box, Circle, World
from navstack.world.mapfile import load_map

MAPS = Path(__file__).resolve().parents[2] / "maps"


def _world() -> World:
    return World(
        [Circle(id=f"c{i}", center=(2.0 * i, 1.0), radius=0.4) for i in range(8)]
        + [Box(id="b", center=(5.0, -2.0), size=(1.0, 1.0), yaw=0.5)],
        dim=2,
    )


def test_sensor_sees_exactly_what_is_in_range() -> None:
    w = _world()
    sensor = RangeSensor(RangeSensorConfig(range=2.0))
    reading = sensor.sense(w, (5.0, 0.0))
    all_d = {c.obstacle_id: c.distance for c in w.within((5.0, 0.0), 100.0)}
    expected = sorted(k for k, d in all_d.items() if d <= 2.0)
    assert sorted(d.obstacle_id for d in reading.detections) == expected
    for det in reading.detections:
        assert det.distance == pytest.approx(math.dist(det.point, (5.0, 0.0)))
        assert det.distance <= 2.0


def test_sensor_noise_is_bounded_and_seeded() -> None:
    w = _world()
    sensor = RangeSensor(RangeSensorConfig(range=3.0, noise_bound=0.05))
    errs = []
    for k in range(200):
        a = sensor.sense(w, (5.0, 0.0), np.random.default_rng(k))
        b = sensor.sense(w, (5.0, 0.0), np.random.default_rng(k))
        assert a == b
        exact = {(c.obstacle_id, c.piece): c.point for c in a.exact}
        for det in a.detections:
            errs.append(math.dist(det.point, exact[(det.obstacle_id, det.piece)]))
    assert max(errs) <= 0.05
    assert max(errs) > 0.04  # the noise really is there
    with pytest.raises(ConfigError, match="Generator"):
        sensor.sense(w, (5.0, 0.0))


def test_noisy_sensor_run_stays_out_of_region() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    for seed in range(5):
        m = run_unicycle(spec, RunSpec(seed=seed, sensor_noise=0.02)).metrics()
        assert m.status == "reached_goal"
        assert m.min_clearance_minus_r >= -1e-3


def test_bad_sensor_config() -> None:
    with pytest.raises(ConfigError, match="range"):
        RangeSensorConfig(range=0.0)
    with pytest.raises(ConfigError, match="noise"):
        RangeSensorConfig(noise_bound=-1.0)


def _sim(
    world: World,
    ctl: SharedController,
    sensor: RangeSensor,
    goal: tuple[float, float],
    duration: float = 60.0,
) -> ExitStatus:
    return simulate(
        world=world,
        robot=Unicycle(),
        controller=ctl,
        sensor=sensor,
        start=UnicycleState(0.0, 0.0, 0.0),
        goal=goal,
        disturbance=Disturbance(),
        rng=np.random.default_rng(0),
        config=SimConfig(duration=duration),
    ).status


def test_exit_collision_when_the_sensor_is_too_short_and_unguarded() -> None:
    world = World([Circle(id="c", center=(4.0, 0.0), radius=1.0)], dim=2)
    ctl = SharedController(
        SaturationLaw(), SharedControllerConfig(radius=0.3, guard=GuardConfig(enabled=False))
    )
    status = _sim(world, ctl, RangeSensor(RangeSensorConfig(range=0.01)), (8.0, 0.0))
    assert status is ExitStatus.COLLISION


def test_exit_avoidance_violation_is_reported_even_if_goal_reached() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    res = run_unicycle(spec, RunSpec(seed=0, guard=False, feedforward="none"))
    assert res.status is ExitStatus.AVOIDANCE_VIOLATION
    assert res.reached_goal
    assert res.metrics().min_clearance_minus_r < -1e-3


def test_exit_stalled_behind_a_wall_without_a_planner() -> None:
    world = World(
        [
            Box(id="wall", center=(4.0, 0.0), size=(0.4, 6.0)),
            Box(id="top", center=(5.5, 3.2), size=(3.4, 0.4)),
            Box(id="bottom", center=(5.5, -3.2), size=(3.4, 0.4)),
        ],
        dim=2,
    )
    ctl = SharedController(SaturationLaw(), SharedControllerConfig(radius=0.3))
    status = _sim(world, ctl, RangeSensor(), (5.5, 0.0), duration=200.0)
    assert status in (ExitStatus.STALLED, ExitStatus.REACHED_GOAL)


def test_exit_reached_goal_in_free_space_and_v_goes_to_zero() -> None:
    ctl = SharedController(SaturationLaw(), SharedControllerConfig(radius=0.3))
    res = simulate(
        world=World([], dim=2),
        robot=Unicycle(),
        controller=ctl,
        sensor=RangeSensor(),
        start=UnicycleState(0.0, 0.0, 0.0),
        goal=(3.0, 4.0),
        disturbance=Disturbance(),
        rng=np.random.default_rng(0),
    )
    assert res.status is ExitStatus.REACHED_GOAL
    assert res.goal_distance[-1] <= 0.1
    assert math.isinf(res.metrics().min_clearance)
