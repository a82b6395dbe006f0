"""Obstacle shapes as frozen dataclasses, in world coordinates (metres, radians).

2-D maps use :class:`Circle`, :class:`Polygon` and :class:`Box` (with ``yaw`` only);
3-D maps use :class:`Sphere` and :class:`Box` (with ``roll``, ``pitch``, ``yaw``).
Shapes carry an ``id`` that is unique within a map; detections and clearance queries
report it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vec = tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class Circle:
    """A disc in a 2-D map.

    Attributes
    ----------
    id : str
        Unique name of the obstacle.
    center : tuple of float, shape (2,)
        Centre, m.
    radius : float
        Radius, m (> 0).
    """

    id: str
    center: Vec
    radius: float

    @property
    def dim(self) -> int:
        return 2


@dataclass(frozen=True, kw_only=True)
class Sphere:
    """A ball in a 3-D map.

    Attributes
    ----------
    id : str
        Unique name of the obstacle.
    center : tuple of float, shape (3,)
        Centre, m.
    radius : float
        Radius, m (> 0).
    """

    id: str
    center: Vec
    radius: float

    @property
    def dim(self) -> int:
        return 3


@dataclass(frozen=True, kw_only=True)
class Polygon:
    """A simple polygon (convex or not, no holes) in a 2-D map.

    Attributes
    ----------
    id : str
        Unique name of the obstacle.
    vertices : tuple of tuple of float, shape (n, 2)
        Vertices in order (either orientation), m; the closing edge is implied.
    """

    id: str
    vertices: tuple[Vec, ...]

    @property
    def dim(self) -> int:
        return 2


@dataclass(frozen=True, kw_only=True)
class Box:
    """A box, axis-aligned or rotated, in a 2-D or 3-D map.

    Attributes
    ----------
    id : str
        Unique name of the obstacle.
    center : tuple of float, shape (dim,)
        Centre, m.
    size : tuple of float, shape (dim,)
        Full side lengths along the box's own axes, m (each > 0).
    yaw : float
        Rotation about z, rad (the only rotation in 2-D).
    pitch, roll : float
        Rotations about y and x, rad (3-D only); the rotation is ``Rz(yaw) Ry(pitch) Rx(roll)``.
    """

    id: str
    center: Vec
    size: Vec
    yaw: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0

    @property
    def dim(self) -> int:
        return len(self.center)

    def rotation(self) -> NDArray[np.float64]:
        """Rotation matrix ``Rz(yaw) Ry(pitch) Rx(roll)``, shape (3, 3)."""
        cy, sy = math.cos(self.yaw), math.sin(self.yaw)
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        cr, sr = math.cos(self.roll), math.sin(self.roll)
        rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
        return np.asarray(rz @ ry @ rx, dtype=np.float64)

    def corners_2d(self) -> NDArray[np.float64]:
        """Corners of a 2-D box, counter-clockwise, shape (4, 2), m."""
        hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        rot = np.array([[c, -s], [s, c]])
        return np.asarray(local @ rot.T + np.asarray(self.center[:2]), dtype=np.float64)


Obstacle = Circle | Sphere | Polygon | Box
"""Any obstacle shape."""
