"""Chapter-5 geometry: U_k,max (Fig 5.1), avoidance-region surfaces, and the search for p_n.

Sign conventions (the thesis contradicts itself, see the design notes): for a surface point
``p_k`` the braking acceleration ``U_k,max`` points *away* from ``p_k`` (along ``p - p_k``), and
``θ_k`` is the angle between the velocity ``v`` and the direction *to* ``p_k``. The quantity
minimised over the avoidance-region surface is the braking margin

    g_k = d_k - ||v||² cos θ_k / (2 (||U_k,max|| - a)),

with ``a = 0`` for the thesis's ``p_n`` (section 5.1) and ``a = α_max`` for the margin the
switch (5.2) tests (``d_n - d_m``): the switch is evaluated at the point where (5.2) is hardest
to satisfy. ``g_k > 0`` everywhere means "safe" in the sense of (5.2).

The search is exact up to a stated tolerance, never a guess: every point of the surface lies on
a ray from the robot whose first hit has the same direction and a smaller ``d_k``, hence a
smaller ``g_k``; so sampling the *whole* surface (hidden parts included) and refining the best
samples by a shrinking pattern search on the surface finds the global minimum. Tests compare
it with dense brute-force sampling.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navstack.robots.quad import laws_kernel, search_kernel
from navstack.world.shapes import Box, Obstacle, Sphere

Array = NDArray[np.float64]

_EPS = 1e-12


def _f(x: object) -> Array:
    """``x`` as a float64 array (what the kernels take)."""
    return np.asarray(x, dtype=np.float64)


def max_accel_norm(directions: Array, u_max: Array) -> Array:
    """||U_k,max|| for unit directions: where each ray meets the box ``|u_i| <= u_i,max``.

    Parameters
    ----------
    directions : ndarray, shape (n, 3) or (3,)
        Unit vectors (any sign: the box is symmetric).
    u_max : ndarray, shape (3,)
        Per-axis acceleration limits, m/s².

    Returns
    -------
    ndarray, shape (n,) or ()
        Length of the longest acceleration along each direction, m/s² (Fig 5.1):
        ``1 / max_i(|e_i| / u_i,max)``.
    """
    d = np.asarray(directions, dtype=np.float64)
    out = search_kernel.accel_norms(np.ascontiguousarray(d.reshape(-1, 3)), _f(u_max))
    return np.asarray(out.reshape(d.shape[:-1]), dtype=np.float64)


def max_accel_along(direction: Array, u_max: Array) -> Array:
    """U_k,max: the largest acceleration in the box of limits along ``direction`` (Fig 5.1).

    Parameters
    ----------
    direction : ndarray, shape (3,)
        Any non-zero vector (normalised here).
    u_max : ndarray, shape (3,)
        Per-axis limits, m/s².

    Returns
    -------
    ndarray, shape (3,)
        The vector on the box surface along ``direction``, m/s².
    """
    return np.asarray(laws_kernel.accel_along(_f(direction), _f(u_max)), dtype=np.float64)


def braking_margin(
    p: Array, v: Array, points: Array, u_max: Array, alpha: float = 0.0
) -> tuple[Array, Array]:
    """g_k for surface points (see the module docstring), and the distances d_k.

    Parameters
    ----------
    p, v : ndarray, shape (3,)
        Robot position (m) and velocity (m/s).
    points : ndarray, shape (n, 3)
        Points ``p_k`` on the avoidance-region surface, m.
    u_max : ndarray, shape (3,)
        Per-axis acceleration limits, m/s².
    alpha : float
        Subtracted from ``||U_k,max||`` (0 for the thesis's ``p_n``, ``α_max`` for (5.2)), m/s².

    Returns
    -------
    g : ndarray, shape (n,)
        Margins, m (``-inf`` where ``||U_k,max|| <= alpha`` and the robot moves toward p_k).
    d : ndarray, shape (n,)
        Distances ``||p - p_k||``, m.
    """
    return search_kernel.margins(
        np.asarray(p, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        np.ascontiguousarray(points, dtype=np.float64),
        np.asarray(u_max, dtype=np.float64),
        float(alpha),
    )


class Region:
    """The avoidance region of one obstacle (the obstacle grown by ``r``): its surface.

    A region is its parameter array ``params`` (the layout of
    :mod:`~navstack.robots.quad.search_kernel`) and its precomputed coarse samples
    ``samples`` (boxes; an empty (0, 3) array for spheres); every method calls the kernels.
    """

    obstacle_id: str
    params: Array
    samples: Array

    def project(self, x: Array) -> Array:
        """Closest surface points to points ``x`` (shape (n, 3)) outside the obstacle."""
        return search_kernel.project_rows(self.params, np.ascontiguousarray(x, dtype=np.float64))

    def normal(self, q: Array) -> Array:
        """Outward unit normals at surface points ``q`` (shape (n, 3))."""
        return search_kernel.normal_rows(self.params, np.ascontiguousarray(q, dtype=np.float64))

    def coarse(self, p: Array) -> tuple[Array, float]:
        """Surface samples covering everything the robot at ``p`` can see, and their spacing."""
        return search_kernel.coarse(self.params, self.samples, np.asarray(p, dtype=np.float64))

    def signed_distance(self, p: Array) -> tuple[float, Array]:
        """Signed distance from ``p`` to the region surface (m, negative inside) and the
        nearest surface point, shape (3,)."""
        return search_kernel.signed_distance(self.params, np.asarray(p, dtype=np.float64))

    def interior_point(self) -> Array | None:
        """A point inside the obstacle (its centre), shape (3,), m; None if not known.

        Used only to break the tie of a head-on approach (the slide of
        :func:`~navstack.robots.quad.laws.slide_direction`): sliding away from the centre
        goes round the nearer side of a convex obstacle.
        """
        return None


_NO_SAMPLES = np.zeros((0, 3))


class SphereRegion(Region):
    """Sphere obstacle of radius R grown by r: a sphere of radius ``R + r``.

    The coarse samples cover the cap the robot sees, ``n · (p - c) >= ρ ||p - c||⁻¹``, on rings
    of equal polar step, so the density is relative to what the robot sees, whatever ρ.
    """

    def __init__(self, sphere: Sphere, r: float) -> None:
        self.obstacle_id = sphere.id
        self.center = np.asarray(sphere.center, dtype=float)
        self.rho = float(sphere.radius + r)
        self.params = search_kernel.sphere_params(self.center, self.rho)
        self.samples = _NO_SAMPLES

    def interior_point(self) -> Array | None:
        return self.center


class BoxRegion(Region):
    """Box obstacle (any rotation) grown by r: a rounded box (faces, quarter cylinders at the
    edges, sphere octants at the corners).

    Coarse samples: a grid on each face of the box grown by ``r`` along its axes, projected
    onto the rounded surface (face points stay, edge and corner zones fold onto the cylinders
    and octants), computed once in the box frame.
    """

    _PER_FACE = 9

    def __init__(self, box: Box, r: float) -> None:
        self.obstacle_id = box.id
        self.center = np.asarray(box.center, dtype=float)
        self.rot = box.rotation()
        self.half = np.asarray(box.size, dtype=float) / 2.0
        self.r = float(r)
        ext = self.half + r
        pts = []
        n = self._PER_FACE
        for axis in range(3):
            j, k = [i for i in range(3) if i != axis]
            sj = np.linspace(-ext[j], ext[j], n)
            sk = np.linspace(-ext[k], ext[k], n)
            gj, gk = np.meshgrid(sj, sk)
            for sign in (-1.0, 1.0):
                face = np.zeros((n * n, 3))
                face[:, axis] = sign * ext[axis]
                face[:, j] = gj.ravel()
                face[:, k] = gk.ravel()
                pts.append(face)
        spacing = float(2.0 * np.max(ext) / (n - 1))
        self.params = search_kernel.box_params(self.center, self.rot, self.half, self.r, spacing)
        local = search_kernel.box_frame_rows(self.params, np.vstack(pts))
        self.samples = np.asarray(local @ self.rot.T + self.center, dtype=np.float64)

    def interior_point(self) -> Array | None:
        return self.center


def make_region(obstacle: Obstacle, r: float) -> Region:
    """The avoidance region of a 3-D obstacle (sphere or box) grown by ``r`` (m)."""
    if isinstance(obstacle, Sphere):
        return SphereRegion(obstacle, r)
    if isinstance(obstacle, Box) and obstacle.dim == 3:
        return BoxRegion(obstacle, r)
    raise TypeError(f"the quad-rotor needs 3-D spheres or boxes, got {obstacle!r}")


@dataclass(frozen=True, slots=True)
class ClosestPoint:
    """The worst surface point p_n of one region for a robot state (section 5.1).

    Attributes
    ----------
    point : ndarray, shape (3,)
        p_n on the avoidance-region surface, m.
    margin : float
        ``g_n`` at p_n (``d_n - d_m`` when searched with ``alpha = α_max``), m.
    distance : float
        d_n = ||p - p_n||, m (negative: the robot is inside the region by that much).
    obstacle_id : str
        Obstacle the point belongs to.
    spacing : float
        Spacing of the coarse samples the search started from, m (0 inside the region).
    """

    point: Array
    margin: float
    distance: float
    obstacle_id: str
    spacing: float = 0.0


def coarse_error_bound(spacing: float, speed: float, distance: float, decel: float) -> float:
    """How far a coarse search's minimum may lie above the true one, m (measured, with a
    factor 4 to spare, over random spheres, boxes and states: see the tests).

    ``0.5 h (1 + ||v||² / (decel · d)) + 1 cm`` for sample spacing ``h``, speed ``||v||``,
    distance ``d`` from the robot to the region surface and braking deceleration
    ``decel = min_i u_i,max - α_max``: the margin's slope on the surface grows like
    ``||v||² / d``.
    """
    return float(
        search_kernel.coarse_error_bound(
            float(spacing), float(speed), float(distance), float(decel)
        )
    )


def refine_from(
    region: Region,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    start: Array,
    step: float,
    tol: float = 1e-2,
) -> ClosestPoint:
    """Local pattern search for the margin from ``start`` (projected onto the surface): the
    basin of a previous p_n, so that two near-equal minima do not alternate tick to tick
    (:func:`~navstack.robots.quad.search_kernel.refine_from`)."""
    q, g, dk = search_kernel.refine_from(
        region.params,
        np.asarray(p, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        np.asarray(u_max, dtype=np.float64),
        float(alpha),
        np.asarray(start, dtype=np.float64),
        float(step),
        float(tol),
    )
    return ClosestPoint(q, g, dk, region.obstacle_id, step)


def closest_point(
    region: Region,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float = 0.0,
    *,
    refine: bool = True,
    starts: int = 2,
    tol: float = 5e-5,
) -> ClosestPoint:
    """p_n = argmin over the region surface of g_k (section 5.1; see the module docstring).

    Coarse samples first; then the ``starts`` best samples (at least 1.5 sample spacings
    apart) are refined by a pattern search: a 7 x 7 grid spanning ±step in the tangent plane,
    projected onto the surface; move to its best point and shrink the step to a third, until
    the step is below ``tol`` (:func:`~navstack.robots.quad.search_kernel.closest_point`).

    Parameters
    ----------
    region : Region
        The avoidance region.
    p, v : ndarray, shape (3,)
        Robot position (m) and velocity (m/s).
    u_max : ndarray, shape (3,)
        Per-axis acceleration limits, m/s².
    alpha : float
        0 for the thesis's p_n, ``α_max`` for the switch's worst point, m/s².
    refine : bool
        False: best coarse sample only (an upper bound of the minimum, cheap).
    starts : int
        Number of best coarse samples refined.
    tol : float
        Final pattern step on the surface, m.

    Returns
    -------
    ClosestPoint
        If the robot is inside the region (or on it) p_n is the nearest surface point and the
        margin is the (negative) signed distance.
    """
    if starts < 1:
        raise ValueError(f"closest_point needs starts >= 1, got {starts}")
    q, g, dk, h = search_kernel.closest_point(
        region.params,
        region.samples,
        np.asarray(p, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        np.asarray(u_max, dtype=np.float64),
        float(alpha),
        bool(refine),
        int(starts),
        float(tol),
    )
    return ClosestPoint(q, g, dk, region.obstacle_id, h)
