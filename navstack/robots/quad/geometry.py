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

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navstack.world.shapes import Box, Obstacle, Sphere

Array = NDArray[np.float64]

_EPS = 1e-12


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
    return np.asarray(1.0 / np.max(np.abs(directions) / u_max, axis=-1), dtype=np.float64)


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
    n = float(np.linalg.norm(direction))
    if n < _EPS:
        raise ValueError("U_k,max needs a non-zero direction")
    e = direction / n
    return np.asarray(e * max_accel_norm(e, u_max), dtype=np.float64)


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
    w = points - p
    d = np.sqrt(np.einsum("ij,ij->i", w, w))
    inv_d = 1.0 / np.maximum(d, _EPS)
    # 1 / ||U_k,max|| = max_i |e_i| / u_i (Fig 5.1), e = w / d
    inv_u = np.abs(w / u_max).max(axis=1) * inv_d
    speed = math.sqrt(float(v @ v))
    toward = (w @ v) * inv_d  # ||v|| cos θ_k
    denom = 1.0 - alpha * inv_u  # (||U|| - α) / ||U||
    if alpha > 0.0:
        ok = denom > _EPS
        scale = np.where(ok, inv_u / np.where(ok, denom, 1.0), np.inf)
    else:
        scale = inv_u
    brake = speed * toward * scale * 0.5
    brake = np.where(toward > 0.0, brake, speed * toward * inv_u * 0.5)
    return np.asarray(d - brake, dtype=np.float64), np.asarray(d, dtype=np.float64)


class Region:
    """The avoidance region of one obstacle (the obstacle grown by ``r``): its surface."""

    obstacle_id: str

    def project(self, x: Array) -> Array:
        """Closest surface points to points ``x`` (shape (n, 3)) outside the obstacle."""
        raise NotImplementedError

    def normal(self, q: Array) -> Array:
        """Outward unit normals at surface points ``q`` (shape (n, 3))."""
        raise NotImplementedError

    def coarse(self, p: Array) -> tuple[Array, float]:
        """Surface samples covering everything the robot at ``p`` can see, and their spacing."""
        raise NotImplementedError

    def signed_distance(self, p: Array) -> tuple[float, Array]:
        """Signed distance from ``p`` to the region surface (m, negative inside) and the
        nearest surface point, shape (3,)."""
        raise NotImplementedError

    def interior_point(self) -> Array | None:
        """A point inside the obstacle (its centre), shape (3,), m; None if not known.

        Used only to break the tie of a head-on approach (the slide of
        :func:`~navstack.robots.quad.laws.slide_direction`): sliding away from the centre
        goes round the nearer side of a convex obstacle.
        """
        return None


class SphereRegion(Region):
    """Sphere obstacle of radius R grown by r: a sphere of radius ``R + r``.

    The coarse samples cover the cap the robot sees, ``n · (p - c) >= ρ ||p - c||⁻¹``, on rings
    of equal polar step, so the density is relative to what the robot sees, whatever ρ.
    """

    _RINGS = 8
    _AZIMUTHS = 16

    def __init__(self, sphere: Sphere, r: float) -> None:
        self.obstacle_id = sphere.id
        self.center = np.asarray(sphere.center, dtype=float)
        self.rho = float(sphere.radius + r)
        gam = np.linspace(0.0, 2.0 * math.pi, self._AZIMUTHS, endpoint=False)
        rings = np.arange(1, self._RINGS + 1) / self._RINGS
        # the pole, then RINGS rings of AZIMUTHS points (polar angle as a fraction of the cap)
        self._fractions = np.concatenate([[0.0], np.repeat(rings, self._AZIMUTHS)])
        self._cg = np.concatenate([[1.0], np.tile(np.cos(gam), self._RINGS)])
        self._sg = np.concatenate([[0.0], np.tile(np.sin(gam), self._RINGS)])

    def project(self, x: Array) -> Array:
        w = x - self.center
        n = np.sqrt(np.einsum("ij,ij->i", w, w))
        return np.asarray(
            self.center + w * (self.rho / np.maximum(n, _EPS))[:, None], dtype=np.float64
        )

    def normal(self, q: Array) -> Array:
        return np.asarray((q - self.center) / self.rho, dtype=np.float64)

    def interior_point(self) -> Array | None:
        return self.center

    def signed_distance(self, p: Array) -> tuple[float, Array]:
        w = p - self.center
        n = float(np.linalg.norm(w))
        u = w / n if n > _EPS else np.array([0.0, 0.0, 1.0])
        return n - self.rho, np.asarray(self.center + self.rho * u, dtype=np.float64)

    def coarse(self, p: Array) -> tuple[Array, float]:
        w = p - self.center
        dist = math.sqrt(float(w @ w))
        axis = w / dist if dist > _EPS else np.array([0.0, 0.0, 1.0])
        cap = math.acos(min(1.0, self.rho / dist)) if dist > self.rho else math.pi / 2
        cap = min(math.pi, cap * 1.05 + 0.02)  # a little beyond the silhouette
        x, y, z = float(axis[0]), float(axis[1]), float(axis[2])
        # a = axis x e_x (or axis x e_y near the x axis), b = axis x a
        a = np.array([0.0, z, -y]) if abs(x) < 0.9 else np.array([-z, 0.0, x])
        a /= math.sqrt(float(a @ a))
        b = np.array([y * a[2] - z * a[1], z * a[0] - x * a[2], x * a[1] - y * a[0]])
        basis = np.stack([a, b, axis])  # rows: local x, y, z (z = axis)
        phi = self._fractions * cap
        sp = np.sin(phi)
        local = np.stack([sp * self._cg, sp * self._sg, np.cos(phi)], axis=1)
        return (
            np.asarray(self.center + self.rho * (local @ basis), dtype=np.float64),
            self.rho * cap / self._RINGS,
        )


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
        local = self._project_local(np.vstack(pts))
        self._samples = np.asarray(local @ self.rot.T + self.center, dtype=np.float64)
        self._spacing = float(2.0 * np.max(ext) / (n - 1))

    def _project_local(self, x: Array) -> Array:
        near = np.clip(x, -self.half, self.half)
        w = x - near
        n = np.sqrt(np.einsum("ij,ij->i", w, w))
        out = np.asarray(near + w * (self.r / np.maximum(n, _EPS))[:, None], dtype=np.float64)
        inside = n < _EPS
        if np.any(inside):  # not expected for points near the surface; push out on the x face
            out[inside] = near[inside] + np.array([self.r, 0.0, 0.0])
        return out

    def project(self, x: Array) -> Array:
        local = (x - self.center) @ self.rot
        return np.asarray(self._project_local(local) @ self.rot.T + self.center, dtype=np.float64)

    def normal(self, q: Array) -> Array:
        local = (q - self.center) @ self.rot
        w = local - np.clip(local, -self.half, self.half)
        n = np.sqrt(np.einsum("ij,ij->i", w, w))
        return np.asarray((w / np.maximum(n, _EPS)[:, None]) @ self.rot.T, dtype=np.float64)

    def signed_distance(self, p: Array) -> tuple[float, Array]:
        local = self.rot.T @ (p - self.center)
        outside = np.maximum(np.abs(local) - self.half, 0.0)
        if np.any(outside > 0):
            near = np.clip(local, -self.half, self.half)
            w = local - near
            n = float(np.linalg.norm(w))
            q = near + w * (self.r / n)
            return n - self.r, np.asarray(self.rot @ q + self.center, dtype=np.float64)
        gaps = self.half - np.abs(local)
        k = int(np.argmin(gaps))
        q = local.copy()
        q[k] = math.copysign(self.half[k] + self.r, local[k] if local[k] != 0 else 1.0)
        return -float(gaps[k]) - self.r, np.asarray(self.rot @ q + self.center, dtype=np.float64)

    def coarse(self, p: Array) -> tuple[Array, float]:
        return self._samples, self._spacing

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


_GRID = 7
_TICKS = np.linspace(-1.0, 1.0, _GRID)
_OFFSETS = np.array([(a, b) for a in _TICKS for b in _TICKS])
"""Pattern of the local search: a 7 x 7 grid spanning ±step in the tangent plane."""


def _cross(a: Array, b: Array) -> Array:
    """Row-wise cross product of (n, 3) arrays (np.cross is slow on small arrays)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _tangents(n: Array) -> tuple[Array, Array]:
    ref = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = _cross(n, ref)
    t1 /= np.sqrt(np.einsum("ij,ij->i", t1, t1))[:, None]
    return t1, _cross(n, t1)


def coarse_error_bound(spacing: float, speed: float, distance: float, decel: float) -> float:
    """How far a coarse search's minimum may lie above the true one, m (measured, with a
    factor 4 to spare, over random spheres, boxes and states: see the tests).

    ``0.5 h (1 + ||v||² / (decel · d)) + 1 cm`` for sample spacing ``h``, speed ``||v||``,
    distance ``d`` from the robot to the region surface and braking deceleration
    ``decel = min_i u_i,max - α_max``: the margin's slope on the surface grows like
    ``||v||² / d``.
    """
    return 0.5 * spacing * (1.0 + speed * speed / (max(decel, 1e-9) * max(distance, 1e-3))) + 0.01


def _pattern_search(
    region: Region,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    q: Array,
    best: Array,
    h: float,
    tol: float,
) -> tuple[Array, Array]:
    """Refine surface points ``q`` (shape (m, 3), margins ``best``) from step ``h`` to ``tol``."""
    m = len(q)
    rows = np.arange(m)
    step = h
    turn = 0.0
    while step > tol:
        t1, t2 = _tangents(region.normal(q))
        # turn the pattern every iteration: a fixed grid can stall on the ridges where the
        # limiting axis of U_k,max changes (g is only piecewise smooth there)
        c, s = math.cos(turn), math.sin(turn)
        t1, t2 = c * t1 + s * t2, c * t2 - s * t1
        turn += 0.7
        off = (_OFFSETS[:, 0, None] * step) * t1[:, None, :] + (_OFFSETS[:, 1, None] * step) * t2[
            :, None, :
        ]
        cand = region.project((q[:, None, :] + off).reshape(-1, 3)).reshape(m, -1, 3)
        gc, _ = braking_margin(p, v, cand.reshape(-1, 3), u_max, alpha)
        gc = gc.reshape(m, -1)
        idx = np.argmin(gc, axis=1)
        q = cand[rows, idx]
        best = gc[rows, idx]
        step /= _GRID // 2
    return q, best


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
    basin of a previous p_n, so that two near-equal minima do not alternate tick to tick."""
    q0 = region.project(np.asarray(start, dtype=float)[None, :])
    g0, _ = braking_margin(p, v, q0, u_max, alpha)
    q, best = _pattern_search(region, p, v, u_max, alpha, q0, g0, step, tol)
    dk = math.sqrt(float(np.sum((q[0] - p) ** 2)))
    return ClosestPoint(q[0], float(best[0]), dk, region.obstacle_id, step)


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
    the step is below ``tol``.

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
    sd, near = region.signed_distance(p)
    if sd <= 0.0:
        return ClosestPoint(near, sd, sd, region.obstacle_id)
    pts, h = region.coarse(p)
    g, d = braking_margin(p, v, pts, u_max, alpha)
    if not refine:
        k = int(np.argmin(g))
        return ClosestPoint(pts[k], float(g[k]), float(d[k]), region.obstacle_id, h)
    order = np.argsort(g)
    chosen = [int(order[0])]
    for k in order[1 : 4 * starts]:
        if len(chosen) == starts:
            break
        if all(float(np.sum((pts[k] - pts[c]) ** 2)) > (1.5 * h) ** 2 for c in chosen):
            chosen.append(int(k))
    q, best = _pattern_search(region, p, v, u_max, alpha, pts[chosen], g[chosen], h, tol)
    k = int(np.argmin(best))
    dk = math.sqrt(float(np.sum((q[k] - p) ** 2)))
    return ClosestPoint(q[k], float(best[k]), dk, region.obstacle_id, h)
