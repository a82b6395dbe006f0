"""Convex decomposition of simple polygons (Hertel-Mehlhorn on a constrained triangulation).

FCL's narrow phase is exact for boxes, spheres, cylinders and triangle meshes, and the safety
guard of the shared controller relies on each obstacle piece being convex (the distance to a
convex set is a convex function, bounded below by its tangent plane). Non-convex polygons are
therefore split into convex pieces before they reach FCL.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Polygon as ShapelyPolygon

Ring = list[tuple[float, float]]


def _ccw(ring: Ring) -> Ring:
    area = 0.0
    for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1], strict=True):
        area += x0 * y1 - x1 * y0
    return ring if area > 0 else ring[::-1]


def is_convex(ring: Ring, tol: float = 1e-12) -> bool:
    """Whether a counter-clockwise ring (no closing vertex) is convex (collinear points allowed)."""
    n = len(ring)
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = ring[i], ring[(i + 1) % n], ring[(i + 2) % n]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) < -tol:
            return False
    return True


def _merge(a: Ring, b: Ring) -> Ring | None:
    """Union of two rings that share exactly one edge, or None if they do not."""
    na, nb = len(a), len(b)
    for i in range(na):
        p, q = a[i], a[(i + 1) % na]
        for j in range(nb):
            if b[j] == q and b[(j + 1) % nb] == p:
                # walk a from q around to p, then b from p around to q (skipping the shared edge)
                merged = [a[(i + 1 + k) % na] for k in range(na)]  # q ... p
                merged += [b[(j + 2 + k) % nb] for k in range(nb - 2)]
                return merged
    return None


def convex_pieces(vertices: NDArray[np.float64] | Sequence[Sequence[float]]) -> list[Ring]:
    """Split a simple polygon into convex pieces.

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Polygon vertices in order (either orientation), m; no closing vertex.

    Returns
    -------
    list of list of (float, float)
        Counter-clockwise convex rings whose union is the polygon. A convex polygon comes back
        as one piece.
    """
    ring = _ccw([(float(x), float(y)) for x, y in vertices])
    if is_convex(ring):
        return [ring]
    tris = shapely.constrained_delaunay_triangles(ShapelyPolygon(ring))
    pieces: list[Ring] = []
    for tri in tris.geoms:
        coords = [(float(x), float(y)) for x, y in list(tri.exterior.coords)[:-1]]
        pieces.append(_ccw(coords))
    merged_any = True
    while merged_any:
        merged_any = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                m = _merge(pieces[i], pieces[j])
                if m is not None and is_convex(m):
                    pieces[i] = m
                    del pieces[j]
                    merged_any = True
                    break
            if merged_any:
                break
    return pieces
