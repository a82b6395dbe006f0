"""Read YAML map files into validated :class:`~navstack.world.spec.MapSpec` objects.

The format is documented in ``maps/README.md``. In short::

    name: fig3_1                               # optional, default: file stem
    dimension: 2                               # 2 or 3
    bounds: {low: [-2, -2], high: [12, 12]}    # m
    robot_radius: 0.5                          # avoidance radius r, m
    start: {position: [0, 0], heading_deg: 0}  # m, degrees
    goal: [10, 10]                             # m
    obstacles:                                 # the planner's map (optional)
      - {id: rock, type: circle, center: [5, 5], radius: 1.0}
    unplanned: []                              # seen only by the sensor (optional)

Angles are degrees in the file and radians in the dataclasses. Every problem, from a missing
file to a goal inside an obstacle, raises :class:`~navstack.errors.MapError` whose one-line
message names the file, the field path (YAML key names, e.g. ``obstacles[2].radius``) and what
was expected.

Parsing is done in two layers: :func:`parse_map` checks the structure of the YAML data (keys,
types, numbers) and builds a :class:`MapSpec`; :func:`validate_map` then checks its meaning
(lengths, signs, polygon simplicity, start and goal placement). :func:`validate_map` is public
so that maps built in code can be checked the same way.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from datetime import date
from numbers import Real
from pathlib import Path
from types import MappingProxyType
from typing import NoReturn, TypeGuard

import numpy as np
import yaml
from shapely.geometry import LinearRing, MultiPoint, Point
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.validation import explain_validity

from navstack.errors import MapError
from navstack.registry import unknown_name_message
from navstack.text import printable
from navstack.world.grid import OccupancyGrid, grid_boxes, grid_from_document, is_grid_document
from navstack.world.motion import (
    MAX_SPEED,
    MAX_WAYPOINTS,
    ConstantVelocity,
    Motion,
    Waypoints,
)
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere, Vec
from navstack.world.spec import MapSpec
from navstack.yamlsafe import DuplicateKeyError, load_yaml

__all__ = ["load_map", "parse_map", "validate_map"]

_MAX_SHOWN = 40
"""Longest excerpt of a user value quoted in an error message, characters."""

MAX_MAGNITUDE = 1e6
"""Largest absolute value of any number in a map, m or degrees. FCL's broad phase crashes
(segfault) on boxes and circles placed or sized near 1e200 m; maps of interest are far
smaller, and 1e6 m keeps FCL and OMPL well inside double precision."""

MAX_NAME_LENGTH = 200
"""Longest map name or obstacle id, characters."""

MAX_OBSTACLES = 50_000
"""Most obstacles (static plus unplanned) a map may hold; a one-line error refuses more before
any is checked or built. Parsing YAML costs about 0.1 ms per obstacle (LibYAML with PyYAML's
Python constructor), so 100,000 would take over 10 s to load; the largest study maps hold
10,000 (``benchmarks/scale.py``)."""

MAX_MAP_BYTES = 4 * 1024 * 1024
"""Largest map file, bytes (4 MiB: about 60,000 one-line circles). Checked before the file is
read, so a 10 MB map is refused at once instead of after a long parse."""

_CLEARANCE_TOL = 1e-9
"""Slack on the clearance test, m, so that a clearance of exactly ``robot_radius`` passes."""

_TOP_REQUIRED = ("dimension", "bounds", "robot_radius", "start", "goal")
_TOP_OPTIONAL = ("name", "obstacles", "unplanned", "grid")
_OBSTACLE_COMMON = ("id", "type")
_MOTION_KEYS = ("velocity", "waypoints")

_WAYPOINT_TOL = 1e-9
"""Slack on "the first waypoint is the obstacle's map position", m (relative above 1 m)."""


# --------------------------------------------------------------------------------------------
# Error locations and value descriptions
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Where:
    """A field path inside one map source, used to raise :class:`MapError`."""

    source: str
    path: str = ""

    def key(self, name: str) -> _Where:
        """The location of mapping key ``name`` below this one."""
        return _Where(self.source, f"{self.path}.{name}" if self.path else name)

    def index(self, i: int) -> _Where:
        """The location of list item ``i`` below this one."""
        return _Where(self.source, f"{self.path}[{i}]")

    def fail(self, message: str) -> NoReturn:
        """Raise a :class:`MapError` at this location, with ``message`` kept on one line."""
        raise MapError(self.source, self.path, " ".join(message.splitlines()))


def _clip(text: str) -> str:
    """``text`` shortened to at most ``_MAX_SHOWN`` characters."""
    return text if len(text) <= _MAX_SHOWN else text[: _MAX_SHOWN - 3] + "..."


def _fmt(x: float) -> str:
    """A number as the user would write it: shortest repr, ``-1`` rather than ``-1.0``."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _fmt_point(p: Sequence[float]) -> str:
    """A point as a tuple of floats, e.g. ``(4.2, 5.0)``."""
    return repr(tuple(float(x) for x in p))


def _fmt_distance(d: float, other: float) -> str:
    """Distance ``d`` rounded for display, but never shown equal to ``other``."""
    for digits in range(3, 18):
        text = f"{d:.{digits}g}"
        if float(text) != other:
            return text
    return repr(d)


def _describe(value: object) -> str:
    """A short, single-line description of a YAML value for "got ..." messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {_clip(repr(value))}"
    if isinstance(value, int):
        if value.bit_length() > 64:
            return f"an integer of about {int(value.bit_length() * math.log10(2)) + 1} digits"
        return str(value)
    if _is_number(value):
        return _clip(_fmt(float(value)))
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, date):
        return f"the date {value.isoformat()}"
    return f"a value of type {type(value).__name__}"


def _number_text_hint(value: object) -> str:
    """A hint for numbers that PyYAML read as text (``1e-3``, quoted numbers), else ``""``."""
    if not isinstance(value, str):
        return ""
    try:
        x = float(value)
    except ValueError:
        return ""
    if not math.isfinite(x):
        return ""
    return " (numbers must not be quoted, and an exponent needs a decimal point: 1.0e-3)"


# --------------------------------------------------------------------------------------------
# Scalar and vector checks shared by parsing and validation
# --------------------------------------------------------------------------------------------


def _is_number(value: object) -> TypeGuard[Real]:
    """Whether ``value`` is an int or float (booleans excluded)."""
    return isinstance(value, Real) and not isinstance(value, bool)


def _finite(value: object, where: _Where) -> float:
    """``value`` as a finite float.

    Parameters
    ----------
    value : object
        An int or float (not a bool, not a string).
    where : _Where
        Location reported on error.

    Returns
    -------
    float
        The value.
    """
    if not _is_number(value):
        where.fail(f"expected a number, got {_describe(value)}{_number_text_hint(value)}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        where.fail(f"expected a finite number, got {_describe(value)}")
    if abs(x) > MAX_MAGNITUDE:
        where.fail(f"expected a number between -1e6 and 1e6, got {_describe(value)}")
    return x


def _positive(value: object, where: _Where) -> float:
    """``value`` as a finite float ``> 0``."""
    x = _finite(value, where)
    if x <= 0.0:
        where.fail(f"expected a positive number, got {_fmt(x)}")
    return x


def _nonempty_str(value: object, where: _Where) -> str:
    """``value`` if it is a non-empty string of at most :data:`MAX_NAME_LENGTH` printable
    characters (names and ids are printed: no control characters or escape sequences)."""
    if not isinstance(value, str) or not value:
        where.fail(f"expected a non-empty string, got {_describe(value)}")
    if len(value) > MAX_NAME_LENGTH:
        where.fail(
            f"expected at most {MAX_NAME_LENGTH} characters, got {len(value)} "
            f"({printable(value, _MAX_SHOWN)})"
        )
    if not value.isprintable():
        where.fail(
            "expected printable characters only (no control characters or escape "
            f"sequences), got {printable(value, _MAX_SHOWN)}"
        )
    return value


def _numbers(value: object, where: _Where) -> Vec:
    """A YAML list of finite numbers as a tuple of floats (any length)."""
    if not isinstance(value, list | tuple):
        where.fail(f"expected a list of numbers, got {_describe(value)}")
    return tuple(_finite(x, where.index(i)) for i, x in enumerate(value))


def _point(value: object, dim: int, where: _Where) -> Vec:
    """A list of exactly ``dim`` finite numbers as a tuple of floats, m."""
    p = _numbers(value, where)
    if len(p) != dim:
        where.fail(f"expected {dim} numbers, got {len(p)}")
    return p


def _dimension(value: object, where: _Where) -> int:
    """The map dimension, 2 or 3."""
    if not isinstance(value, int) or isinstance(value, bool) or value not in (2, 3):
        where.fail(f"expected 2 or 3, got {_describe(value)}")
    return value


# --------------------------------------------------------------------------------------------
# Mapping structure
# --------------------------------------------------------------------------------------------


def _mapping(value: object, where: _Where, expected: str) -> Mapping[str, object]:
    """``value`` if it is a mapping with string keys; ``expected`` describes it on error."""
    if not isinstance(value, Mapping):
        where.fail(f"expected {expected}, got {_describe(value)}")
    for key in value:
        if not isinstance(key, str):
            where.fail(f"keys must be names, got the key {_describe(key)}")
    return value


def _check_keys(
    data: Mapping[str, object],
    required: Sequence[str],
    optional: Sequence[str],
    where: _Where,
) -> None:
    """Reject unknown keys (with a did-you-mean) and then missing required keys."""
    allowed = sorted({*required, *optional})
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=3, cutoff=0.6)
            hint = f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""
            where.fail(f"unknown key {_clip(repr(key))}{hint}; allowed: {', '.join(allowed)}")
    for key in required:
        if key not in data:
            where.fail(f"missing required key {key!r}")


def _list_of_obstacles(value: object, where: _Where) -> list[object]:
    """An obstacle list; ``null`` (an empty YAML key) counts as empty."""
    if value is None:
        return []
    if not isinstance(value, list):
        where.fail(f"expected a list of obstacles, got {_describe(value)}")
    return value


# --------------------------------------------------------------------------------------------
# Obstacle parsing
# --------------------------------------------------------------------------------------------


def _angle(data: Mapping[str, object], key: str, where: _Where) -> float:
    """Optional angle ``key`` (degrees in YAML) in radians; 0 when absent."""
    return math.radians(_finite(data[key], where.key(key))) if key in data else 0.0


def _parse_circle(data: Mapping[str, object], where: _Where, oid: str) -> Obstacle:
    """A :class:`Circle` from its YAML mapping."""
    return Circle(
        id=oid,
        center=_numbers(data["center"], where.key("center")),
        radius=_finite(data["radius"], where.key("radius")),
    )


def _parse_sphere(data: Mapping[str, object], where: _Where, oid: str) -> Obstacle:
    """A :class:`Sphere` from its YAML mapping."""
    return Sphere(
        id=oid,
        center=_numbers(data["center"], where.key("center")),
        radius=_finite(data["radius"], where.key("radius")),
    )


def _parse_box(data: Mapping[str, object], where: _Where, oid: str) -> Obstacle:
    """A :class:`Box` from its YAML mapping, angles converted to radians."""
    return Box(
        id=oid,
        center=_numbers(data["center"], where.key("center")),
        size=_numbers(data["size"], where.key("size")),
        yaw=_angle(data, "yaw_deg", where),
        pitch=_angle(data, "pitch_deg", where),
        roll=_angle(data, "roll_deg", where),
    )


def _parse_polygon(data: Mapping[str, object], where: _Where, oid: str) -> Obstacle:
    """A :class:`Polygon` from its YAML mapping; a repeated closing vertex is dropped."""
    at = where.key("vertices")
    raw = data["vertices"]
    if not isinstance(raw, list):
        at.fail(f"expected a list of [x, y] vertices, got {_describe(raw)}")
    vertices = tuple(_numbers(v, at.index(i)) for i, v in enumerate(raw))
    if len(vertices) > 3 and vertices[0] == vertices[-1]:
        vertices = vertices[:-1]
    return Polygon(id=oid, vertices=vertices)


@dataclass(frozen=True)
class _ShapeSyntax:
    """Keys and parser of one obstacle ``type``."""

    required: tuple[str, ...]
    optional: tuple[str, ...]
    parse: Callable[[Mapping[str, object], _Where, str], Obstacle]


_SHAPES: Mapping[str, _ShapeSyntax] = MappingProxyType(
    {
        "box": _ShapeSyntax(("center", "size"), ("yaw_deg", "pitch_deg", "roll_deg"), _parse_box),
        "circle": _ShapeSyntax(("center", "radius"), (), _parse_circle),
        "polygon": _ShapeSyntax(("vertices",), (), _parse_polygon),
        "sphere": _ShapeSyntax(("center", "radius"), (), _parse_sphere),
    }
)

_ALL_SHAPE_KEYS = tuple(sorted({k for s in _SHAPES.values() for k in s.required + s.optional}))


def _parse_motion(value: object, where: _Where) -> Motion:
    """An obstacle's ``motion`` mapping: ``{velocity: [...]}`` or ``{waypoints: [[t, ...]]}``.

    Structure and numbers only; lengths, times and the first waypoint are checked by
    :func:`validate_map`.
    """
    data = _mapping(value, where, "a mapping like {velocity: [...]} or {waypoints: [...]}")
    _check_keys(data, (), _MOTION_KEYS, where)
    if len(data) != 1:
        where.fail("expected exactly one of the keys velocity or waypoints")
    if "velocity" in data:
        return ConstantVelocity(velocity=_numbers(data["velocity"], where.key("velocity")))
    at = where.key("waypoints")
    raw = data["waypoints"]
    if not isinstance(raw, list):
        at.fail(f"expected a list of [t, x, y] waypoints, got {_describe(raw)}")
    if len(raw) > MAX_WAYPOINTS:
        at.fail(f"expected at most {MAX_WAYPOINTS} waypoints, got {len(raw)}")
    rows = [_numbers(w, at.index(i)) for i, w in enumerate(raw)]
    for i, w in enumerate(rows):
        if not w:
            at.index(i).fail("expected [t, x, y] (3-D: [t, x, y, z]), got an empty list")
    return Waypoints(times=tuple(w[0] for w in rows), points=tuple(w[1:] for w in rows))


def _parse_obstacle(
    value: object, where: _Where, default_id: str, may_move: bool = False
) -> tuple[Obstacle, Motion | None]:
    """One obstacle from its YAML mapping.

    Parameters
    ----------
    value : object
        The YAML item, a mapping with a ``type`` key.
    where : _Where
        Its location, e.g. ``obstacles[2]``.
    default_id : str
        Id used when the item has none.

    may_move : bool
        Whether a ``motion`` key is allowed (unplanned obstacles only).

    Returns
    -------
    obstacle : Obstacle
        The shape, not yet validated (see :func:`validate_map`).
    motion : Motion or None
        Its ``motion``, if any.
    """
    data = _mapping(value, where, "a mapping with a 'type' key")
    if "motion" in data and not may_move:
        where.key("motion").fail(
            "only unplanned obstacles may move (the planner's map is static);"
            " list the obstacle under 'unplanned'"
        )
    if "type" not in data:
        _check_keys(data, (), _OBSTACLE_COMMON + _ALL_SHAPE_KEYS, where)
        where.fail(f"missing required key 'type' (one of {', '.join(sorted(_SHAPES))})")
    kind = data["type"]
    if not isinstance(kind, str):
        where.key("type").fail(f"expected an obstacle type name, got {_describe(kind)}")
    syntax = _SHAPES.get(kind)
    if syntax is None:
        where.key("type").fail(unknown_name_message("obstacle type", kind, sorted(_SHAPES)))
    extra = ("id", "motion") if may_move else ("id",)
    _check_keys(data, ("type", *syntax.required), (*extra, *syntax.optional), where)
    oid = _nonempty_str(data["id"], where.key("id")) if "id" in data else default_id
    motion = _parse_motion(data["motion"], where.key("motion")) if "motion" in data else None
    return syntax.parse(data, where, oid), motion


def _parse_obstacles(
    value: object, where: _Where, prefix: str, may_move: bool = False
) -> tuple[tuple[Obstacle, ...], dict[str, Motion]]:
    """An obstacle list and the motions in it; items without an id get ``f"{prefix}-{i}"``."""
    items = _list_of_obstacles(value, where)
    obstacles: list[Obstacle] = []
    motions: dict[str, Motion] = {}
    for i, item in enumerate(items):
        ob, motion = _parse_obstacle(item, where.index(i), f"{prefix}-{i}", may_move)
        obstacles.append(ob)
        if motion is not None:
            motions[ob.id] = motion  # a duplicate id is reported by validate_map
    return tuple(obstacles), motions


# --------------------------------------------------------------------------------------------
# Top-level parsing
# --------------------------------------------------------------------------------------------


def _default_name(source: str) -> str:
    """The file stem of ``source``, or ``"unnamed"`` for ``"<memory>"``-like sources."""
    if source.startswith("<") and source.endswith(">"):
        return "unnamed"
    return Path(source).stem or "unnamed"


def _parse_grid_key(value: object, where: _Where, count: int) -> list[Obstacle]:
    """The ``grid`` key of a navstack map: ``file.yaml`` or ``{file: ..., unknown: occupied}``
    (a ``map_server`` YAML, relative to the map file); its obstacle cells as static boxes."""
    if isinstance(value, str):
        value = {"file": value}
    spec = _mapping(value, where, "a map_server YAML file name, or {file: ..., unknown: ...}")
    _check_keys(spec, ("file",), ("unknown",), where)
    name = _nonempty_str(spec["file"], where.key("file"))
    unknown = spec.get("unknown", "occupied")
    if unknown not in ("occupied", "free"):
        where.key("unknown").fail(f"expected occupied or free, got {_describe(unknown)}")
    path = Path(name)
    if not path.is_absolute():
        path = Path(os.path.dirname(where.source) or ".") / path
    data, source = read_map_document(path)
    if not is_grid_document(data):
        where.key("file").fail(f"{name}: not a map_server YAML (it needs image and resolution)")
    grid = grid_from_document(data, source, unknown_occupied=unknown == "occupied")
    return _grid_obstacles(grid, where, count)


def parse_map(data: object, source: str = "<memory>") -> MapSpec:
    """Build and validate a map from already-parsed YAML data.

    Parameters
    ----------
    data : object
        The result of ``yaml.safe_load`` on a map file: a mapping with the keys described in
        ``maps/README.md``. Lengths are in metres, angles in degrees.
    source : str, optional
        Name of the file the data came from, used in error messages and as the default map
        name (its stem).

    Returns
    -------
    MapSpec
        The validated map, angles in radians.

    Raises
    ------
    MapError
        If anything is missing, of the wrong type or meaningless; the message names the
        field path, e.g. ``obstacles[2].radius``.
    """
    root = _Where(source)
    if data is None:
        root.fail("the map is empty")
    top = _mapping(data, root, f"a mapping with the keys {', '.join(_TOP_REQUIRED)}")
    _check_keys(top, _TOP_REQUIRED, _TOP_OPTIONAL, root)

    name = _nonempty_str(top["name"], root.key("name")) if "name" in top else None
    dim = _dimension(top["dimension"], root.key("dimension"))

    at_bounds = root.key("bounds")
    bounds = _mapping(top["bounds"], at_bounds, "a mapping like {low: [...], high: [...]}")
    _check_keys(bounds, ("low", "high"), (), at_bounds)

    at_start = root.key("start")
    start = _mapping(top["start"], at_start, "a mapping like {position: [...], heading_deg: 0}")
    _check_keys(start, ("position",), ("heading_deg",), at_start)
    heading = _angle(start, "heading_deg", at_start)

    count = sum(len(v) for v in (top.get("obstacles"), top.get("unplanned")) if isinstance(v, list))
    if count > MAX_OBSTACLES:
        root.key("obstacles").fail(
            f"{count} obstacles (static and unplanned): at most {MAX_OBSTACLES} per map"
        )
    static, _ = _parse_obstacles(top.get("obstacles"), root.key("obstacles"), "obstacle")
    if "grid" in top:
        if dim != 2:
            root.key("grid").fail(f"an occupancy grid is 2-D; this map is {dim}-D")
        static = static + tuple(_parse_grid_key(top["grid"], root.key("grid"), count))
    unplanned, motion = _parse_obstacles(
        top.get("unplanned"), root.key("unplanned"), "unplanned", may_move=True
    )
    spec = MapSpec(
        name=name if name is not None else _default_name(source),
        dim=dim,
        bounds_low=_numbers(bounds["low"], at_bounds.key("low")),
        bounds_high=_numbers(bounds["high"], at_bounds.key("high")),
        robot_radius=_finite(top["robot_radius"], root.key("robot_radius")),
        start=_numbers(start["position"], at_start.key("position")),
        start_heading=heading,
        goal=_numbers(top["goal"], root.key("goal")),
        obstacles=static,
        unplanned=unplanned,
        source=source,
        motion=motion,
    )
    validate_map(spec)
    return spec


def _read_text(source: str) -> str:
    """The contents of file ``source`` as text; any failure is a :class:`MapError`."""
    where = _Where(source)
    try:
        return Path(source).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        where.fail("file not found")
    except IsADirectoryError:
        where.fail("is a directory, not a map file")
    except PermissionError:
        where.fail("permission denied")
    except UnicodeDecodeError as exc:
        where.fail(f"not a UTF-8 text file (invalid byte at offset {exc.start})")
    except (OSError, ValueError) as exc:
        where.fail(f"cannot read the file: {exc}")


def _yaml_error_message(exc: Exception, text: str) -> str:
    """A one-line description of an exception raised by ``yaml.safe_load`` on ``text``."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        mark = exc.problem_mark
        message = f"YAML syntax error at line {mark.line + 1}, column {mark.column + 1}: "
        message += exc.problem or "invalid YAML"
        context = exc.context_mark
        if exc.context and context is not None and context.line != mark.line:
            message += f" ({exc.context} at line {context.line + 1}, column {context.column + 1})"
        return message
    if isinstance(exc, yaml.reader.ReaderError):
        line = text.count("\n", 0, max(exc.position, 0)) + 1
        return f"YAML syntax error at line {line}: {exc.reason} (character {exc.character!r})"
    if isinstance(exc, RecursionError):
        return "YAML syntax error: the document is nested too deeply"
    return f"invalid YAML value: {_clip(str(exc))}"


_LIBYAML_TOO_DEEP = "exceeded maximum nesting depth"
"""LibYAML's ``problem`` for a document nested deeper than its limit."""


def _parse_yaml(text: str, source: str) -> object:
    """``yaml.safe_load(text)`` refusing duplicate keys; any failure is a :class:`MapError`.

    LibYAML's loader (when PyYAML has it) reads large maps about ten times faster; a document
    it rejects is read again by the pure-Python loader, whose error message is reported. A
    document nested deeper than LibYAML's limit (1,000 levels) is not: the pure-Python scanner
    takes time quadratic in the depth to reach its RecursionError (1.3 s for 5,000 brackets,
    15 s with a recursion limit of 10,000), so that error is reported at once, as the same
    "nested too deeply".
    """
    try:
        return load_yaml(text)
    except DuplicateKeyError as exc:
        _Where(source).fail(str(exc))
    except yaml.MarkedYAMLError as exc:
        if exc.problem == _LIBYAML_TOO_DEEP:
            _Where(source).fail(_yaml_error_message(RecursionError(), text))
    except Exception:  # reported below, with the pure-Python loader's message
        pass
    try:
        return load_yaml(text, fast=False)
    except DuplicateKeyError as exc:
        _Where(source).fail(str(exc))
    except Exception as exc:  # PyYAML also raises ValueError, RecursionError... on bad input
        _Where(source).fail(_yaml_error_message(exc, text))


BUNDLED_MAPS = Path(__file__).resolve().parents[2] / "maps"
"""The repository's ``maps/`` folder (its maps load by name: ``load_map("fig3_1")``)."""


def bundled_map_path(name: str) -> str:
    """``name`` itself, or the bundled map it names when no such file exists: ``"fig3_1"``
    or ``"liveness/hole_10"`` (no ``.yaml``) is ``maps/fig3_1.yaml`` from any directory."""
    if Path(name).suffix or Path(name).exists():
        return name
    candidate = BUNDLED_MAPS / f"{name}.yaml"
    return str(candidate) if candidate.is_file() else name


def read_map_document(path: str | os.PathLike[str]) -> tuple[object, str]:
    """Read and parse a YAML map file (a navstack map or a ``map_server`` grid).

    Returns
    -------
    data : object
        The parsed document (not None).
    source : str
        ``path`` as a string.

    Raises
    ------
    MapError
        Missing, unreadable, too large, empty, or not YAML.
    """
    source = bundled_map_path(os.fspath(path))
    try:
        size = os.stat(source).st_size
    except OSError:
        size = 0  # _read_text reports the problem
    if size > MAX_MAP_BYTES and Path(source).is_file():
        _Where(source).fail(
            f"the file is {size / 2**20:.1f} MiB: at most {MAX_MAP_BYTES // 2**20} MiB per map "
            f"(and {MAX_OBSTACLES} obstacles)"
        )
    text = _read_text(source)
    data = _parse_yaml(text, source)
    if data is None:
        _Where(source).fail("the file is empty (no YAML document)")
    return data, source


def load_map(path: str | os.PathLike[str]) -> MapSpec:
    """Read, parse and validate a YAML map file.

    Parameters
    ----------
    path : str or os.PathLike
        The map file (format: ``maps/README.md``), or the name of a bundled map without
        ``.yaml`` (``"fig3_1"``: :func:`bundled_map_path`). Lengths in metres, angles in
        degrees.

    Returns
    -------
    MapSpec
        The validated map, angles in radians; ``name`` defaults to the file stem and
        ``source`` is the file read.

    Raises
    ------
    MapError
        For any problem: missing or unreadable file, YAML syntax error (with its line),
        empty file, wrong structure or an impossible map; an occupancy grid
        (``map_server`` YAML), which has no start or goal (:func:`load_grid_map`). No other
        exception escapes for bad file content.
    """
    data, source = read_map_document(path)
    if is_grid_document(data):
        _Where(source).fail(
            "an occupancy grid (ROS map_server YAML) has no start or goal: give them "
            "(navstack run/plan/check --start x,y --goal x,y [--radius r], or load_grid_map)"
        )
    return parse_map(data, source=source)


DEFAULT_GRID_RADIUS = 0.25
"""Robot radius r on an occupancy grid when none is given, m."""


def load_grid_map(
    path: str | os.PathLike[str],
    *,
    start: Sequence[float],
    goal: Sequence[float],
    robot_radius: float = DEFAULT_GRID_RADIUS,
    start_heading: float = 0.0,
    unknown_occupied: bool = True,
) -> MapSpec:
    """A validated 2-D map from a ROS ``map_server`` YAML and its image.

    The occupied (and, by default, unknown) cells become static boxes
    (:mod:`navstack.world.grid`); the bounds are the grid's extent.

    Parameters
    ----------
    path : str or os.PathLike
        The ``map_server`` YAML.
    start, goal : sequence of float, shape (2,)
        Start and goal, m.
    robot_radius : float
        Avoidance radius r, m.
    start_heading : float
        Start heading, rad.
    unknown_occupied : bool
        Whether unknown cells are obstacles.

    Returns
    -------
    MapSpec

    Raises
    ------
    MapError
        A bad grid file or image, too many boxes, or a start or goal the map's checks refuse.
    """
    data, source = read_map_document(path)
    if not is_grid_document(data):
        _Where(source).fail("not an occupancy grid (a map_server YAML has image and resolution)")
    grid = grid_from_document(data, source, unknown_occupied=unknown_occupied)
    boxes = _grid_obstacles(grid, _Where(source))
    (x0, y0), (x1, y1) = grid.bounds()
    spec = MapSpec(
        name=_default_name(source),
        dim=2,
        bounds_low=(x0, y0),
        bounds_high=(x1, y1),
        robot_radius=robot_radius,
        start=tuple(float(v) for v in start),
        start_heading=start_heading,
        goal=tuple(float(v) for v in goal),
        obstacles=tuple(boxes),
        source=source,
    )
    validate_map(spec)
    return spec


def _grid_obstacles(grid: OccupancyGrid, where: _Where, count: int = 0) -> list[Obstacle]:
    """The grid's boxes, refused when they and the map's ``count`` other obstacles exceed
    :data:`MAX_OBSTACLES`."""
    boxes = grid_boxes(grid)
    if count + len(boxes) > MAX_OBSTACLES:
        others = f"{count} obstacles and " if count else ""
        where.fail(
            f"{others}the grid's occupied cells make {len(boxes)} boxes: at most "
            f"{MAX_OBSTACLES} per map (use a coarser resolution)"
        )
    return list(boxes)


# --------------------------------------------------------------------------------------------
# Semantic validation
# --------------------------------------------------------------------------------------------


def _shape_name(obstacle: Obstacle) -> str:
    """The YAML ``type`` of an obstacle."""
    names: dict[type, str] = {Circle: "circle", Sphere: "sphere", Polygon: "polygon", Box: "box"}
    return names[type(obstacle)]


def _check_bounds(spec: MapSpec, dim: int, where: _Where) -> tuple[Vec, Vec]:
    """Validated ``(low, high)`` bounds, m."""
    low = _point(spec.bounds_low, dim, where.key("low"))
    high = _point(spec.bounds_high, dim, where.key("high"))
    for axis, (lo, hi) in enumerate(zip(low, high, strict=True)):
        if lo >= hi:
            where.fail(
                f"low must be below high on every axis, got low[{axis}] = {_fmt(lo)}"
                f" >= high[{axis}] = {_fmt(hi)}"
            )
    return low, high


def _check_polygon(poly: Polygon, where: _Where) -> None:
    """A 2-D polygon must have >= 3 distinct vertices, no repeats, area, and be simple."""
    at = where.key("vertices")
    if not isinstance(poly.vertices, Sequence):
        at.fail(f"expected a list of [x, y] vertices, got {_describe(poly.vertices)}")
    vertices = [_point(v, 2, at.index(i)) for i, v in enumerate(poly.vertices)]
    distinct = set(vertices)
    if len(distinct) < 3:
        at.fail(f"expected at least 3 distinct vertices, got {len(distinct)}")
    if len(distinct) < len(vertices):
        first = next(v for i, v in enumerate(vertices) if v in vertices[:i])
        at.fail(f"vertex {_fmt_point(first)} appears more than once")
    if MultiPoint(vertices).convex_hull.area <= 0.0:
        at.fail("the polygon has zero area (all vertices lie on one line)")
    if not LinearRing(vertices).is_simple or not ShapelyPolygon(vertices).is_valid:
        reason = explain_validity(ShapelyPolygon(vertices))
        at.fail(f"the polygon is not simple: its edges cross ({reason})")


def _check_box(box: Box, dim: int, where: _Where) -> None:
    """Centre and sizes of a box, and no pitch or roll in 2-D."""
    _point(box.center, dim, where.key("center"))
    size = _point(box.size, dim, where.key("size"))
    for i, s in enumerate(size):
        _positive(s, where.key("size").index(i))
    for key, angle in (("yaw_deg", box.yaw), ("pitch_deg", box.pitch), ("roll_deg", box.roll)):
        value = _finite(angle, where.key(key))
        if dim == 2 and key != "yaw_deg" and value != 0.0:
            where.key(key).fail("a 2-D box can only be rotated by yaw_deg")


def _check_obstacle(obstacle: object, dim: int, where: _Where) -> Obstacle:
    """Validate one obstacle against the map dimension; returns it typed."""
    if not isinstance(obstacle, Circle | Sphere | Polygon | Box):
        where.fail(f"expected a Circle, Sphere, Polygon or Box, got {_describe(obstacle)}")
    _nonempty_str(obstacle.id, where.key("id"))
    kind = _shape_name(obstacle)
    if isinstance(obstacle, Circle | Polygon) and dim != 2:
        where.fail(f"{kind!r} is a 2-D shape but the map is {dim}-D")
    if isinstance(obstacle, Sphere) and dim != 3:
        where.fail(f"{kind!r} is a 3-D shape but the map is {dim}-D")
    if isinstance(obstacle, Circle | Sphere):
        _point(obstacle.center, dim, where.key("center"))
        _positive(obstacle.radius, where.key("radius"))
    elif isinstance(obstacle, Polygon):
        _check_polygon(obstacle, where)
    else:
        _check_box(obstacle, dim, where)
    return obstacle


def _check_obstacle_list(value: object, key: str, dim: int, root: _Where) -> list[Obstacle]:
    """Validate ``spec.obstacles`` or ``spec.unplanned``."""
    where = root.key(key)
    if not isinstance(value, Sequence) or isinstance(value, str):
        where.fail(f"expected a list of obstacles, got {_describe(value)}")
    return [_check_obstacle(o, dim, where.index(i)) for i, o in enumerate(value)]


def _check_unique_ids(lists: Sequence[tuple[str, Sequence[Obstacle]]], root: _Where) -> None:
    """Obstacle ids must be unique across the static and unplanned lists."""
    seen: dict[str, str] = {}
    for key, obstacles in lists:
        for i, obstacle in enumerate(obstacles):
            where = root.key(key).index(i)
            if obstacle.id in seen:
                where.key("id").fail(
                    f"duplicate id {obstacle.id!r} (already used by {seen[obstacle.id]})"
                )
            seen[obstacle.id] = where.path


def _signed_distance(point: Vec, obstacle: Obstacle) -> float:
    """Distance from ``point`` to the surface of ``obstacle``, m; ``<= 0`` inside.

    Circles and spheres are exact; 2-D polygons and boxes use shapely (0 inside); 3-D boxes
    use the exact signed distance in the box frame.
    """
    if isinstance(obstacle, Circle | Sphere):
        return math.dist(point, obstacle.center) - obstacle.radius
    if isinstance(obstacle, Box) and len(point) == 3:
        with np.errstate(over="ignore", invalid="ignore"):  # absurd but finite coordinates
            offset = np.asarray(point, dtype=np.float64) - np.asarray(obstacle.center)
            q = np.abs(obstacle.rotation().T @ offset) - np.asarray(obstacle.size) / 2.0
            outside = math.hypot(*np.maximum(q, 0.0).tolist())
            return outside + min(float(np.max(q)), 0.0)
    ring = obstacle.corners_2d() if isinstance(obstacle, Box) else obstacle.vertices
    shape = ShapelyPolygon(ring)
    pt = Point(point[0], point[1])
    if shape.covers(pt):
        return -float(shape.exterior.distance(pt))
    return float(shape.distance(pt))


def _fmt_bounds(low: Vec, high: Vec) -> str:
    """Bounds as ``[-2, 12] x [-2, 12]``."""
    return " x ".join(f"[{_fmt(lo)}, {_fmt(hi)}]" for lo, hi in zip(low, high, strict=True))


def _check_placement(
    point: Vec,
    spec_bounds: tuple[Vec, Vec],
    robot_radius: float,
    obstacles: Sequence[Obstacle],
    where: _Where,
) -> None:
    """``point`` must lie in the bounds and keep ``robot_radius`` from every obstacle."""
    low, high = spec_bounds
    if any(not lo <= x <= hi for x, lo, hi in zip(point, low, high, strict=True)):
        where.fail(f"{_fmt_point(point)} is outside the bounds {_fmt_bounds(low, high)}")
    if not obstacles:
        return
    distance, worst = min(
        ((_signed_distance(point, o), o) for o in obstacles), key=lambda pair: pair[0]
    )
    if distance <= 0.0:
        where.fail(f"{_fmt_point(point)} is inside obstacle {worst.id!r}")
    if distance < robot_radius - _CLEARANCE_TOL:
        where.fail(
            f"{_fmt_point(point)} is {_fmt_distance(distance, robot_radius)} m from obstacle"
            f" {worst.id!r}, inside the avoidance radius robot_radius = {_fmt(robot_radius)}"
        )


def validate_map(spec: MapSpec) -> None:
    """Check that a map makes sense; :func:`parse_map` calls it, and so can map builders.

    Checks, in order: name, dimension (2 or 3), bounds (``low < high``), robot radius
    (``> 0``, and ``2 r`` no wider than the narrowest side of the bounds), start, heading
    and goal (finite, of length ``dim``), every obstacle (shape allowed in this dimension,
    positive radius and sizes, simple polygons with at least 3 distinct vertices and
    non-zero area, no pitch or roll in 2-D), unique ids across ``obstacles`` and
    ``unplanned``, and finally that start and goal lie inside the bounds with a clearance of
    at least ``robot_radius`` from every obstacle, static and unplanned (moving ones where
    they stand at ``t = 0``). Motions belong to unplanned obstacles only: a velocity has
    ``dim`` numbers; waypoints (at most :data:`~navstack.world.motion.MAX_WAYPOINTS`, at
    least 2) have ``1 + dim`` numbers, strictly increasing times from 0, and the first one at
    the obstacle's anchor (the centre, or a polygon's first vertex); no speed above
    :data:`~navstack.world.motion.MAX_SPEED` (1e4 m/s). Obstacles need not
    lie inside the bounds. Every number must lie within ±:data:`MAX_MAGNITUDE` (1e6 m or
    degrees).

    Parameters
    ----------
    spec : MapSpec
        The map (lengths in metres, angles in radians).

    Raises
    ------
    MapError
        On the first problem found; the field path uses the YAML key names
        (``start.position``, ``obstacles[1].size[0]``, ``start.heading_deg``...).
    """
    root = _Where(spec.source if isinstance(spec.source, str) else "<memory>")
    _nonempty_str(spec.name, root.key("name"))
    dim = _dimension(spec.dim, root.key("dimension"))
    bounds = _check_bounds(spec, dim, root.key("bounds"))
    robot_radius = _positive(spec.robot_radius, root.key("robot_radius"))
    extent = min(hi - lo for lo, hi in zip(*bounds, strict=True))
    if 2.0 * robot_radius > extent:
        root.key("robot_radius").fail(
            f"the robot (2 r = {_fmt(2.0 * robot_radius)} m) does not fit in the bounds,"
            f" whose narrowest side is {_fmt(extent)} m"
        )
    start = _point(spec.start, dim, root.key("start").key("position"))
    _finite(spec.start_heading, root.key("start").key("heading_deg"))
    goal = _point(spec.goal, dim, root.key("goal"))
    static = _check_obstacle_list(spec.obstacles, "obstacles", dim, root)
    unplanned = _check_obstacle_list(spec.unplanned, "unplanned", dim, root)
    _check_unique_ids((("obstacles", static), ("unplanned", unplanned)), root)
    _check_motions(spec.motion, unplanned, static, dim, root)
    everything = static + unplanned
    _check_placement(start, bounds, robot_radius, everything, root.key("start").key("position"))
    _check_placement(goal, bounds, robot_radius, everything, root.key("goal"))


def _fmt_speed(speed: float) -> str:
    """A speed above :data:`MAX_SPEED` with enough digits to show that it is above."""
    for digits in range(6, 18):
        text = f"{speed:.{digits}g}"
        if float(text) > MAX_SPEED:
            return text
    return repr(speed)


def _anchor(obstacle: Obstacle) -> Vec:
    """The point a motion's waypoints place: the centre, or a polygon's first vertex."""
    if isinstance(obstacle, Polygon):
        return tuple(obstacle.vertices[0])
    return tuple(obstacle.center)


def _check_motion(motion: object, obstacle: Obstacle, dim: int, where: _Where) -> None:
    """One obstacle's motion (see :func:`validate_map`)."""
    if isinstance(motion, ConstantVelocity):
        _point(motion.velocity, dim, where.key("velocity"))
        speed = math.hypot(*motion.velocity)
        if speed > MAX_SPEED:
            where.key("velocity").fail(
                f"the speed {_fmt_speed(speed)} m/s exceeds {_fmt(MAX_SPEED)} m/s"
            )
        return
    if not isinstance(motion, Waypoints):
        where.fail(f"expected a ConstantVelocity or Waypoints, got {_describe(motion)}")
    at = where.key("waypoints")
    if not isinstance(motion.times, Sequence) or not isinstance(motion.points, Sequence):
        at.fail("expected sequences of times and points")
    n = len(motion.times)
    if len(motion.points) != n:
        at.fail(f"expected as many times as points, got {n} and {len(motion.points)}")
    if n < 2:
        at.fail(f"expected at least 2 waypoints (a single one does not move), got {n}")
    if n > MAX_WAYPOINTS:
        at.fail(f"expected at most {MAX_WAYPOINTS} waypoints, got {n}")
    prev = -math.inf
    for i, (t, q) in enumerate(zip(motion.times, motion.points, strict=True)):
        row = at.index(i)
        if not isinstance(q, Sequence) or len(q) != dim:
            size = len(q) if isinstance(q, Sequence) else 0
            row.fail(
                f"expected {dim + 1} numbers [t, {'x, y, z' if dim == 3 else 'x, y'}],"
                f" got {1 + size}"
            )
        tt = _finite(t, row.index(0))
        for j, x in enumerate(q):
            _finite(x, row.index(j + 1))
        if i == 0 and tt != 0.0:
            row.index(0).fail(f"the first waypoint must be at t = 0, got {_fmt(tt)}")
        if tt <= prev:
            row.index(0).fail(f"times must increase strictly, got {_fmt(tt)} after {_fmt(prev)}")
        if i > 0:
            speed = math.dist(q, motion.points[i - 1]) / (tt - prev)
            if speed > MAX_SPEED:
                row.fail(
                    f"reaching it takes {_fmt_speed(speed)} m/s, faster than {_fmt(MAX_SPEED)} m/s"
                )
        prev = tt
    anchor = _anchor(obstacle)
    first = motion.points[0]
    if any(
        abs(a - b) > _WAYPOINT_TOL * max(1.0, abs(a)) for a, b in zip(anchor, first, strict=True)
    ):
        what = "first vertex" if isinstance(obstacle, Polygon) else "center"
        at.index(0).fail(
            f"the first waypoint {_fmt_point(first)} must be the obstacle's {what}"
            f" {_fmt_point(anchor)}"
        )


def _check_motions(
    motions: object,
    unplanned: Sequence[Obstacle],
    static: Sequence[Obstacle],
    dim: int,
    root: _Where,
) -> None:
    """Every motion belongs to an unplanned obstacle and is well-formed."""
    if not isinstance(motions, Mapping):
        root.key("motion").fail(f"expected a mapping of obstacle ids, got {_describe(motions)}")
    index = {o.id: i for i, o in enumerate(unplanned)}
    planned = {o.id: i for i, o in enumerate(static)}
    for oid, motion in motions.items():
        if oid in planned:
            root.key("obstacles").index(planned[oid]).key("motion").fail(
                "only unplanned obstacles may move (the planner's map is static);"
                " list the obstacle under 'unplanned'"
            )
        if oid not in index:
            root.key("motion").fail(f"motion for an unknown obstacle id {_clip(repr(oid))}")
        i = index[oid]
        _check_motion(motion, unplanned[i], dim, root.key("unplanned").index(i).key("motion"))
