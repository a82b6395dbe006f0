"""Compiled chapter-5 geometry: avoidance-region surfaces, the braking margin and the p_n search.

The one implementation of what :mod:`navstack.robots.quad.geometry` documents (its classes
and functions wrap these kernels): the braking margin ``g_k`` of a surface point (section 5.1,
(5.2) with ``α_max``), the surfaces of the avoidance regions (a sphere grown by r, a rotated
box grown by r) with their projection, outward normals, signed distance and coarse samples,
and the search for the worst point (coarse samples, then a shrinking, turning 7 x 7 pattern
search on the surface).

A region travels as one float array laid out by the ``R_*`` indices (:func:`sphere_params`,
:func:`box_params`) plus an array of precomputed coarse samples (boxes; empty for spheres).
A region with ``R_SHIFTED`` set is translated by ``R_OFFSET`` (a moving obstacle where it
stands when sensed).

Every sum of products is evaluated left to right, ``(a0 b0 + a1 b1) + a2 b2``, and the
pattern search's tie-breaks are the first minimum, so these kernels give the same bits as the
interpreted formulas they replaced (those summed in a fixed order as well).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import ieee_kernel

Array = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

EPS = 1e-12
"""Smallest length divided by, m."""

SPHERE, BOX = 0.0, 1.0
"""Region kind codes (``R_KIND``)."""

R_KIND = 0
R_CENTER = 1  # 3 entries
R_RHO = 4  # sphere: R + r; box: r
R_HALF = 5  # box half sizes, 3 entries
R_ROT = 8  # box rotation, row-major 3 x 3
R_SHIFTED = 17
R_OFFSET = 18  # 3 entries
R_SPACING = 21  # box: spacing of the coarse samples, m
R_SIZE = 22
"""Layout of a region's parameter array."""

RINGS = 8
AZIMUTHS = 16
"""Coarse samples of a sphere: the pole, then RINGS rings of AZIMUTHS points."""

_GAM = np.linspace(0.0, 2.0 * math.pi, AZIMUTHS, endpoint=False)
SPHERE_FRACTIONS = np.concatenate([[0.0], np.repeat(np.arange(1, RINGS + 1) / RINGS, AZIMUTHS)])
SPHERE_COS = np.concatenate([[1.0], np.tile(np.cos(_GAM), RINGS)])
SPHERE_SIN = np.concatenate([[0.0], np.tile(np.sin(_GAM), RINGS)])
"""Polar angle (fraction of the cap) and azimuth cosine and sine of each sphere sample."""

GRID = 7
_TICKS = np.linspace(-1.0, 1.0, GRID)
OFFSETS = np.array([(a, b) for a in _TICKS for b in _TICKS])
"""Pattern of the local search: a 7 x 7 grid spanning ±step in the tangent plane."""


def sphere_params(center: Array, rho: float) -> Array:
    """Parameter array of a sphere region of centre ``center`` (m) and radius ``rho`` (m)."""
    out = np.zeros(R_SIZE)
    out[R_KIND] = SPHERE
    out[R_CENTER : R_CENTER + 3] = center
    out[R_RHO] = rho
    return out


def box_params(center: Array, rot: Array, half: Array, r: float, spacing: float) -> Array:
    """Parameter array of a box region: centre (m), rotation (3 x 3), half sizes (m), growth
    ``r`` (m) and the spacing of its coarse samples (m)."""
    out = np.zeros(R_SIZE)
    out[R_KIND] = BOX
    out[R_CENTER : R_CENTER + 3] = center
    out[R_RHO] = r
    out[R_HALF : R_HALF + 3] = half
    out[R_ROT : R_ROT + 9] = np.asarray(rot, dtype=np.float64).ravel()
    out[R_SPACING] = spacing
    return out


def shifted_params(base: Array, offset: Array) -> Array:
    """``base`` translated by ``offset`` (m, shape (3,))."""
    out = base.copy()
    out[R_SHIFTED] = 1.0
    out[R_OFFSET : R_OFFSET + 3] = offset
    return out


# -- the braking margin ---------------------------------------------------------------------


@ieee_kernel
def _max_ratio(w0: float, w1: float, w2: float, u0: float, u1: float, u2: float) -> float:
    """``max(abs(w0 / u0), abs(w1 / u1), abs(w2 / u2))``, the same bits, with one division
    where the largest ratio is clear.

    ``abs(w / u)`` is ``|w| / |u|`` exactly (rounding is symmetric). Rounding is monotone, so
    ``fl(a) > fl(b)`` implies ``a > b``: a strict ``fl(|w_i| |u_j|) > fl(|w_j| |u_i|)`` proves
    the exact ratio ``|w_i| / |u_i|`` above ``|w_j| / |u_j|``, hence its rounded quotient at
    least as large, and the maximum of the rounded quotients is that quotient. Otherwise (a
    tie of the products, a zero or NaN): the three divisions.
    """
    a0, a1, a2 = abs(w0), abs(w1), abs(w2)
    b0, b1, b2 = abs(u0), abs(u1), abs(u2)
    p01, p10 = a0 * b1, a1 * b0
    p02, p20 = a0 * b2, a2 * b0
    p12, p21 = a1 * b2, a2 * b1
    if p01 > p10 and p02 > p20:
        return a0 / b0
    if p10 > p01 and p12 > p21:
        return a1 / b1
    if p20 > p02 and p21 > p12:
        return a2 / b2
    return max(abs(w0 / u0), abs(w1 / u1), abs(w2 / u2))


@ieee_kernel
def margin_at(
    p: Array, v: Array, speed: float, q0: float, q1: float, q2: float, u_max: Array, alpha: float
) -> tuple[float, float]:
    """``(g_k, d_k)`` of one surface point ``q`` for the state ``(p, v)`` (``speed`` =
    ``||v||``): ``g_k = d_k - ||v||² cos θ_k / (2 (||U_k,max|| - alpha))``, m
    (``-inf`` where ``||U_k,max|| <= alpha`` and the robot moves toward ``q``)."""
    w0, w1, w2 = q0 - p[0], q1 - p[1], q2 - p[2]
    d = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    inv_d = 1.0 / max(d, EPS)
    # 1 / ||U_k,max|| = max_i |e_i| / u_i (Fig 5.1), e = w / d
    inv_u = _max_ratio(w0, w1, w2, u_max[0], u_max[1], u_max[2]) * inv_d
    toward = (w0 * v[0] + w1 * v[1] + w2 * v[2]) * inv_d  # ||v|| cos θ_k
    if toward > 0.0:
        if alpha > 0.0:
            denom = 1.0 - alpha * inv_u  # (||U|| - α) / ||U||
            scale = inv_u / denom if denom > EPS else math.inf
        else:
            scale = inv_u
        brake = speed * toward * scale * 0.5
    else:
        brake = speed * toward * inv_u * 0.5
    return d - brake, d


@ieee_kernel
def speed_of(v: Array) -> float:
    """``||v||`` summed in order, m/s."""
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@ieee_kernel
def margins(p: Array, v: Array, points: Array, u_max: Array, alpha: float) -> tuple[Array, Array]:
    """:func:`margin_at` for each row of ``points`` (shape (n, 3)): ``(g, d)``, shapes (n,)."""
    n = points.shape[0]
    g = np.empty(n)
    d = np.empty(n)
    speed = speed_of(v)
    for k in range(n):
        g[k], d[k] = margin_at(p, v, speed, points[k, 0], points[k, 1], points[k, 2], u_max, alpha)
    return g, d


PRUNE_SLACK = 1e-6
"""Absolute slack of the braking-ball test of :func:`margins_pruned`, m (the rounding of a
margin or of a distance to the ball is below 1e-9 m for coordinates under 1e3 m)."""

PRUNE_REACH = 1e3
"""Largest coordinate magnitude (m) and speed (m/s) at which :func:`margins_pruned` prunes."""


@ieee_kernel
def braking_ball(v: Array, u_max: Array, alpha: float) -> tuple[float, float]:
    """``(κ, ρ)`` of the ball that holds every surface point with margin ``g_k <= c``:
    centre ``p + κ v / 2``, radius ``ρ + max(c, 0)`` (``κ = ||v|| / (2 D)``, ``ρ = κ ||v||
    / 2``, ``D = min_i |u_i| - max(alpha, 0)``, the smallest ``||U_k,max|| - α`` of
    :func:`margin_at`); ``κ = -1`` where the ball is not used (``alpha`` above half the
    smallest limit, a zero limit,
    a speed above :data:`PRUNE_REACH` or not finite).

    With ``x = q - p``, for the braking margin of (5.2) (with ``α_max``, section 5.1): ``g_k
    <= c`` gives ``||x||² - c ||x|| <= κ (v · x)⁺`` (the brake term
    of :func:`margin_at` is at most ``||v|| (v · x)⁺ / (2 D ||x||)``), i.e. ``R² <= c ||x|| +
    ρ²`` with ``R = ||x - κ v / 2||``; for ``c >= 0``, ``||x|| <= R + ρ`` gives ``R <= ρ +
    c``; for ``c < 0`` the same at ``c = 0``. Contrapositive: ``R > ρ + max(c, 0)`` implies
    ``g_k > c``, and more: ``g_k >= R - ρ`` wherever ``R >= ρ``.
    """
    u_min = min(abs(u_max[0]), abs(u_max[1]), abs(u_max[2]))
    a = max(alpha, 0.0)
    speed = speed_of(v)
    if not (u_min > 0.0 and a <= 0.5 * u_min and speed <= PRUNE_REACH):
        return -1.0, 0.0
    k = speed / (2.0 * (u_min - a))
    return k, 0.5 * k * speed


@ieee_kernel
def margins_pruned(
    p: Array,
    v: Array,
    points: Array,
    u_max: Array,
    alpha: float,
    cap: float,
    g: Array,
    d: Array,
) -> bool:
    """:func:`margins` of the rows of ``points`` (shape (n, 3)) into ``g`` and ``d`` (shape
    (n,)), except for rows shown to have a margin above ``min(cap, the smallest margin so
    far)`` (m): those get ``inf`` in both. Returns whether any row was pruned.

    With ``cap = inf`` the first smallest entry of ``g`` (``_first_min``: index, value, its
    ``d``) is the unpruned one's. With a finite ``cap``: the same where the unpruned minimum
    is at most ``cap``; otherwise the minimum of ``g`` is above ``cap`` too.

    Proof: the row nearest the centre of the braking ball (:func:`braking_ball`) is evaluated
    first (``cap = inf``), then the rows in order; ``c`` is ``min(cap, smallest margin so
    far)``. A row at distance ``R`` from the ball's centre with ``R > (ρ + max(c, 0)) (1 +
    1e-12) +`` :data:`PRUNE_SLACK` has an exact margin ``>= R - ρ > c + 1e-6`` m, and its
    computed margin differs from the exact one by under ``1e-9 + 1e-14 ρ`` m (coordinates and
    speed below :data:`PRUNE_REACH`, ``alpha`` at most half the smallest limit: no division
    near zero), so it is
    above ``c``: not the first minimum, and not NaN (its inputs are finite). Every evaluated
    row gets :func:`margin_at`'s bits.
    """
    n = points.shape[0]
    speed = speed_of(v)
    kappa, rho = braking_ball(v, u_max, alpha)
    ok = kappa >= 0.0 and n > 0
    if ok:
        for i in range(3):
            if not (abs(p[i]) <= PRUNE_REACH):
                ok = False
    if not ok:
        for k in range(n):
            g[k], d[k] = margin_at(
                p, v, speed, points[k, 0], points[k, 1], points[k, 2], u_max, alpha
            )
        return False
    c0 = p[0] + 0.5 * kappa * v[0]
    c1 = p[1] + 0.5 * kappa * v[1]
    c2 = p[2] + 0.5 * kappa * v[2]
    first = -1
    inc = cap if cap < math.inf else math.inf  # NaN: no cap
    if not (cap < math.inf):  # the incumbent from the row nearest the centre
        first = 0
        near = math.inf
        for k in range(n):
            x0, x1, x2 = points[k, 0] - c0, points[k, 1] - c1, points[k, 2] - c2
            r2 = x0 * x0 + x1 * x1 + x2 * x2
            if r2 < near:
                near = r2
                first = k
        g[first], d[first] = margin_at(
            p, v, speed, points[first, 0], points[first, 1], points[first, 2], u_max, alpha
        )
        if g[first] < inc:
            inc = g[first]
    reach = PRUNE_REACH * PRUNE_REACH
    thr = (rho + max(inc, 0.0)) * (1.0 + 1e-12) + PRUNE_SLACK
    thr2 = thr * thr  # inf without a finite incumbent: nothing pruned
    pruned = False
    for k in range(n):
        if k == first:
            continue
        q0, q1, q2 = points[k, 0], points[k, 1], points[k, 2]
        x0, x1, x2 = q0 - c0, q1 - c1, q2 - c2
        r2 = x0 * x0 + x1 * x1 + x2 * x2
        if thr2 < r2 and r2 < reach:
            g[k] = math.inf
            d[k] = math.inf
            pruned = True
            continue
        gk, dk = margin_at(p, v, speed, q0, q1, q2, u_max, alpha)
        g[k], d[k] = gk, dk
        if gk < inc:
            inc = gk
            thr = (rho + max(inc, 0.0)) * (1.0 + 1e-12) + PRUNE_SLACK
            thr2 = thr * thr
    return pruned


@ieee_kernel
def coarse_at_most(
    prm: Array, samples: Array, p: Array, v: Array, u_max: Array, alpha: float, cap: float
) -> tuple[Array, float, float, float]:
    """:func:`closest_point` with ``refine=False`` where its margin is at most ``cap`` (m):
    the same bits; otherwise a margin above ``cap`` (possibly ``inf``; the point is then
    any) (:func:`margins_pruned`)."""
    sd, near = signed_distance(prm, p)
    if sd <= 0.0:
        return near, sd, sd, 0.0
    pts, h = coarse(prm, samples, p)
    n = pts.shape[0]
    g = np.empty(n)
    d = np.empty(n)
    margins_pruned(p, v, pts, u_max, alpha, cap, g, d)
    k = _first_min(g)
    return pts[k].copy(), g[k], d[k], h


# -- region surfaces ------------------------------------------------------------------------


@ieee_kernel
def _to_local(prm: Array, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """Box frame coordinates of a point: ``(x - c) @ rot``."""
    a0 = x0 - prm[R_CENTER]
    a1 = x1 - prm[R_CENTER + 1]
    a2 = x2 - prm[R_CENTER + 2]
    r = R_ROT
    return (
        a0 * prm[r] + a1 * prm[r + 3] + a2 * prm[r + 6],
        a0 * prm[r + 1] + a1 * prm[r + 4] + a2 * prm[r + 7],
        a0 * prm[r + 2] + a1 * prm[r + 5] + a2 * prm[r + 8],
    )


@ieee_kernel
def _rotate(prm: Array, a0: float, a1: float, a2: float) -> tuple[float, float, float]:
    """A box-frame vector in the world frame: ``a @ rot.T``."""
    r = R_ROT
    return (
        a0 * prm[r] + a1 * prm[r + 1] + a2 * prm[r + 2],
        a0 * prm[r + 3] + a1 * prm[r + 4] + a2 * prm[r + 5],
        a0 * prm[r + 6] + a1 * prm[r + 7] + a2 * prm[r + 8],
    )


@ieee_kernel
def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one value."""
    return min(max(x, lo), hi)


@ieee_kernel
def _box_project_local(prm: Array, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """Closest point of the rounded box surface to a box-frame point outside the box."""
    h0, h1, h2 = prm[R_HALF], prm[R_HALF + 1], prm[R_HALF + 2]
    n0, n1, n2 = _clip(x0, -h0, h0), _clip(x1, -h1, h1), _clip(x2, -h2, h2)
    w0, w1, w2 = x0 - n0, x1 - n1, x2 - n2
    n = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    if n < EPS:  # not expected near the surface; push out on the x face
        return n0 + prm[R_RHO], n1 + 0.0, n2 + 0.0
    s = prm[R_RHO] / max(n, EPS)
    return n0 + w0 * s, n1 + w1 * s, n2 + w2 * s


@ieee_kernel
def project_point(prm: Array, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """Closest surface point of the region to a point outside the obstacle, m."""
    if prm[R_SHIFTED] != 0.0:
        o0, o1, o2 = prm[R_OFFSET], prm[R_OFFSET + 1], prm[R_OFFSET + 2]
        y0, y1, y2 = _project_base(prm, x0 - o0, x1 - o1, x2 - o2)
        return y0 + o0, y1 + o1, y2 + o2
    return _project_base(prm, x0, x1, x2)


@ieee_kernel
def _project_base(prm: Array, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    c0, c1, c2 = prm[R_CENTER], prm[R_CENTER + 1], prm[R_CENTER + 2]
    if prm[R_KIND] == SPHERE:
        w0, w1, w2 = x0 - c0, x1 - c1, x2 - c2
        n = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        s = prm[R_RHO] / max(n, EPS)
        return c0 + w0 * s, c1 + w1 * s, c2 + w2 * s
    a0, a1, a2 = _to_local(prm, x0, x1, x2)
    b0, b1, b2 = _box_project_local(prm, a0, a1, a2)
    y0, y1, y2 = _rotate(prm, b0, b1, b2)
    return y0 + c0, y1 + c1, y2 + c2


@ieee_kernel
def project_in_place(prm: Array, x: Array) -> None:
    """:func:`project_point` of each row of ``x`` (shape (n, 3), m), written over it: the
    same operations in the same order (the region's kind and shift tested once)."""
    n = x.shape[0]
    shifted = prm[R_SHIFTED] != 0.0
    o0, o1, o2 = prm[R_OFFSET], prm[R_OFFSET + 1], prm[R_OFFSET + 2]
    c0, c1, c2 = prm[R_CENTER], prm[R_CENTER + 1], prm[R_CENTER + 2]
    if shifted:
        for k in range(n):
            x[k, 0], x[k, 1], x[k, 2] = x[k, 0] - o0, x[k, 1] - o1, x[k, 2] - o2
    if prm[R_KIND] == SPHERE:
        rho = prm[R_RHO]
        for k in range(n):
            w0, w1, w2 = x[k, 0] - c0, x[k, 1] - c1, x[k, 2] - c2
            nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
            s = rho / max(nw, EPS)
            x[k, 0], x[k, 1], x[k, 2] = c0 + w0 * s, c1 + w1 * s, c2 + w2 * s
    else:
        r = R_ROT
        h0, h1, h2 = prm[R_HALF], prm[R_HALF + 1], prm[R_HALF + 2]
        grow = prm[R_RHO]
        for k in range(n):
            a0, a1, a2 = x[k, 0] - c0, x[k, 1] - c1, x[k, 2] - c2
            l0 = a0 * prm[r] + a1 * prm[r + 3] + a2 * prm[r + 6]  # _to_local
            l1 = a0 * prm[r + 1] + a1 * prm[r + 4] + a2 * prm[r + 7]
            l2 = a0 * prm[r + 2] + a1 * prm[r + 5] + a2 * prm[r + 8]
            n0, n1, n2 = _clip(l0, -h0, h0), _clip(l1, -h1, h1), _clip(l2, -h2, h2)
            w0, w1, w2 = l0 - n0, l1 - n1, l2 - n2  # _box_project_local
            nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
            if nw < EPS:
                b0, b1, b2 = n0 + grow, n1 + 0.0, n2 + 0.0
            else:
                s = grow / max(nw, EPS)
                b0, b1, b2 = n0 + w0 * s, n1 + w1 * s, n2 + w2 * s
            y0 = b0 * prm[r] + b1 * prm[r + 1] + b2 * prm[r + 2]  # _rotate
            y1 = b0 * prm[r + 3] + b1 * prm[r + 4] + b2 * prm[r + 5]
            y2 = b0 * prm[r + 6] + b1 * prm[r + 7] + b2 * prm[r + 8]
            x[k, 0], x[k, 1], x[k, 2] = y0 + c0, y1 + c1, y2 + c2
    if shifted:
        for k in range(n):
            x[k, 0], x[k, 1], x[k, 2] = x[k, 0] + o0, x[k, 1] + o1, x[k, 2] + o2


@ieee_kernel
def normal_at(prm: Array, q0: float, q1: float, q2: float) -> tuple[float, float, float]:
    """Outward unit normal of the region surface at a surface point."""
    if prm[R_SHIFTED] != 0.0:
        q0, q1, q2 = q0 - prm[R_OFFSET], q1 - prm[R_OFFSET + 1], q2 - prm[R_OFFSET + 2]
    c0, c1, c2 = prm[R_CENTER], prm[R_CENTER + 1], prm[R_CENTER + 2]
    if prm[R_KIND] == SPHERE:
        rho = prm[R_RHO]
        return (q0 - c0) / rho, (q1 - c1) / rho, (q2 - c2) / rho
    a0, a1, a2 = _to_local(prm, q0, q1, q2)
    h0, h1, h2 = prm[R_HALF], prm[R_HALF + 1], prm[R_HALF + 2]
    w0, w1, w2 = a0 - _clip(a0, -h0, h0), a1 - _clip(a1, -h1, h1), a2 - _clip(a2, -h2, h2)
    n = max(math.sqrt(w0 * w0 + w1 * w1 + w2 * w2), EPS)
    return _rotate(prm, w0 / n, w1 / n, w2 / n)


@ieee_kernel
def signed_distance(prm: Array, p: Array) -> tuple[float, Array]:
    """Signed distance from ``p`` to the region surface (m, negative inside) and the nearest
    surface point, shape (3,)."""
    x0, x1, x2 = p[0], p[1], p[2]
    shifted = prm[R_SHIFTED] != 0.0
    if shifted:
        x0, x1, x2 = x0 - prm[R_OFFSET], x1 - prm[R_OFFSET + 1], x2 - prm[R_OFFSET + 2]
    c0, c1, c2 = prm[R_CENTER], prm[R_CENTER + 1], prm[R_CENTER + 2]
    out = np.empty(3)
    if prm[R_KIND] == SPHERE:
        w0, w1, w2 = x0 - c0, x1 - c1, x2 - c2
        n = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        if n > EPS:
            u0, u1, u2 = w0 / n, w1 / n, w2 / n
        else:
            u0, u1, u2 = 0.0, 0.0, 1.0
        rho = prm[R_RHO]
        d = n - rho
        out[0], out[1], out[2] = c0 + rho * u0, c1 + rho * u1, c2 + rho * u2
    else:
        a0, a1, a2 = _to_local(prm, x0, x1, x2)
        h0, h1, h2 = prm[R_HALF], prm[R_HALF + 1], prm[R_HALF + 2]
        r = prm[R_RHO]
        if abs(a0) - h0 > 0.0 or abs(a1) - h1 > 0.0 or abs(a2) - h2 > 0.0:
            n0, n1, n2 = _clip(a0, -h0, h0), _clip(a1, -h1, h1), _clip(a2, -h2, h2)
            w0, w1, w2 = a0 - n0, a1 - n1, a2 - n2
            n = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
            s = r / n
            b0, b1, b2 = n0 + w0 * s, n1 + w1 * s, n2 + w2 * s
            d = n - r
        else:
            g0, g1, g2 = h0 - abs(a0), h1 - abs(a1), h2 - abs(a2)
            b0, b1, b2 = a0, a1, a2
            if g0 <= g1 and g0 <= g2:  # argmin: the first smallest gap
                b0 = math.copysign(h0 + r, a0 if a0 != 0 else 1.0)
                d = -g0 - r
            elif g1 <= g2:
                b1 = math.copysign(h1 + r, a1 if a1 != 0 else 1.0)
                d = -g1 - r
            else:
                b2 = math.copysign(h2 + r, a2 if a2 != 0 else 1.0)
                d = -g2 - r
        y0, y1, y2 = _rotate(prm, b0, b1, b2)
        out[0], out[1], out[2] = y0 + c0, y1 + c1, y2 + c2
    if shifted:
        out[0] += prm[R_OFFSET]
        out[1] += prm[R_OFFSET + 1]
        out[2] += prm[R_OFFSET + 2]
    return d, out


@ieee_kernel
def coarse(prm: Array, samples: Array, p: Array) -> tuple[Array, float]:
    """Surface samples covering everything the robot at ``p`` can see (shape (n, 3), m) and
    their spacing (m): a sphere's visible cap on rings of equal polar step (a little beyond
    the silhouette), or a box's precomputed face grids."""
    shifted = prm[R_SHIFTED] != 0.0
    o0, o1, o2 = prm[R_OFFSET], prm[R_OFFSET + 1], prm[R_OFFSET + 2]
    if prm[R_KIND] != SPHERE:
        if not shifted:
            return samples, prm[R_SPACING]
        pts = np.empty_like(samples)
        for k in range(samples.shape[0]):
            pts[k, 0] = samples[k, 0] + o0
            pts[k, 1] = samples[k, 1] + o1
            pts[k, 2] = samples[k, 2] + o2
        return pts, prm[R_SPACING]
    x0, x1, x2 = p[0], p[1], p[2]
    if shifted:
        x0, x1, x2 = x0 - o0, x1 - o1, x2 - o2
    c0, c1, c2 = prm[R_CENTER], prm[R_CENTER + 1], prm[R_CENTER + 2]
    rho = prm[R_RHO]
    w0, w1, w2 = x0 - c0, x1 - c1, x2 - c2
    dist = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    if dist > EPS:
        x, y, z = w0 / dist, w1 / dist, w2 / dist
    else:
        x, y, z = 0.0, 0.0, 1.0
    cap = math.acos(min(1.0, rho / dist)) if dist > rho else math.pi / 2
    cap = min(math.pi, cap * 1.05 + 0.02)
    # a = axis x e_x (or axis x e_y near the x axis), b = axis x a
    if abs(x) < 0.9:
        a0, a1, a2 = 0.0, z, -y
    else:
        a0, a1, a2 = -z, 0.0, x
    na = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    a0, a1, a2 = a0 / na, a1 / na, a2 / na
    b0, b1, b2 = y * a2 - z * a1, z * a0 - x * a2, x * a1 - y * a0
    n = SPHERE_FRACTIONS.shape[0]
    pts = np.empty((n, 3))
    sp, cp = 0.0, 1.0  # sin and cos of the polar angle, evaluated once per ring
    for k in range(n):
        if k == 0 or SPHERE_FRACTIONS[k] != SPHERE_FRACTIONS[k - 1]:
            phi = SPHERE_FRACTIONS[k] * cap
            sp, cp = math.sin(phi), math.cos(phi)
        l0, l1, l2 = sp * SPHERE_COS[k], sp * SPHERE_SIN[k], cp
        pts[k, 0] = c0 + rho * (l0 * a0 + l1 * b0 + l2 * x)
        pts[k, 1] = c1 + rho * (l0 * a1 + l1 * b1 + l2 * y)
        pts[k, 2] = c2 + rho * (l0 * a2 + l1 * b2 + l2 * z)
        if shifted:
            pts[k, 0] += o0
            pts[k, 1] += o1
            pts[k, 2] += o2
    return pts, rho * cap / RINGS


# -- the search -----------------------------------------------------------------------------


@ieee_kernel
def coarse_error_bound(spacing: float, speed: float, distance: float, decel: float) -> float:
    """How far a coarse search's minimum may lie above the true one, m:
    ``0.5 h (1 + ||v||² / (decel · d)) + 1 cm`` (:func:`navstack.robots.quad.geometry.
    coarse_error_bound`)."""
    return 0.5 * spacing * (1.0 + speed * speed / (max(decel, 1e-9) * max(distance, 1e-3))) + 0.01


@ieee_kernel
def _first_min(x: Array) -> int:
    """``np.argmin``: the first smallest entry (the first NaN if any)."""
    k = 0
    for i in range(x.shape[0]):
        if math.isnan(x[i]):
            return i
        if x[i] < x[k]:
            k = i
    return k


@ieee_kernel
def pattern_search(
    prm: Array,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    q: Array,
    best: Array,
    h: float,
    tol: float,
) -> tuple[Array, Array]:
    """Refine surface points ``q`` (shape (m, 3), margins ``best``) from step ``h`` to
    ``tol`` (m): a 7 x 7 grid spanning ±step in the tangent plane, turned by 0.7 rad every
    iteration (a fixed grid can stall on the ridges where the limiting axis of U_k,max
    changes), projected onto the surface; move to its best point, shrink the step to a
    third."""
    m = q.shape[0]
    q = q.copy()
    best = best.copy()
    speed = speed_of(v)
    npat = OFFSETS.shape[0]
    gc = np.empty(npat)
    cand = np.empty((npat, 3))
    step = h
    turn = 0.0
    while step > tol:
        c, s = math.cos(turn), math.sin(turn)
        turn += 0.7
        for i in range(m):
            n0, n1, n2 = normal_at(prm, q[i, 0], q[i, 1], q[i, 2])
            if abs(n0) < 0.9:  # t1 = n x e_x
                t0, t1, t2 = n1 * 0.0 - n2 * 0.0, n2 * 1.0 - n0 * 0.0, n0 * 0.0 - n1 * 1.0
            else:  # t1 = n x e_y
                t0, t1, t2 = n1 * 0.0 - n2 * 1.0, n2 * 0.0 - n0 * 0.0, n0 * 1.0 - n1 * 0.0
            nt = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
            t0, t1, t2 = t0 / nt, t1 / nt, t2 / nt
            s0, s1, s2 = n1 * t2 - n2 * t1, n2 * t0 - n0 * t2, n0 * t1 - n1 * t0
            a0, a1, a2 = c * t0 + s * s0, c * t1 + s * s1, c * t2 + s * s2
            b0, b1, b2 = c * s0 - s * t0, c * s1 - s * t1, c * s2 - s * t2
            # two passes (the pattern, then its margins): the same operations per point as
            # project_point and margin_at, in loops short enough to overlap
            for k in range(npat):
                e = OFFSETS[k, 0] * step
                f = OFFSETS[k, 1] * step
                cand[k, 0] = q[i, 0] + (e * a0 + f * b0)
                cand[k, 1] = q[i, 1] + (e * a1 + f * b1)
                cand[k, 2] = q[i, 2] + (e * a2 + f * b2)
            project_in_place(prm, cand)
            for k in range(npat):
                gc[k], _ = margin_at(p, v, speed, cand[k, 0], cand[k, 1], cand[k, 2], u_max, alpha)
            j = _first_min(gc)
            q[i, 0], q[i, 1], q[i, 2] = cand[j, 0], cand[j, 1], cand[j, 2]
            best[i] = gc[j]
        step /= GRID // 2
    return q, best


@ieee_kernel
def _dist(a: Array, b: Array) -> float:
    """``sqrt(sum((a - b)²))`` over 3 entries, m."""
    x0, x1, x2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)


@ieee_kernel
def closest_point(
    prm: Array,
    samples: Array,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    refine: bool,
    starts: int,
    tol: float,
) -> tuple[Array, float, float, float]:
    """p_n = argmin of ``g_k`` over the region surface (section 5.1): ``(point, margin,
    distance, spacing)`` (m; spacing 0 inside the region, where p_n is the nearest surface
    point and the margin is the negative signed distance).

    Coarse samples first; then the ``starts`` best samples (at least 1.5 sample spacings
    apart, taken in the order of a stable sort of their margins) are refined by
    :func:`pattern_search` to ``tol``; ``refine=False``: the best coarse sample.
    """
    sd, near = signed_distance(prm, p)
    if sd <= 0.0:
        return near, sd, sd, 0.0
    pts, h = coarse(prm, samples, p)
    g, d = margins(p, v, pts, u_max, alpha)
    if not refine:
        k = _first_min(g)
        return pts[k].copy(), g[k], d[k], h
    return refine_samples(prm, p, v, u_max, alpha, pts, g, h, starts, tol)


@ieee_kernel
def _next_in_order(g: Array, taken: BoolArray) -> int:
    """The next entry of a stable argsort of ``g`` (NaN last) among those not ``taken``
    (marked taken): the first smallest."""
    k = -1
    for i in range(g.shape[0]):
        if taken[i]:
            continue
        if k < 0 or g[i] < g[k] or (math.isnan(g[k]) and not math.isnan(g[i])):
            k = i
    taken[k] = True
    return k


@ieee_kernel
def refine_samples(
    prm: Array,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    pts: Array,
    g: Array,
    h: float,
    starts: int,
    tol: float,
) -> tuple[Array, float, float, float]:
    """The refining half of :func:`closest_point` from its coarse samples ``pts`` (shape (n,
    3), m), their margins ``g`` (shape (n,), m) and spacing ``h`` (m): ``(point, margin,
    distance, spacing)``."""
    n = g.shape[0]
    # the first 4 * starts entries of a stable argsort (NaN last), each found when the
    # selection below first looks at it (with one start, only the first is ever needed)
    want = min(4 * starts, n)
    taken = np.zeros(n, dtype=np.bool_)
    chosen = np.empty(starts, dtype=np.int64)
    chosen[0] = _next_in_order(g, taken)
    count = 1
    lim = (1.5 * h) * (1.5 * h)
    for _ in range(1, want):
        if count == starts:
            break
        k = _next_in_order(g, taken)
        far = True
        for c in range(count):
            x0 = pts[k, 0] - pts[chosen[c], 0]
            x1 = pts[k, 1] - pts[chosen[c], 1]
            x2 = pts[k, 2] - pts[chosen[c], 2]
            if not (x0 * x0 + x1 * x1 + x2 * x2 > lim):
                far = False
                break
        if far:
            chosen[count] = k
            count += 1
    q0 = np.empty((count, 3))
    g0 = np.empty(count)
    for c in range(count):
        q0[c] = pts[chosen[c]]
        g0[c] = g[chosen[c]]
    q, best = pattern_search(prm, p, v, u_max, alpha, q0, g0, h, tol)
    k = _first_min(best)
    return q[k].copy(), best[k], _dist(q[k], p), h


@ieee_kernel
def refine_from(
    prm: Array,
    p: Array,
    v: Array,
    u_max: Array,
    alpha: float,
    start: Array,
    step: float,
    tol: float,
) -> tuple[Array, float, float]:
    """Local pattern search from ``start`` projected onto the surface (the basin of a
    previous p_n): ``(point, margin, distance)``, m."""
    q0 = np.empty((1, 3))
    q0[0, 0], q0[0, 1], q0[0, 2] = project_point(prm, start[0], start[1], start[2])
    g0, _ = margins(p, v, q0, u_max, alpha)
    q, best = pattern_search(prm, p, v, u_max, alpha, q0, g0, step, tol)
    return q[0].copy(), best[0], _dist(q[0], p)


@ieee_kernel
def project_rows(prm: Array, x: Array) -> Array:
    """:func:`project_point` for each row of ``x`` (shape (n, 3)), m."""
    out = np.empty_like(x)
    for k in range(x.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = project_point(prm, x[k, 0], x[k, 1], x[k, 2])
    return out


@ieee_kernel
def box_frame_rows(prm: Array, x: Array) -> Array:
    """The box's rounded surface points closest to box-frame points ``x`` (shape (n, 3)),
    in the box frame, m (the box's coarse samples before they are placed)."""
    out = np.empty_like(x)
    for k in range(x.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = _box_project_local(prm, x[k, 0], x[k, 1], x[k, 2])
    return out


@ieee_kernel
def normal_rows(prm: Array, q: Array) -> Array:
    """:func:`normal_at` for each row of ``q`` (shape (n, 3))."""
    out = np.empty_like(q)
    for k in range(q.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = normal_at(prm, q[k, 0], q[k, 1], q[k, 2])
    return out


@ieee_kernel
def accel_norms(directions: Array, u_max: Array) -> Array:
    """||U_k,max|| for unit directions (rows of ``directions``, shape (n, 3)): where each ray
    meets the box ``|u_i| <= u_i,max``, ``1 / max_i(|e_i| / u_i,max)`` (Fig 5.1), m/s²."""
    n = directions.shape[0]
    out = np.empty(n)
    for k in range(n):
        e = directions[k]
        out[k] = 1.0 / max(abs(e[0]) / u_max[0], abs(e[1]) / u_max[1], abs(e[2]) / u_max[2])
    return out
