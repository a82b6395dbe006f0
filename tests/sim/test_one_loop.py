"""Both robots run in the one closed loop: the same numeric guard, stall rule and record."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

from navstack.robots.quad.loop import QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import Candidate, QuadObstacleSensor
from navstack.robots.quad.shared import QuadControlInfo, QuadMemory, QuadSharedController
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.sequencing import WaypointSequencer
from navstack.sim.status import ExitStatus
from navstack.world import Box, MapSpec, Sphere
from navstack.world.fcl_world import World

BAD_TICK = 23
Array = Any


class _NaNAfter(QuadSharedController):
    """The chapter-5 controller, with a NaN command from BAD_TICK on."""

    calls = 0

    def step(  # type: ignore[override]
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: Any,
        candidates: Sequence[Candidate],
        dt: float,
        memory: QuadMemory,
    ) -> tuple[Array, QuadMemory, QuadControlInfo]:
        u, mem, info = super().step(position, velocity, t, reference, candidates, dt, memory)
        self.calls += 1
        if self.calls - 1 >= BAD_TICK:
            u = np.array([math.nan, 0.0, 0.0])
        return u, mem, info


class _LateGoal:
    """A static goal that turns infinite from tick BAD_TICK on."""

    final_goal = (6.0, 0.0, 1.0)

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        return (math.inf, 0.0, 1.0) if t >= BAD_TICK * 0.01 - 1e-9 else self.final_goal


def _spec(obstacles: Sequence[Any], goal: tuple[float, float, float]) -> MapSpec:
    return MapSpec(
        name="loop",
        dim=3,
        bounds_low=(-5.0, -5.0, -2.0),
        bounds_high=(15.0, 5.0, 4.0),
        robot_radius=0.25,
        start=(0.0, 0.0, 1.0),
        start_heading=0.0,
        goal=goal,
        obstacles=tuple(obstacles),
    )


def _fly(spec: MapSpec, *, goal: Any = None, controller: Any = None, **cfg: Any) -> QuadResult:
    run = QuadRunSpec(seed=0)
    world = World.from_map(spec, include_unplanned=True)
    layer = controller or build_quad_controller(spec, run)
    return simulate_quad(
        sensor=QuadObstacleSensor(world, spec.robot_radius),
        controller=layer,
        goal=goal if goal is not None else spec.goal,
        start=np.asarray(spec.start, dtype=float),
        plant=TranslationalPlant(TranslationalModel(run.model)),
        disturbance=InputDisturbance(alpha=run.model.alpha),
        rng=np.random.default_rng(0),
        config=QuadSimConfig(**cfg),
    )


def test_a_quad_controller_that_goes_non_finite_ends_numeric_error_at_its_tick() -> None:
    spec = _spec([Sphere(id="s", center=(3.0, 0.4, 1.0), radius=0.5)], (6.0, 0.0, 1.0))
    run = QuadRunSpec(seed=0)
    bad = _NaNAfter(build_quad_controller(spec, run).config)  # type: ignore[arg-type]
    res = _fly(spec, controller=bad, duration=5.0)
    assert res.status is ExitStatus.NUMERIC_ERROR and res.status.exit_code == 7
    assert res.numeric_tick == BAD_TICK and res.numeric_what == "command"
    assert res.ticks == BAD_TICK and np.all(np.isfinite(res.position))


def test_a_quad_goal_that_goes_non_finite_ends_numeric_error() -> None:
    spec = _spec([], (6.0, 0.0, 1.0))
    res = _fly(spec, goal=_LateGoal(), duration=5.0)
    assert res.status is ExitStatus.NUMERIC_ERROR
    assert (res.numeric_tick, res.numeric_what) == (BAD_TICK, "goal")


def test_a_quad_that_makes_no_progress_stalls() -> None:
    """The goal lies inside a wall: the quad brakes at the region and can get no closer."""
    wall = Box(id="wall", center=(4.0, 0.0, 1.0), size=(0.4, 6.0, 4.0))
    spec = _spec([wall], (4.0, 0.0, 1.0))
    res = _fly(spec, duration=30.0, dt=0.02, stall_window=5.0)
    assert res.status is ExitStatus.STALLED and res.status.exit_code == 4
    assert res.metrics().min_clearance_minus_r >= -1e-3  # stalled safely
    assert res.t[-1] < 29.0  # ended by the stall rule, not by the time limit


def test_the_quad_records_the_waypoint_index() -> None:
    spec = _spec([], (4.0, 0.0, 1.0))
    path = np.array([[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [4.0, 0.0, 1.0]])
    res = _fly(spec, goal=WaypointSequencer(path), duration=20.0)
    assert res.status is ExitStatus.REACHED_GOAL
    assert res.goal_index[0] == 1 and res.goal_index[-1] == 2
    assert (np.diff(res.goal_index) >= 0).all()


@pytest.mark.parametrize("robot", ["unicycle", "quad"])
def test_both_results_satisfy_one_protocol(robot: str) -> None:
    from navstack.robots.registry import get_robot
    from navstack.sim.metrics import RunMetrics

    kind = get_robot(robot)
    spec = (
        _spec([], (3.0, 0.0, 1.0))
        if robot == "quad"
        else MapSpec(
            name="loop2",
            dim=2,
            bounds_low=(-5.0, -5.0),
            bounds_high=(10.0, 5.0),
            robot_radius=0.25,
            start=(0.0, 0.0),
            start_heading=0.0,
            goal=(3.0, 0.0),
            obstacles=(),
        )
    )
    res = kind.simulate(spec, kind.run_spec(spec, {"duration": 30.0}))
    m = res.metrics()
    assert isinstance(m, RunMetrics) and m.status == res.status.value == "reached_goal"
    assert res.ticks == len(res.t) == len(res.to_columns()["t"]) == m.ticks
    assert res.r == 0.25 and res.dt == 0.01
    line = res.summary("x")
    assert line.startswith("            x: reached_goal") and "switch(es)" in line
