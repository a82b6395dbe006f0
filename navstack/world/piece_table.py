"""The flat piece table of a world's convex pieces, for the compiled distance kernels.

:func:`build_piece_table` lays every convex piece of a world out in the arrays
:mod:`navstack.kernels.pieces` describes, from the same shapes and rings FCL is given (a box's
rotation is :meth:`Box.rotation`, a 2-D box's yaw its cosine and sine, a polygon piece its
collinear-free convex ring), so the kernels and FCL measure the same geometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.pieces import BOX_2D, BOX_3D, CIRCLE_2D, N_PARAM, RING_2D, SPHERE_3D
from navstack.world.convex import Ring
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere


@dataclass(frozen=True, slots=True)
class PieceTable:
    """Every convex piece of a world as flat arrays (layout: :mod:`navstack.kernels.pieces`).

    The arrays are built once; only ``offset`` changes (the world's moving pieces, at its
    current time).

    Attributes
    ----------
    kind : ndarray of int64, shape (n,)
        Kind code per piece.
    param : ndarray of float64, shape (n, N_PARAM)
        Parameters per piece at its map position.
    ring : ndarray of int64, shape (n, 4)
        Rows of a polygon piece's ring and of its polygon's exterior in ``verts``.
    verts : ndarray of float64, shape (m, 2)
        Ring vertices, m.
    offset : ndarray of float64, shape (n, 3)
        Displacement of each piece from its map position, m.
    """

    kind: NDArray[np.int64]
    param: NDArray[np.float64]
    ring: NDArray[np.int64]
    verts: NDArray[np.float64]
    offset: NDArray[np.float64]

    @property
    def size(self) -> int:
        """Number of pieces."""
        return len(self.kind)


def build_piece_table(pieces: Sequence[tuple[Obstacle, Ring | None]], dim: int) -> PieceTable:
    """The piece table of a world's pieces, in the world's piece order.

    Parameters
    ----------
    pieces : sequence of (Obstacle, ring or None)
        Each piece's obstacle and, for a polygon piece, its convex counter-clockwise ring.
    dim : int
        The world's dimension (2 or 3).

    Returns
    -------
    PieceTable
        Offsets all zero (every piece at its map position).
    """
    n = len(pieces)
    kind = np.zeros(n, dtype=np.int64)
    param = np.zeros((n, N_PARAM), dtype=np.float64)
    ring = np.zeros((n, 4), dtype=np.int64)
    verts: list[tuple[float, float]] = []
    exterior: dict[str, tuple[int, int]] = {}
    for i, (ob, piece_ring) in enumerate(pieces):
        if isinstance(ob, Circle):
            kind[i] = CIRCLE_2D
            param[i, :3] = (ob.center[0], ob.center[1], ob.radius)
        elif isinstance(ob, Sphere):
            kind[i] = SPHERE_3D
            param[i, :4] = (*ob.center, ob.radius)
        elif isinstance(ob, Box) and dim == 2:
            kind[i] = BOX_2D
            hx, hy = ob.size[0] / 2.0, ob.size[1] / 2.0
            param[i, :6] = (ob.center[0], ob.center[1], hx, hy, math.cos(ob.yaw), math.sin(ob.yaw))
        elif isinstance(ob, Box):
            kind[i] = BOX_3D
            param[i, :3] = ob.center
            param[i, 3:6] = np.asarray(ob.size, dtype=float) / 2.0
            param[i, 6:15] = ob.rotation().reshape(9)
        elif isinstance(ob, Polygon):
            if piece_ring is None:
                raise ValueError(f"polygon {ob.id!r} piece {i} has no ring")
            kind[i] = RING_2D
            if ob.id not in exterior:
                exterior[ob.id] = (len(verts), len(ob.vertices))
                verts.extend((float(x), float(y)) for x, y in ob.vertices)
            ring[i] = (len(verts), len(piece_ring), *exterior[ob.id])
            verts.extend((float(x), float(y)) for x, y in piece_ring)
        else:
            raise TypeError(f"unsupported obstacle type {type(ob).__name__}")
    vert_arr = np.array(verts, dtype=np.float64).reshape(-1, 2)
    return PieceTable(kind, param, ring, vert_arr, np.zeros((n, 3), dtype=np.float64))
