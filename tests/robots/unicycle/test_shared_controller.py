"""The shared controller's decisions where the thesis is loose, and the guard."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.robots.unicycle.guard import GuardConfig, guard_speed
from navstack.robots.unicycle.laws import SaturationLaw
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleState
from navstack.robots.unicycle.shared import SharedController, SharedControllerConfig
from navstack.sensors import Detection, RangeSensor
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world import Box, Circle, Polygon, World


def _controller(r: float = 0.5, **kw: object) -> SharedController:
    return SharedController(SaturationLaw(), SharedControllerConfig(radius=r, **kw))  # type: ignore[arg-type]


def _run(
    world: World,
    start: UnicycleState,
    goal: tuple[float, float],
    r: float,
    seed: int = 0,
    duration: float = 90.0,
    **kw: object,
):  # type: ignore[no-untyped-def]
    return simulate(
        world=world,
        robot=Unicycle(),
        controller=_controller(r, **kw),
        sensor=RangeSensor(),
        start=start,
        goal=goal,
        disturbance=Disturbance(forward=0.03, angular=0.03),
        rng=np.random.default_rng(seed),
        config=SimConfig(duration=duration),
    )


def test_tracking_when_nothing_is_sensed() -> None:
    ctl = _controller()
    cmd, _mem, info = ctl.step(UnicycleState(0, 0, 0), (5.0, 0.0), [], 0.01, ctl.initial_memory())
    assert info.zeta == 0 and info.mode == "tracking"
    assert info.target == (5.0, 0.0)  # p_d = p + ∇φ_s = p_g
    assert cmd.v > 0


def test_switch_on_and_tangent_target() -> None:
    ctl = _controller()
    det = Detection((2.0, 0.1), math.hypot(2.0, 0.1), "o", 0)
    mem0 = ctl.initial_memory()
    _cmd, _mem, info = ctl.step(UnicycleState(0, 0, 0), (5.0, 0.0), [det], 0.01, mem0)
    assert info.zeta == 1 and info.mode == "avoidance"
    dp = (info.target[0], info.target[1])
    normal = (-2.0, -0.1)
    assert dp[0] * normal[0] + dp[1] * normal[1] == pytest.approx(0.0, abs=1e-9)  # (2.8)


def test_head_on_takes_a_tangent_and_keeps_moving() -> None:
    """Goal straight behind the obstacle point: N_L ∇φ_s = 0; the tie-break goes left."""
    ctl = _controller()
    det = Detection((2.0, 0.0), 2.0, "o", 0)
    _, _, info = ctl.step(UnicycleState(0, 0, 0), (5.0, 0.0), [det], 0.01, ctl.initial_memory())
    assert info.mode == "avoidance"
    assert info.target[0] == pytest.approx(0.0, abs=1e-12)
    assert info.target[1] == pytest.approx(1.0)  # floor min(|∇φ_s|, min_lookahead), to the left
    # heading slightly right of the obstacle: the tangent nearer the heading (right) is taken
    _, _, info = ctl.step(UnicycleState(0, 0, -0.05), (5.0, 0.0), [det], 0.01, ctl.initial_memory())
    assert info.target[1] < 0


def test_head_on_run_reaches_goal_without_entering_region() -> None:
    world = World([Circle(id="c", center=(5.0, 0.0), radius=1.0)], dim=2)
    res = _run(world, UnicycleState(0.0, 0.0, 0.0), (10.0, 0.0), 0.5)
    m = res.metrics()
    assert res.status is ExitStatus.REACHED_GOAL
    assert m.min_clearance_minus_r >= -1e-3
    assert m.switches >= 1


def test_hysteresis_stops_chattering() -> None:
    world = World([Circle(id="c", center=(5.0, 5.0), radius=1.0)], dim=2)
    m_h = _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5).metrics()
    m_0 = _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5, switch_exit="literal").metrics()
    assert m_h.switches <= 3
    assert m_0.switches > 5 * m_h.switches  # the literal switch chatters


def test_guard_off_enters_region_guard_on_does_not() -> None:
    """The literal discrete-time controller enters the avoidance region; the guard prevents it."""
    world = World([Circle(id="c", center=(5.0, 5.0), radius=1.0)], dim=2)
    worst_off = min(
        _run(
            world,
            UnicycleState(0, 0, 0),
            (10.0, 10.0),
            0.5,
            seed=s,
            feedforward="none",
            guard=GuardConfig(enabled=False),
        )
        .metrics()
        .min_clearance_minus_r
        for s in range(5)
    )
    worst_on = min(
        _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5, seed=s, feedforward="none")
        .metrics()
        .min_clearance_minus_r
        for s in range(5)
    )
    assert worst_off < -1e-3
    assert worst_on >= 0.0


def test_guard_limits_approach_speed() -> None:
    cfg = GuardConfig(rate=2.0, forward_bound=0.0, angular_bound=0.0)
    det = Detection((1.0, 0.0), 1.0, "o", 0)
    # heading straight at the point, h = 0.5: approach <= γ h / dt = κ h = 1.0 m/s
    v = guard_speed(1.5, 0.0, 0.0, (0.0, 0.0), [det], 0.5, 0.01, 1.5, cfg)
    assert v == pytest.approx(1.0)
    # heading away: unconstrained
    assert guard_speed(1.5, 0.0, math.pi, (0.0, 0.0), [det], 0.5, 0.01, 1.5, cfg) == 1.5
    # inside the region (h < 0): it must back away
    det_in = Detection((0.4, 0.0), 0.4, "o", 0)
    assert guard_speed(0.5, 0.0, 0.0, (0.0, 0.0), [det_in], 0.5, 0.01, 1.5, cfg) < 0


def test_two_obstacles_at_once_gap_passage() -> None:
    world = World(
        [
            Circle(id="a", center=(5.0, 1.6), radius=1.0),
            Circle(id="b", center=(5.0, -1.6), radius=1.0),
        ],
        dim=2,
    )
    for seed in range(5):
        res = _run(world, UnicycleState(0.0, 0.1, 0.0), (10.0, 0.0), 0.35, seed=seed)
        m = res.metrics()
        assert m.min_clearance_minus_r >= -1e-3
        assert res.status is ExitStatus.REACHED_GOAL


def test_concave_corner_is_escaped_safely() -> None:
    """A U-shaped (non-convex) pocket in front of the robot, goal behind it."""
    cup = Polygon(
        id="cup",
        vertices=((4, -2), (6, -2), (6, 2), (4, 2), (4, 1.5), (5.5, 1.5), (5.5, -1.5), (4, -1.5)),
    )
    world = World([cup], dim=2)
    for seed in range(3):
        res = _run(world, UnicycleState(0.0, 0.0, 0.0), (9.0, 0.0), 0.3, seed=seed, duration=120)
        m = res.metrics()
        assert m.min_clearance_minus_r >= -1e-3
        assert res.status in (ExitStatus.REACHED_GOAL, ExitStatus.STALLED, ExitStatus.TIMEOUT)


def test_box_wall_with_goal_in_front_is_reached() -> None:
    """A goal 1 m in front of a wall is not a reason to avoid the wall ((2.4) with a cut ray)."""
    world = World([Box(id="wall", center=(6.0, 0.0), size=(0.5, 8.0))], dim=2)
    res = _run(world, UnicycleState(0.0, 0.0, 0.0), (4.75, 0.0), 0.35)
    assert res.status is ExitStatus.REACHED_GOAL


def test_memory_is_returned_and_replay_is_deterministic() -> None:
    world = World([Circle(id="c", center=(5.0, 5.0), radius=1.0)], dim=2)
    a = _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5, seed=11)
    b = _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5, seed=11)
    c = _run(world, UnicycleState(0, 0, 0), (10.0, 10.0), 0.5, seed=12)
    np.testing.assert_array_equal(a.state, b.state)
    assert not np.array_equal(a.state[: c.ticks], c.state[: a.ticks]) or a.ticks != c.ticks


def test_second_obstacle_ahead_on_the_tangent_does_not_cause_flip_flop() -> None:
    """A crate 2.4 m down the rock's tangent: the robot keeps going round, then passes it."""
    world = World(
        [
            Circle(id="rock", center=(5.0, 5.0), radius=1.0),
            Box(id="crate", center=(8.0, 6.0), size=(0.6, 0.6), yaw=0.3),
        ],
        dim=2,
    )
    for seed in range(5):
        res = _run(world, UnicycleState(0.0, 0.0, 0.0), (10.0, 10.0), 0.5, seed=seed)
        m = res.metrics()
        assert res.status is ExitStatus.REACHED_GOAL, (seed, m)
        assert m.min_clearance_minus_r >= -1e-3
        assert m.switches <= 6
