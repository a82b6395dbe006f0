"""The compiled unicycle loop gives the Python loop's result bit for bit, and runs most ticks.

Each case runs the same seeded run twice through :func:`unicycle_simulation`, once with the
compiled ticks (:mod:`navstack.robots.unicycle.fast`) and once with every tick in the Python
loop, and compares every recorded column exactly (``np.array_equal``: not approximately), the
status and, for a mission, the navigator's replans.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

from navstack.mission import plan_map
from navstack.planning.config import PlannerConfig
from navstack.robots.unicycle.kind import UnicycleKind
from navstack.robots.unicycle.loop import unicycle_simulation
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.scenario import RunSpec, build_controller, thesis_disturbance
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.sequencing.navigator import Navigator
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec


def _run(spec: MapSpec, run: RunSpec, goal: Any, compiled: bool) -> tuple[Any, int]:
    sim = unicycle_simulation(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(run.robot),
        controller=build_controller(spec, run),
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range, noise_bound=run.sensor_noise)),
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=goal,
        disturbance=thesis_disturbance(run.law, run.disturbance_bound),
        rng=np.random.default_rng(run.seed),
        config=run.sim,
        compiled=compiled,
    )
    res = sim.run()
    return res, sim.robot.compiled_ticks  # type: ignore[attr-defined]


def _same(a: Any, b: Any) -> None:
    assert a.status is b.status and a.ticks == b.ticks
    ca, cb = a.to_columns(), b.to_columns()
    assert ca.keys() == cb.keys()
    for name in ca:
        x, y = np.asarray(ca[name]), np.asarray(cb[name])
        nan_ok = x.dtype.kind == "f"
        assert np.array_equal(x, y, equal_nan=nan_ok), name


def _navigator(spec: MapSpec, run: RunSpec, path: Any) -> Navigator:
    return Navigator(
        spec=spec,
        path=path,
        planner=PlannerConfig(),
        follower=UnicycleKind().follower(run),
        seed=run.seed + 1,
    )


@pytest.mark.parametrize(("law", "noise"), [("saturation", 0.0), ("sensor_noise", 0.01)])
def test_bug_trap_mission_compiled_equals_python(law: str, noise: float) -> None:
    spec = load_map("bug_trap")
    run = RunSpec(law=law, seed=3, sensor_noise=noise)
    run = dataclasses.replace(run, sim=dataclasses.replace(run.sim, duration=200.0))
    plan = plan_map(spec, None, seed=run.seed)
    nav_c, nav_p = _navigator(spec, run, plan.path), _navigator(spec, run, plan.path)
    fast, n_fast = _run(spec, run, nav_c, compiled=True)
    slow, n_slow = _run(spec, run, nav_p, compiled=False)
    _same(fast, slow)
    assert [(r.t, r.reason, r.length) for r in nav_c.replans] == [
        (r.t, r.reason, r.length) for r in nav_p.replans
    ]
    assert fast.reached_goal
    assert n_slow == 0 and n_fast > 0.95 * fast.ticks  # the compiled loop ran almost every tick


@pytest.mark.parametrize(
    ("name", "law", "bound", "noise"),
    [
        ("fig3_1", "sensor_noise", 0.03, 0.0),  # static goal, disturbance, reaches
        ("fig3_1", "sensor_noise", 0.03, 0.02),  # the same with sensor noise
        ("bug_trap", "saturation", 0.03, 0.0),  # the controller alone: trapped, ends stalled
        ("obstacle_field", "saturation", 0.3, 0.0),  # the thesis's α as the disturbance bound
    ],
)
def test_controller_alone_compiled_equals_python(
    name: str, law: str, bound: float, noise: float
) -> None:
    spec = load_map(name)
    run = RunSpec(law=law, seed=1, disturbance_bound=bound, sensor_noise=noise)
    fast, n_fast = _run(spec, run, spec.goal, compiled=True)
    slow, _ = _run(spec, run, spec.goal, compiled=False)
    _same(fast, slow)
    assert n_fast > 0.9 * fast.ticks


def test_blocked_corridor_replans_the_same_compiled() -> None:
    spec = load_map("liveness/blocked_corridor")
    run = RunSpec(seed=0)
    plan = plan_map(spec, None, seed=0)
    nav_c, nav_p = _navigator(spec, run, plan.path), _navigator(spec, run, plan.path)
    fast, _ = _run(spec, run, nav_c, compiled=True)
    slow, _ = _run(spec, run, nav_p, compiled=False)
    _same(fast, slow)
    assert len(nav_c.replans) == len(nav_p.replans) >= 1
