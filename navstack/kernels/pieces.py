"""Layout of the flat piece table the distance kernels read.

A piece table describes every convex piece of a world in preallocated numpy arrays (built by
:mod:`navstack.world.piece_table`):

- ``kind`` : int64, shape (n,): one of the kind codes below.
- ``param`` : float64, shape (n, :data:`N_PARAM`): the piece's parameters at its map position
  (columns below; unused columns are 0).
- ``ring`` : int64, shape (n, 4): for :data:`RING_2D`, the first row and the number of rows in
  ``verts`` of the piece's convex counter-clockwise ring, then of its whole polygon's exterior
  ring (either orientation); zeros for other kinds.
- ``verts`` : float64, shape (m, 2): ring vertices, m.
- ``offset`` : float64, shape (n, 3): displacement of each piece from its map position at the
  world's current time, m (zeros for a static piece; z = 0 in 2-D).

2-D pieces are evaluated in the plane (the query's z is ignored and every nearest point has
z = 0), which is what the world's prisms at z = 0 give.
"""

from __future__ import annotations

CIRCLE_2D = 0
"""A disc: ``param[:3] = (cx, cy, radius)``, m."""

BOX_2D = 1
"""A rotated rectangle: ``param[:6] = (cx, cy, hx, hy, cos yaw, sin yaw)`` (half sizes, m)."""

RING_2D = 2
"""A convex polygon piece: its ring and its polygon's exterior in ``verts`` (``ring`` row)."""

SPHERE_3D = 3
"""A ball: ``param[:4] = (cx, cy, cz, radius)``, m."""

BOX_3D = 4
"""A rotated box: ``param[:15] = (cx, cy, cz, hx, hy, hz, R00, R01, R02, R10, ..., R22)``,
half sizes in m and the rotation matrix row by row (local to world)."""

N_PARAM = 15
"""Columns of ``param``."""

KIND_NAMES = {
    CIRCLE_2D: "circle_2d",
    BOX_2D: "box_2d",
    RING_2D: "ring_2d",
    SPHERE_3D: "sphere_3d",
    BOX_3D: "box_3d",
}
"""Name of each kind code."""
