"""Random obstacle fields for a 2-D map: circles with a minimum gap, placed by rejection.

A field is drawn from a ``numpy.random.Generator`` (the caller's, e.g. a Monte Carlo trial's),
so the same generator state gives the same field. Every pair of placed circles, every circle
and the map's bounds, and every circle and the given static obstacles are at least ``gap``
apart (surface to surface), and no circle comes within ``keep_clear`` of the given points (a
start and a goal). With ``gap >= 2 r`` for a robot of radius r, the discs grown by r stay
disjoint and clear of the bounds, so every free point of the field is reachable with
clearance >= r (the static obstacles aside).

Placement is sequential rejection sampling on a uniform grid of cell ``2 r_max + gap``
(only the 3 x 3 neighbouring cells are tested), so a field of thousands of circles costs
O(count x attempts) distance tests, not O(count² x attempts).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from navstack.errors import ConfigError
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Circle, Obstacle, Polygon

RadiusDraw = Callable[[np.random.Generator], float]

SHAPES = ("circle", "box", "polygon")
"""Shapes a field may hold; a box or polygon of "radius" R lies inside the circle of radius R
about its centre, so every gap holds for it as for that circle."""


@dataclass(frozen=True, kw_only=True)
class CircleField:
    """How a random field of circles is drawn.

    Attributes
    ----------
    count : int
        Number of circles (>= 0).
    radius_max : float
        Largest radius :attr:`radius` may draw, m (> 0; sets the grid's cell).
    gap : float
        Least surface-to-surface distance between circles, to the bounds and to the static
        obstacles, m (>= 0).
    keep_clear : float
        Least distance from a circle's surface to each kept-clear point, m (>= 0).
    attempts : int
        Centres drawn per circle before giving up (>= 1).
    prefix : str
        Obstacle ids are ``f"{prefix}{k}"``.
    shapes : tuple of str
        Shapes drawn (uniformly) for each placed obstacle, from :data:`SHAPES`; a box gets a
        random aspect and yaw, a polygon 3-7 vertices at random angles on its circle
        (convex). With circles only (the default) no shape draws are made.
    """

    count: int
    radius_max: float
    gap: float
    keep_clear: float = 1.0
    attempts: int = 1000
    prefix: str = "field-"
    shapes: tuple[str, ...] = ("circle",)

    def __post_init__(self) -> None:
        if not self.shapes or any(k not in SHAPES for k in self.shapes):
            raise ConfigError(
                f"field shapes must be some of {', '.join(SHAPES)}, got {self.shapes}"
            )
        if self.count < 0:
            raise ConfigError(f"field count must be >= 0, got {self.count}")
        if not (math.isfinite(self.radius_max) and self.radius_max > 0):
            raise ConfigError(f"field radius_max must be > 0 m, got {self.radius_max}")
        for n in ("gap", "keep_clear"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"field {n} must be >= 0 m, got {v}")
        if self.attempts < 1:
            raise ConfigError(f"field attempts must be >= 1, got {self.attempts}")


def _shape(
    config: CircleField, k: int, center: tuple[float, float], rad: float, rng: np.random.Generator
) -> Obstacle:
    """The k-th obstacle, of a shape drawn from ``config.shapes``, inside the circle."""
    oid = f"{config.prefix}{k}"
    kind = config.shapes[0] if len(config.shapes) == 1 else str(rng.choice(config.shapes))
    if kind == "circle":
        return Circle(id=oid, center=center, radius=rad)
    if kind == "box":
        a = float(rng.uniform(0.15, 0.85)) * math.pi / 2  # aspect: the diagonal's angle
        yaw = float(rng.uniform(-math.pi, math.pi))
        return Box(
            id=oid, center=center, size=(2 * rad * math.cos(a), 2 * rad * math.sin(a)), yaw=yaw
        )
    n = int(rng.integers(3, 8))
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    verts = tuple((center[0] + rad * math.cos(t), center[1] + rad * math.sin(t)) for t in angles)
    return Polygon(id=oid, vertices=verts)


def circle_field(
    config: CircleField,
    radius: RadiusDraw,
    low: Sequence[float],
    high: Sequence[float],
    rng: np.random.Generator,
    *,
    clear_of: Sequence[Sequence[float]] = (),
    static: World | None = None,
) -> list[Obstacle]:
    """Draw a field of circles (or other shapes) (see the module docstring for what it guarantees).

    Parameters
    ----------
    config : CircleField
        Count, gap, clearances, attempts.
    radius : callable
        ``radius(rng)`` draws one circle's radius, m (in ``(0, config.radius_max]``).
    low, high : sequence of float, shape (2,)
        The map's bounds, m.
    rng : numpy.random.Generator
        Source of every draw: per circle, its radius, then centres until one fits.
    clear_of : sequence of points, shape (k, 2)
        Points no circle may come within ``config.keep_clear`` of (start, goal), m.
    static : World, optional
        Obstacles already in the map; circles keep ``config.gap`` from them.

    Returns
    -------
    list of Obstacle
        ``config.count`` obstacles (circles unless ``config.shapes`` says otherwise), ids
        ``prefix0`` ... in placement order.

    Raises
    ------
    ValueError
        When a circle finds no place in ``config.attempts`` draws (the field is too dense),
        or a drawn radius is outside ``(0, radius_max]``.
    """
    gap, rmax = config.gap, config.radius_max
    cell = 2.0 * rmax + gap
    lo = (float(low[0]), float(low[1]))
    hi = (float(high[0]), float(high[1]))
    grid: dict[tuple[int, int], list[tuple[float, float, float]]] = {}
    points = [(float(q[0]), float(q[1])) for q in clear_of]
    placed: list[Obstacle] = []
    for k in range(config.count):
        rad = float(radius(rng))
        if not (0.0 < rad <= rmax):
            raise ValueError(f"field radius {rad:g} m outside (0, {rmax:g}]")
        edge = rad + gap
        if hi[0] - lo[0] <= 2 * edge or hi[1] - lo[1] <= 2 * edge:
            raise ValueError(f"bounds too small for a circle of radius {rad:g} m and gap {gap:g}")
        for _ in range(config.attempts):
            x = float(rng.uniform(lo[0] + edge, hi[0] - edge))
            y = float(rng.uniform(lo[1] + edge, hi[1] - edge))
            if any(math.hypot(x - q[0], y - q[1]) < rad + config.keep_clear for q in points):
                continue
            i, j = math.floor(x / cell), math.floor(y / cell)
            if any(
                math.hypot(x - cx, y - cy) < rad + cr + gap
                for di in (-1, 0, 1)
                for dj in (-1, 0, 1)
                for cx, cy, cr in grid.get((i + di, j + dj), ())
            ):
                continue
            if static is not None and not static.is_valid((x, y), edge):
                continue
            grid.setdefault((i, j), []).append((x, y, rad))
            placed.append(_shape(config, k, (x, y), rad, rng))
            break
        else:
            raise ValueError(
                f"could not place field circle {k} (radius {rad:g} m, gap {gap:g} m) "
                f"in {config.attempts} attempts"
            )
    return placed
