"""Start, goal and robot radius given on the command line instead of by the map file.

``--start x,y[,heading_deg]`` (2-D) or ``x,y,z`` (3-D), ``--goal x,y[,z]`` and ``--radius r``
replace the map's; the result is validated exactly as a map file is
(:func:`~navstack.world.mapfile.validate_map`), and an error names the option that caused it.
"""

from __future__ import annotations

import math
from dataclasses import replace

from navstack.errors import MapError
from navstack.world.mapfile import validate_map
from navstack.world.spec import MapSpec

_FIELDS = {"start.position": "--start", "start.heading_deg": "--start", "goal": "--goal"}


def _numbers(option: str, text: str) -> list[float]:
    parts = [p.strip() for p in text.split(",")]
    out: list[float] = []
    for p in parts:
        try:
            v = float(p)
        except ValueError:
            raise MapError(f"{option} {text}", "", f"{p!r} is not a number") from None
        if not math.isfinite(v):
            raise MapError(f"{option} {text}", "", f"{p!r} is not a finite number")
        out.append(v)
    return out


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
        ``"x,y"`` or ``"x,y,heading_deg"`` on a 2-D map (the heading in degrees, as in map
        files; the map's heading when omitted), ``"x,y,z"`` on a 3-D map, m.
    goal : str, optional
        ``"x,y"`` (2-D) or ``"x,y,z"`` (3-D), m.
    radius : float, optional
        The avoidance radius r, m.

    Returns
    -------
    MapSpec
        The map with the overrides (unchanged when none is given).

    Raises
    ------
    MapError
        A value that does not parse, has the wrong number of coordinates, or fails the map's
        own checks (outside the bounds, inside an obstacle or its avoidance radius, ...); the
        message names the option.
    """
    if start is None and goal is None and radius is None:
        return spec
    dim = spec.dim
    changes: dict[str, object] = {}
    if start is not None:
        xs = _numbers("--start", start)
        allowed = (2, 3) if dim == 2 else (3,)
        if len(xs) not in allowed:
            form = "x,y or x,y,heading_deg" if dim == 2 else "x,y,z"
            raise MapError(f"--start {start}", "", f"a {dim}-D map takes {form}")
        changes["start"] = tuple(xs[:dim])
        if dim == 2 and len(xs) == 3:
            changes["start_heading"] = math.radians(xs[2])
    if goal is not None:
        xs = _numbers("--goal", goal)
        if len(xs) != dim:
            form = "x,y" if dim == 2 else "x,y,z"
            raise MapError(f"--goal {goal}", "", f"a {dim}-D map takes {form}")
        changes["goal"] = tuple(xs)
    if radius is not None:
        changes["robot_radius"] = float(radius)
    out = replace(spec, **changes)  # type: ignore[arg-type]
    try:
        validate_map(out)
    except MapError as err:
        option = _FIELDS.get(err.field, "--radius" if err.field == "robot_radius" else "")
        given = {"--start": start, "--goal": goal, "--radius": radius}.get(option)
        if given is None:  # the map itself, or an override that made another field invalid
            options = ", ".join(
                f"{k} {v}"
                for k, v in (("--start", start), ("--goal", goal), ("--radius", radius))
                if v is not None
            )
            raise MapError(err.source, err.field, f"{err.message} (with {options})") from None
        raise MapError(f"{option} {given}", "", err.message) from None
    return out
