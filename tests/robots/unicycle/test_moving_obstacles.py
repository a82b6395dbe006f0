"""Moving unplanned obstacles: map format, World at time t, sensing, both robots' extensions.

Hand-computed and analytic cross-checks (FCL against the moved shape), and closed-loop runs
over several seeds that measure the avoidance region, with and without the extensions.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from navstack.errors import ConfigError, MapError
from navstack.mission import plan_map, planner_world
from navstack.robots.quad.loop import QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import Candidate, QuadObstacleSensor
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.robots.unicycle.closing import advance, closing_speed
from navstack.robots.unicycle.guard import GuardConfig, guard_speed
from navstack.robots.unicycle.layer import AvoidanceLayer
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec, build_shared_controller, thesis_disturbance
from navstack.robots.unicycle.shared import SharedController
from navstack.sensors.range_sensor import Detection, RangeSensor, RangeSensorConfig
from navstack.sequencing import WaypointSequencer
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World, signed_distance, translated
from navstack.world.mapfile import load_map, parse_map
from navstack.world.motion import ConstantVelocity, Waypoints
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[3]


def _doc(name: str) -> Any:
    return yaml.safe_load((ROOT / "maps" / name).read_text(encoding="utf-8"))


# ---------------------------------------------------------------------------------------------
# Map format
# ---------------------------------------------------------------------------------------------


def test_bundled_moving_maps_load() -> None:
    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    assert spec.motion["walker-1"] == ConstantVelocity(velocity=(0.0, 0.3))
    cart = spec.motion["cart"]
    assert isinstance(cart, Waypoints)
    assert cart.times[0] == 0.0 and cart.points[0] == (18.0, 7.0)
    assert set(spec.motion) <= {o.id for o in spec.unplanned}
    quad = load_map(ROOT / "maps" / "quad_moving.yaml")
    assert quad.dim == 3 and len(quad.motion) == 3
    assert all(len(m.offset(1.0)) == 3 for m in quad.motion.values())


def _with_motion(motion: Any, *, planned: bool = False) -> Any:
    doc = copy.deepcopy(_doc("moving_field.yaml"))
    ob = {"id": "m", "type": "circle", "center": [2.0, -6.0], "radius": 0.3, "motion": motion}
    doc["obstacles" if planned else "unplanned"].append(ob)
    return doc


@pytest.mark.parametrize(
    ("motion", "planned", "message"),
    [
        ({"velocity": [1, 0]}, True, "obstacles[3].motion: only unplanned obstacles may move"),
        ({"velocity": [1, 0, 0]}, False, "unplanned[4].motion.velocity: expected 2 numbers, got 3"),
        ({"velocity": [1, ".nan"]}, False, "motion.velocity[1]: expected a number"),
        ({"velocity": [2e4, 0]}, False, "motion.velocity: the speed 20000 m/s exceeds 10000"),
        ({"waypoints": [[0, 2, -6], [1, 3, -6], [1, 4, -6]]}, False, "waypoints[2][0]: times"),
        ({"waypoints": [[0.5, 2, -6], [1, 3, -6]]}, False, "must be at t = 0, got 0.5"),
        ({"waypoints": [[0, 2, -5], [1, 3, -6]]}, False, "must be the obstacle's center"),
        ({"waypoints": [[0, 2, -6], [1, 3]]}, False, "waypoints[1]: expected 3 numbers"),
        ({"waypoints": [[0, 2, -6]]}, False, "expected at least 2 waypoints"),
        ({"waypoints": [[0, 2, -6], [1e-9, 3, -6]]}, False, "faster than 10000 m/s"),
        ({"velocity": [1, 0], "waypoints": []}, False, "exactly one of the keys"),
        ({"velocty": [1, 0]}, False, "unknown key 'velocty' (did you mean 'velocity'?)"),
    ],
)
def test_bad_motion_is_a_one_line_map_error(motion: Any, planned: bool, message: str) -> None:
    with pytest.raises(MapError) as err:
        parse_map(_with_motion(motion, planned=planned))
    text = str(err.value)
    assert message in text and "\n" not in text


def test_too_many_waypoints() -> None:
    rows = [[float(i), 2.0, -6.0 + 1e-3 * i] for i in range(10_001)]
    with pytest.raises(MapError, match="at most 10000 waypoints, got 10001"):
        parse_map(_with_motion({"waypoints": rows}))


def test_polygon_waypoints_place_its_first_vertex() -> None:
    doc = copy.deepcopy(_doc("moving_field.yaml"))
    verts = [[2.0, -6.0], [3.0, -6.0], [2.5, -5.0]]
    motion = {"waypoints": [[0, 2.0, -6.0], [4, 4.0, -6.0]]}
    doc["unplanned"].append({"id": "tri", "type": "polygon", "vertices": verts, "motion": motion})
    spec = parse_map(doc)
    assert spec.motion["tri"].offset(2.0) == (1.0, 0.0)
    doc["unplanned"][-1]["motion"] = {"waypoints": [[0, 3.0, -6.0], [4, 4.0, -6.0]]}
    with pytest.raises(MapError, match="first vertex"):
        parse_map(doc)


# ---------------------------------------------------------------------------------------------
# Motions and the world at time t
# ---------------------------------------------------------------------------------------------


def test_waypoints_interpolate_and_hold() -> None:
    m = Waypoints(times=(0.0, 2.0, 6.0), points=((1.0, 1.0), (3.0, 1.0), (3.0, -3.0)))
    assert m.offset(-1.0) == (0.0, 0.0)
    assert m.offset(1.0) == (1.0, 0.0)
    assert m.offset(4.0) == (2.0, -2.0)
    assert m.offset(100.0) == (2.0, -4.0)
    assert m.velocity_at(0.5) == (1.0, 0.0)
    assert m.velocity_at(2.0) == (0.0, -1.0)  # right-continuous at a waypoint
    assert m.velocity_at(6.0) == (0.0, 0.0)  # held after the last
    assert m.max_speed == 1.0
    c = ConstantVelocity(velocity=(0.3, -0.4))
    assert c.offset(10.0) == pytest.approx((3.0, -4.0)) and c.max_speed == pytest.approx(0.5)
    fast = ConstantVelocity(velocity=(1e4, 0.0))
    assert fast.offset(1e6) == (1e7, 0.0) and fast.velocity_at(1e6) == (0.0, 0.0)  # stopped


_SHAPES_2D: list[Obstacle] = [
    Circle(id="c", center=(0.0, 0.0), radius=1.0),
    Box(id="b", center=(5.0, 0.0), size=(1.0, 2.0), yaw=0.3),
    Polygon(id="p", vertices=((0, 5), (4, 5), (4, 6), (1, 6), (1, 9), (0, 9))),  # an L: 2 pieces
    Circle(id="still", center=(-5.0, -5.0), radius=0.5),
]
_MOTIONS_2D = {
    "c": ConstantVelocity(velocity=(0.3, -0.1)),
    "b": Waypoints(times=(0.0, 2.0, 5.0), points=((5.0, 0.0), (6.0, 1.0), (6.0, -3.0))),
    "p": ConstantVelocity(velocity=(-0.2, 0.4)),
}


def test_world_at_time_t_matches_the_moved_shapes_2d() -> None:
    world = World(_SHAPES_2D, 2, motions=_MOTIONS_2D)
    rng = np.random.default_rng(3)
    for t in (0.0, 1.0, 3.0, 7.0):
        world.set_time(t)
        moved = [world.placed(o.id) for o in _SHAPES_2D]
        assert moved[3] is _SHAPES_2D[3]  # a static obstacle is never copied
        for _ in range(150):
            q = tuple(float(x) for x in rng.uniform(-6.0, 10.0, 2))
            ref = min(signed_distance(o, q)[0] for o in moved)
            c = world.clearance(q)
            assert c is not None and c.distance == pytest.approx(ref, abs=1e-9)
            if c.distance > 0:  # the nearest point lies on the moved shape
                d, pt = signed_distance(world.placed(c.obstacle_id), q)
                assert math.dist(pt, c.point) < 1e-9 and d == pytest.approx(c.distance, abs=1e-9)
            for hit in world.within(q, 1.5):
                assert hit.distance <= 1.5
                whole = signed_distance(world.placed(hit.obstacle_id), q)[0]
                assert hit.distance >= whole - 1e-9  # a piece is never nearer than its obstacle
            assert world.is_valid(q, 0.2) == (ref > 0.2)
    world.set_time(4.0)
    assert world.offset("b") == pytest.approx((1.0, -5.0 / 3.0))
    assert world.velocity("b") == pytest.approx((0.0, -4.0 / 3.0))
    assert world.velocity("still") == (0.0, 0.0)


def test_world_at_time_t_matches_the_moved_shapes_3d() -> None:
    obs: list[Obstacle] = [
        Sphere(id="s", center=(0.0, 0.0, 0.0), radius=1.0),
        Box(id="b", center=(4.0, 0.0, 1.0), size=(1.0, 2.0, 0.5), yaw=0.4, pitch=0.2),
    ]
    motions = {
        "s": ConstantVelocity(velocity=(1.0, 0.5, -0.2)),
        "b": ConstantVelocity(velocity=(0.0, -1.0, 0.3)),
    }
    world = World(obs, 3, motions=motions)
    rng = np.random.default_rng(5)
    for t in (0.0, 2.5):
        world.set_time(t)
        for _ in range(150):
            q = tuple(float(x) for x in rng.uniform(-4.0, 8.0, 3))
            ref = min(signed_distance(translated(o, world.offset(o.id)), q)[0] for o in obs)
            c = world.clearance(q)
            assert c is not None and c.distance == pytest.approx(ref, abs=1e-9)


def test_planner_world_never_moves() -> None:
    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    planner = planner_world(spec)
    assert not planner.has_motion and planner.max_speed == 0.0
    assert {o.id for o in planner.obstacles} == {o.id for o in spec.obstacles}
    sim = World.from_map(spec, include_unplanned=True)
    assert sim.has_motion and set(sim.motions) == set(spec.motion)
    assert sim.max_speed == pytest.approx(0.5)  # the cart's 7 m in 14 s


# ---------------------------------------------------------------------------------------------
# Sensing
# ---------------------------------------------------------------------------------------------


def test_detections_carry_the_exact_velocity() -> None:
    world = World(_SHAPES_2D, 2, motions=_MOTIONS_2D)
    world.set_time(1.0)
    for noise in (0.0, 0.05):
        sensor = RangeSensor(RangeSensorConfig(range=20.0, noise_bound=noise))
        reading = sensor.sense(world, (2.0, 2.0), np.random.default_rng(0))
        by_id = {d.obstacle_id: d.velocity for d in reading.detections}
        assert by_id["c"] == (0.3, -0.1)
        assert by_id["b"] == (0.5, 0.5)
        assert by_id["p"] == (-0.2, 0.4)
        assert by_id["still"] == (0.0, 0.0)
    static = World(_SHAPES_2D, 2)
    dets = RangeSensor(RangeSensorConfig(range=20.0)).sense(static, (2.0, 2.0)).detections
    assert all(d.velocity == (0.0, 0.0) for d in dets)


def test_quad_candidates_stand_where_the_obstacle_is() -> None:
    sphere = Sphere(id="s", center=(0.0, 0.0, 5.0), radius=1.0)
    world = World([sphere], 3, motions={"s": ConstantVelocity(velocity=(1.0, 0.0, 0.0))})
    sensor = QuadObstacleSensor(world, r=0.2)
    sensor.set_time(3.0)
    (cand,) = sensor.sense(np.array([6.0, 0.0, 5.0]), 5.0)
    assert cand.moving and list(cand.velocity) == [1.0, 0.0, 0.0]
    assert cand.clearance == pytest.approx(2.0)
    d, q = cand.region.signed_distance(np.array([6.0, 0.0, 5.0]))
    assert d == pytest.approx(6.0 - 3.0 - 1.2) and q == pytest.approx([4.2, 0.0, 5.0])


# ---------------------------------------------------------------------------------------------
# The unicycle extension, by hand
# ---------------------------------------------------------------------------------------------


def test_advance_moves_only_approaching_detections() -> None:
    p = (0.0, 0.0)
    static = Detection((2.0, 0.0), 2.0, "a", 0)
    receding = Detection((0.0, 3.0), 3.0, "b", 0, (0.0, 1.0))
    closing = Detection((4.0, 0.0), 4.0, "c", 0, (-0.5, 0.3))  # closes at 0.5 m/s
    dets = (static, receding)
    assert advance(p, dets, 2.0) is dets  # nothing approaches: the very same tuple
    out = advance(p, (static, receding, closing), 2.0)
    assert closing_speed(p, closing) == pytest.approx(0.5)
    moved = next(d for d in out if d.obstacle_id == "c")
    assert moved.distance == pytest.approx(3.0) and moved.point == pytest.approx((3.0, 0.0))
    assert [d.distance for d in out] == sorted(d.distance for d in out)
    far = advance(p, (Detection((1.0, 0.0), 1.0, "d", 0, (-5.0, 0.0)),), 2.0)
    assert far[0].distance == pytest.approx(1e-3)  # kept just in front of the robot


def test_guard_subtracts_the_closing_speed() -> None:
    cfg = GuardConfig(forward_bound=0.0, angular_bound=0.0)
    r, dt = 0.5, 0.01
    # heading straight at a piece 1 m away: barrier b = κ (d - r) = 1 m/s (γ/dt = κ = 2 /s)
    static = Detection((1.0, 0.0), 1.0, "o", 0)
    assert guard_speed(1.5, 0.0, 0.0, (0.0, 0.0), [static], r, dt, 1.5, cfg) == pytest.approx(1.0)
    coming = static._replace(velocity=(-0.4, 0.0))  # closes at 0.4 m/s: 0.6 m/s is left
    assert guard_speed(1.5, 0.0, 0.0, (0.0, 0.0), [coming], r, dt, 1.5, cfg) == pytest.approx(0.6)
    going = static._replace(velocity=(0.4, 0.0))
    assert guard_speed(1.5, 0.0, 0.0, (0.0, 0.0), [going], r, dt, 1.5, cfg) == pytest.approx(1.4)
    # heading away from a piece closing at 2 m/s with b < 0: the robot must back off at 1 m/s
    fast = static._replace(velocity=(-2.0, 0.0))
    assert guard_speed(0.0, 0.0, 0.0, (0.0, 0.0), [fast], r, dt, 1.5, cfg) == pytest.approx(-1.0)


# ---------------------------------------------------------------------------------------------
# Closed loop: unicycle
# ---------------------------------------------------------------------------------------------


class _StaticView:
    """The controller fed detections without velocities: the thesis's static-obstacle switch
    and guard, for comparison."""

    def __init__(self, inner: SharedController) -> None:
        self.inner = inner
        self.config = inner.config

    def initial_memory(self) -> Any:
        return self.inner.initial_memory()

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        dets: Sequence[Detection],
        dt: float,
        memory: Any,
    ) -> Any:
        blind = tuple(d._replace(velocity=(0.0, 0.0)) for d in dets)
        return self.inner.step(state, goal, blind, dt, memory)


def _crossing_spec(case: str, speed: float) -> MapSpec:
    """A circle that meets the robot's straight run from (0, 0) to (20, 0)."""
    if case == "head_on":
        ob = Circle(id="o", center=(14.0, 0.0), radius=0.5)
        motion = ConstantVelocity(velocity=(-speed, 0.0))
    else:  # crossing: at x = 8 when the robot (about 0.55 m/s) gets there
        ob = Circle(id="o", center=(8.0, -speed * 8.0 / 0.55), radius=0.5)
        motion = ConstantVelocity(velocity=(0.0, speed))
    return MapSpec(
        name=case, dim=2, bounds_low=(-5.0, -30.0), bounds_high=(25.0, 30.0), robot_radius=0.35,
        start=(0.0, 0.0), start_heading=0.0, goal=(20.0, 0.0), obstacles=(), unplanned=(ob,),
        motion={"o": motion},
    )  # fmt: skip


def _run_unicycle(spec: MapSpec, seed: int, *, extension: bool) -> SimResult:
    run = RunSpec(seed=seed, sim=SimConfig(duration=80.0))
    controller: AvoidanceLayer = build_shared_controller(spec, run)
    if not extension:
        controller = _StaticView(build_shared_controller(spec, run))  # type: ignore[arg-type]
    return simulate(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(run.robot),
        controller=controller,
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range)),
        start=UnicycleState(0.0, 0.0, 0.0),
        goal=spec.goal,
        disturbance=thesis_disturbance(run.law, run.disturbance_bound),
        rng=np.random.default_rng(seed),
        config=run.sim,
    )


def test_unicycle_crossing_obstacle_extension_keeps_out() -> None:
    spec = _crossing_spec("crossing", 0.6)
    for seed in range(3):
        with_ext = _run_unicycle(spec, seed, extension=True)
        assert with_ext.status is ExitStatus.REACHED_GOAL
        assert with_ext.metrics().min_clearance_minus_r > 0.0  # measured: +0.013..+0.020 m
        blind = _run_unicycle(spec, seed, extension=False)
        assert blind.status is ExitStatus.AVOIDANCE_VIOLATION  # measured: about -0.14 m
        assert blind.metrics().min_clearance_minus_r < -0.05


def test_unicycle_head_on_obstacle_extension_keeps_out() -> None:
    spec = _crossing_spec("head_on", 1.0)
    for seed in range(2):
        with_ext = _run_unicycle(spec, seed, extension=True)
        assert with_ext.status is ExitStatus.REACHED_GOAL
        assert with_ext.metrics().min_clearance_minus_r > 0.05  # measured: about +0.12 m
        blind = _run_unicycle(spec, seed, extension=False)
        assert blind.metrics().min_clearance_minus_r < -0.1  # measured: about -0.23 m


def test_zero_velocity_motion_changes_nothing() -> None:
    spec = dataclasses.replace(_crossing_spec("head_on", 0.0), motion={})
    frozen = dataclasses.replace(spec, motion={"o": ConstantVelocity(velocity=(0.0, 0.0))})
    a = _run_unicycle(spec, 0, extension=True)
    b = _run_unicycle(frozen, 0, extension=True)
    assert a.ticks == b.ticks
    assert np.array_equal(a.state, b.state) and np.array_equal(a.command, b.command)


# ---------------------------------------------------------------------------------------------
# Closed loop: quad-rotor (relative velocity in (5.2))
# ---------------------------------------------------------------------------------------------


class _StaticQuadSensor(QuadObstacleSensor):
    """Candidates without their velocity: (5.2) with the robot's own velocity only."""

    def sense(self, position: Sequence[float] | np.ndarray, horizon: float) -> list[Candidate]:
        return [
            Candidate(c.region, c.clearance, c.origin) for c in super().sense(position, horizon)
        ]

    @property
    def max_speed(self) -> float:
        return 0.0


def _fly(spec: MapSpec, seed: int, *, relative: bool) -> tuple[str, float]:
    run = QuadRunSpec(seed=seed, duration=25.0)
    world = World.from_map(spec, include_unplanned=True)
    sensor_type = QuadObstacleSensor if relative else _StaticQuadSensor
    res = simulate_quad(
        sensor=sensor_type(world, spec.robot_radius),
        controller=build_quad_controller(spec, run),
        goal=WaypointSequencer(plan_map(spec, seed=seed).path),
        start=np.asarray(spec.start, dtype=float),
        plant=TranslationalPlant(TranslationalModel(run.model)),
        disturbance=InputDisturbance(alpha=run.model.alpha, kind=run.disturbance),
        rng=np.random.default_rng(seed),
        config=QuadSimConfig(dt=run.dt, duration=run.duration),
    )
    return res.status.value, res.metrics().min_clearance_minus_r


def test_quad_relative_velocity_keeps_out_of_a_crossing_sphere() -> None:
    spec = load_map(ROOT / "maps" / "quad_moving.yaml")
    for seed in range(2):
        status, margin = _fly(spec, seed, relative=True)
        assert status == "reached_goal" and margin > 0.1  # measured: +0.23..+0.24 m
    status, margin = _fly(spec, 0, relative=False)
    assert status == "collision" and margin < 0.0  # measured: -0.205 m (crosser-1)


# ---------------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------------


def test_figures_draw_moving_obstacles_at_t0_with_their_track() -> None:
    from matplotlib.figure import Figure

    from navstack.viz.map_artist import draw_map, motion_track

    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    ax = Figure().add_subplot(1, 1, 1)
    draw_map(ax, spec)
    tracks = {ln.get_gid(): ln for ln in ax.get_lines() if str(ln.get_gid()).startswith("track:")}
    assert set(tracks) == {f"track:{oid}" for oid in spec.motion}
    walker = tracks["track:walker-1"]
    assert walker.get_linestyle() == "--"
    xs, ys = walker.get_data()
    assert (xs[0], ys[0]) == (6.0, -3.0) and ys[-1] == pytest.approx(10.0)  # to the bounds
    body = next(p for p in ax.patches if p.get_gid() == "obstacle:walker-1")
    assert tuple(body.center) == (6.0, -3.0)  # type: ignore[attr-defined]
    cart = motion_track(spec.motion["cart"], (18.0, 7.0), spec.bounds_low, spec.bounds_high)
    assert cart.shape == (5, 2) and tuple(cart[-1]) == (18.0, -5.0)


# ---------------------------------------------------------------------------------------------
# Monte Carlo placement
# ---------------------------------------------------------------------------------------------


def test_random_placement_with_a_speed_moves_across_the_path() -> None:
    from navstack.errors import ConfigError
    from navstack.experiments.kinds.base import (
        check_unplanned,
        place_unplanned,
        placed_motion,
    )
    from navstack.experiments.params import Where

    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    static = World.from_map(spec)
    where = Where("spec.yaml", "params.unplanned")
    base = {"placement": "random", "count": 6, "radius": 0.4}
    plain = check_unplanned(base, where)
    moving = check_unplanned(
        {**base, "speed": {"uniform": [0.1, 0.5]}, "heading": "crossing"}, where
    )
    a = place_unplanned(plain, spec, static, spec.start, spec.goal, np.random.default_rng(4))  # type: ignore[arg-type]
    b = place_unplanned(moving, spec, static, spec.start, spec.goal, np.random.default_rng(4))  # type: ignore[arg-type]
    assert all("velocity" not in o for o in a) and placed_motion(a) == {}
    assert a[0]["center"] == b[0]["center"]  # the draws for a velocity follow each placement
    for o in b:  # the start-goal line is the x axis: crossing means along ±y
        vx, vy = o["velocity"]
        assert vx == pytest.approx(0.0, abs=1e-12) and 0.1 <= abs(vy) <= 0.5
    motions = placed_motion(b)
    assert set(motions) == {o["id"] for o in b}
    # a trial with moving obstacles is outside the (static-obstacle) assumptions, either kind
    from navstack.experiments.kinds import TRIAL_KINDS
    from navstack.experiments.kinds.base import moving_count

    for kind in ("unicycle_mission", "quad_mission"):
        check = TRIAL_KINDS.get(kind)().assumptions
        base_realised = {"disturbance_bound": 0.0, "dt": 0.01}
        assert "moving obstacles: 6" in check({**base_realised, "unplanned": b})
        assert "moving" not in check({**base_realised, "unplanned": a})
    assert moving_count("map", spec) == {"moving": len(spec.motion)}
    assert moving_count(a, spec) == {}
    with pytest.raises(ConfigError, match="a heading needs a speed"):
        check_unplanned({**base, "heading": "crossing"}, where)
    with pytest.raises(ConfigError, match="expected random or crossing"):
        check_unplanned({**base, "speed": 0.2, "heading": "sideways"}, where)


def test_run_spec_carries_the_closing_horizon_to_the_controller() -> None:
    """``RunSpec.closing_horizon`` (and ``navstack run --closing-horizon``) sets T; bad T is
    a one-line error."""
    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    for horizon in (0.0, 3.5):
        ctl = build_shared_controller(spec, RunSpec(closing_horizon=horizon))
        assert ctl.config.closing_horizon == horizon
    for bad in (-1.0, math.nan, math.inf):
        with pytest.raises(ConfigError, match="closing_horizon"):
            RunSpec(closing_horizon=bad)


def test_cbf_rows_ask_for_the_closing_speed_of_a_moving_piece() -> None:
    """ḣ_i = a_i·u − n_i·v_o,i: an approaching piece raises its row by n_i·v_o,i exactly, a
    static one is unchanged."""
    from navstack.robots.unicycle.layers.cbf import CBFConfig, barrier_rows

    cfg = CBFConfig(radius=0.35)
    state = UnicycleState(0.0, 0.0, 0.3)
    still = Detection((2.0, 0.0), 2.0, "o", 0)
    coming = still._replace(velocity=(-0.5, 0.2))  # n = (-1, 0): closing at 0.5 m/s
    _, a0, b0 = barrier_rows(state, [still], cfg)
    _, a1, b1 = barrier_rows(state, [coming], cfg)
    assert np.array_equal(a0, a1)
    assert b1[0] - b0[0] == pytest.approx(0.5, abs=1e-12)


def test_cbf_keeps_out_of_moving_obstacles() -> None:
    """The CBF layer on the moving field stays out of the region (ignoring the velocities it
    enters by about 0.16 m on these seeds, measured)."""
    from navstack.robots.unicycle.scenario import run_unicycle

    spec = load_map(ROOT / "maps" / "moving_field.yaml")
    for seed in (0, 1):
        res = run_unicycle(spec, RunSpec(layer="cbf", seed=seed, sim=SimConfig(duration=60.0)))
        assert float(np.min(res.clearance)) - spec.robot_radius >= -1e-3
