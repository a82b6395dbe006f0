"""The unicycle switch's extension to moving obstacles: detections advanced by their closing
speed.

The thesis's switch (2.4) and avoidance law (2.6)-(2.9) assume static obstacles. A detection
of a convex piece at ``q`` (distance ``d``, outward normal ``n = (p - q) / d`` toward the
robot) puts the whole piece in the half-plane ``{x : n · (x - q) <= 0}``. If the piece
translates at constant velocity ``v_o``, its closing speed is ``c = n · v_o`` and over the
next ``T`` seconds it stays inside the half-plane advanced by ``max(c, 0) T`` along ``n``.
:func:`advance` replaces each moving detection by that advanced half-plane's point,

    q' = q + max(c, 0) T n,      d' = d - max(c, 0) T,

so the unchanged switch and avoidance law react to where the obstacle can be ``T`` seconds
ahead along the line of sight: they start avoiding ``c T`` earlier and steer round the
inflated region. ``T`` (``SharedControllerConfig.closing_horizon``) is the time the robot needs
to turn away and clear the obstacle's path: 2 s by default, the time to turn by π at the
default ω limit of π rad/s plus about the time to move ``r + hysteresis`` sideways at the
saturation law's cruising speed (measured on a head-on obstacle at 1 m/s, 3 m sensing range,
3 seeds: T = 1 s and 1.5 s entered the region by 0.15 m and 0.04 m, T = 2 s and 3 s kept
0.12 m and 0.14 m clear). A static or receding detection is returned unchanged (the same
object), so maps without motion behave bit for bit as before.

What it guarantees and what not. The safety certificate stays the discrete-time guard
(:func:`~navstack.robots.unicycle.guard.guard_speed`), which sees the *true* detections and accounts
for each obstacle's closing speed over the tick exactly (the tangent half-plane moves with the
piece). That certificate holds whenever the guard's admissible interval is non-empty, which
needs the robot to be able to recede at the closing speed: ``ν_max n · h(θ) >= c - κ h_i + e``.
Advancing the detections makes that the usual case (the robot is already heading away when the
obstacle arrives) but proves nothing: an obstacle closing faster than ``ν_max``, one detected
too late (the sensing range must cover the closing speed times the time to turn and clear:
head-on at 1.3 m/s against a 3 m range entered the region by 2-6 cm for every T tried), one
that comes at the robot's side while it cannot turn in time, or one whose velocity changes
within ``T`` (timed waypoints) can still enter the region; the run records it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel
from navstack.robots.unicycle.guard import detection_arrays
from navstack.sensors.range_sensor import Detection

MIN_DISTANCE = 1e-3
"""Smallest advanced distance, m: a detection whose half-plane would pass the robot within
``T`` is kept just in front of it (the robot then sees itself inside the avoidance region)."""


def closing_speed(p: Sequence[float], det: Detection) -> float:
    """``n · v_o``: how fast the detected piece approaches the robot at ``p``, m/s (negative:
    receding)."""
    v = det.velocity
    return float(
        _closing(float(p[0]), float(p[1]), det.point[0], det.point[1], det.distance, v[0], v[1])
    )


@kernel
def _closing(px: float, py: float, qx: float, qy: float, d: float, vx: float, vy: float) -> float:
    """``n · v_o`` for the detection at ``(qx, qy)`` at distance ``d`` (0 for ``d <= 0``), m/s."""
    if d <= 0.0:
        return 0.0
    return ((px - qx) * vx + (py - qy) * vy) / d


@kernel
def advance_kernel(
    px: float,
    py: float,
    points: NDArray[np.float64],
    distances: NDArray[np.float64],
    velocities: NDArray[np.float64],
    horizon: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64], bool]:
    """:func:`advance` on arrays.

    Parameters
    ----------
    px, py : float
        Robot position, m.
    points : ndarray, shape (n, 2)
        Detected closest points, m, nearest first.
    distances : ndarray, shape (n,)
        Their distances, m.
    velocities : ndarray, shape (n, 2)
        Their pieces' velocities, m/s.
    horizon : float
        ``T``, s (>= 0).

    Returns
    -------
    points, distances : ndarray, shapes (n, 2) and (n,)
        The advanced detections, sorted by advanced distance (stable); the inputs themselves
        when nothing approaches.
    order : ndarray of int64, shape (n,)
        Row of the input each output row came from.
    changed : bool
        Whether any detection was advanced.
    """
    n = distances.shape[0]
    order = np.arange(n)
    if horizon <= 0.0:
        return points, distances, order, False
    out_p = points.copy()
    out_d = distances.copy()
    changed = False
    for i in range(n):
        vx, vy = velocities[i, 0], velocities[i, 1]
        if not (vx or vy):
            continue
        d = distances[i]
        c = _closing(px, py, points[i, 0], points[i, 1], d, vx, vy)
        if c <= 0.0:
            continue
        d_new = max(d - c * horizon, MIN_DISTANCE)
        f = (d - d_new) / d
        out_p[i, 0] = points[i, 0] + f * (px - points[i, 0])
        out_p[i, 1] = points[i, 1] + f * (py - points[i, 1])
        out_d[i] = d_new
        changed = True
    if not changed:
        return points, distances, order, False
    order = np.argsort(out_d, kind="mergesort")  # stable, as list.sort
    return out_p[order], out_d[order], order, True


def advance(
    p: Sequence[float], detections: Sequence[Detection], horizon: float
) -> Sequence[Detection]:
    """Each approaching detection moved to its half-plane ``horizon`` s ahead (module doc).

    Parameters
    ----------
    p : sequence of float, shape (2,)
        Robot position, m.
    detections : sequence of Detection
        The sensor's detections (with exact velocities), nearest first.
    horizon : float
        ``T``, s (>= 0).

    Returns
    -------
    sequence of Detection
        ``detections`` itself when no detection approaches (static maps); otherwise a new
        tuple, sorted by the advanced distance.
    """
    if horizon <= 0.0 or not any(d.velocity[0] or d.velocity[1] for d in detections):
        return detections
    points, distances, velocities = detection_arrays(detections)
    q, d, order, changed = advance_kernel(
        float(p[0]), float(p[1]), points, distances, velocities, float(horizon)
    )
    if not changed:
        return detections
    return tuple(
        detections[int(j)]._replace(point=(float(q[i, 0]), float(q[i, 1])), distance=float(d[i]))
        if d[i] != distances[int(j)] or q[i, 0] != points[int(j), 0] or q[i, 1] != points[int(j), 1]
        else detections[int(j)]
        for i, j in enumerate(order)
    )


def check_horizon(horizon: float) -> bool:
    """Whether ``horizon`` is a valid ``closing_horizon`` (finite, >= 0 s)."""
    return math.isfinite(horizon) and horizon >= 0.0
