"""The compiled quad-rotor loop gives the Python loop's result bit for bit, and runs most ticks.

Each case flies the same seeded run twice, once with the compiled ticks
(:mod:`navstack.robots.quad.fast`) and once with every tick in the Python loop, and compares
every recorded column exactly (``np.array_equal``: not approximately), the status and, for a
mission, the navigator's replans. The cases cover a static goal, the path follower, the
navigator, and a stop of the compiled loop for each reason it has (refreshes of both neighbour
lists, the navigator's new obstacle, the avoidance region, the stall rule, the map's bounds, a
non-finite state, the time limit, the goal).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from navstack.mission import plan_map
from navstack.planning.config import PlannerConfig
from navstack.robots.quad import fast
from navstack.robots.quad.kind import QuadKind
from navstack.robots.quad.loop import QuadLoop, QuadSimConfig, RigidPlant, TranslationalPlant
from navstack.robots.quad.plant import RigidBodyPlant
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller, run_quad, scenario
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.sequencing.follower import PathFollower
from navstack.sequencing.navigator import Navigator
from navstack.sim.loop import GoalSource, Simulation
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World
from navstack.world.shapes import Sphere
from navstack.world.spec import MapSpec

Poke = Callable[[QuadLoop], None]


def _fly(
    spec: MapSpec,
    run: QuadRunSpec,
    goal: Any,
    compiled: bool,
    poke: Poke | None = None,
    stall_window: float = 30.0,
    bounded: bool = True,
) -> tuple[QuadResult, int, World]:
    """One run through :class:`QuadLoop` (as ``run_quad`` builds it, translational plant):
    its result, the ticks that ran compiled, and its world. ``bounded=False``: the controller
    is not told the map's bounds (the loop still ends a run that leaves them)."""
    world = World.from_map(spec, include_unplanned=True)
    cfg = QuadSimConfig(
        dt=run.dt, duration=run.duration, goal_tolerance=run.goal_tolerance,
        stall_window=stall_window,
    )  # fmt: skip
    loop = cfg.loop_config()
    start = np.asarray(spec.start, dtype=float)
    plant = TranslationalPlant(TranslationalModel(run.model))
    part = QuadLoop(
        sensor=QuadObstacleSensor(world, spec.robot_radius),
        controller=build_quad_controller(
            spec if bounded else dataclasses.replace(spec, bounds_low=None, bounds_high=None), run
        ),
        plant=plant,
        disturbance=InputDisturbance(alpha=run.model.alpha, kind=run.disturbance),
        rng=np.random.default_rng(run.seed),
        start=start,
        n=loop.max_ticks,
        config=cfg,
        compiled=compiled,
    )
    if poke is not None:
        poke(part)
    res = Simulation(part, plant.initial(start), goal, loop).run()
    return res, part.compiled_ticks, world


def _same(a: QuadResult, b: QuadResult) -> None:
    assert a.status is b.status and a.ticks == b.ticks
    assert a.numeric_tick == b.numeric_tick and a.numeric_what == b.numeric_what
    ca, cb = a.to_columns(), b.to_columns()
    assert ca.keys() == cb.keys()
    for name in ca:
        x, y = np.asarray(ca[name]), np.asarray(cb[name])
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), name


def _both(
    spec: MapSpec,
    run: QuadRunSpec,
    goal: Callable[[], Any],
    poke: Poke | None = None,
    stall_window: float = 30.0,
    bounded: bool = True,
) -> tuple[QuadResult, int, World, World]:
    """The run compiled and in Python (a fresh goal source each), checked equal: the
    compiled result, its compiled ticks and both worlds."""
    fast, n_fast, w_fast = _fly(spec, run, goal(), True, poke, stall_window, bounded)
    slow, n_slow, w_slow = _fly(spec, run, goal(), False, poke, stall_window, bounded)
    _same(fast, slow)
    assert n_slow == 0
    return fast, n_fast, w_fast, w_slow


def _field() -> MapSpec:
    """Fig 6.7's room with three unplanned spheres, two of them on the straight line."""
    spec, _ = scenario("fig6_7")
    spheres = (
        Sphere(id="u0", center=(-0.1, -0.35, 0.5), radius=0.15),
        Sphere(id="u1", center=(0.3, 1.1, 0.6), radius=0.12),
        Sphere(id="u2", center=(1.05, 0.95, 0.5), radius=0.1),
    )
    return dataclasses.replace(spec, unplanned=spheres)


def test_static_goal_compiled_equals_python() -> None:
    spec = _field()
    run = dataclasses.replace(scenario("fig6_7")[1], seed=3)
    fast, n_fast, wf, ws = _both(spec, run, lambda: spec.goal)
    assert fast.status is ExitStatus.REACHED_GOAL
    assert n_fast == fast.ticks - 1  # every tick but the last, which ends the run
    assert int(np.sum(fast.zeta)) > 0  # it avoided something
    # both neighbour lists were refreshed, at the same ticks in both loops
    assert wf.neighbours.refreshes == ws.neighbours.refreshes > 1
    assert wf.nearest_list.refreshes == ws.nearest_list.refreshes > 1


def test_run_quad_compiled_equals_python(monkeypatch: pytest.MonkeyPatch) -> None:
    """The public path (``run_quad``, as the CLI, missions and Monte Carlo trials call it)
    takes the compiled loop for the translational plant."""
    spec, run = scenario("fig6_7", seed=1, plant="translational")
    ran = [0]
    kernel = fast.run_ticks

    def counted(*args: Any) -> int:
        done = int(kernel(*args))
        ran[0] += done
        return done

    monkeypatch.setattr(fast, "run_ticks", counted)
    compiled = run_quad(spec, run, compiled=True)
    assert ran[0] == compiled.ticks - 1
    python = run_quad(spec, run, compiled=False)
    assert ran[0] == compiled.ticks - 1  # none in the Python loop's run
    _same(compiled, python)
    assert compiled.status is ExitStatus.REACHED_GOAL


def _plan(spec: MapSpec, seed: int) -> Any:
    plan = plan_map(spec, None, seed=seed)
    assert plan.path is not None and plan.path.shape[1] == 3
    return plan.path


@pytest.mark.parametrize(
    ("seed", "status"),
    [
        (3, ExitStatus.REACHED_GOAL),  # round u2 (8 ticks in avoidance)
        (2, ExitStatus.STALLED),  # the plan runs into u1: stalled on the distance along it
    ],
)
def test_path_follower_compiled_equals_python(seed: int, status: ExitStatus) -> None:
    spec = _field()
    run = dataclasses.replace(scenario("fig6_7")[1], seed=seed, duration=80.0)
    path = _plan(spec, seed)
    follower = QuadKind().follower(run)
    fast, n_fast, _, _ = _both(spec, run, lambda: PathFollower(path, follower))
    assert fast.status is status
    assert n_fast == fast.ticks - 1
    assert int(np.sum(fast.zeta)) > 0
    assert (np.diff(fast.goal_index) >= 0).all()


def test_navigator_compiled_equals_python() -> None:
    """The navigator: the compiled loop stops for each unplanned sphere the sensor meets first
    (and for a replan); both loops remember and replan the same."""
    spec = _field()
    run = dataclasses.replace(scenario("fig6_7")[1], seed=4, duration=80.0)
    path = _plan(spec, 4)
    navs: list[Navigator] = []

    def nav() -> GoalSource:
        follower = QuadKind().follower(run)
        navs.append(
            Navigator(spec=spec, path=path, planner=PlannerConfig(), follower=follower, seed=5)
        )
        return navs[-1]

    fast, n_fast, _, _ = _both(spec, run, nav)
    nav_c, nav_p = navs
    assert nav_c.memory == nav_p.memory and len(nav_c.memory) >= 1
    assert [(r.t, r.reason, r.status, r.length) for r in nav_c.replans] == [
        (r.t, r.reason, r.status, r.length) for r in nav_p.replans
    ]
    assert fast.status is ExitStatus.REACHED_GOAL
    assert n_fast > 0.95 * fast.ticks


def test_stalled_compiled_equals_python() -> None:
    """A goal inside a wall: the robot holds off it until the stall rule ends the run."""
    spec, run = scenario("fig6_7", seed=0)
    goal = (0.75, 0.35, 0.75)  # wall_b's centre
    fast, n_fast, _, _ = _both(spec, run, lambda: goal, stall_window=4.0)
    assert fast.status is ExitStatus.STALLED
    assert n_fast == fast.ticks - 1


def test_avoidance_region_entered_compiled_equals_python() -> None:
    """A start inside the avoidance region (0.1 m from wall_a's face, r = 0.25 m): the ticks
    in it are the Python loop's, the rest compiled; the run reports the violation."""
    spec, run = scenario("fig6_7", seed=0)
    wall = World.from_map(spec).clearance((-0.55, -0.6, 0.75))
    assert wall is not None and wall.distance < 0.2
    spec = dataclasses.replace(spec, start=(-0.55, -0.6, 0.75))
    fast, n_fast, _, _ = _both(spec, run, lambda: spec.goal)
    inside = int(np.sum(fast.clearance < spec.robot_radius - 1e-3))
    assert fast.status is ExitStatus.AVOIDANCE_VIOLATION and inside >= 1
    assert n_fast == fast.ticks - 1 - inside


def test_out_of_bounds_compiled_equals_python() -> None:
    """A goal beyond the map's high x and a controller not told the bounds: the robot flies
    out and the Python loop ends the run."""
    spec, run = scenario("fig6_7", seed=0)
    spec = dataclasses.replace(spec, goal=(2.5, -1.5, 0.5))
    fast, n_fast, _, _ = _both(spec, run, lambda: spec.goal, bounded=False)
    assert fast.status is ExitStatus.OUT_OF_BOUNDS
    assert n_fast == fast.ticks - 1


@pytest.mark.parametrize("tick", [0, 250])
def test_non_finite_state_compiled_equals_python(tick: int) -> None:
    """A NaN disturbance at ``tick``: the state after it is not finite (``NUMERIC_ERROR``,
    what ``"state"``, at the next tick, which is not recorded)."""

    def poke(part: QuadLoop) -> None:
        part._deltas[tick, 1] = np.nan

    spec, run = scenario("fig6_7", seed=0)
    fast, n_fast, _, _ = _both(spec, run, lambda: spec.goal, poke)
    assert fast.status is ExitStatus.NUMERIC_ERROR
    assert fast.numeric_tick == tick + 1 and fast.numeric_what == "state"
    assert n_fast == tick + 1


def test_time_limit_compiled_equals_python() -> None:
    spec, run = scenario("fig6_7", seed=0)
    run = dataclasses.replace(run, duration=3.0)
    fast, n_fast, _, _ = _both(spec, run, lambda: spec.goal)
    assert fast.status is ExitStatus.TIMEOUT and fast.ticks == 300
    assert n_fast == 299


def test_rigid_plant_runs_in_python() -> None:
    """The rigid body is the Python loop's (the compiled loop integrates (4.1) only)."""
    spec, run = scenario("fig6_7", seed=0, plant="rigid", duration=0.5)
    world = World.from_map(spec, include_unplanned=True)
    cfg = QuadSimConfig(dt=run.dt, duration=run.duration)
    part = QuadLoop(
        sensor=QuadObstacleSensor(world, spec.robot_radius),
        controller=build_quad_controller(spec, run),
        plant=RigidPlant(RigidBodyPlant()),
        disturbance=InputDisturbance(alpha=run.model.alpha),
        rng=np.random.default_rng(0),
        start=np.asarray(spec.start),
        n=cfg.loop_config().max_ticks,
        config=cfg,
    )
    assert part._fast is None and part.compiled_ticks == 0
