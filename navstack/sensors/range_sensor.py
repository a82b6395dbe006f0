"""Omnidirectional range sensor over the world's range query (``World.within``: FCL's broad
phase behind a neighbour list, exact distances from the compiled kernels)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.kernels.jit import kernel
from navstack.kernels.scalar import dist_rows
from navstack.world.fcl_world import Clearance, World


class Detection(NamedTuple):
    """One sensed obstacle piece.

    Attributes
    ----------
    point : tuple of float, shape (dim,)
        Measured closest point on the obstacle surface, world frame, m (``p_o`` of (2.2)).
    distance : float
        Measured distance from the robot centre to ``point``, m (``d_o``).
    obstacle_id : str
        Id of the obstacle.
    piece : int
        Convex piece index within the obstacle.
    velocity : tuple of float, shape (dim,)
        Velocity of the obstacle at the time of sensing, m/s: exact (no noise, no
        estimation; the world's own motion), zeros for a static obstacle. Defaults to 2-D
        zeros for detections built by hand.
    """

    point: tuple[float, ...]
    distance: float
    obstacle_id: str
    piece: int
    velocity: tuple[float, ...] = (0.0, 0.0)


class SensorReading(NamedTuple):
    """What one call of :meth:`RangeSensor.sense` returns.

    Attributes
    ----------
    detections : tuple of Detection
        What the controller may see, nearest first.
    exact : tuple of Clearance
        Noiseless values of the same pieces, for metrics only.
    """

    detections: tuple[Detection, ...]
    exact: tuple[Clearance, ...]


@dataclass(frozen=True, kw_only=True)
class RangeSensorConfig:
    """Range sensor settings.

    Attributes
    ----------
    range : float
        Sensing range, m (> 0): obstacle pieces whose surface is within it are detected.
    noise_bound : float
        Bound on the measurement error of each closest point, m (>= 0): the measured point
        is the true one plus a vector drawn uniformly from the disc (ball in 3-D) of this
        radius. 0 gives exact measurements.
    """

    range: float = 3.0
    noise_bound: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.range) and self.range > 0):
            raise ConfigError(f"sensor range must be a positive number of metres, got {self.range}")
        if not (math.isfinite(self.noise_bound) and self.noise_bound >= 0):
            raise ConfigError(f"sensor noise_bound must be >= 0 m, got {self.noise_bound}")


class RangeSensor:
    """Detects every obstacle piece within range through ``World.within``.

    Parameters
    ----------
    config : RangeSensorConfig
        Range and noise.
    """

    def __init__(self, config: RangeSensorConfig | None = None) -> None:
        self.config = config or RangeSensorConfig()

    def sense(
        self, world: World, position: tuple[float, ...], rng: np.random.Generator | None = None
    ) -> SensorReading:
        """Detect the obstacles around ``position``.

        Parameters
        ----------
        world : World
            The world the robot moves in (static and unplanned obstacles).
        position : tuple of float, shape (dim,)
            Robot centre, m.
        rng : numpy.random.Generator, optional
            Source of measurement noise; required when ``noise_bound > 0``.

        Returns
        -------
        SensorReading
            Detections (noisy points and distances, exact velocities) and the exact values,
            nearest first, for the obstacles where they stand at the world's current time
            (``World.set_time``).
        """
        exact = tuple(world.within(position, self.config.range))
        eta = self.config.noise_bound
        moving = world.has_motion
        if eta == 0.0 or not exact:
            if moving:
                dets = tuple(
                    Detection(c.point, c.distance, c.obstacle_id, c.piece, _vel(world, c))
                    for c in exact
                )
            else:
                dets = tuple(Detection(c.point, c.distance, c.obstacle_id, c.piece) for c in exact)
            return SensorReading(dets, exact)
        if rng is None:
            raise ConfigError("a noisy sensor needs a numpy.random.Generator")
        dim = len(position)
        points = np.array([c.point for c in exact], dtype=float)
        noisy = np.empty_like(points)
        dist = np.empty(len(exact))
        here = np.asarray(position, dtype=float)
        noisy_points(rng, points, here, float(eta), 1.0 / dim, noisy, dist)
        out = []
        for j in np.argsort(dist, kind="stable"):  # nearest first, ties in range order
            c = exact[int(j)]
            pt = tuple(noisy[j].tolist())
            if moving:
                out.append(Detection(pt, float(dist[j]), c.obstacle_id, c.piece, _vel(world, c)))
            else:
                out.append(Detection(pt, float(dist[j]), c.obstacle_id, c.piece))
        return SensorReading(tuple(out), exact)


@kernel
def noisy_points(
    rng: np.random.Generator,
    exact: NDArray[np.float64],
    p: NDArray[np.float64],
    eta: float,
    inv_dim: float,
    out: NDArray[np.float64],
    dist: NDArray[np.float64],
) -> None:
    """The sensor's measurement model: each exact closest point plus a vector drawn uniformly
    from the ball of radius ``eta`` (``dim`` normals for its direction, then one uniform for
    its radius, ``u ** (1 / dim)``).

    Parameters
    ----------
    rng : numpy.random.Generator
        The run's generator (numba draws the same numbers as NumPy and advances it alike).
    exact : ndarray, shape (m, dim)
        Exact closest points, m.
    p : ndarray, shape (>= dim,)
        Robot centre, m.
    eta : float
        Noise bound, m.
    inv_dim : float
        ``1 / dim`` (passed in, so that ``u ** inv_dim`` is the C library's ``pow`` as in
        CPython, not a square root the compiler would substitute for a constant 0.5).
    out : ndarray, shape (m, dim)
        The measured points, m.
    dist : ndarray, shape (m,)
        Their distances from ``p``, m (``math.dist``, bit for bit).
    """
    m, dim = exact.shape
    v = np.empty(dim)
    for j in range(m):
        s = 0.0
        for a in range(dim):
            v[a] = rng.normal()
        for a in range(dim):
            s += v[a] * v[a]
        scale = eta * rng.uniform() ** inv_dim / max(math.sqrt(s), 1e-300)
        for a in range(dim):
            out[j, a] = exact[j, a] + v[a] * scale
        dist[j] = dist_rows(out[j], p, dim)


def _vel(world: World, c: Clearance) -> tuple[float, ...]:
    """The exact velocity of the obstacle of ``c`` at the world's time, m/s."""
    return world.velocity(c.obstacle_id)
