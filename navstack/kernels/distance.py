"""Exact signed distance and nearest surface point for each convex piece kind (compiled).

Every function takes the query point's coordinates (m) and the piece's parameters at its map
position and returns ``(d, x, y, z)``: the signed distance from the point to the piece's
surface (m, negative inside) and the nearest surface point (m; ``z = 0`` for 2-D kinds).
Inside a piece the nearest surface point is the exit through the nearest face (boxes) or along
the ray from the centre (circles, spheres; the +x direction at the centre itself), the same
conventions as :func:`navstack.world.fcl_world.signed_distance`. A polygon piece inside
reports its whole polygon's exterior (the piece's internal edges are not surface).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel


@kernel
def circle_2d(
    qx: float, qy: float, cx: float, cy: float, radius: float
) -> tuple[float, float, float, float]:
    """Signed distance to a disc of centre ``(cx, cy)`` and ``radius`` (m)."""
    vx, vy = qx - cx, qy - cy
    n = math.sqrt(vx * vx + vy * vy)
    if n > 0.0:
        ux, uy = vx / n, vy / n
    else:
        ux, uy = 1.0, 0.0
    return n - radius, cx + radius * ux, cy + radius * uy, 0.0


@kernel
def sphere_3d(
    qx: float, qy: float, qz: float, cx: float, cy: float, cz: float, radius: float
) -> tuple[float, float, float, float]:
    """Signed distance to a ball of centre ``(cx, cy, cz)`` and ``radius`` (m)."""
    vx, vy, vz = qx - cx, qy - cy, qz - cz
    n = math.sqrt(vx * vx + vy * vy + vz * vz)
    if n > 0.0:
        ux, uy, uz = vx / n, vy / n, vz / n
    else:
        ux, uy, uz = 1.0, 0.0, 0.0
    return n - radius, cx + radius * ux, cy + radius * uy, cz + radius * uz


@kernel
def _clip(v: float, h: float) -> float:
    return -h if v < -h else (h if v > h else v)


@kernel
def _exit(v: float, h: float) -> float:
    """The face a point at local coordinate ``v`` leaves a slab of half width ``h`` by, m."""
    if v == 0.0:
        return h
    return math.copysign(h, v)


@kernel
def box_2d(
    qx: float, qy: float, cx: float, cy: float, hx: float, hy: float, c: float, s: float
) -> tuple[float, float, float, float]:
    """Signed distance to a rectangle of centre ``(cx, cy)``, half sizes ``(hx, hy)`` (m),
    rotated by the yaw whose cosine and sine are ``c`` and ``s``."""
    dx, dy = qx - cx, qy - cy
    lx, ly = c * dx + s * dy, -s * dx + c * dy  # R^T (q - centre)
    ox, oy = max(abs(lx) - hx, 0.0), max(abs(ly) - hy, 0.0)
    if ox > 0.0 or oy > 0.0:
        nx, ny = _clip(lx, hx), _clip(ly, hy)
        d = math.sqrt(ox * ox + oy * oy)
    else:  # inside: out through the nearest face (the first on a tie)
        gx, gy = hx - abs(lx), hy - abs(ly)
        nx, ny = lx, ly
        if gx <= gy:
            nx, d = _exit(lx, hx), -gx
        else:
            ny, d = _exit(ly, hy), -gy
    return d, c * nx - s * ny + cx, s * nx + c * ny + cy, 0.0


@kernel
def box_3d(
    qx: float, qy: float, qz: float, param: NDArray[np.float64]
) -> tuple[float, float, float, float]:
    """Signed distance to a rotated box; ``param`` is its row of the piece table
    (:data:`navstack.kernels.pieces.BOX_3D`)."""
    dx, dy, dz = qx - param[0], qy - param[1], qz - param[2]
    h = (param[3], param[4], param[5])
    r = param[6:15]
    # R^T (q - centre), R row-major
    lx = r[0] * dx + r[3] * dy + r[6] * dz
    ly = r[1] * dx + r[4] * dy + r[7] * dz
    lz = r[2] * dx + r[5] * dy + r[8] * dz
    ox, oy, oz = max(abs(lx) - h[0], 0.0), max(abs(ly) - h[1], 0.0), max(abs(lz) - h[2], 0.0)
    if ox > 0.0 or oy > 0.0 or oz > 0.0:
        nx, ny, nz = _clip(lx, h[0]), _clip(ly, h[1]), _clip(lz, h[2])
        d = math.sqrt(ox * ox + oy * oy + oz * oz)
    else:  # inside: out through the nearest face (the first on a tie)
        gx, gy, gz = h[0] - abs(lx), h[1] - abs(ly), h[2] - abs(lz)
        nx, ny, nz = lx, ly, lz
        if gx <= gy and gx <= gz:
            nx, d = _exit(lx, h[0]), -gx
        elif gy <= gz:
            ny, d = _exit(ly, h[1]), -gy
        else:
            nz, d = _exit(lz, h[2]), -gz
    return (
        d,
        r[0] * nx + r[1] * ny + r[2] * nz + param[0],
        r[3] * nx + r[4] * ny + r[5] * nz + param[1],
        r[6] * nx + r[7] * ny + r[8] * nz + param[2],
    )


@kernel
def _nearest_on_ring(
    qx: float, qy: float, verts: NDArray[np.float64], start: int, count: int
) -> tuple[float, float, float]:
    """Squared distance from ``(qx, qy)`` to a closed ring's edges and the nearest point."""
    best, bx, by = math.inf, 0.0, 0.0
    for k in range(count):
        ax, ay = verts[start + k, 0], verts[start + k, 1]
        j = start + (k + 1) % count
        ex, ey = verts[j, 0] - ax, verts[j, 1] - ay
        ee = ex * ex + ey * ey
        t = ((qx - ax) * ex + (qy - ay) * ey) / ee if ee > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        px, py = ax + t * ex, ay + t * ey
        d2 = (qx - px) * (qx - px) + (qy - py) * (qy - py)
        if d2 < best:
            best, bx, by = d2, px, py
    return best, bx, by


@kernel
def ring_2d(
    qx: float, qy: float, verts: NDArray[np.float64], ring: NDArray[np.int64]
) -> tuple[float, float, float, float]:
    """Signed distance to a convex polygon piece; ``ring`` is its row of the piece table
    (first row and count of the piece's counter-clockwise ring in ``verts``, then of its
    polygon's exterior). Outside the piece: the distance to the piece. Inside it (closed):
    minus the distance to the polygon's exterior and the nearest exterior point."""
    start, count = ring[0], ring[1]
    inside = True
    for k in range(count):
        ax, ay = verts[start + k, 0], verts[start + k, 1]
        j = start + (k + 1) % count
        if (verts[j, 0] - ax) * (qy - ay) - (verts[j, 1] - ay) * (qx - ax) < 0.0:
            inside = False
            break
    if inside:
        d2, x, y = _nearest_on_ring(qx, qy, verts, ring[2], ring[3])
        return -math.sqrt(d2), x, y, 0.0
    d2, x, y = _nearest_on_ring(qx, qy, verts, start, count)
    return math.sqrt(d2), x, y, 0.0
