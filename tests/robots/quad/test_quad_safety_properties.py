"""Property-based safety tests of the quad-rotor's shared controller (hypothesis).

Random layouts of spheres and boxes (any rotation) near the straight line from the start to
the goal, random start and goal, both limit presets (``thesis_sim``, ``qdrone``), random r and
control period, and disturbance realisations within α, all inside what
:func:`navstack.robots.quad.assumptions.check_quad` states: ``uniform`` (a fresh uniform draw per
tick, as the simulation does), ``constant`` (one vector, each component in ``[-α_i, α_i]``,
held for the run), ``extreme`` (every component at ``±α_i``, signs drawn per tick), and two
adversarial ones computed from the state each tick: ``toward`` (the acceleration ``-δ`` points
at the nearest obstacle surface, every component at its bound) and ``along`` (``-δ`` along
the velocity: it speeds the robot up and lengthens every braking distance). Property: the
avoidance region is never entered, ``min clearance - r >= -1 mm``, with the clearance
measured by the simulation on the true geometry (FCL).

Size: the CI run is deterministic (``derandomize=True``) and small. A larger campaign::

    NAVSTACK_HYPOTHESIS_EXAMPLES=5000 python -m pytest -q \\
        tests/robots/quad/test_quad_safety_properties.py \\
        -p no:cacheprovider --hypothesis-seed=1

(with the variable set the run is randomised, so processes with different seeds split a
campaign). Every counterexample found is kept under ``tests/regressions/`` (a map file plus its
run settings in ``quad_runs.yaml``) and replayed by :func:`test_quad_regressions`.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from campaign_record import RECORD, record
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from navstack.robots.checks import TOUCH
from navstack.robots.quad.assumptions import QuadAssumptions, check_quad, surface_distance_3d
from navstack.robots.quad.laws import QuadAvoidanceConfig
from navstack.robots.quad.loop import QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.translational import TranslationalModel, TranslationalState
from navstack.world import Box, World
from navstack.world.mapfile import load_map, validate_map
from navstack.world.shapes import Obstacle, Sphere
from navstack.world.spec import MapSpec

Array = NDArray[np.float64]
REGRESSIONS = Path(__file__).resolve().parents[2] / "regressions"
INDEX = REGRESSIONS / "quad_runs.yaml"
TOLERANCE = 1e-3
"""Allowed numerical entry into the avoidance region, m."""

_ENV = os.environ.get("NAVSTACK_HYPOTHESIS_EXAMPLES")
EXAMPLES = int(_ENV) if _ENV else 24
ASSUME = QuadAssumptions(allow_touching=os.environ.get("NAVSTACK_QUAD_TOUCHING") == "1")
"""The claim's assumptions; ``NAVSTACK_QUAD_TOUCHING=1`` (campaigns only) also draws obstacles
that touch or overlap, to measure whether item 6's crease rule is still needed."""
MODES = ("uniform", "constant", "extreme", "toward", "along")
DURATION = {"thesis_sim": 4.0, "qdrone": 6.0}
"""Simulated time per example, s: long enough to meet the obstacles near the start."""
LENGTH = {"thesis_sim": (3.0, 8.0), "qdrone": (0.8, 2.0)}
"""Start-to-goal distance per preset, m (the Q-Drone flies at 0.4 m/s)."""


@dataclass(frozen=True, kw_only=True)
class QuadCase:
    """One example: a 3-D map, a run, and how δ is realised within α."""

    spec: MapSpec
    run: QuadRunSpec
    mode: str = "uniform"
    direction: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class _Drawn:
    """The per-tick δ of the state-free modes (the loop asks for all of them up front)."""

    alpha: Array
    mode: str
    direction: Array

    def sample(self, rng: np.random.Generator, n: int) -> Array:
        a = self.alpha
        if self.mode == "constant":
            return np.asarray(np.tile(self.direction * a, (n, 1)), dtype=np.float64)
        if self.mode == "extreme":
            return np.asarray(rng.choice([-1.0, 1.0], size=(n, 3)) * a, dtype=np.float64)
        return np.asarray(rng.uniform(-a, a, size=(n, 3)), dtype=np.float64)


class _AdversarialPlant(TranslationalPlant):
    """The translational plant with δ chosen from the state each tick (``toward``, ``along``)."""

    def __init__(self, model: TranslationalModel, world: World, mode: str) -> None:
        super().__init__(model)
        self.world = world
        self.mode = mode
        self.alpha = np.asarray(model.config.alpha, dtype=float)

    def step(
        self, state: TranslationalState, desired: Any, u: Array, dt: float, delta: Array
    ) -> TranslationalState:
        p, v = state.position, state.velocity
        if self.mode == "toward":
            c = self.world.clearance(tuple(float(x) for x in p))
            push = np.zeros(3) if c is None else np.asarray(c.point) - p
        else:
            push = v
        # p̈ = u - δ (4.1): -δ along push, every component at its bound
        d = -self.alpha * np.sign(push)
        return self.model.step(state, u, dt, d)


def simulate_case(case: QuadCase) -> float:
    """Run ``case`` on the translational plant; returns ``min clearance - r``, m."""
    spec, run = case.spec, case.run
    world = World.from_map(spec, include_unplanned=True)
    model = TranslationalModel(run.model)
    plant: TranslationalPlant = (
        _AdversarialPlant(model, world, case.mode)
        if case.mode in ("toward", "along")
        else TranslationalPlant(model)
    )
    drawn = _Drawn(np.asarray(run.model.alpha), case.mode, np.asarray(case.direction))
    res = simulate_quad(
        sensor=QuadObstacleSensor(world, spec.robot_radius),
        controller=build_quad_controller(spec, run),
        goal=(spec.goal[0], spec.goal[1], spec.goal[2]),
        start=np.asarray(spec.start, dtype=float),
        plant=plant,
        disturbance=drawn,  # type: ignore[arg-type]
        rng=np.random.default_rng(run.seed),
        config=QuadSimConfig(dt=run.dt, duration=run.duration, goal_tolerance=0.3),
    )
    return float(np.min(res.clearance)) - spec.robot_radius


# ---------------------------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------------------------


def _fin(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def _obstacle(draw: st.DrawFn, i: int, start: Array, goal: Array) -> Obstacle:
    s = draw(_fin(0.2, 0.9))
    off = np.array([draw(_fin(-0.8, 0.8)) for _ in range(3)])
    c = tuple(float(x) for x in start + s * (goal - start) + off)
    if draw(st.booleans()):
        return Sphere(id=f"o{i}", center=c, radius=draw(_fin(0.05, 0.8)))
    return Box(
        id=f"o{i}",
        center=c,
        size=(draw(_fin(0.05, 1.5)), draw(_fin(0.05, 1.5)), draw(_fin(0.05, 1.5))),
        yaw=math.radians(draw(_fin(0.0, 180.0))),
        pitch=math.radians(draw(st.one_of(st.just(0.0), _fin(-45.0, 45.0)))),
        roll=math.radians(draw(st.one_of(st.just(0.0), _fin(-45.0, 45.0)))),
    )


@st.composite
def quad_cases(draw: st.DrawFn) -> QuadCase:
    """A 3-D map and run inside the stated assumptions."""
    preset = draw(st.sampled_from(["thesis_sim", "qdrone"]))
    r = draw(_fin(0.1, 0.4))
    lo, hi = LENGTH[preset]
    length = draw(_fin(lo, hi))
    start = np.array([0.0, 0.0, 1.5])
    heading = math.radians(draw(_fin(-30.0, 30.0)))
    climb = draw(_fin(-0.8, 0.8))
    goal = start + np.array([length * math.cos(heading), length * math.sin(heading), climb])
    run = QuadRunSpec(
        preset=preset,
        seed=draw(st.integers(0, 2**31 - 1)),
        duration=DURATION[preset],
        dt=draw(st.sampled_from([0.01, 0.02, 0.005])),
    )
    base = MapSpec(
        name="quad_prop",
        dim=3,
        bounds_low=(-4.0, -6.0, -3.0),
        bounds_high=(hi + 4.0, 6.0, 6.0),
        robot_radius=r,
        start=tuple(float(x) for x in start),
        start_heading=0.0,
        goal=tuple(float(x) for x in goal),
        obstacles=(),
    )
    kept: list[Obstacle] = []
    for i in range(draw(st.integers(1, 5))):
        ob = draw(_obstacle(i, start, goal))
        trial = replace(base, obstacles=(*kept, ob))
        if check_quad(trial, run, ASSUME):  # too close to another, to the start or the goal
            continue
        kept.append(ob)
    spec = replace(base, obstacles=tuple(kept))
    validate_map(spec)
    assume(kept)
    assume(not check_quad(spec, run, ASSUME))
    mode = draw(st.sampled_from(MODES))
    direction = (draw(_fin(-1.0, 1.0)), draw(_fin(-1.0, 1.0)), draw(_fin(-1.0, 1.0)))
    return QuadCase(spec=spec, run=run, mode=mode, direction=direction)


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=_ENV is None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(quad_cases())
def test_quad_avoidance_region_never_entered(case: QuadCase) -> None:
    t0 = time.perf_counter()
    margin = simulate_case(case)
    if RECORD:
        line = {
            "preset": case.run.preset,
            "mode": case.mode,
            "dt": case.run.dt,
            "obstacles": len(case.spec.obstacles),
            "touching": _touching_pairs(case.spec),
            "margin": margin,
        }
        record(line, t0)
    assert margin >= -TOLERANCE, f"entered the avoidance region by {-margin:.4g} m"


def _touching_pairs(spec: MapSpec) -> int:
    """Pairs of obstacles whose surfaces touch or overlap."""
    obs = spec.all_obstacles
    return sum(surface_distance_3d(a, b) <= TOUCH for i, a in enumerate(obs) for b in obs[i + 1 :])


def _obstacle_yaml(ob: Obstacle) -> dict[str, Any]:
    if isinstance(ob, Sphere):
        return {"id": ob.id, "type": "sphere", "center": list(ob.center), "radius": ob.radius}
    assert isinstance(ob, Box)
    return {
        "id": ob.id,
        "type": "box",
        "center": list(ob.center),
        "size": list(ob.size),
        "yaw_deg": math.degrees(ob.yaw),
        "pitch_deg": math.degrees(ob.pitch),
        "roll_deg": math.degrees(ob.roll),
    }


def save_regression(
    case: QuadCase, name: str, expect: str = "safe", why: str = "", enters: bool = False
) -> None:
    """Write ``case`` as ``tests/regressions/<name>.yaml`` plus its entry in ``quad_runs.yaml``."""
    spec = case.spec
    REGRESSIONS.mkdir(exist_ok=True)
    data = {
        "name": name,
        "dimension": 3,
        "bounds": {"low": list(spec.bounds_low), "high": list(spec.bounds_high)},
        "robot_radius": spec.robot_radius,
        "start": {"position": list(spec.start)},
        "goal": list(spec.goal),
        "obstacles": [_obstacle_yaml(ob) for ob in spec.all_obstacles],
    }
    (REGRESSIONS / f"{name}.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    runs = yaml.safe_load(INDEX.read_text()) if INDEX.exists() else {}
    run = case.run
    runs[name] = {
        "preset": run.preset,
        "seed": run.seed,
        "dt": run.dt,
        "duration": run.duration,
        "avoidance": run.avoidance.kind,
        "slide": run.avoidance.slide,
        "mode": case.mode,
        "direction": list(case.direction),
        "expect": expect,
        "enters": enters,
        "why": why,
    }
    INDEX.write_text(yaml.safe_dump(runs, sort_keys=True))


def _load_regressions() -> list[tuple[str, QuadCase, str, bool]]:
    if not INDEX.exists():
        return []
    out = []
    for name, s in sorted(yaml.safe_load(INDEX.read_text()).items()):
        spec = load_map(REGRESSIONS / f"{name}.yaml")
        run = QuadRunSpec(
            preset=s["preset"],
            seed=s["seed"],
            dt=s["dt"],
            duration=s["duration"],
            avoidance=QuadAvoidanceConfig(
                kind=s.get("avoidance", "shared"), slide=bool(s.get("slide", False))
            ),
        )
        direction = tuple(float(x) for x in s["direction"])
        case = QuadCase(spec=spec, run=run, mode=s["mode"], direction=direction)  # type: ignore[arg-type]
        out.append((name, case, s["expect"], bool(s.get("enters", False))))
    return out


_REGRESSIONS = _load_regressions()
_PARAMS = [
    pytest.param(
        *row,
        id=row[0],
        marks=[pytest.mark.xfail(strict=True, reason="open counterexample")]
        if row[2] == "open"
        else [],
    )
    for row in _REGRESSIONS
]


@pytest.mark.parametrize(("name", "case", "expect", "enters"), _PARAMS)
def test_quad_regressions(name: str, case: QuadCase, expect: str, enters: bool) -> None:
    """Each saved counterexample: safe now (fixed), outside the assumptions (and, where
    ``enters`` is set, still entering the region: the assumption is needed), or ``open``
    (inside the assumptions and still entering: a strict expected failure, so a fix shows)."""
    violations = check_quad(case.spec, case.run)
    if expect == "outside_assumptions":
        assert violations, f"{name} should violate a stated assumption"
        if enters:
            assert simulate_case(case) < -TOLERANCE
    else:
        assert not violations, violations
        assert simulate_case(case) >= -TOLERANCE


def test_moving_and_overlapping_obstacles_are_outside_the_quad_assumptions() -> None:
    """Item 5 (static obstacles) and item 6 (touching or overlapping obstacles form a
    non-convex wall) are reported by name."""
    from pathlib import Path

    from navstack.world.mapfile import load_map

    root = Path(__file__).resolve().parents[3]
    moving = load_map(root / "maps" / "quad_moving.yaml")
    lines = check_quad(moving, QuadRunSpec())
    assert any(line.startswith("static obstacles:") for line in lines)
    crease = load_map(root / "tests" / "regressions" / "quad_toward_squeeze.yaml")
    lines = check_quad(crease, QuadRunSpec(preset="qdrone"))
    assert any("touch or overlap" in line for line in lines)
