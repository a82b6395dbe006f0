"""3-D obstacles seen from above or from the side: outlines on an axis plane, for the
quad-rotor's top-down and side panels and its animation.

A sphere projects to a disc, a (rotated) box to the convex hull of its projected corners;
the avoidance region (the obstacle grown by ``r``) projects to that outline grown by ``r``
(projection commutes with the Minkowski sum with a ball).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely
from matplotlib import patches
from matplotlib.axes import Axes
from numpy.typing import NDArray

from navstack.world.shapes import Box, Obstacle, Sphere

PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
"""Axis indices of each projection plane."""

STATIC_3D_COLOR = "0.35"
"""Face colour of static obstacles in the 3-D figures (dark grey)."""
UNPLANNED_3D_COLOR = "tab:red"
"""Face colour of unplanned obstacles in the 3-D figures (only the sensor sees them)."""


def outline(ob: Obstacle, plane: str, grow: float = 0.0) -> NDArray[np.float64] | None:
    """The outline of a 3-D obstacle projected on ``plane``, grown by ``grow`` m.

    Parameters
    ----------
    ob : Obstacle
        A 3-D :class:`Sphere` or :class:`Box`.
    plane : {"xy", "xz", "yz"}
        The projection plane.
    grow : float
        Dilation, m (the avoidance radius for the region's outline).

    Returns
    -------
    ndarray, shape (n, 2), or None
        Closed outline vertices, m (``None`` for a shape this does not project).
    """
    i, j = PLANES[plane]
    shape: Any
    if isinstance(ob, Sphere):
        shape = shapely.Point(ob.center[i], ob.center[j]).buffer(ob.radius + grow, 32)
    elif isinstance(ob, Box) and ob.dim == 3:
        half = np.asarray(ob.size) / 2.0
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        corners = (signs * half) @ ob.rotation().T + np.asarray(ob.center)
        shape = shapely.MultiPoint(corners[:, [i, j]]).convex_hull
        if grow > 0:
            shape = shape.buffer(grow, 16)
    else:
        return None
    return np.asarray(shape.exterior.coords, dtype=np.float64)


def draw_projected(
    ax: Axes,
    obstacles: Sequence[Obstacle],
    plane: str,
    r: float,
    color: str,
    *,
    kind: str,
) -> None:
    """Filled outlines of ``obstacles`` on ``plane`` and their dashed avoidance regions.

    Gids: ``"<kind>:<id>"`` for the obstacle (``kind`` is ``"obstacle"`` or ``"unplanned"``)
    and ``"region:<id>"`` for its region.
    """
    for ob in obstacles:
        body = outline(ob, plane)
        if body is None:
            continue
        ax.add_patch(
            patches.Polygon(
                body, closed=True, facecolor=color, edgecolor=color, alpha=0.8, linewidth=0.8,
                gid=f"{kind}:{ob.id}", zorder=2,
            )
        )  # fmt: skip
        ring = outline(ob, plane, r)
        assert ring is not None
        ax.add_patch(
            patches.Polygon(
                ring, closed=True, fill=False, edgecolor=color, linestyle="--", linewidth=0.9,
                alpha=0.55, gid=f"region:{ob.id}", zorder=1.5,
            )
        )  # fmt: skip
