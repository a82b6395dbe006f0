"""Liveness of the quad-rotor's shared controller (issue 14): the slide along a surface.

Small deterministic cases, each with the translational model at dt = 0.02 s (the largest the
quad's assumptions allow) and the seeded uniform disturbance within α, asserting that the
quad reaches the goal *and* never enters the avoidance region (min clearance - r >= -1 mm):

- a wide flat plate (a thin box much wider than the sensing ball) straight across the line
  to a goal behind it, met exactly head-on (the tie-break: to the left of the goal
  direction), with the robot's line off the plate's centre (the nearer edge), and with the
  goal off the line (the side of the goal's projection); plates of several widths; the
  Q-Drone limits as well as the section 6.1 ones;
- a window in a wall of boxes (10 m x 10 m, so that going round is not an option) on the
  straight line, as narrow as 2r + 0.2 m at the section 6.1 speeds and 2r + 0.1 m at the
  Q-Drone's: the quad flies through the hole;
- the map's bounds: two ``quad_field_navigation`` trials in which the slide's direction
  pointed out through a face (a side kept from the previous obstacle, the goal's projection
  under a sphere) and the robot stayed pressed into the corner of the face and the surface
  (the floor beside a wall; the floor, the x face and a sphere) until the run ended.

Before the slide (``QuadAvoidanceConfig(slide=False)``, the parent commit's controller) every
one of them ends ``stalled`` or ``timeout`` in front of the obstacle (the chapter-5 law brakes
along U_n only). The mechanism itself (the barrier rows still hold with the slide's wish,
(5.9) unchanged for ``kind="thesis"``) is tested at the end.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.mission import run_mission
from navstack.planning.presets import load_preset
from navstack.robots.quad.geometry import braking_margin, max_accel_along
from navstack.robots.quad.laws import (
    QuadAvoidanceConfig,
    margin_rate,
    shared_avoidance_command,
    slide_direction,
    slide_wish,
)
from navstack.robots.quad.laws_kernel import SLIDE_FACE, slide_faces
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QUAD_SCENARIOS, QuadRunSpec, run_quad
from navstack.robots.registry import get_robot
from navstack.sequencing import SequencerConfig
from navstack.sequencing.navigator import ReplanConfig
from navstack.world.mapfile import load_map
from navstack.world.shapes import Box, Obstacle, Sphere
from navstack.world.spec import MapSpec

TOL = 1e-3
"""Allowed numerical entry into the avoidance region, m."""
R = 0.25
"""Avoidance radius, m."""
Z = 1.5
"""Flight height, m."""
DIST = {"thesis_sim": 3.0, "qdrone": 1.0}
"""Distance from the start to the obstacle's plane, m (the goal is as far behind it)."""
DURATION = {"thesis_sim": 20.0, "qdrone": 40.0}
"""Time limit, s."""


def _map(name: str, obstacles: tuple[Obstacle, ...], dist: float, goal_y: float) -> MapSpec:
    return MapSpec(
        name=name,
        dim=3,
        bounds_low=(-3.0, -8.0, -4.0),
        bounds_high=(2 * dist + 3.0, 8.0, 8.0),
        robot_radius=R,
        start=(0.0, 0.0, Z),
        start_heading=0.0,
        goal=(2 * dist, goal_y, Z),
        obstacles=obstacles,
    )


def plate(width: float, preset: str, offset: float = 0.0, goal_y: float = 0.0) -> MapSpec:
    """A square plate ``width`` m wide, 0.1 m thick, across the line at ``DIST``, its centre
    ``offset`` m to the side (+y) of the line; the goal ``goal_y`` m to the side."""
    d = DIST[preset]
    box = Box(id="plate", center=(d, offset, Z), size=(0.1, width, width))
    return _map("plate", (box,), d, goal_y)


def window(hole: float, preset: str, offset: float = 0.0, wall: float = 10.0) -> MapSpec:
    """A wall ``wall`` m square, 0.2 m thick, of four boxes round a square hole ``hole`` m
    wide centred ``offset`` m to the side (+y) of the line."""
    d, t, half, h = DIST[preset], 0.2, wall / 2.0, hole / 2.0
    lo, hi = offset - h, offset + h
    boxes = (
        Box(id="right", center=(d, (-half + lo) / 2, Z), size=(t, lo + half, wall)),
        Box(id="left", center=(d, (hi + half) / 2, Z), size=(t, half - hi, wall)),
        Box(id="bottom", center=(d, offset, (Z - half + Z - h) / 2), size=(t, hole, half - h)),
        Box(id="top", center=(d, offset, (Z + h + Z + half) / 2), size=(t, hole, half - h)),
    )
    return _map("window", boxes, d, 0.0)


def fly(spec: MapSpec, preset: str, slide: bool = True) -> QuadResult:
    run = QuadRunSpec(
        preset=preset,
        dt=0.02,
        duration=DURATION[preset],
        seed=0,
        avoidance=QuadAvoidanceConfig(slide=slide),
    )
    return run_quad(spec, run)


def crossing(res: QuadResult, x: float) -> np.ndarray:
    """(y, z) where the path first crosses the plane at ``x`` (m)."""
    past = np.flatnonzero(res.position[:, 0] > x)
    assert past.size, "never crossed the obstacle's plane"
    return np.asarray(res.position[past[0], 1:], dtype=np.float64)


def assert_reached_and_clear(res: QuadResult) -> None:
    m = res.metrics()
    assert m.reached_goal, (m.status, m.switches)
    assert m.min_clearance_minus_r >= -TOL, m.min_clearance_minus_r


# -- plates ------------------------------------------------------------------------------------


@pytest.mark.parametrize("width", [2.0, 3.0, 5.0])
def test_plate_met_exactly_head_on_is_passed_on_the_left(width: float) -> None:
    """Goal straight behind the plate's centre: the tie-break slides to the left (+y)."""
    res = fly(plate(width, "thesis_sim"), "thesis_sim")
    assert_reached_and_clear(res)
    y, _ = crossing(res, DIST["thesis_sim"])
    assert y > width / 2  # round the left edge


def test_plate_met_off_its_centre_is_passed_round_the_nearer_edge() -> None:
    """The plate's centre 0.3 m to the left of the line: its right edge is nearer."""
    res = fly(plate(3.0, "thesis_sim", offset=0.3), "thesis_sim")
    assert_reached_and_clear(res)
    y, _ = crossing(res, DIST["thesis_sim"])
    assert y < 0.3 - 1.5


def test_plate_with_the_goal_off_the_line_is_passed_on_the_goals_side() -> None:
    """The goal 0.6 m to the right: its projection on the plate picks the right (not the
    tie-break's left)."""
    res = fly(plate(3.0, "thesis_sim", goal_y=-0.6), "thesis_sim")
    assert_reached_and_clear(res)
    y, _ = crossing(res, DIST["thesis_sim"])
    assert y < -1.5


def test_plate_head_on_with_the_qdrone_limits() -> None:
    res = fly(plate(3.0, "qdrone"), "qdrone")
    assert_reached_and_clear(res)
    assert res.metrics().switches <= 3


# -- windows -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("preset", "hole"), [("thesis_sim", 2 * R + 0.2), ("qdrone", 2 * R + 0.1)])
def test_window_on_the_line_is_flown_through(preset: str, hole: float) -> None:
    res = fly(window(hole, preset), preset)
    assert_reached_and_clear(res)
    y, z = crossing(res, DIST[preset])
    assert abs(y) < hole / 2 and abs(z - Z) < hole / 2  # through the hole, not round the wall


# -- the map's bounds --------------------------------------------------------------------------

FIELD_TRIALS = {
    # quad_field_navigation trial: (simulation seed, its three unplanned spheres (centre, radius))
    564: (
        3192119603,
        (
            ((1.5245426970099176, -0.506784927422639, 0.6030149793267907), 0.12458774482633844),
            ((-1.0096168913364916, 1.540458063543762, 1.0180059284931053), 0.189020945111889),
            ((1.5713473115154561, 0.48656215752539533, 0.29654009210032095), 0.16531408131407033),
        ),
    ),
    930: (
        3507550062,
        (
            ((-0.6902706192362693, 0.8342272615882187, 0.6531930878841317), 0.19179405969503965),
            ((-0.9003388645801695, -1.1203166164307359, 0.24287512463747946), 0.13132342324141297),
            ((1.5711935587755423, -0.3606261980485481, 1.6014846978508568), 0.13795210073272546),
        ),
    ),
}


@pytest.mark.parametrize("trial", sorted(FIELD_TRIALS))
def test_field_trial_pressed_into_a_face_reaches(trial: int) -> None:
    """``quad_field_navigation`` trials 564 and 930 (planner none, the study's defaults): the
    slide's direction pointed out through the floor (and, in 564, the x face beside a sphere
    resting 0.13 m above the floor); both ended ``stalled``/``timeout`` at z = 0 pressed into
    the corner. With the direction held inside the box both reach the goal, clear."""
    seed, spheres = FIELD_TRIALS[trial]
    unplanned = tuple(
        Sphere(id=f"random-{i}", center=c, radius=r) for i, (c, r) in enumerate(spheres)
    )
    spec = replace(load_map("fig6_7"), unplanned=unplanned)
    run = replace(QUAD_SCENARIOS.get("fig6_7")().run, seed=seed)
    mission = run_mission(
        spec,
        run,
        None,
        use_planner=False,
        sequencer=SequencerConfig(follow="path", acceptance_radius=1.0),
        replan=ReplanConfig(enabled=True),
    )
    metrics = mission.metrics()
    assert metrics["status"] == "reached_goal", metrics["status"]
    assert metrics["min_clearance_minus_r"] >= -TOL, metrics["min_clearance_minus_r"]
    assert float(np.min(mission.sim.position[:, 2])) > 0.0  # stayed inside the bounds


def test_window_off_the_line_behind_a_plan_is_flown_through() -> None:
    """``maps/liveness/window_080.yaml`` (a 0.8 m window 1.6 m left of and 0.7 m above the
    straight line) behind its RRT plan at margin 0.0625 m: the quad meets the frame at speed,
    slides along it past the window onto the frame's other side. With the side kept from the
    first piece of the frame (and for 3 s after each episode) it slid on, away from the window,
    and timed out after 13 switches; with the side picked afresh from the target along the plan
    on each new piece and each new episode it passes through the window."""
    spec = load_map("maps/liveness/window_080.yaml")
    planner = replace(load_preset("rrt"), margin=0.0625, adapt_margin=False)
    mission = run_mission(spec, get_robot("quad").run_spec(spec, {"seed": 0}), planner)
    metrics = mission.metrics()
    assert metrics["status"] == "reached_goal", (metrics["status"], metrics["switches"])
    assert metrics["min_clearance_minus_r"] >= -TOL, metrics["min_clearance_minus_r"]
    x = mission.sim.position[:, 0]
    crossing_at = mission.sim.position[int(np.flatnonzero(x > 4.0)[0])]
    assert abs(crossing_at[1] - 1.6) < 0.4 and abs(crossing_at[2] - 2.2) < 0.4  # the window


def test_slide_faces_are_the_faces_within_reach() -> None:
    low, high = np.array([-1.0, -1.0, 0.0]), np.array([1.0, 1.0, 2.0])
    p = np.array([1.0 - SLIDE_FACE / 2, 0.0, SLIDE_FACE / 4])
    np.testing.assert_array_equal(slide_faces(p, low, high), [[1, 0, 0], [0, 0, -1]])
    assert slide_faces(np.array([0.0, 0.0, 1.0]), low, high).shape == (0, 3)


def test_slide_direction_never_points_out_through_a_near_face() -> None:
    """Random surface normals, near faces and candidates: the direction lies in the tangent
    plane, does not point out through any near face, and is the closest such direction to the
    goal's projection whenever that one is long enough (checked against a sweep of the plane's
    directions); with no faces it is the direction without them."""
    rng = np.random.default_rng(5)
    axes = np.eye(3)
    checked = 0
    for _ in range(400):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        k = int(rng.integers(1, 4))
        idx = rng.choice(3, size=k, replace=False)
        faces = np.array([axes[i] * rng.choice([-1.0, 1.0]) for i in sorted(idx)])
        p = rng.uniform(-1, 1, 3)
        goal = p + rng.normal(size=3) * 3.0
        t = slide_direction(n, p, goal, faces=faces)
        assert abs(np.linalg.norm(t) - 1.0) < 1e-9
        assert abs(t @ n) < 1e-9
        inside = bool(np.all(faces @ t <= 1e-9))
        # a sweep of the unit directions of the tangent plane that stay inside
        a = np.cross(n, axes[int(np.argmin(np.abs(n)))])
        a /= np.linalg.norm(a)
        b = np.cross(n, a)
        ang = np.linspace(0.0, 2 * np.pi, 20001)
        dirs = np.outer(np.cos(ang), a) + np.outer(np.sin(ang), b)
        ok = dirs[np.all(dirs @ faces.T <= 1e-12, axis=1)]
        g = (goal - p) / np.linalg.norm(goal - p)
        if ok.size == 0:
            continue  # boxed in: no direction stays inside (the faces are then ignored)
        assert inside
        best = float(np.max(ok @ g))
        if best >= 0.1:  # the goal's projection onto the cone picks the direction
            assert t @ g >= best - 1e-6
            checked += 1
    assert checked > 100
    n = np.array([-1.0, 0.0, 0.0])
    np.testing.assert_array_equal(
        slide_direction(n, np.zeros(3), np.array([6.0, 1.0, -1.0]), faces=np.zeros((0, 3))),
        slide_direction(n, np.zeros(3), np.array([6.0, 1.0, -1.0])),
    )


def test_slide_direction_refuses_more_than_three_faces() -> None:
    n = np.array([-1.0, 0.0, 0.0])
    with pytest.raises(ConfigError, match="at most 3 finite outward normals"):
        slide_direction(n, np.zeros(3), np.ones(3), faces=np.eye(3).repeat(2, axis=0))


def test_slide_direction_at_the_floor_keeps_a_side_along_it() -> None:
    """A wall with normal -e_x, the floor near (outward -e_z): a kept direction down the wall
    is not kept (all of it points out through the floor); the goal's side along the wall is."""
    n = np.array([-1.0, 0.0, 0.0])
    p = np.array([0.0, 0.0, 0.01])
    floor = np.array([[0.0, 0.0, -1.0]])
    prev = np.array([0.0, -0.3, -0.954])
    t = slide_direction(n, p, np.array([3.0, 2.0, 0.0]), previous=prev, faces=floor)
    np.testing.assert_allclose(t, [0.0, 1.0, 0.0], atol=1e-12)
    kept = slide_direction(n, p, np.array([3.0, 2.0, 0.0]), previous=prev)
    assert kept[2] < -0.9  # without the face the side down the wall is kept


# -- the mechanism -----------------------------------------------------------------------------

U_MAX = np.array([3.0, 3.0, 5.0])
ALPHA = np.array([0.1, 0.1, 0.05])
A_MAX = float(np.linalg.norm(ALPHA))


def test_the_slides_wish_never_breaks_a_barrier_row() -> None:
    """Random states near a surface point: whatever the slide wishes, the command meets every
    row ġ_k >= -κ g_k (worst δ) that it can meet (the QP is feasible), in the box of limits;
    without a wish the answer is the earlier one."""
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(200):
        p = rng.uniform(-1, 1, 3)
        v = rng.uniform(-2, 2, 3)
        pts = p + rng.normal(size=(rng.integers(1, 4), 3)) * 0.8
        g, _ = braking_margin(p, v, pts, U_MAX, A_MAX)
        if not np.all(g >= 0):
            continue
        u_n = max_accel_along(p - pts[0], U_MAX)
        n = (p - pts[0]) / np.linalg.norm(p - pts[0])
        t = slide_direction(n, p, p + np.array([5.0, 0.0, 0.0]))
        wish = slide_wish(u_n, t, n, p, pts[0], v, speed=2.0, gain=2.0)
        u, how = shared_avoidance_command(p, v, u_n, pts, g, U_MAX, ALPHA, A_MAX, 2.0, wish=wish)
        assert np.all(np.abs(u) <= U_MAX + 1e-9)
        if how == "maxmin":
            continue
        c, grad = margin_rate(p, v, pts, U_MAX, A_MAX)
        rate = c + grad @ u - np.abs(grad) @ ALPHA
        assert np.all(rate >= -2.0 * g - 1e-6), (how, rate, g)
        checked += 1
    assert checked > 50


def test_slide_direction_tie_breaks() -> None:
    """Head-on at a face with normal -e_x, goal along +e_x: left of the goal direction (+y);
    off the obstacle's centre by more than 5 cm: away from it; goal off the line: its side;
    a previous direction still in the plane: kept."""
    n = np.array([-1.0, 0.0, 0.0])
    p = np.zeros(3)
    goal = np.array([6.0, 0.0, 0.0])
    np.testing.assert_allclose(slide_direction(n, p, goal), [0.0, 1.0, 0.0], atol=1e-12)
    centre = np.array([3.0, 0.3, 0.0])
    np.testing.assert_allclose(
        slide_direction(n, p, goal, interior=centre), [0.0, -1.0, 0.0], atol=1e-12
    )
    near_centre = np.array([3.0, 0.01, 0.0])
    np.testing.assert_allclose(
        slide_direction(n, p, goal, interior=near_centre), [0.0, 1.0, 0.0], atol=1e-12
    )
    t = slide_direction(n, p, np.array([6.0, 0.0, -1.0]), interior=centre)
    np.testing.assert_allclose(t, [0.0, 0.0, -1.0], atol=1e-12)
    prev = np.array([0.3, 0.0, 0.954])
    kept = slide_direction(n, p, goal, previous=prev / np.linalg.norm(prev))
    np.testing.assert_allclose(kept, [0.0, 0.0, 1.0], atol=1e-12)


def test_thesis_kind_is_the_thesis_law_on_a_plate() -> None:
    """``kind="thesis"``: (5.9) alone, the slide does not apply; it bounces in front of the
    plate as the thesis's law does."""
    run = QuadRunSpec(
        preset="thesis_sim", dt=0.02, duration=8.0, avoidance=QuadAvoidanceConfig(kind="thesis")
    )
    res = run_quad(plate(3.0, "thesis_sim"), run)
    assert not res.reached_goal
    assert float(np.max(res.position[:, 0])) < DIST["thesis_sim"]
    unsafe = res.zeta == 1
    for i in np.flatnonzero(unsafe):
        u_n = max_accel_along(res.position[i] - res.p_n[i], U_MAX)
        np.testing.assert_allclose(res.command[i], u_n, atol=1e-9)
