"""Start, goal and robot radius given on the command line instead of by the map file.

``--start x,y[,heading_deg]`` (2-D) or ``x,y,z`` (3-D), ``--goal x,y[,z]`` and ``--radius r``
replace the map's (and give an occupancy grid, which has none, its start and goal); the result
is validated exactly as a map file is (:func:`~navstack.world.mapfile.validate_map`), and an
error names the option that caused it.
"""

from __future__ import annotations

import math
import os
from dataclasses import replace

from navstack.errors import MapError
from navstack.world.grid import is_grid_document
from navstack.world.mapfile import (
    DEFAULT_GRID_RADIUS,
    load_grid_map,
    parse_map,
    read_map_document,
    validate_map,
)
from navstack.world.spec import MapSpec

_FIELDS = {"start.position": "--start", "start.heading_deg": "--start", "goal": "--goal"}


def _numbers(option: str, text: str) -> list[float]:
    out: list[float] = []
    for p in (p.strip() for p in text.split(",")):
        try:
            v = float(p)
        except ValueError:
            raise MapError(f"{option} {text}", "", f"{p!r} is not a number") from None
        if not math.isfinite(v):
            raise MapError(f"{option} {text}", "", f"{p!r} is not a finite number")
        out.append(v)
    return out


def parse_start(text: str, dim: int) -> tuple[tuple[float, ...], float | None]:
    """``--start``: the position (shape (dim,), m) and the heading (rad; None if not given).

    A 2-D map takes ``x,y`` or ``x,y,heading_deg``, a 3-D map ``x,y,z``.
    """
    xs = _numbers("--start", text)
    if len(xs) not in ((2, 3) if dim == 2 else (3,)):
        form = "x,y or x,y,heading_deg" if dim == 2 else "x,y,z"
        raise MapError(f"--start {text}", "", f"a {dim}-D map takes {form}")
    heading = math.radians(xs[2]) if dim == 2 and len(xs) == 3 else None
    return tuple(xs[:dim]), heading


def parse_goal(text: str, dim: int) -> tuple[float, ...]:
    """``--goal``: ``x,y`` (2-D) or ``x,y,z`` (3-D), m."""
    xs = _numbers("--goal", text)
    if len(xs) != dim:
        raise MapError(
            f"--goal {text}", "", f"a {dim}-D map takes {'x,y' if dim == 2 else 'x,y,z'}"
        )
    return tuple(xs)


def _relabel(err: MapError, start: str | None, goal: str | None, radius: float | None) -> MapError:
    """A map check's error, named by the option that caused it."""
    option = _FIELDS.get(err.field, "--radius" if err.field == "robot_radius" else "")
    given = {"--start": start, "--goal": goal, "--radius": radius}.get(option)
    if given is None:  # the map itself, or an override that made another field invalid
        used = [(k, v) for k, v in (("--start", start), ("--goal", goal), ("--radius", radius))]
        options = ", ".join(f"{k} {v}" for k, v in used if v is not None)
        return MapError(err.source, err.field, f"{err.message} (with {options})")
    return MapError(f"{option} {given}", "", err.message)


def with_overrides(
    spec: MapSpec,
    *,
    start: str | None = None,
    goal: str | None = None,
    radius: float | None = None,
) -> MapSpec:
    """``spec`` with its start, goal or robot radius replaced, validated as a map.

    Parameters
    ----------
    spec : MapSpec
        The map as loaded.
    start : str, optional
        See :func:`parse_start` (the map's heading is kept when none is given).
    goal : str, optional
        See :func:`parse_goal`.
    radius : float, optional
        The avoidance radius r, m.

    Returns
    -------
    MapSpec
        The map with the overrides (``spec`` itself when none is given).

    Raises
    ------
    MapError
        A value that does not parse, has the wrong number of coordinates, or fails the map's
        own checks (outside the bounds, inside an obstacle or its avoidance radius, ...); the
        message names the option.
    """
    if start is None and goal is None and radius is None:
        return spec
    changes: dict[str, object] = {}
    if start is not None:
        changes["start"], heading = parse_start(start, spec.dim)
        if heading is not None:
            changes["start_heading"] = heading
    if goal is not None:
        changes["goal"] = parse_goal(goal, spec.dim)
    if radius is not None:
        changes["robot_radius"] = float(radius)
    out = replace(spec, **changes)  # type: ignore[arg-type]
    try:
        validate_map(out)
    except MapError as err:
        raise _relabel(err, start, goal, radius) from None
    return out


def load_with_overrides(
    path: str | os.PathLike[str],
    *,
    start: str | None = None,
    goal: str | None = None,
    radius: float | None = None,
) -> MapSpec:
    """Load a navstack map or a ``map_server`` occupancy grid, with the options applied.

    A grid has no start or goal: both options are then required, and ``radius`` defaults to
    :data:`~navstack.world.mapfile.DEFAULT_GRID_RADIUS`.

    Raises
    ------
    MapError
        As :func:`~navstack.world.mapfile.load_map` and :func:`with_overrides`.
    """
    data, source = read_map_document(path)
    if not is_grid_document(data):
        return with_overrides(parse_map(data, source=source), start=start, goal=goal, radius=radius)
    if start is None or goal is None:
        raise MapError(
            source,
            "",
            "an occupancy grid (ROS map_server YAML) has no start or goal: give --start x,y "
            f"and --goal x,y (and --radius, default {DEFAULT_GRID_RADIUS:g} m)",
        )
    position, heading = parse_start(start, 2)
    target = parse_goal(goal, 2)
    try:
        return load_grid_map(
            source,
            start=position,
            goal=target,
            robot_radius=DEFAULT_GRID_RADIUS if radius is None else float(radius),
            start_heading=0.0 if heading is None else heading,
        )
    except MapError as err:
        if err.field in _FIELDS or err.field == "robot_radius":
            raise _relabel(err, start, goal, radius) from None
        raise
