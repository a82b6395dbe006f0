"""The OMPL planner adapter: validity, repeatability, failure, presets, the planner's world."""

from __future__ import annotations

import dataclasses
import itertools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from numpy.typing import NDArray

from navstack.errors import ConfigError, UnknownNameError
from navstack.mission import plan_map, planner_world
from navstack.planning import (
    PlannerConfig,
    PlanningError,
    PlanStatus,
    load_preset,
    path_is_valid,
    plan,
    preset_names,
)
from navstack.planning.presets import PRESET_DIR, parse_preset
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map, parse_map
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere
from navstack.world.spec import MapSpec

MAPS = Path(__file__).resolve().parents[2] / "maps"
FAST_RRT = PlannerConfig(algorithm="rrt", range=5.0, time_budget=5.0)


def _shapely(ob: Obstacle) -> shapely.Geometry:
    if isinstance(ob, Box):
        return shapely.Polygon(ob.corners_2d())
    if isinstance(ob, Polygon):
        return shapely.Polygon(ob.vertices)
    raise TypeError(type(ob))


def _segment_clearance(ob: Obstacle, a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Distance from segment ab to the obstacle, computed without FCL."""
    if isinstance(ob, Circle):
        c = np.asarray(ob.center)
        ab = b - a
        s = 0.0 if not ab.any() else float(np.clip(np.dot(c - a, ab) / np.dot(ab, ab), 0, 1))
        return float(np.linalg.norm(a + s * ab - c)) - ob.radius
    seg = shapely.LineString([a, b]) if np.any(a != b) else shapely.Point(a)
    return float(shapely.distance(seg, _shapely(ob)))


def _min_path_clearance(spec: MapSpec, path: NDArray[np.float64], *, unplanned: bool = False):
    obstacles = spec.unplanned if unplanned else spec.obstacles
    return min(
        _segment_clearance(ob, a, b) for ob in obstacles for a, b in itertools.pairwise(path)
    )


@pytest.mark.parametrize("map_name", ["bug_trap.yaml", "obstacle_field.yaml"])
@pytest.mark.parametrize("algorithm", ["rrt", "rrtstar"])
def test_every_state_and_segment_keeps_r_plus_margin(map_name: str, algorithm: str) -> None:
    spec = load_map(MAPS / map_name)
    cfg = dataclasses.replace(FAST_RRT, algorithm=algorithm)  # RRT*: stop at its first path
    for seed in range(5):
        res = plan_map(spec, cfg, seed=seed)
        assert res.status is PlanStatus.EXACT
        assert np.allclose(res.path[0], spec.start) and res.goal_distance <= cfg.goal_tolerance
        need = spec.robot_radius + cfg.margin
        # checked independently of FCL: analytic circles, shapely boxes
        assert _min_path_clearance(spec, res.path) >= need - 1e-9
        assert _min_path_clearance(spec, res.raw_path) >= need - 1e-9
        assert res.length <= float(np.sum(np.linalg.norm(np.diff(res.raw_path, axis=0), axis=1)))
        lo, hi = np.array(spec.bounds_low), np.array(spec.bounds_high)
        assert np.all(res.path >= lo) and np.all(res.path <= hi)


def test_same_seed_same_path_and_different_seed_different_path() -> None:
    spec = load_map(MAPS / "bug_trap.yaml")
    a = plan_map(spec, FAST_RRT, seed=11)
    plan_map(spec, FAST_RRT, seed=5)  # other work in between must not matter
    b = plan_map(spec, FAST_RRT, seed=11)
    c = plan_map(spec, FAST_RRT, seed=12)
    assert np.array_equal(a.path, b.path) and np.array_equal(a.raw_path, b.raw_path)
    assert a.vertex_count == b.vertex_count
    assert not np.array_equal(a.raw_path, c.raw_path)


def test_rrtstar_with_an_iteration_budget_is_repeatable() -> None:
    spec = load_map(MAPS / "obstacle_field.yaml")
    cfg = PlannerConfig(algorithm="rrtstar", range=5.0, stop_at_first=False, iterations=400)
    a, b = plan_map(spec, cfg, seed=3), plan_map(spec, cfg, seed=3)
    assert np.array_equal(a.path, b.path) and a.vertex_count == b.vertex_count
    assert math.isfinite(a.best_cost)


def test_same_seed_same_path_in_a_new_process() -> None:
    code = (
        "import sys; from navstack.world.mapfile import load_map; "
        "from navstack.mission import plan_map; from navstack.planning import PlannerConfig; "
        "r = plan_map(load_map(sys.argv[1]), PlannerConfig(range=5.0), seed=11); "
        "print(r.raw_path.tobytes().hex())"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(MAPS / "bug_trap.yaml")],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()[0]
    here = plan_map(load_map(MAPS / "bug_trap.yaml"), PlannerConfig(range=5.0), seed=11)
    assert out == here.raw_path.tobytes().hex()


def test_the_planner_world_holds_no_unplanned_obstacle() -> None:
    spec = load_map(MAPS / "bug_trap.yaml")
    assert spec.unplanned
    world = planner_world(spec)
    assert set(world.obstacle_ids) == {ob.id for ob in spec.obstacles}
    assert not {ob.id for ob in spec.unplanned} & set(world.obstacle_ids)
    for ob in spec.unplanned:  # the centre of every unplanned obstacle is free space to it
        assert isinstance(ob, Circle)
        assert world.is_valid(ob.center, 0.0)


def test_the_plan_goes_straight_through_an_unplanned_obstacle() -> None:
    text = """
dimension: 2
bounds: {low: [0, -5], high: [20, 5]}
robot_radius: 0.3
start: {position: [1, 0]}
goal: [19, 0]
unplanned:
  - {id: crate, type: circle, center: [10, 0], radius: 1.5}
"""
    import yaml

    spec = parse_map(yaml.safe_load(text), "<test>")
    res = plan_map(spec, FAST_RRT, seed=0)
    assert res.status is PlanStatus.EXACT
    # simplified to the straight line: the planner never saw the crate
    assert res.path.shape[0] == 2
    assert _min_path_clearance(spec, res.path, unplanned=True) < 0


def test_tree_is_exported_parent_to_child() -> None:
    spec = load_map(MAPS / "bug_trap.yaml")
    res = plan_map(spec, FAST_RRT, seed=2)
    tree = res.tree
    n = tree.vertices.shape[0]
    assert n == res.vertex_count and tree.edges.shape == (n - 1, 2)
    indegree = np.bincount(tree.edges[:, 1], minlength=n)
    roots = np.flatnonzero(indegree == 0)
    assert len(roots) == 1 and np.allclose(tree.vertices[roots[0]], spec.start)
    assert np.all(indegree <= 1)
    assert tree.segments.shape == (n - 1, 2, 2)
    world = planner_world(spec)
    for a, b in tree.segments[:50]:
        assert world.segment_valid(a, b, spec.robot_radius + FAST_RRT.margin)


def test_unreachable_goal_ends_in_a_failure_status_within_the_budget() -> None:
    import yaml

    text = """
dimension: 2
bounds: {low: [0, 0], high: [20, 20]}
robot_radius: 0.3
start: {position: [2, 2]}
goal: [15, 15]
obstacles:
  - {type: box, center: [15, 12.5], size: [6, 1]}
  - {type: box, center: [15, 17.5], size: [6, 1]}
  - {type: box, center: [12.5, 15], size: [1, 6]}
  - {type: box, center: [17.5, 15], size: [1, 6]}
"""
    spec = parse_map(yaml.safe_load(text), "<walled-in goal>")
    res = plan_map(spec, dataclasses.replace(FAST_RRT, time_budget=0.3), seed=0)
    assert res.status is PlanStatus.APPROXIMATE and not res.solved
    assert res.goal_distance > 2.0
    assert res.planning_time < 5.0  # ends at its budget, not a hang


def test_start_inside_the_planning_margin_is_a_one_line_error() -> None:
    world = World(
        [Circle(id="rock", center=(5.0, 5.0), radius=1.0)],
        dim=2,
        bounds_low=(0.0, 0.0),
        bounds_high=(10.0, 10.0),
    )
    with pytest.raises(PlanningError, match=r"start .* from obstacle 'rock'.*r \+ margin"):
        plan(world, (6.4, 5.0), (9.0, 9.0), radius=0.3, config=PlannerConfig(margin=0.25))
    with pytest.raises(PlanningError, match=r"goal .* outside the bounds"):
        plan(world, (1.0, 1.0), (11.0, 9.0), radius=0.3)
    with pytest.raises(PlanningError, match="not a finite position"):
        plan(world, (1.0, math.nan), (9.0, 9.0), radius=0.3)


def test_path_is_valid_rejects_a_segment_through_an_obstacle() -> None:
    world = World(
        [Circle(id="rock", center=(5.0, 5.0), radius=1.0)],
        dim=2,
        bounds_low=(0.0, 0.0),
        bounds_high=(10.0, 10.0),
    )
    assert path_is_valid(world, np.array([[1.0, 1.0], [1.0, 9.0], [9.0, 9.0]]), 0.3)
    assert not path_is_valid(world, np.array([[1.0, 1.0], [9.0, 9.0]]), 0.3)
    assert not path_is_valid(world, np.zeros((0, 2)), 0.3)


def test_three_dimensional_plan_round_a_sphere() -> None:
    world = World(
        [Sphere(id="ball", center=(5.0, 5.0, 5.0), radius=2.0)],
        dim=3,
        bounds_low=(0.0, 0.0, 0.0),
        bounds_high=(10.0, 10.0, 10.0),
    )
    res = plan(world, (1.0, 1.0, 1.0), (9.0, 9.0, 9.0), radius=0.2, config=FAST_RRT, seed=4)
    assert res.status is PlanStatus.EXACT and res.path.shape[1] == 3
    assert path_is_valid(world, res.path, 0.45)
    for a, b in zip(res.path[:-1], res.path[1:], strict=False):  # analytic segment-sphere distance
        ab, c = b - a, np.array([5.0, 5.0, 5.0])
        s = float(np.clip(np.dot(c - a, ab) / np.dot(ab, ab), 0, 1))
        assert np.linalg.norm(a + s * ab - c) - 2.0 >= 0.45 - 1e-9


def test_every_bundled_preset_loads_and_unknown_names_get_a_suggestion() -> None:
    names = preset_names()
    assert {"rrt", "rrtstar"} <= set(names)
    for name in names:
        cfg = load_preset(name)
        assert cfg.goal_bias == 0.05  # the thesis's goal bias in every bundled preset
    with pytest.raises(UnknownNameError, match=r"did you mean 'rrtstar'.*known: aorrtc"):
        load_preset("rrtstr")
    assert load_preset(str(PRESET_DIR / "rrt.yaml")) == load_preset("rrt")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"algorithm": "prn"}, "algorithm 'prn' is not an OMPL geometric planner .did you mean"),
        ({"algorithm": "rrt", "params": {"samples": 3}}, "'samples': RRT has no setSamples"),
        ({"algorithm": "rrt", "iterations": 100}, "iterations: rrt does not count iterations"),
        ({"goal_bais": 0.05}, "unknown key 'goal_bais' .did you mean 'goal_bias'"),
        ({"goal_bias": 1.5}, r"goal_bias must be in \[0, 1\]"),
        ({"range": "far"}, "range: expected a finite number"),
        ({"simplify": 1}, "simplify: expected true or false"),
        ({"iterations": 2.5}, "iterations: expected a whole number"),
        ({"time_budget": 0}, "time_budget must be a positive number"),
        ([1, 2], "expected a mapping"),
    ],
)
def test_bad_presets_give_one_line_errors(data: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        parse_preset(data, "planners/bad.yaml")
    assert "\n" not in str(info.value) and str(info.value).startswith("planners/bad.yaml")


def test_progress_is_reported_during_a_long_solve() -> None:
    spec = load_map(MAPS / "obstacle_field.yaml")
    seen: list[tuple[float, float]] = []
    cfg = PlannerConfig(algorithm="rrtstar", range=5.0, stop_at_first=False, time_budget=0.8)
    res = plan_map(spec, cfg, seed=0, progress=lambda t, c: seen.append((t, c)))
    assert res.status is PlanStatus.EXACT
    assert len(seen) >= 2 and all(b[0] > a[0] for a, b in itertools.pairwise(seen))
    assert math.isfinite(seen[-1][1])  # RRT* reports its best length once it has a path
