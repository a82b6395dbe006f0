"""The obstacle's slice in the component view of Fig 6.1: what the thesis plots against each
position component.

Ch. 6.1 on Fig 6.1: "the obstacle is plotted as the points corresponding to a slice of the
obstacle in the current plane at the robot's position in time. This component view shows
that the avoidance region is maintained at all time." Read here as: for component ``i`` at
time ``t``, the line through the robot's position ``p(t)`` parallel to axis ``i`` cuts the
obstacle in one interval ``[lo_i(t), hi_i(t)]`` (a convex obstacle; empty when the line
misses it). The robot is outside the obstacle exactly when ``p_i(t)`` is outside that
interval, and outside a sphere's avoidance region exactly when ``p_i(t)`` is outside the
slice of the sphere grown by ``r``; so the component plot shows the avoidance region kept,
as the thesis says. Pure geometry on arrays; the figure is
:func:`navstack.robots.quad.figures.quad_position_figure`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navstack.world.shapes import Box, Sphere

F64 = NDArray[np.float64]


def sphere_slice(sphere: Sphere, positions: F64, axis: int, grow: float = 0.0) -> tuple[F64, F64]:
    """The slice along ``axis`` of ``sphere`` (radius grown by ``grow``) through each position.

    Parameters
    ----------
    sphere : Sphere
        The obstacle.
    positions : ndarray, shape (n, 3)
        Robot positions, m.
    axis : int
        0, 1 or 2 (x, y, z).
    grow : float
        Added to the radius, m (``r`` gives the avoidance region's slice).

    Returns
    -------
    (ndarray, ndarray), each shape (n,)
        Lower and upper ends of the slice, m; NaN where the line misses the sphere.
    """
    _check_axis(axis, positions)
    c = np.asarray(sphere.center, dtype=np.float64)
    others = [k for k in range(3) if k != axis]
    off2 = np.sum((positions[:, others] - c[others]) ** 2, axis=1)
    half2 = (sphere.radius + grow) ** 2 - off2
    half = np.sqrt(np.where(half2 >= 0.0, half2, np.nan))
    return c[axis] - half, c[axis] + half


def box_slice(box: Box, positions: F64, axis: int) -> tuple[F64, F64]:
    """The slice along ``axis`` of a (rotated) 3-D box through each position (slab method).

    Parameters
    ----------
    box : Box
        A 3-D box: centre, size and rotation ``Rz(yaw) Ry(pitch) Rx(roll)``.
    positions : ndarray, shape (n, 3)
        Robot positions, m.
    axis : int
        0, 1 or 2 (x, y, z).

    Returns
    -------
    (ndarray, ndarray), each shape (n,)
        Lower and upper ends of the slice, m; NaN where the line misses the box.
    """
    _check_axis(axis, positions)
    if box.dim != 3:
        raise ValueError(f"box_slice: box {box.id!r} is {box.dim}-D, expected 3-D")
    rot = box.rotation()
    half = 0.5 * np.asarray(box.size, dtype=np.float64)
    # the line p + s e_axis in the box frame: q + s d
    q = (positions - np.asarray(box.center, dtype=np.float64)) @ rot  # rows: R^T (p - c)
    d = rot[axis, :]  # R^T e_axis
    lo = np.full(positions.shape[0], -np.inf)
    hi = np.full(positions.shape[0], np.inf)
    for j in range(3):
        if abs(d[j]) < 1e-12:  # parallel to this slab: inside it or no cut at all
            outside = np.abs(q[:, j]) > half[j]
            lo[outside], hi[outside] = np.inf, -np.inf
            continue
        s1, s2 = (-half[j] - q[:, j]) / d[j], (half[j] - q[:, j]) / d[j]
        lo = np.maximum(lo, np.minimum(s1, s2))
        hi = np.minimum(hi, np.maximum(s1, s2))
    miss = lo > hi
    p = positions[:, axis]
    return np.where(miss, np.nan, p + lo), np.where(miss, np.nan, p + hi)


def _check_axis(axis: int, positions: F64) -> None:
    if axis not in (0, 1, 2):
        raise ValueError(f"slice: axis must be 0, 1 or 2, got {axis}")
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"slice: positions must have shape (n, 3), got {positions.shape}")
