"""Which obstacles can matter: an FCL range query with a conservative horizon.

:class:`QuadObstacleSensor` holds the avoidance region of every obstacle of a 3-D world and,
for a robot position and a horizon, returns the regions of the obstacles whose surface lies
within the horizon (``World.within``: FCL's broad phase behind a neighbour list, exact
distances from the compiled kernels) with their
clearance (and, for a moving obstacle, its exact velocity and its region where it stands at
the world's current time). The horizon is rounded up to a ladder of ``step`` metres so the
world reuses a few probe objects instead of building one per tick.

:attr:`QuadObstacleSensor.table` holds every region as the kernels read them
(:class:`RegionTable`) and :attr:`QuadObstacleSensor.piece_obstacle` each piece's row in it:
the compiled tick (:mod:`~navstack.robots.quad.tick_kernel`) senses on them without a
:class:`Candidate` per obstacle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from navstack.robots.quad.geometry import Region, make_region
from navstack.robots.quad.search_kernel import R_SIZE, shifted_params
from navstack.world.fcl_world import World


class ShiftedRegion(Region):
    """The avoidance region of a moving obstacle: its map-position region translated by
    ``offset`` (m, shape (3,)), where the obstacle stands at the time of sensing (the
    kernels' shifted parameters, :func:`~navstack.robots.quad.search_kernel.shifted_params`)."""

    def __init__(self, base: Region, offset: np.ndarray) -> None:
        self.base = base
        self.offset = offset
        self.obstacle_id = base.obstacle_id
        self.params = shifted_params(base.params, np.asarray(offset, dtype=np.float64))
        self.samples = base.samples


@dataclass(frozen=True, eq=False)
class RegionTable:
    """Every obstacle's avoidance region as the controller's kernels read them, one row per
    obstacle of the world (in ``World.obstacles`` order).

    Attributes
    ----------
    names : tuple of str
        Obstacle ids, shape (n,).
    params : ndarray, shape (n, R_SIZE)
        Region parameters (:mod:`~navstack.robots.quad.search_kernel`).
    samples : ndarray, shape (S, 3)
        Every region's precomputed coarse samples one after another, m.
    starts, counts : ndarray of int64, shape (n,)
        Each region's first row in ``samples`` and its number of rows.
    """

    names: tuple[str, ...]
    params: NDArray[np.float64]
    samples: NDArray[np.float64]
    starts: NDArray[np.int64]
    counts: NDArray[np.int64]


def region_table(regions: Sequence[Region]) -> RegionTable:
    """The :class:`RegionTable` of ``regions``, in order."""
    n = len(regions)
    counts = np.array([len(r.samples) for r in regions], dtype=np.int64)
    starts = np.zeros(n, dtype=np.int64)
    if n > 1:
        np.cumsum(counts[:-1], out=starts[1:])
    parts = [np.asarray(r.samples, dtype=np.float64).reshape(-1, 3) for r in regions]
    samples = np.ascontiguousarray(np.concatenate(parts)) if n else np.zeros((0, 3))
    params = np.ascontiguousarray(
        np.stack([r.params for r in regions]) if n else np.zeros((0, R_SIZE)), dtype=np.float64
    )
    return RegionTable(tuple(r.obstacle_id for r in regions), params, samples, starts, counts)


_ZERO3 = np.zeros(3)
_ZERO3.flags.writeable = False


@dataclass(frozen=True, slots=True)
class Candidate:
    """An obstacle within the horizon.

    Attributes
    ----------
    region : Region
        Its avoidance region (the obstacle grown by r).
    clearance : float
        Distance from ``origin`` to the obstacle surface, m (``World.within``).
    origin : ndarray, shape (3,)
        Where the robot was when sensed, m (bounds at other points use
        ``clearance - ||q - origin||``).
    velocity : ndarray, shape (3,)
        The obstacle's exact velocity at the time of sensing, m/s (zeros: static).
    moving : bool
        Whether the obstacle moves (then ``region`` stands where it is when sensed).
    obstacle_id : str
        Id of the obstacle (``""`` when unknown).
    """

    region: Region
    clearance: float
    origin: np.ndarray
    velocity: np.ndarray = field(default_factory=lambda: _ZERO3)  # shared, read-only
    moving: bool = False
    obstacle_id: str = ""


class QuadObstacleSensor:
    """Range queries over a 3-D world's obstacles (static and unplanned alike).

    Parameters
    ----------
    world : World
        A 3-D world of spheres and boxes (``World.from_map(spec, include_unplanned=True)``).
    r : float
        Avoidance radius, m.
    step : float
        Horizon rounding, m.
    """

    def __init__(self, world: World, r: float, step: float = 0.5) -> None:
        if world.dim != 3:
            raise ValueError("the quad-rotor sensor needs a 3-D world")
        self.world = world
        self.r = r
        self.step = step
        self.regions = {ob.id: make_region(ob, r) for ob in world.obstacles}
        self.table = region_table([self.regions[ob.id] for ob in world.obstacles])
        index = {ob.id: i for i, ob in enumerate(world.obstacles)}
        n = world.num_pieces
        self.piece_obstacle = np.array(
            [index[world.piece_key(i)[0]] for i in range(n)], dtype=np.int64
        )
        """Row of :attr:`table` of each piece of the world's piece table."""

    def sense(self, position: Sequence[float] | np.ndarray, horizon: float) -> list[Candidate]:
        """Obstacles whose surface is within ``horizon`` (m) of ``position`` (shape (3,), m)."""
        h = self.step * math.ceil(max(horizon, self.step) / self.step)
        origin = np.asarray(position, dtype=float)
        found = self.world.within((float(origin[0]), float(origin[1]), float(origin[2])), h)
        seen: dict[str, Candidate] = {}
        world = self.world
        for c in found:  # sorted by distance: keep each obstacle's nearest piece
            oid = c.obstacle_id
            if oid in seen:
                continue
            if oid in world.motions:
                off = np.asarray(world.offset(oid), dtype=float)
                region: Region = ShiftedRegion(self.regions[oid], off)
                vel = np.asarray(world.velocity(oid), dtype=float)
                seen[oid] = Candidate(region, c.distance, origin, vel, True, oid)
            else:
                seen[oid] = Candidate(self.regions[oid], c.distance, origin, obstacle_id=oid)
        return list(seen.values())

    @property
    def max_speed(self) -> float:
        """Largest speed of any obstacle of the world, m/s (0: all static)."""
        return self.world.max_speed

    def set_time(self, t: float) -> None:
        """Put the world's moving obstacles where they stand at time ``t`` (s)."""
        self.world.set_time(t)

    def clearance(self, position: np.ndarray) -> float:
        """True distance from ``position`` to the nearest obstacle surface, m (inf if none)."""
        return self.world.clearance_distance(position)
