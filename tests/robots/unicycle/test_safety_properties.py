"""Property-based safety tests of the unicycle's shared controller (hypothesis).

Random layouts of circles, boxes and convex polygons, random starts, goals, headings, run
settings and disturbance realisations, all drawn inside what
:mod:`navstack.robots.unicycle.assumptions` states. Property: the avoidance region is never entered,
``min clearance - r >= -1 mm``, with the clearance measured by the simulation on the true
geometry.

Size: the CI run is deterministic (``derandomize=True``) and small. A larger campaign::

    NAVSTACK_HYPOTHESIS_EXAMPLES=5000 python -m pytest -q \\
        tests/robots/unicycle/test_safety_properties.py \\
        -p no:cacheprovider --hypothesis-seed=1

sets the number of examples; with the variable set the run is randomised, so several
processes with different ``--hypothesis-seed`` values split a campaign between them
(``NAVSTACK_HYPOTHESIS_RECORD=FILE`` appends one JSON line per example to FILE, for counting).
Disturbance realisations: uniform, ±bound per tick, a held vector, and ``toward`` (every
component at its bound, pushing toward the nearest surface, chosen from the pose each tick).

Every counterexample found is kept under ``tests/regressions/`` (a map file plus its run
settings in ``runs.yaml``) and replayed by :func:`test_regressions`.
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
from shapely.geometry import MultiPoint, Point
from shapely.geometry import Polygon as ShapelyPolygon

from navstack.robots.unicycle.assumptions import (
    UnicycleAssumptions,
    check_unicycle,
    surface_distance,
)
from navstack.robots.unicycle.loop import unicycle_simulation
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleState
from navstack.robots.unicycle.scenario import RunSpec, build_controller, thesis_disturbance
from navstack.sensors import RangeSensor, RangeSensorConfig
from navstack.sim.loop import SimConfig
from navstack.world import Box, Circle, Polygon, World
from navstack.world.mapfile import load_map, validate_map
from navstack.world.shapes import Obstacle
from navstack.world.spec import MapSpec

REGRESSIONS = Path(__file__).resolve().parents[2] / "regressions"
TOLERANCE = 1e-3
"""Allowed numerical entry into the avoidance region, m."""

_ENV = os.environ.get("NAVSTACK_HYPOTHESIS_EXAMPLES")
EXAMPLES = int(_ENV) if _ENV else 60
DURATION = 12.0
"""Simulated time per example, s (long enough to meet the obstacles on the way)."""

ASSUME = UnicycleAssumptions()


@dataclass(frozen=True, kw_only=True)
class Realisation(Disturbance):
    """A disturbance with a chosen realisation inside its bounds.

    ``mode``: ``"uniform"`` (independent uniform draws, as the simulation does by default),
    ``"extreme"`` (every component at ±bound, signs drawn), ``"constant"`` (one vector
    ``direction`` (each in [-1, 1]) times the bounds, held for the whole run). The fourth
    mode, ``"toward"``, depends on the pose and is applied by :class:`_AdversarialUnicycle`.
    """

    mode: str = "uniform"
    direction: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        b = np.asarray(self.bounds, dtype=float)
        if self.mode == "extreme":
            return np.asarray(rng.choice([-1.0, 1.0], size=(n, 3)) * b, dtype=np.float64)
        if self.mode == "constant":
            return np.asarray(np.tile(np.asarray(self.direction) * b, (n, 1)), dtype=np.float64)
        return super().sample(rng, n)


@dataclass(frozen=True, kw_only=True)
class Case:
    """One example: a map, run settings and a disturbance realisation."""

    spec: MapSpec
    run: RunSpec
    mode: str = "uniform"
    direction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    slip: float | None = None
    """Physical lateral disturbance bound, m/s; None: what the thesis setting draws."""

    def disturbance(self) -> Disturbance:
        """The bounds of the disturbance the robot really gets."""
        base = thesis_disturbance(self.run.law, self.run.disturbance_bound)
        lateral = base.lateral if self.slip is None else self.slip
        return Disturbance(forward=base.forward, lateral=lateral, angular=base.angular)


class _AdversarialUnicycle(Unicycle):
    """The unicycle with δ chosen from the pose each tick (mode ``toward``): every component
    at its bound, pushing toward the nearest obstacle surface (forward speed and lateral slip
    along the direction to it, the turn rate turning toward it)."""

    def __init__(self, config: Any, world: World, bounds: tuple[float, float, float]) -> None:
        super().__init__(config)
        self.world = world
        self.bounds = bounds

    def step(
        self,
        state: UnicycleState,
        command: Any,
        dt: float,
        disturbance: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> UnicycleState:
        c = self.world.clearance((state.x, state.y))
        if c is None:
            return super().step(state, command, dt, (0.0, 0.0, 0.0))
        dx, dy = c.point[0] - state.x, c.point[1] - state.y
        ch, sh = math.cos(state.theta), math.sin(state.theta)
        fwd, lat = ch * dx + sh * dy, -sh * dx + ch * dy  # body frame
        f, lt, a = self.bounds
        d = (
            math.copysign(f, fwd),
            math.copysign(lt, lat),
            math.copysign(a, math.atan2(lat, fwd)),
        )
        return super().step(state, command, dt, d)


def simulate_case(case: Case) -> float:
    """Run ``case``; returns ``min clearance - r`` over the run, m."""
    spec, run = case.spec, case.run
    base = case.disturbance()
    dist = Realisation(
        forward=base.forward,
        lateral=base.lateral,
        angular=base.angular,
        mode=case.mode,
        direction=case.direction,
    )
    world = World.from_map(spec, include_unplanned=True)
    robot = (
        _AdversarialUnicycle(run.robot, world, base.bounds)
        if case.mode == "toward"
        else Unicycle(run.robot)
    )
    sim = unicycle_simulation(
        world=world,
        robot=robot,
        controller=build_controller(spec, run),
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range, noise_bound=run.sensor_noise)),
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=spec.goal,
        disturbance=dist,
        rng=np.random.default_rng(run.seed),
        config=run.sim,
    )
    res = sim.run()
    return float(np.min(res.clearance)) - spec.robot_radius


# ---------------------------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------------------------


def _fin(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def _obstacle(draw: st.DrawFn, i: int, length: float) -> Obstacle:
    cx = draw(_fin(0.15, 0.85)) * length
    cy = draw(_fin(-1.5, 1.5))
    kind = draw(st.sampled_from(["circle", "box", "polygon"]))
    if kind == "circle":
        return Circle(id=f"o{i}", center=(cx, cy), radius=draw(_fin(0.05, 1.2)))
    if kind == "box":
        return Box(
            id=f"o{i}",
            center=(cx, cy),
            size=(draw(_fin(0.05, 1.5)), draw(_fin(0.05, 1.5))),
            yaw=math.radians(draw(_fin(0.0, 180.0))),
        )
    n = draw(st.integers(3, 7))
    pts = [(cx + draw(_fin(-0.9, 0.9)), cy + draw(_fin(-0.9, 0.9))) for _ in range(n)]
    hull = MultiPoint(pts).convex_hull
    assume(hull.geom_type == "Polygon" and hull.area > 0.01)
    ring = [(round(x, 6), round(y, 6)) for x, y in list(hull.exterior.coords)[:-1]]
    assume(len(set(ring)) == len(ring) >= 3)
    return Polygon(id=f"o{i}", vertices=tuple(ring))


def _far_enough(ob: Obstacle, kept: list[Obstacle], gap: float) -> bool:
    """Touching or overlapping (one wall), or at least ``gap`` apart: assumption 6."""
    return all((d := surface_distance(ob, k)) <= 0.0 or d >= gap for k in kept)


@st.composite
def cases(draw: st.DrawFn) -> Case:
    """A map and run inside the stated assumptions."""
    r = draw(_fin(0.15, 0.6))
    length = draw(_fin(4.0, 8.0))
    goal = (length, draw(_fin(-2.0, 2.0)))
    law = draw(st.sampled_from(["saturation", "sensor_noise"]))
    hysteresis = draw(_fin(0.02, 0.3))
    dt = draw(st.sampled_from([0.005, 0.01, 0.02, 0.05]))
    bound = draw(_fin(0.0, 0.3))
    noise = draw(_fin(0.0, 1.0)) * ASSUME.noise_fraction * r
    lateral = bound if law == "sensor_noise" else 0.0  # what the guard assumes
    v_limit = draw(_fin(0.3, 2.0))
    need = r + hysteresis + noise + (v_limit + bound + lateral) * dt
    sensor_range = need + draw(_fin(0.0, 3.0))
    kept: list[Obstacle] = []
    start = (0.0, 0.0)
    base = MapSpec(
        name="prop",
        dim=2,
        bounds_low=(-3.0, -4.0),
        bounds_high=(length + 3.0, 4.0),
        robot_radius=r,
        start=start,
        start_heading=math.radians(draw(_fin(-180.0, 180.0))),
        goal=goal,
        obstacles=(),
    )
    probe = RunSpec(hysteresis=hysteresis)
    for i in range(draw(st.integers(1, 8))):
        ob = draw(_obstacle(i, length))
        if not _far_enough(ob, kept, ASSUME.spacing_factor * r):
            continue
        trial = replace(base, obstacles=(ob,))
        if check_unicycle(trial, probe, ASSUME):  # start or goal too close to it
            continue
        kept.append(ob)
    spec = replace(base, obstacles=tuple(kept))
    validate_map(spec)
    run = RunSpec(
        law=law,
        seed=draw(st.integers(0, 2**31 - 1)),
        disturbance_bound=bound,
        sensor_range=sensor_range,
        sensor_noise=noise,
        hysteresis=hysteresis,
        sim=SimConfig(dt=dt, duration=DURATION),
        robot=replace(RunSpec().robot, v_limit=v_limit),
    )
    mode = draw(st.sampled_from(["uniform", "extreme", "constant", "toward"]))
    direction = (draw(_fin(-1.0, 1.0)), draw(_fin(-1.0, 1.0)), draw(_fin(-1.0, 1.0)))
    # the sensor-noise law's δ_2 (thesis Fig 3.1) as a real slip, within the stated bound
    slip = min(bound, ASSUME.max_lateral_slip) if law == "sensor_noise" else 0.0
    case = Case(spec=spec, run=run, mode=mode, direction=direction, slip=slip)
    assume(not check_unicycle(spec, run, ASSUME, case.disturbance()))
    return case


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
@given(cases())
def test_avoidance_region_never_entered(case: Case) -> None:
    t0 = time.perf_counter()
    margin = simulate_case(case)
    if RECORD:
        line = {
            "law": case.run.law,
            "mode": case.mode,
            "dt": case.run.sim.dt,
            "obstacles": len(case.spec.obstacles),
            "margin": margin,
        }
        record(line, t0)
    assert margin >= -TOLERANCE, f"entered the avoidance region by {-margin:.4g} m"


@st.composite
def squeeze_cases(draw: st.DrawFn) -> Case:
    """The robot between two pieces at the smallest spacing assumption 6 allows (surfaces
    ``spacing_factor * r`` to ``+ 0.3 m`` apart), facing either, its goal past them, under a
    disturbance held at up to the controller's α = 0.3 (the saturation law: no lateral slip).
    Where a held push meets pieces on both sides the guard's rate-κ interval can be empty."""
    r = draw(_fin(0.15, 0.5))
    # at least 2 (r + start margin): a start between them must exist
    gap = max(ASSUME.spacing_factor * r, 2 * (r + ASSUME.start_margin)) + draw(_fin(0.01, 0.3))
    dt = draw(st.sampled_from([0.005, 0.01, 0.02]))
    bound = draw(_fin(0.0, 0.3))
    hysteresis = draw(_fin(0.02, 0.3))
    v_limit = draw(_fin(0.3, 2.0))
    # a wall (box) on the right, a circle or a second box on the left, gap between surfaces
    wall = Box(id="wall", center=(gap / 2 + 1.0, 0.0), size=(2.0, 4.0), yaw=0.0)
    left_r = draw(_fin(0.2, 1.0))
    left: Obstacle = (
        Circle(id="left", center=(-gap / 2 - left_r, draw(_fin(-0.3, 0.3))), radius=left_r)
        if draw(st.booleans())
        else Box(id="left", center=(-gap / 2 - 0.5, 0.0), size=(1.0, 3.0), yaw=0.0)
    )
    x0 = draw(_fin(-1.0, 1.0)) * (gap / 2 - r - ASSUME.start_margin - 5e-3)
    spec = MapSpec(
        name="squeeze",
        dim=2,
        bounds_low=(-4.0, -4.0),
        bounds_high=(4.0, 6.0),
        robot_radius=r,
        start=(x0, 0.0),
        start_heading=math.radians(draw(_fin(-180.0, 180.0))),
        goal=(draw(_fin(-0.5, 0.5)) * (gap / 2 - r), 4.5),
        obstacles=(wall, left),
    )
    validate_map(spec)
    need = r + hysteresis + (v_limit + bound) * dt
    run = RunSpec(
        law="saturation",
        seed=draw(st.integers(0, 2**31 - 1)),
        disturbance_bound=bound,
        sensor_range=need + draw(_fin(0.0, 2.0)),
        sensor_noise=0.0,
        hysteresis=hysteresis,
        sim=SimConfig(dt=dt, duration=6.0),
        robot=replace(RunSpec().robot, v_limit=v_limit),
    )
    signs = draw(st.sampled_from([-1.0, 1.0])), draw(st.sampled_from([-1.0, 1.0]))
    case = Case(spec=spec, run=run, mode="constant", direction=(signs[0], 0.0, signs[1]))
    assume(not check_unicycle(spec, run, ASSUME, case.disturbance()))
    return case


@settings(
    max_examples=max(EXAMPLES // 2, 30),
    deadline=None,
    derandomize=_ENV is None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(squeeze_cases())
def test_held_push_between_two_pieces_never_enters(case: Case) -> None:
    """Between two pieces at the minimum spacing with a held push toward either: the guard
    relaxes its rate (γ up to 1) rather than give up, and the robot stays out."""
    margin = simulate_case(case)
    assert margin >= -TOLERANCE, f"entered the avoidance region by {-margin:.4g} m"


def _map_yaml(spec: MapSpec) -> dict[str, Any]:
    """The map-file form of ``spec`` (angles in degrees)."""
    obs: list[dict[str, Any]] = []
    for ob in spec.obstacles:
        if isinstance(ob, Circle):
            obs.append(
                {"id": ob.id, "type": "circle", "center": list(ob.center), "radius": ob.radius}
            )
        elif isinstance(ob, Box):
            obs.append(
                {
                    "id": ob.id,
                    "type": "box",
                    "center": list(ob.center),
                    "size": list(ob.size),
                    "yaw_deg": math.degrees(ob.yaw),
                }
            )
        elif isinstance(ob, Polygon):
            obs.append({"id": ob.id, "type": "polygon", "vertices": [list(v) for v in ob.vertices]})
    return {
        "name": spec.name,
        "dimension": 2,
        "bounds": {"low": list(spec.bounds_low), "high": list(spec.bounds_high)},
        "robot_radius": spec.robot_radius,
        "start": {"position": list(spec.start), "heading_deg": math.degrees(spec.start_heading)},
        "goal": list(spec.goal),
        "obstacles": obs,
    }


def save_regression(
    case: Case, name: str, expect: str = "safe", why: str = "", enters: bool = False
) -> None:
    """Write ``case`` as ``tests/regressions/<name>.yaml`` plus its entry in ``runs.yaml``."""
    REGRESSIONS.mkdir(exist_ok=True)
    (REGRESSIONS / f"{name}.yaml").write_text(
        yaml.safe_dump(_map_yaml(replace(case.spec, name=name)), sort_keys=False)
    )
    index = REGRESSIONS / "runs.yaml"
    runs = yaml.safe_load(index.read_text()) if index.exists() else {}
    run = case.run
    runs[name] = {
        "law": run.law,
        "seed": run.seed,
        "disturbance_bound": run.disturbance_bound,
        "sensor_range": run.sensor_range,
        "sensor_noise": run.sensor_noise,
        "hysteresis": run.hysteresis,
        "dt": run.sim.dt,
        "duration": run.sim.duration,
        "v_limit": run.robot.v_limit,
        "mode": case.mode,
        "direction": list(case.direction),
        "slip": case.slip,
        "expect": expect,
        "enters": enters,
        "why": why,
    }
    index.write_text(yaml.safe_dump(runs, sort_keys=True))


def _load_regressions() -> list[tuple[str, Case, str, bool]]:
    index = REGRESSIONS / "runs.yaml"
    if not index.exists():
        return []
    out = []
    for name, s in sorted(yaml.safe_load(index.read_text()).items()):
        spec = load_map(REGRESSIONS / f"{name}.yaml")
        run = RunSpec(
            law=s["law"],
            seed=s["seed"],
            disturbance_bound=s["disturbance_bound"],
            sensor_range=s["sensor_range"],
            sensor_noise=s["sensor_noise"],
            hysteresis=s["hysteresis"],
            sim=SimConfig(dt=s["dt"], duration=s["duration"]),
            robot=replace(RunSpec().robot, v_limit=s["v_limit"]),
        )
        direction = tuple(float(x) for x in s["direction"])
        case = Case(
            spec=spec,
            run=run,
            mode=s["mode"],
            direction=direction,  # type: ignore[arg-type]
            slip=s["slip"],
        )
        out.append((name, case, s["expect"], bool(s.get("enters", False))))
    return out


_REGRESSIONS = _load_regressions()


@pytest.mark.parametrize(
    ("name", "case", "expect", "enters"), _REGRESSIONS, ids=[row[0] for row in _REGRESSIONS]
)
def test_regressions(name: str, case: Case, expect: str, enters: bool) -> None:
    """Each saved counterexample: either safe now (fixed), or outside the assumptions (and,
    where ``enters`` is set, still entering the region: the assumption is needed)."""
    violations = check_unicycle(case.spec, case.run, ASSUME, case.disturbance())
    if expect == "outside_assumptions":
        assert violations, f"{name} should violate a stated assumption"
        if enters:
            assert simulate_case(case) < -TOLERANCE
    else:
        assert not violations, violations
        assert simulate_case(case) >= -TOLERANCE


def test_polygon_with_collinear_vertices_has_true_distances() -> None:
    """The geometry bug behind ``collinear_polygon``: exact distances from everywhere."""
    verts = ((3.016356, -0.5), (3.317081, 0.0), (3.317081, -0.25), (3.317081, -0.344062))
    world = World([Polygon(id="p", vertices=verts)], dim=2)
    shape = ShapelyPolygon(verts)
    for x in np.linspace(2.5, 4.0, 7):
        for y in np.linspace(-1.0, 0.6, 7):
            c = world.clearance((x, y))
            assert c is not None
            sign = -1.0 if shape.contains(Point(x, y)) else 1.0
            assert c.distance == pytest.approx(
                sign * shape.exterior.distance(Point(x, y)), abs=1e-9
            )


def test_moving_obstacles_are_outside_the_stated_assumptions() -> None:
    """The proof is for static obstacles: a map with motion is reported, naming the movers."""
    spec = load_map(REGRESSIONS.parent.parent / "maps" / "moving_field.yaml")
    lines = check_unicycle(spec, RunSpec())
    moving = [line for line in lines if line.startswith("static obstacles:")]
    assert len(moving) == 1 and all(i in moving[0] for i in spec.motion)
    frozen = replace(spec, motion={})
    assert not [line for line in check_unicycle(frozen, RunSpec()) if "static" in line]
