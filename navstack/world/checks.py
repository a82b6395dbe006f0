"""Numeric checks at the library's entry points, before FCL or OMPL see a number.

A NaN or a 1e300 coordinate handed to FCL can crash the process while the broad phase is
built (a segfault, not an exception), and a NaN clearance compares false with every bound, so
it would look safe. :class:`~navstack.world.fcl_world.World` and the planner therefore check
every coordinate they are given: finite and within ±:data:`MAX_MAGNITUDE` (the bound map files
already obey), radii and sizes above zero.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

from navstack.errors import MapError
from navstack.world.motion import ConstantVelocity, Motion, Waypoints
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere

MAX_MAGNITUDE = 1e6
"""Largest absolute coordinate, size or angle accepted, m or rad (the map files' bound)."""

MAX_SHOWN = 60
"""Longest id or value shown in a message, characters."""


def shown(value: object) -> str:
    """``repr(value)``, cut to :data:`MAX_SHOWN` characters."""
    text = repr(value)
    return text if len(text) <= MAX_SHOWN else text[: MAX_SHOWN - 3] + "..."


def check_number(value: object, source: str, field: str, *, positive: bool = False) -> float:
    """``value`` as a float, finite, within ±:data:`MAX_MAGNITUDE` (and > 0 if ``positive``).

    Raises
    ------
    MapError
        ``source: field: expected ...``.
    """
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        raise MapError(source, field, f"expected a number, got {shown(value)}") from None
    if not math.isfinite(x) or abs(x) > MAX_MAGNITUDE:
        raise MapError(
            source, field, f"expected a finite number between -1e6 and 1e6, got {shown(value)}"
        )
    if positive and x <= 0.0:
        raise MapError(source, field, f"expected a number > 0, got {shown(value)}")
    return x


def check_point(values: object, dim: int | None, source: str, field: str) -> tuple[float, ...]:
    """A point of ``dim`` coordinates (any length if None), each checked by
    :func:`check_number`."""
    if not isinstance(values, Sequence) or isinstance(values, str):
        raise MapError(source, field, f"expected a list of numbers, got {shown(values)}")
    if dim is not None and len(values) != dim:
        raise MapError(source, field, f"expected {dim} numbers, got {len(values)}")
    return tuple(check_number(v, source, f"{field}[{i}]") for i, v in enumerate(values))


def check_obstacle(ob: Obstacle, dim: int, source: str, field: str) -> None:
    """Every number of one obstacle: finite, within range; radii and sizes > 0."""
    if isinstance(ob, Circle | Sphere):
        check_point(ob.center, dim, source, f"{field}.center")
        check_number(ob.radius, source, f"{field}.radius", positive=True)
    elif isinstance(ob, Box):
        check_point(ob.center, dim, source, f"{field}.center")
        size = check_point(ob.size, dim, source, f"{field}.size")
        if min(size) <= 0.0:
            raise MapError(source, f"{field}.size", f"expected sizes > 0, got {size}")
        for key in ("yaw", "pitch", "roll"):
            check_number(getattr(ob, key), source, f"{field}.{key}")
    elif isinstance(ob, Polygon):
        if len(ob.vertices) < 3:
            raise MapError(source, f"{field}.vertices", "expected at least 3 vertices")
        for i, v in enumerate(ob.vertices):
            check_point(v, 2, source, f"{field}.vertices[{i}]")


def check_motion(motion: Motion, source: str, field: str) -> None:
    """The numbers of one obstacle motion (velocity, or waypoint times and points)."""
    if isinstance(motion, ConstantVelocity):
        check_point(motion.velocity, None, source, f"{field}.velocity")
    elif isinstance(motion, Waypoints):
        check_point(motion.times, None, source, f"{field}.times")
        for i, p in enumerate(motion.points):
            check_point(p, None, source, f"{field}.points[{i}]")


def check_world(
    obstacles: Iterable[Obstacle],
    dim: int,
    bounds: Iterable[Sequence[float] | None],
    motions: Mapping[str, Motion] | None,
    source: str = "<memory>",
) -> None:
    """The inputs of a :class:`~navstack.world.fcl_world.World`, checked before FCL sees them.

    Parameters
    ----------
    obstacles : iterable of Obstacle
        The obstacles (lengths in m, angles in rad).
    dim : int
        2 or 3.
    bounds : iterable of (sequence of float or None)
        ``(low, high)``, m; None for no bounds.
    motions : mapping of str to Motion or None
        Obstacle motions by id.
    source : str
        Where the inputs came from (a map file), for the message.

    Raises
    ------
    MapError
        The first non-finite, out-of-range or non-positive number, naming the obstacle id.
    """
    for name, b in zip(("bounds.low", "bounds.high"), bounds, strict=True):
        if b is not None:
            check_point(b, dim, source, name)
    for ob in obstacles:
        check_obstacle(ob, dim, source, f"obstacle {shown(getattr(ob, 'id', '?'))}")
    for oid, motion in (motions or {}).items():
        check_motion(motion, source, f"motion of {shown(oid)}")
