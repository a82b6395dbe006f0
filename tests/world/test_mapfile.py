"""Tests of the YAML map loader and validator (navstack.world.mapfile)."""

from __future__ import annotations

import contextlib
import copy
import itertools
import math
import random
import sys
from collections.abc import Callable
from datetime import date
from pathlib import Path
from typing import Any

import pytest
import yaml
from shapely.geometry import LineString, Point
from shapely.geometry import Polygon as ShapelyPolygon

from navstack.errors import MapError
from navstack.world.mapfile import load_map, parse_map, validate_map
from navstack.world.shapes import Box, Circle, Polygon, Sphere
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[2]
MAPS = ROOT / "maps"
FIXTURES = Path(__file__).resolve().parents[1] / "data" / "maps"

Doc = dict[str, Any]


def base_2d() -> Doc:
    """A valid 2-D map document (Fig 3.1)."""
    return {
        "dimension": 2,
        "bounds": {"low": [-2, -2], "high": [12, 12]},
        "robot_radius": 0.5,
        "start": {"position": [0, 0], "heading_deg": 0},
        "goal": [10, 10],
        "obstacles": [{"id": "rock", "type": "circle", "center": [5, 5], "radius": 1.0}],
    }


def base_3d() -> Doc:
    """A valid 3-D map document."""
    return {
        "dimension": 3,
        "bounds": {"low": [-5, -5, 0], "high": [5, 5, 6]},
        "robot_radius": 0.3,
        "start": {"position": [0, -4, 1]},
        "goal": [3, 3, 4],
        "obstacles": [{"id": "ball", "type": "sphere", "center": [2, 0, 2], "radius": 0.8}],
    }


def write(tmp_path: Path, doc: object, name: str = "bad.yaml") -> Path:
    """Dump ``doc`` as YAML into ``tmp_path / name``."""
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return path


def load_error(path: Path) -> MapError:
    """The MapError raised by loading ``path`` (fails the test if none is raised)."""
    with pytest.raises(MapError) as info:
        load_map(path)
    return info.value


def check_error(err: MapError, source: Path | str, field: str, phrase: str) -> None:
    """The error names ``source`` and ``field``, contains ``phrase`` and is one line."""
    text = str(err)
    assert "\n" not in text and "\r" not in text
    assert err.source == str(source)
    assert err.field == field
    prefix = f"{source}: {field}: " if field else f"{source}: "
    assert text.startswith(prefix), text
    assert phrase in err.message, text


# --------------------------------------------------------------------------------------------
# Bundled maps and fixtures
# --------------------------------------------------------------------------------------------


def test_fig3_1_loads_with_expected_values() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    assert spec.name == "fig3_1"
    assert spec.dim == 2
    assert spec.bounds_low == (-2.0, -2.0)
    assert spec.bounds_high == (12.0, 12.0)
    assert spec.robot_radius == 0.5
    assert spec.start == (0.0, 0.0)
    assert spec.start_heading == 0.0
    assert spec.goal == (10.0, 10.0)
    assert spec.obstacles == (Circle(id="rock", center=(5.0, 5.0), radius=1.0),)
    assert spec.unplanned == ()
    assert spec.source == str(MAPS / "fig3_1.yaml")


def test_fig3_1_rock_is_on_the_straight_line() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    rock = spec.obstacles[0]
    assert isinstance(rock, Circle)
    assert LineString([spec.start, spec.goal]).distance(Point(rock.center)) == 0.0


def _shapely(obstacle: object) -> ShapelyPolygon:
    if isinstance(obstacle, Circle):
        return Point(obstacle.center).buffer(obstacle.radius, 256)
    assert isinstance(obstacle, Box)
    return ShapelyPolygon(obstacle.corners_2d())


def test_obstacle_field_matches_its_design() -> None:
    spec = load_map(MAPS / "obstacle_field.yaml")
    assert spec.dim == 2
    assert spec.start == (0.0, 0.0)
    assert spec.start_heading == 0.0
    assert spec.goal == (30.0, -3.0)
    assert spec.robot_radius == 0.35
    circles = [o for o in spec.obstacles if isinstance(o, Circle)]
    boxes = [o for o in spec.obstacles if isinstance(o, Box)]
    assert len(circles) + len(boxes) == len(spec.obstacles)
    assert 10 <= len(circles) <= 14
    assert len(boxes) == 2
    assert all(0.5 <= c.radius <= 1.5 for c in circles)
    shapes = [_shapely(o) for o in spec.obstacles]
    for a, b in itertools.combinations(shapes, 2):
        assert a.distance(b) >= 2.5
    for shape in shapes:
        assert shape.distance(Point(spec.start)) >= 2.0
        assert shape.distance(Point(spec.goal)) >= 2.0
    line = LineString([spec.start, spec.goal])
    blocking = [s for s in shapes if s.distance(line) < spec.robot_radius]
    assert len(blocking) >= 4


def test_fixture_2d_defaults_radians_and_unplanned() -> None:
    spec = load_map(FIXTURES / "shapes_2d.yaml")
    assert spec.name == "shapes_2d"  # file stem
    assert spec.start_heading == pytest.approx(math.pi / 2)
    assert [o.id for o in spec.obstacles] == ["obstacle-0", "obstacle-1", "wall"]
    assert [o.id for o in spec.unplanned] == ["unplanned-0", "crate"]
    polygon = spec.obstacles[1]
    assert isinstance(polygon, Polygon)
    assert polygon.vertices == ((8.0, 2.0), (10.0, 2.0), (9.0, 4.0))  # closing vertex dropped
    wall = spec.obstacles[2]
    assert isinstance(wall, Box)
    assert wall.yaw == pytest.approx(math.radians(30))
    assert (wall.pitch, wall.roll) == (0.0, 0.0)
    assert spec.all_obstacles == spec.obstacles + spec.unplanned


def test_fixture_3d_loads_spheres_and_rotated_box() -> None:
    spec = load_map(FIXTURES / "three_d.yaml")
    assert spec.dim == 3
    assert spec.start_heading == pytest.approx(math.pi / 2)
    ball, beam = spec.obstacles
    assert ball == Sphere(id="ball", center=(2.0, 0.0, 2.0), radius=0.8)
    assert isinstance(beam, Box)
    assert beam.size == (4.0, 0.5, 0.5)
    assert (beam.yaw, beam.pitch, beam.roll) == pytest.approx(
        (math.radians(45), math.radians(10), math.radians(5))
    )
    assert spec.unplanned == (Sphere(id="unplanned-0", center=(-2.0, 2.0, 3.0), radius=0.5),)


def test_name_and_heading_are_optional(tmp_path: Path) -> None:
    doc = base_2d()
    del doc["start"]["heading_deg"]
    spec = load_map(write(tmp_path, doc, "my_map.yaml"))
    assert spec.name == "my_map"
    assert spec.start_heading == 0.0
    doc["name"] = "explicit"
    assert load_map(write(tmp_path, doc)).name == "explicit"


def test_obstacle_lists_may_be_absent_or_null(tmp_path: Path) -> None:
    doc = base_2d()
    del doc["obstacles"]
    doc["unplanned"] = None
    spec = load_map(write(tmp_path, doc))
    assert spec.obstacles == ()
    assert spec.unplanned == ()


def test_parse_map_from_memory() -> None:
    spec = parse_map(base_2d())
    assert spec.source == "<memory>"
    assert spec.name == "unnamed"
    with pytest.raises(MapError) as info:
        parse_map({**base_2d(), "robot_radius": 0})
    check_error(info.value, "<memory>", "robot_radius", "expected a positive number, got 0")


def test_clearance_of_exactly_robot_radius_is_allowed(tmp_path: Path) -> None:
    doc = base_2d()
    doc["start"]["position"] = [3.5, 5]  # 1.5 from the centre: clearance 0.5 = robot_radius
    assert load_map(write(tmp_path, doc)).start == (3.5, 5.0)


# --------------------------------------------------------------------------------------------
# 3-D geometry: rotated boxes
# --------------------------------------------------------------------------------------------


def _beam_map(start: list[float], **angles: float) -> Doc:
    doc = base_3d()
    beam = {"id": "beam", "type": "box", "center": [0, 0, 3], "size": [4, 0.5, 0.5]}
    doc["obstacles"].append({**beam, **angles})
    doc["start"]["position"] = start
    return doc


def test_start_inside_yawed_box_is_rejected(tmp_path: Path) -> None:
    # (1, 1, 3) is on the long axis of the box yawed by 45 degrees, but outside the same
    # box unrotated (|y| = 1 > 0.25).
    path = write(tmp_path, _beam_map([1, 1, 3], yaw_deg=45))
    check_error(
        load_error(path), path, "start.position", "(1.0, 1.0, 3.0) is inside obstacle 'beam'"
    )
    # the same point is free when the box is not rotated
    assert load_map(write(tmp_path, _beam_map([1, 1, 3]))).start == (1.0, 1.0, 3.0)


def test_start_inside_unrotated_extent_but_outside_yawed_box_is_accepted(tmp_path: Path) -> None:
    # (1.5, -0.2, 3) is inside the unrotated box, and 0.95 m from the box yawed by 45 degrees.
    assert load_map(write(tmp_path, _beam_map([1.5, -0.2, 3], yaw_deg=45))).dim == 3
    path = write(tmp_path, _beam_map([1.5, -0.2, 3]))
    check_error(load_error(path), path, "start.position", "is inside obstacle 'beam'")


def test_start_inside_pitched_box_is_rejected(tmp_path: Path) -> None:
    # pitch 90 degrees turns the long axis from x to z: (0, 0, 4.5) is 1.5 m along it.
    path = write(tmp_path, _beam_map([0, 0, 4.5], pitch_deg=90))
    check_error(load_error(path), path, "start.position", "is inside obstacle 'beam'")
    assert load_map(write(tmp_path, _beam_map([0, 0, 4.5]))).dim == 3


def test_start_too_close_to_rotated_box_reports_the_distance(tmp_path: Path) -> None:
    # 0.2 m beyond the box's +y face, along the rotated y axis (-sin 45, cos 45, 0).
    offset = 0.25 + 0.2
    start = [-offset * math.sqrt(0.5), offset * math.sqrt(0.5), 3.0]
    path = write(tmp_path, _beam_map(start, yaw_deg=45))
    check_error(
        load_error(path),
        path,
        "start.position",
        "is 0.2 m from obstacle 'beam', inside the avoidance radius robot_radius = 0.3",
    )


# --------------------------------------------------------------------------------------------
# One test per error class
# --------------------------------------------------------------------------------------------

Edit = Callable[[Doc], object]


def _set(doc: Doc, dotted: str, value: object) -> Doc:
    """Set ``doc[a][b][0]...`` for ``dotted = "a.b.0"``; returns ``doc``."""
    *parents, last = dotted.split(".")
    node: Any = doc
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node[part]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return doc


def _del(doc: Doc, dotted: str) -> Doc:
    *parents, last = dotted.split(".")
    node: Any = doc
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node[part]
    del node[last]
    return doc


def _with_key(doc: Doc, key: object, value: object) -> dict[object, object]:
    """A copy of ``doc`` with an extra (possibly non-string) key."""
    out: dict[object, object] = {k: v for k, v in doc.items()}
    out[key] = value
    return out


def _obstacle(**fields: object) -> Callable[[Doc], Doc]:
    """Edit that replaces the obstacle list with one obstacle."""
    return lambda d: _set(d, "obstacles", [fields])


def _in_3d(edit: Callable[[Doc], Doc]) -> Callable[[Doc], Doc]:
    return lambda d: edit(base_3d())


BOWTIE = [[0, 0], [2, 2], [2, 0], [0, 2]]

ERROR_CASES: list[tuple[str, Edit, str, str]] = [
    # numbers
    (
        "negative radius",
        lambda d: _set(d, "obstacles.0.radius", -1),
        "obstacles[0].radius",
        "expected a positive number, got -1",
    ),
    (
        "zero robot radius",
        lambda d: _set(d, "robot_radius", 0),
        "robot_radius",
        "expected a positive number, got 0",
    ),
    (
        "bool as number",
        lambda d: _set(d, "robot_radius", True),
        "robot_radius",
        "expected a number, got the boolean true",
    ),
    (
        "quoted number",
        lambda d: _set(d, "obstacles.0.radius", "1.0"),
        "obstacles[0].radius",
        "expected a number, got the string '1.0' (numbers must not be quoted",
    ),
    (
        "exponent without dot",
        lambda d: _set(d, "obstacles.0.radius", "1e-3"),
        "obstacles[0].radius",
        "an exponent needs a decimal point: 1.0e-3",
    ),
    (
        "nan",
        lambda d: _set(d, "obstacles.0.radius", math.nan),
        "obstacles[0].radius",
        "expected a finite number, got nan",
    ),
    (
        "infinite heading",
        lambda d: _set(d, "start.heading_deg", -math.inf),
        "start.heading_deg",
        "expected a finite number, got -inf",
    ),
    (
        "nan in a vector",
        lambda d: _set(d, "goal", [1, math.nan]),
        "goal[1]",
        "expected a finite number, got nan",
    ),
    (
        "huge integer",
        lambda d: _set(d, "robot_radius", 10**400),
        "robot_radius",
        "expected a finite number, got an integer of about 401 digits",
    ),
    # structure and types
    (
        "top-level not a mapping",
        lambda d: [d],
        "",
        "expected a mapping with the keys dimension, bounds, robot_radius, start, goal, got a list",
    ),
    (
        "top-level unknown key",
        lambda d: {**d, "obstacle": []},
        "",
        "unknown key 'obstacle' (did you mean 'obstacles'?); allowed: bounds, dimension, goal,"
        " grid, name, obstacles, robot_radius, start, unplanned",
    ),
    (
        "non-string key",
        lambda d: _with_key(d, 7, 1),
        "",
        "keys must be names, got the key 7",
    ),
    (
        "missing required key",
        lambda d: _del(d, "goal"),
        "",
        "missing required key 'goal'",
    ),
    (
        "missing obstacle key",
        lambda d: _del(d, "obstacles.0.radius"),
        "obstacles[0]",
        "missing required key 'radius'",
    ),
    (
        "missing start position",
        lambda d: _set(d, "start", {"heading_deg": 0}),
        "start",
        "missing required key 'position'",
    ),
    (
        "misspelt obstacle key",
        lambda d: _set(d, "obstacles.0", {"type": "circle", "center": [5, 5], "raduis": 1}),
        "obstacles[0]",
        "unknown key 'raduis' (did you mean 'radius'?); allowed: center, id, radius, type",
    ),
    (
        "missing type",
        lambda d: _del(d, "obstacles.0.type"),
        "obstacles[0]",
        "missing required key 'type' (one of box, circle, polygon, sphere)",
    ),
    (
        "misspelt type key",
        lambda d: _set(d, "obstacles.0", {"typ": "circle", "center": [5, 5], "radius": 1}),
        "obstacles[0]",
        "unknown key 'typ' (did you mean 'type'?)",
    ),
    (
        "unknown obstacle type",
        lambda d: _set(d, "obstacles.0.type", "cirle"),
        "obstacles[0].type",
        "unknown obstacle type 'cirle' (did you mean 'circle'?); known: box, circle, polygon,"
        " sphere",
    ),
    (
        "obstacle type not a string",
        lambda d: _set(d, "obstacles.0.type", 3),
        "obstacles[0].type",
        "expected an obstacle type name, got 3",
    ),
    (
        "string where a list is expected",
        lambda d: _set(d, "obstacles.0.center", "5, 5"),
        "obstacles[0].center",
        "expected a list of numbers, got the string '5, 5'",
    ),
    (
        "obstacles not a list",
        lambda d: _set(d, "obstacles", {"rock": {"type": "circle"}}),
        "obstacles",
        "expected a list of obstacles, got a mapping",
    ),
    (
        "obstacle not a mapping",
        lambda d: _set(d, "unplanned", [[1, 2]]),
        "unplanned[0]",
        "expected a mapping with a 'type' key, got a list",
    ),
    (
        "start not a mapping",
        lambda d: _set(d, "start", [0, 0]),
        "start",
        "expected a mapping like {position: [...], heading_deg: 0}, got a list",
    ),
    (
        "bounds not a mapping",
        lambda d: _set(d, "bounds", [[-2, -2], [12, 12]]),
        "bounds",
        "expected a mapping like {low: [...], high: [...]}, got a list",
    ),
    (
        "name not a string",
        lambda d: _set(d, "name", 5),
        "name",
        "expected a non-empty string, got 5",
    ),
    (
        "empty id",
        lambda d: _set(d, "obstacles.0.id", ""),
        "obstacles[0].id",
        "expected a non-empty string, got the string ''",
    ),
    # dimension, lengths and bounds
    (
        "dimension 4",
        lambda d: _set(d, "dimension", 4),
        "dimension",
        "expected 2 or 3, got 4",
    ),
    (
        "dimension as string",
        lambda d: _set(d, "dimension", "2"),
        "dimension",
        "expected 2 or 3, got the string '2'",
    ),
    (
        "position of wrong length",
        lambda d: _set(d, "start.position", [0, 0, 0]),
        "start.position",
        "expected 2 numbers, got 3",
    ),
    (
        "goal of wrong length",
        lambda d: _set(d, "goal", [10]),
        "goal",
        "expected 2 numbers, got 1",
    ),
    (
        "bounds of wrong length",
        lambda d: _set(d, "bounds.low", [-2, -2, 0]),
        "bounds.low",
        "expected 2 numbers, got 3",
    ),
    (
        "bounds low >= high",
        lambda d: _set(d, "bounds.high", [12, -2]),
        "bounds",
        "low must be below high on every axis, got low[1] = -2 >= high[1] = -2",
    ),
    # shapes
    (
        "2-D shape in 3-D map",
        _in_3d(
            lambda d: _set(d, "obstacles.0", {"type": "circle", "center": [1, 1, 1], "radius": 1})
        ),
        "obstacles[0]",
        "'circle' is a 2-D shape but the map is 3-D",
    ),
    (
        "polygon in 3-D map",
        _in_3d(lambda d: _set(d, "unplanned", [{"type": "polygon", "vertices": BOWTIE}])),
        "unplanned[0]",
        "'polygon' is a 2-D shape but the map is 3-D",
    ),
    (
        "3-D shape in 2-D map",
        _obstacle(type="sphere", center=[5, 5], radius=1),
        "obstacles[0]",
        "'sphere' is a 3-D shape but the map is 2-D",
    ),
    (
        "box center of wrong length in 3-D",
        _in_3d(lambda d: _set(d, "obstacles.0", {"type": "box", "center": [1, 1], "size": [1, 1]})),
        "obstacles[0].center",
        "expected 3 numbers, got 2",
    ),
    (
        "box size zero",
        _obstacle(type="box", center=[5, 5], size=[1, 0]),
        "obstacles[0].size[1]",
        "expected a positive number, got 0",
    ),
    (
        "box size negative",
        _obstacle(type="box", center=[5, 5], size=[-1.5, 1]),
        "obstacles[0].size[0]",
        "expected a positive number, got -1.5",
    ),
    (
        "box size of wrong length",
        _obstacle(type="box", center=[5, 5], size=[1, 1, 1]),
        "obstacles[0].size",
        "expected 2 numbers, got 3",
    ),
    (
        "pitch on a 2-D box",
        _obstacle(type="box", center=[5, 5], size=[1, 1], pitch_deg=10),
        "obstacles[0].pitch_deg",
        "a 2-D box can only be rotated by yaw_deg",
    ),
    (
        "self-intersecting polygon",
        _obstacle(type="polygon", vertices=BOWTIE),
        "obstacles[0].vertices",
        "the polygon is not simple: its edges cross (Self-intersection[1 1])",
    ),
    (
        "polygon with 2 distinct vertices",
        _obstacle(type="polygon", vertices=[[0, 0], [1, 0], [0, 0]]),
        "obstacles[0].vertices",
        "expected at least 3 distinct vertices, got 2",
    ),
    (
        "polygon with a repeated vertex",
        _obstacle(type="polygon", vertices=[[0, 0], [1, 0], [1, 0], [0, 1]]),
        "obstacles[0].vertices",
        "vertex (1.0, 0.0) appears more than once",
    ),
    (
        "polygon with zero area",
        _obstacle(type="polygon", vertices=[[0, 0], [1, 1], [2, 2], [3, 3]]),
        "obstacles[0].vertices",
        "the polygon has zero area (all vertices lie on one line)",
    ),
    (
        "polygon vertex of wrong length",
        _obstacle(type="polygon", vertices=[[0, 0], [1, 0, 5], [0, 1]]),
        "obstacles[0].vertices[1]",
        "expected 2 numbers, got 3",
    ),
    (
        "polygon vertices not a list",
        _obstacle(type="polygon", vertices="square"),
        "obstacles[0].vertices",
        "expected a list of [x, y] vertices, got the string 'square'",
    ),
    # ids
    (
        "duplicate id across lists",
        lambda d: _set(
            d, "unplanned", [{"id": "rock", "type": "circle", "center": [1, 8], "radius": 1}]
        ),
        "unplanned[0].id",
        "duplicate id 'rock' (already used by obstacles[0])",
    ),
    (
        "explicit id equal to a default id",
        lambda d: _set(
            d,
            "obstacles",
            [
                {"id": "obstacle-1", "type": "circle", "center": [5, 5], "radius": 1},
                {"type": "circle", "center": [1, 8], "radius": 1},
            ],
        ),
        "obstacles[1].id",
        "duplicate id 'obstacle-1' (already used by obstacles[0])",
    ),
    # start and goal placement
    (
        "start outside bounds",
        lambda d: _set(d, "start.position", [50, 1]),
        "start.position",
        "(50.0, 1.0) is outside the bounds [-2, 12] x [-2, 12]",
    ),
    (
        "goal inside obstacle",
        lambda d: _set(d, "goal", [5, 5]),
        "goal",
        "(5.0, 5.0) is inside obstacle 'rock'",
    ),
    (
        "start too close to obstacle",
        lambda d: _set(d, "start.position", [3.8, 5]),
        "start.position",
        "(3.8, 5.0) is 0.2 m from obstacle 'rock', inside the avoidance radius robot_radius = 0.5",
    ),
    (
        "goal too close to unplanned obstacle",
        lambda d: _set(
            d, "unplanned", [{"id": "crate", "type": "circle", "center": [10, 10.5], "radius": 0.3}]
        ),
        "goal",
        "(10.0, 10.0) is 0.2 m from obstacle 'crate'",
    ),
    (
        "goal inside rotated 2-D box",
        _obstacle(id="wall", type="box", center=[9, 9], size=[4, 0.2], yaw_deg=45),
        "goal",
        "(10.0, 10.0) is inside obstacle 'wall'",
    ),
    (
        "start too close to polygon",
        _obstacle(id="tri", type="polygon", vertices=[[0.3, -1], [2, -1], [0.3, 2]]),
        "start.position",
        "(0.0, 0.0) is 0.3 m from obstacle 'tri'",
    ),
]


@pytest.mark.parametrize(
    ("edit", "field", "phrase"),
    [pytest.param(e, f, p, id=name) for name, e, f, p in ERROR_CASES],
)
def test_error_cases(tmp_path: Path, edit: Edit, field: str, phrase: str) -> None:
    doc = edit(base_2d())
    path = write(tmp_path, doc, "bad.yaml")
    check_error(load_error(path), path, field, phrase)


def test_error_messages_exact(tmp_path: Path) -> None:
    path = write(tmp_path, _set(base_2d(), "obstacles.0.radius", -1))
    assert (
        str(load_error(path)) == f"{path}: obstacles[0].radius: expected a positive number, got -1"
    )


# --------------------------------------------------------------------------------------------
# File-level errors
# --------------------------------------------------------------------------------------------


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    check_error(load_error(path), path, "", "file not found")


def test_directory(tmp_path: Path) -> None:
    check_error(load_error(tmp_path), tmp_path, "", "is a directory")


@pytest.mark.parametrize("text", ["", "   \n", "# just a comment\n", "---\n", "--- ~\n"])
def test_empty_file(tmp_path: Path, text: str) -> None:
    path = tmp_path / "empty.yaml"
    path.write_text(text, encoding="utf-8")
    check_error(load_error(path), path, "", "the file is empty")


def test_syntax_error_fixture_reports_line() -> None:
    path = FIXTURES / "syntax_error.yaml"
    check_error(
        load_error(path),
        path,
        "",
        "YAML syntax error at line 6, column 6: expected ',' or ']', but got ':'"
        " (while parsing a flow sequence at line 5, column 7)",
    )


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        ("dimension: 2\nrobot_radius: 0.5\ngoal: a: b\n", "YAML syntax error at line 3, column 8"),
        ("a: 1\n\tb: 2\n", "YAML syntax error at line 2"),
        ("a: [1, 2\n", "YAML syntax error at line 2"),
        ("a: \x00\n", "YAML syntax error at line 1"),
        ("--- 1\n--- 2\n", "expected a single document in the stream"),
        ("a: !!python/object:os.system x\n", "could not determine a constructor"),
        ("{[1, 2]: 3}\n", "found unhashable key"),
        ("a: !!float abc\n", "invalid YAML value: could not convert string to float"),
        ("a: !!timestamp 2020-13-45\n", "invalid YAML value: month must be in 1..12"),
        ("a: 1" + "0" * 5000 + "\n", "invalid YAML value"),
        ("[" * 5000 + "]" * 5000, "nested too deeply"),
        ("- 1\n- 2\n", "expected a mapping with the keys"),
        ("just a string\n", "expected a mapping with the keys"),
    ],
)
def test_yaml_level_errors(tmp_path: Path, text: str, phrase: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    check_error(load_error(path), path, "", phrase)


def test_nesting_verdict_does_not_depend_on_the_recursion_limit(tmp_path: Path) -> None:
    """1,500 nested brackets are over LibYAML's limit: the map is refused as nested too deeply
    even where the pure-Python parser, with a raised recursion limit, would read them (as a
    list, and refuse it as no mapping; it took 4 s to)."""
    path = tmp_path / "deep.yaml"
    path.write_text("[" * 1500 + "]" * 1500, encoding="utf-8")
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(20_000)
    try:
        err = load_error(path)
    finally:
        sys.setrecursionlimit(limit)
    check_error(err, path, "", "YAML syntax error: the document is nested too deeply")


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"dimension: 2\n\xff\xfe\x00junk")
    check_error(load_error(path), path, "", "not a UTF-8 text file")


# --------------------------------------------------------------------------------------------
# validate_map on maps built in code
# --------------------------------------------------------------------------------------------


def _spec(**changes: Any) -> MapSpec:
    fields: dict[str, Any] = {
        "name": "code",
        "dim": 2,
        "bounds_low": (0.0, 0.0),
        "bounds_high": (10.0, 10.0),
        "robot_radius": 0.5,
        "start": (1.0, 1.0),
        "start_heading": 0.0,
        "goal": (9.0, 9.0),
        "obstacles": (Circle(id="c", center=(5.0, 5.0), radius=1.0),),
    }
    fields.update(changes)
    return MapSpec(**fields)


def test_validate_map_accepts_a_valid_spec() -> None:
    validate_map(_spec())
    validate_map(
        _spec(
            dim=3,
            bounds_low=(0.0, 0.0, 0.0),
            bounds_high=(10.0, 10.0, 10.0),
            start=(1.0, 1.0, 1.0),
            goal=(9.0, 9.0, 9.0),
            obstacles=(Box(id="b", center=(5.0, 5.0, 5.0), size=(1.0, 2.0, 3.0), roll=0.3),),
        )
    )


@pytest.mark.parametrize(
    ("changes", "field", "phrase"),
    [
        ({"robot_radius": math.nan}, "robot_radius", "expected a finite number, got nan"),
        ({"start_heading": math.inf}, "start.heading_deg", "expected a finite number, got inf"),
        ({"dim": 1}, "dimension", "expected 2 or 3, got 1"),
        ({"name": ""}, "name", "expected a non-empty string"),
        (
            {"obstacles": (Sphere(id="s", center=(5.0, 5.0), radius=1.0),)},
            "obstacles[0]",
            "'sphere' is a 3-D shape but the map is 2-D",
        ),
        (
            {
                "obstacles": (
                    Polygon(id="p", vertices=((0.0, 5.0), (2.0, 7.0), (2.0, 5.0), (0.0, 7.0))),
                )
            },
            "obstacles[0].vertices",
            "not simple",
        ),
        (
            {"obstacles": (Box(id="b", center=(5.0, 5.0), size=(1.0, 1.0), roll=0.1),)},
            "obstacles[0].roll_deg",
            "a 2-D box can only be rotated by yaw_deg",
        ),
        (
            {
                "obstacles": (Circle(id="x", center=(5.0, 5.0), radius=1.0),),
                "unplanned": (Circle(id="x", center=(7.0, 2.0), radius=1.0),),
            },
            "unplanned[0].id",
            "duplicate id 'x' (already used by obstacles[0])",
        ),
        ({"obstacles": ("rock",)}, "obstacles[0]", "expected a Circle, Sphere, Polygon or Box"),
        ({"goal": (5.5, 5.0)}, "goal", "(5.5, 5.0) is inside obstacle 'c'"),
    ],
)
def test_validate_map_rejects(changes: dict[str, Any], field: str, phrase: str) -> None:
    with pytest.raises(MapError) as info:
        validate_map(_spec(**changes))
    check_error(info.value, "<memory>", field, phrase)


# --------------------------------------------------------------------------------------------
# Fuzzing: only MapError may come out, whatever the file holds
# --------------------------------------------------------------------------------------------

JUNK: list[object] = [
    None,
    True,
    False,
    0,
    -1,
    2,
    3,
    1e308,
    -1e308,
    10**400,
    math.nan,
    math.inf,
    -math.inf,
    "nan",
    ".nan",
    "NaN",
    "inf",
    "",
    "abc",
    "1e-3",
    "circle",
    date(2020, 1, 1),
    [],
    [[]],
    [None],
    [1],
    [1, 2],
    [1, 2, 3],
    [math.nan, 1],
    [[1, 2], [3]],
    [[0, 0], [0, 0], [0, 0]],
    {},
    {"a": 1},
    {"type": "circle"},
    {"type": "box", "center": [0, 0], "size": [0, 0]},
    {"position": "x"},
    {"low": [1, 1], "high": [0, 0]},
]


def _random_junk(rng: random.Random, depth: int = 0) -> object:
    """A random YAML-representable value: a junk atom, or a list or mapping of junk."""
    roll = rng.random()
    if depth > 3 or roll < 0.6:
        return copy.deepcopy(rng.choice(JUNK))
    if roll < 0.8:
        return [_random_junk(rng, depth + 1) for _ in range(rng.randint(0, 4))]
    keys = ["type", "center", "radius", "size", "vertices", "id", "low", "high", "x", "position"]
    return {rng.choice(keys): _random_junk(rng, depth + 1) for _ in range(rng.randint(0, 4))}


def _paths(node: object, prefix: tuple[object, ...] = ()) -> list[tuple[object, ...]]:
    """Every path (tuple of keys and indices) into a nested document."""
    found: list[tuple[object, ...]] = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            found += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            found += _paths(value, (*prefix, i))
    return found


def _mutate(doc: Doc, rng: random.Random) -> object:
    """``doc`` with one random node replaced by junk, deleted, or given an extra key."""
    path = rng.choice(_paths(doc))
    if not path:
        return _random_junk(rng)
    node: Any = doc
    for step in path[:-1]:
        node = node[step]
    action = rng.random()
    if action < 0.7:
        node[path[-1]] = _random_junk(rng)
    elif action < 0.85 and isinstance(node, dict):
        del node[path[-1]]
    elif isinstance(node, dict):
        node[rng.choice(["extra", "radius", "yaw_deg", "pitch_deg", "type"])] = _random_junk(rng)
    return doc


def _full_2d() -> Doc:
    doc = base_2d()
    doc["obstacles"] += [
        {"type": "polygon", "vertices": [[0, 3], [2, 3], [1, 4]]},
        {"id": "b", "type": "box", "center": [8, 2], "size": [1, 2], "yaw_deg": 30},
    ]
    doc["unplanned"] = [{"id": "u", "type": "circle", "center": [2, 8], "radius": 0.3}]
    return doc


def _full_3d() -> Doc:
    doc = base_3d()
    doc["obstacles"].append(
        {"type": "box", "center": [0, 0, 3], "size": [4, 0.5, 0.5], "yaw_deg": 45, "roll_deg": 3}
    )
    doc["unplanned"] = [{"type": "sphere", "center": [-3, 3, 3], "radius": 0.5}]
    return doc


def _only_map_error(path: Path) -> None:
    try:
        load_map(path)
    except MapError as err:
        text = str(err)
        assert "\n" not in text
        assert text.startswith(f"{path}: ")


RAW_GARBAGE = [
    "",
    "---",
    "...",
    "[",
    "]",
    "{a: 1",
    ": :",
    "\t",
    "- - - -",
    "*undefined",
    "&a [*a]",
    "&a {b: *a}",
    "a: &x 1\nb: *x",
    "%YAML 9.9\n--- 1",
    "%TAG ! tag:x,2000:\n--- !foo 1",
    "? [a]\n: 1",
    "!!binary zzz",
    "!!set {a, b}",
    "!!omap [a: 1]",
    "!!int 0x",
    "!!bool maybe",
    "!!null x",
    "!!str",
    "dimension: !!binary aGVsbG8=",
    "dimension: 2\nbounds: !!set {low, high}",
    "dimension: 2\nbounds: {low: !!omap [a: 1], high: [1, 1]}",
    "'unterminated",
    '"bad \\q escape"',
    "a: b: c",
    "- a\nb: c",
    "\ufeffdimension: 2",
    "\x07",
    "\ud800",
]


def test_fuzz_raw_garbage_only_raises_map_error(tmp_path: Path) -> None:
    for i, text in enumerate(RAW_GARBAGE):
        path = tmp_path / f"raw{i}.yaml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        _only_map_error(path)


def test_fuzz_random_documents_only_raise_map_error(tmp_path: Path) -> None:
    rng = random.Random(20240611)
    path = tmp_path / "fuzz.yaml"
    for _ in range(300):
        doc = _random_junk(rng)
        path.write_text(yaml.safe_dump(doc), encoding="utf-8")
        _only_map_error(path)


@pytest.mark.parametrize("make", [_full_2d, _full_3d], ids=["2d", "3d"])
def test_fuzz_mutated_maps_only_raise_map_error(tmp_path: Path, make: Callable[[], Doc]) -> None:
    load_map(write(tmp_path, make(), "valid.yaml"))  # the unmutated map is valid
    rng = random.Random(7)
    path = tmp_path / "fuzz.yaml"
    for _ in range(400):
        doc = make()
        for _ in range(rng.randint(1, 3)):
            mutated = _mutate(doc, rng)
            if not isinstance(mutated, dict):
                break
            doc = mutated
        path.write_text(yaml.safe_dump(mutated), encoding="utf-8")
        _only_map_error(path)
        with contextlib.suppress(MapError):
            parse_map(mutated, source="fuzz")


def test_readme_example_is_a_valid_map() -> None:
    text = (MAPS / "README.md").read_text(encoding="utf-8")
    example = text.split("```yaml\n", 1)[1].split("```", 1)[0]
    spec = parse_map(yaml.safe_load(example), source="README.md")
    assert [o.id for o in spec.obstacles] == ["rock", "obstacle-1", "obstacle-2"]
    assert [o.id for o in spec.unplanned] == ["crate"]
