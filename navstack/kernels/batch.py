"""Distances from one point to a list of candidate pieces of a piece table (compiled)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.distance import box_2d, box_3d, circle_2d, ring_2d, sphere_3d
from navstack.kernels.jit import kernel
from navstack.kernels.pieces import BOX_2D, BOX_3D, CIRCLE_2D, RING_2D, SPHERE_3D
from navstack.kernels.scalar import norm3


@kernel
def piece_distance(
    q: NDArray[np.float64],
    i: int,
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
) -> tuple[float, float, float, float]:
    """Signed distance from ``q`` (shape (3,), m; z ignored in 2-D) to piece ``i`` where it
    stands (its map position plus ``offset[i]``) and the nearest surface point, m."""
    qx, qy, qz = q[0] - offset[i, 0], q[1] - offset[i, 1], q[2] - offset[i, 2]
    k = kind[i]
    p = param[i]
    if k == CIRCLE_2D:
        d, x, y, z = circle_2d(qx, qy, p[0], p[1], p[2])
    elif k == BOX_2D:
        d, x, y, z = box_2d(qx, qy, p[0], p[1], p[2], p[3], p[4], p[5])
    elif k == RING_2D:
        d, x, y, z = ring_2d(qx, qy, verts, ring[i])
    elif k == SPHERE_3D:
        d, x, y, z = sphere_3d(qx, qy, qz, p[0], p[1], p[2], p[3])
    elif k == BOX_3D:
        d, x, y, z = box_3d(qx, qy, qz, p)
    else:
        d, x, y, z = np.nan, np.nan, np.nan, np.nan
    return d, x + offset[i, 0], y + offset[i, 1], z + offset[i, 2]


@kernel
def distances(
    q: NDArray[np.float64],
    idx: NDArray[np.int64],
    n: int,
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
    out_d: NDArray[np.float64],
    out_pt: NDArray[np.float64],
) -> None:
    """Fill ``out_d[:n]`` (m) and ``out_pt[:n]`` (shape (n, 3), m) with the signed distance
    from ``q`` (shape (3,), m) to each piece ``idx[:n]`` and its nearest surface point
    (:func:`piece_distance`). An unknown kind code gives NaN."""
    for j in range(n):
        d, x, y, z = piece_distance(q, idx[j], kind, param, ring, verts, offset)
        out_d[j] = d
        out_pt[j, 0] = x
        out_pt[j, 1] = y
        out_pt[j, 2] = z


@kernel
def within_range(
    q: NDArray[np.float64],
    radius: float,
    idx: NDArray[np.int64],
    n: int,
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
    out_d: NDArray[np.float64],
    out_pt: NDArray[np.float64],
    out_row: NDArray[np.int64],
) -> int:
    """The candidates ``idx[:n]`` whose signed distance from ``q`` (shape (3,), m) is at most
    ``radius`` (m), nearest first (a stable sort: ties keep the order of ``idx``).

    Returns their number ``m`` and fills ``out_d[:m]`` (m), ``out_pt[:m]`` (shape (m, 3), m)
    and ``out_row[:m]`` (piece rows) (:func:`piece_distance`).
    """
    m = 0
    for j in range(n):
        i = idx[j]
        d, x, y, z = piece_distance(q, i, kind, param, ring, verts, offset)
        if not d <= radius:
            continue
        k = m  # insertion: after every entry not farther than d
        while k > 0 and out_d[k - 1] > d:
            out_d[k] = out_d[k - 1]
            out_pt[k, 0], out_pt[k, 1], out_pt[k, 2] = (
                out_pt[k - 1, 0],
                out_pt[k - 1, 1],
                out_pt[k - 1, 2],
            )
            out_row[k] = out_row[k - 1]
            k -= 1
        out_d[k] = d
        out_pt[k, 0], out_pt[k, 1], out_pt[k, 2] = x, y, z
        out_row[k] = i
        m += 1
    return m


@kernel
def first_per_group(
    rows: NDArray[np.int64],
    values: NDArray[np.float64],
    m: int,
    group: NDArray[np.int64],
    out_group: NDArray[np.int64],
    out_value: NDArray[np.float64],
) -> int:
    """Keep the first of ``rows[:m]`` in each group (``group[row]``, e.g. a piece's
    obstacle), in order: returns their number ``k`` and fills ``out_group[:k]`` (the groups)
    and ``out_value[:k]`` (their ``values``)."""
    k = 0
    for j in range(m):
        gr = group[rows[j]]
        seen = False
        for i in range(k):
            if out_group[i] == gr:
                seen = True
                break
        if seen:
            continue
        out_group[k] = gr
        out_value[k] = values[j]
        k += 1
    return k


@kernel
def nearest_two(
    q: NDArray[np.float64],
    idx: NDArray[np.int64],
    n: int,
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
) -> tuple[int, float, float]:
    """The nearest of the candidates ``idx[:n]`` to ``q`` (shape (3,), m): ``(row, d1, d2)``,
    its piece row (-1 if none) and signed distance and the second-smallest distance (m;
    ``inf`` where there is none) (:func:`piece_distance`)."""
    row = -1
    d1 = np.inf
    d2 = np.inf
    for j in range(n):
        i = idx[j]
        d, _, _, _ = piece_distance(q, i, kind, param, ring, verts, offset)
        if d < d1:
            d2 = d1
            d1 = d
            row = i
        elif d < d2:
            d2 = d
    return row, d1, d2


@kernel
def nearest_covered(
    q: NDArray[np.float64],
    idx: NDArray[np.int64],
    n: int,
    origin: NDArray[np.float64],
    radius: float,
    drift: float,
    gap: float,
    slack: float,
    kind: NDArray[np.int64],
    param: NDArray[np.float64],
    ring: NDArray[np.int64],
    verts: NDArray[np.float64],
    offset: NDArray[np.float64],
) -> tuple[int, float]:
    """The nearest of a neighbour list's candidates ``idx[:n]`` to ``q`` (shape (3,), m), when
    the list provably holds the nearest piece of the whole table: ``(row, d)``, its row and
    signed distance (m), or ``(-1, d)`` when it does not (refresh the list).

    The list (a broad phase at ``origin``, shape (3,), m, of ``radius`` m, obstacles drifted
    by at most ``drift`` m since) holds every piece with a point within ``radius - slack - |q -
    origin| - drift`` of ``q``; with ``max(d, 0) + gap`` inside that, every piece left out is
    farther than ``d + gap`` (``gap``, m, covers the kernels' rounding, ~1e-14 m), so ``d``
    is the smallest :func:`piece_distance` over every piece bit for bit.
    """
    row, d1, _ = nearest_two(q, idx, n, kind, param, ring, verts, offset)
    if row < 0:
        return -1, d1
    reach = max(d1, 0.0) + gap + norm3(q[0] - origin[0], q[1] - origin[1], q[2] - origin[2])
    if not reach + drift <= radius - slack:
        return -1, d1
    return row, d1
