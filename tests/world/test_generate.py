"""Random circle fields (:mod:`navstack.world.generate`): the gaps, the kept-clear points, the
static obstacles and the bounds hold for every circle, the same generator gives the same
field, and a field too dense to place is a clear error."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.world.fcl_world import World
from navstack.world.generate import CircleField, circle_field
from navstack.world.mapfile import parse_map
from navstack.world.shapes import Box, Circle, Polygon


def _uniform(lo: float, hi: float):  # type: ignore[no-untyped-def]
    return lambda g: float(g.uniform(lo, hi))


def test_every_gap_start_goal_and_bound_clearance_holds() -> None:
    cfg = CircleField(count=300, radius_max=1.0, gap=0.6, keep_clear=1.25)
    start, goal = (1.5, 1.5), (58.5, 58.5)
    field = circle_field(
        cfg, _uniform(0.3, 1.0), (0, 0), (60, 60), np.random.default_rng(3), clear_of=(start, goal)
    )
    assert len(field) == 300
    assert len({c.id for c in field}) == 300
    for c in field:
        (x, y), rad = c.center, c.radius
        assert 0.3 <= rad <= 1.0
        assert min(x, y, 60 - x, 60 - y) >= rad + 0.6  # gap to the bounds
        for q in (start, goal):
            assert math.dist(c.center, q) >= rad + 1.25
    for a, b in itertools.combinations(field, 2):
        assert math.dist(a.center, b.center) - a.radius - b.radius >= 0.6


def test_the_same_generator_gives_the_same_field_and_another_one_another() -> None:
    cfg = CircleField(count=50, radius_max=0.8, gap=0.5)
    a = circle_field(cfg, _uniform(0.2, 0.8), (0, 0), (30, 30), np.random.default_rng(9))
    b = circle_field(cfg, _uniform(0.2, 0.8), (0, 0), (30, 30), np.random.default_rng(9))
    c = circle_field(cfg, _uniform(0.2, 0.8), (0, 0), (30, 30), np.random.default_rng(10))
    assert a == b
    assert a != c


def test_circles_keep_the_gap_from_the_static_obstacles() -> None:
    spec = parse_map(
        {
            "dimension": 2,
            "bounds": {"low": [0, 0], "high": [20, 20]},
            "robot_radius": 0.25,
            "start": {"position": [1, 1], "heading_deg": 0},
            "goal": [19, 19],
            "obstacles": [{"id": "wall", "type": "box", "center": [10, 10], "size": [12, 1]}],
        }
    )
    static = World.from_map(spec)
    cfg = CircleField(count=60, radius_max=0.6, gap=0.6)
    field = circle_field(
        cfg, _uniform(0.3, 0.6), (0, 0), (20, 20), np.random.default_rng(1), static=static
    )
    for c in field:
        cl = static.clearance(c.center)
        assert cl is not None and cl.distance >= c.radius + 0.6


def test_a_field_too_dense_to_place_is_an_error() -> None:
    cfg = CircleField(count=200, radius_max=1.0, gap=0.6, attempts=200)
    with pytest.raises(ValueError, match="could not place field circle"):
        circle_field(cfg, _uniform(0.9, 1.0), (0, 0), (20, 20), np.random.default_rng(0))
    with pytest.raises(ValueError, match="outside"):
        circle_field(
            CircleField(count=1, radius_max=0.5, gap=0.1),
            _uniform(0.6, 0.7),
            (0, 0),
            (20, 20),
            np.random.default_rng(0),
        )
    with pytest.raises(ConfigError, match="gap"):
        CircleField(count=1, radius_max=0.5, gap=-0.1)


def test_boxes_and_polygons_lie_in_their_circles_and_keep_the_gap() -> None:
    """Mixed shapes: each box and polygon lies inside the circle it was placed as, so points
    of each shape's boundary (its vertices; 16 points of a circle) are at least the gap from
    every other shape (FCL distance)."""
    cfg = CircleField(count=40, radius_max=1.5, gap=0.3, shapes=("circle", "box", "polygon"))
    field = circle_field(cfg, _uniform(0.4, 1.5), (0, 0), (30, 30), np.random.default_rng(5))
    kinds = {type(o).__name__ for o in field}
    assert kinds == {"Circle", "Box", "Polygon"}
    for o in field:
        others = [q for q in field if q.id != o.id]
        rest = World(others, dim=2)
        for probe in _boundary_points(o):
            cl = rest.clearance(probe)
            assert cl is not None and cl.distance >= 0.3 - 1e-9
        if isinstance(o, Box):
            assert max(math.dist(q, o.center) for q in _boundary_points(o)) <= 1.5 + 1e-9


def _boundary_points(o):  # type: ignore[no-untyped-def]
    if isinstance(o, Circle):
        return [
            (o.center[0] + o.radius * math.cos(t), o.center[1] + o.radius * math.sin(t))
            for t in np.linspace(0, 2 * math.pi, 16, endpoint=False)
        ]
    if isinstance(o, Box):
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        hx, hy = o.size[0] / 2, o.size[1] / 2
        return [
            (o.center[0] + c * x - s * y, o.center[1] + s * x + c * y)
            for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))
        ]
    assert isinstance(o, Polygon)
    return list(o.vertices)


def test_a_circle_only_field_draws_the_same_with_shapes_given() -> None:
    a = circle_field(
        CircleField(count=30, radius_max=1.0, gap=0.5),
        _uniform(0.3, 1.0),
        (0, 0),
        (30, 30),
        np.random.default_rng(2),
    )
    b = circle_field(
        CircleField(count=30, radius_max=1.0, gap=0.5, shapes=("circle",)),
        _uniform(0.3, 1.0),
        (0, 0),
        (30, 30),
        np.random.default_rng(2),
    )
    assert a == b
    with pytest.raises(ConfigError, match="shapes"):
        CircleField(count=1, radius_max=1.0, gap=0.1, shapes=("hexagon",))
