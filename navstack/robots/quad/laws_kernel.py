"""Compiled chapter-5 laws of the translational quad-rotor (the one implementation of each).

:mod:`navstack.robots.quad.laws` documents the laws and wraps these kernels: the tracking law
((5.14) saturated as in (5.17)/(5.21)), U_k,max (Fig 5.1) and the avoidance law (5.9), the
velocity cut-off of section 6.1, the exact step of the double integrator (4.1) with its
cut-off, the bounds' barrier rows and their per-axis filter, the margin rates of fixed surface
points, the multi-obstacle avoidance QP (through :func:`navstack.kernels.qp.qp_solve`), and
the slide's direction and wish. Vectors are shape (3,) arrays; sums of products run left to
right.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import ieee_kernel
from navstack.kernels.qp import QP_OK, qp_solve
from navstack.robots.quad.search_kernel import EPS, margins

Array = NDArray[np.float64]

HOW_THESIS, HOW_SLIDE, HOW_CLOSEST, HOW_MAXMIN = 0, 1, 2, 3
"""How :func:`shared_avoidance` chose its command."""

HOW_NAMES = ("thesis", "slide", "closest", "maxmin")
"""Names of the ``HOW_*`` codes."""

TAU = 1e-4
"""Step of the central differences in :func:`margin_rate` (s along the motion, m/s in v)."""

SLIDE_PICK = 0.05
"""Smallest ``||P ĝ||`` (the sine of the angle between the goal direction and the normal) at
which the goal's projection picks the slide's side; below it the approach counts as head-on."""

SLIDE_KEEP = 0.5
"""Smallest length of the previous slide direction projected onto the current tangent plane
for it to be kept (the plane turned by less than 60°)."""

SLIDE_OFFSET = 0.05
"""Smallest offset of the robot from the obstacle's centre, across the normal (m), that picks
the side of a head-on slide; the disturbance moves a robot flying straight by millimetres."""

SLIDE_BRAKE = 0.1
"""Approach speed toward p_n (m/s) at and above which the slide's wish brakes with all of
U_n,max; below it the wish's share of U_n,max falls linearly to none at rest."""

SLIDE_FACE = 0.1
"""Distance of the robot's centre from a face of the map's bounds (m) within which the slide's
direction may not point out through that face (:func:`slide_faces`)."""


@ieee_kernel
def dot3(a: Array, b: Array) -> float:
    """``a · b`` of two 3-vectors, summed in order."""
    return float(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])


@ieee_kernel
def norm3(a: Array) -> float:
    """``||a||`` of a 3-vector (``sqrt`` of :func:`dot3`)."""
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@ieee_kernel
def tracking(
    p: Array, v: Array, r_p: Array, r_v: Array, r_a: Array, alpha: Array, u_max: Array
) -> Array:
    """Safe-mode law ``u_i = σ_i(ε_i + r̈_i + (1 + α_i) ε̇_i)`` ((5.14) saturated), m/s²."""
    out = np.empty(3)
    for i in range(3):
        x = (r_p[i] - p[i]) + r_a[i] + (1.0 + alpha[i]) * (r_v[i] - v[i])
        out[i] = min(max(x, -u_max[i]), u_max[i])
    return out


@ieee_kernel
def accel_along(direction: Array, u_max: Array) -> Array:
    """U_k,max: the largest acceleration in the box of limits along ``direction`` (Fig 5.1),
    m/s²; ``1 / max_i(|e_i| / u_i,max)`` along the unit ``e``."""
    n = norm3(direction)
    if n < EPS:
        raise ValueError("U_k,max needs a non-zero direction")
    e0, e1, e2 = direction[0] / n, direction[1] / n, direction[2] / n
    s = 1.0 / max(abs(e0) / u_max[0], abs(e1) / u_max[1], abs(e2) / u_max[2])
    out = np.empty(3)
    out[0], out[1], out[2] = e0 * s, e1 * s, e2 * s
    return out


@ieee_kernel
def avoidance(p: Array, p_n: Array, normal: Array, u_max: Array) -> Array:
    """Unsafe-mode law (5.9): ``U_n,max`` along ``p - p_n`` (along ``normal`` on or inside the
    surface, where ``p - p_n`` does not point away), m/s²."""
    away = p - p_n
    if norm3(away) < 1e-9 or dot3(away, normal) <= 0.0:
        away = normal
    return accel_along(away, u_max)


@ieee_kernel
def cutoff(u: Array, v: Array, dt: float, v_max: Array, u_max: Array) -> Array:
    """The velocity cut-off of section 6.1: ``u_i`` limited so that ``v_i + u_i dt`` stays
    within ``±v_i,max`` (pulling an axis beyond it back), within ``±u_i,max``, m/s²
    (``v_max`` infinite: a no-op)."""
    if math.isinf(v_max[0]):
        return u.copy()
    out = np.empty(3)
    for i in range(3):
        vi, cap, ui, um = v[i], v_max[i], u[i], u_max[i]
        hi = (cap - vi) / dt  # negative when beyond the cut-off: pulls back
        lo = (-cap - vi) / dt
        if vi <= cap:
            hi = max(hi, 0.0)
        if vi >= -cap:
            lo = min(lo, 0.0)
        out[i] = min(max(min(max(ui, lo), hi), -um), um)
    return out


@ieee_kernel
def axis_step(p: float, v: float, a: float, dt: float, vmax: float) -> tuple[float, float]:
    """Exact step of one axis of (4.1) with the velocity held within ±vmax: (m, m/s)."""
    v = min(max(v, -vmax), vmax)
    v1 = v + a * dt
    if (-vmax <= v1 and v1 <= vmax) or a == 0.0:
        return p + v * dt + 0.5 * a * dt * dt, v1
    cap = math.copysign(vmax, a)
    ts = (cap - v) / a  # time at which the cut-off is reached (0 <= ts < dt)
    return p + v * ts + 0.5 * a * ts * ts + cap * (dt - ts), cap


@ieee_kernel
def integrate(
    p: Array, v: Array, u: Array, delta: Array, dt: float, u_max: Array, v_max: Array
) -> tuple[Array, Array]:
    """(4.1), ``p̈ = u - δ``: ``u`` clipped to ±u_max, each axis exact with the velocity
    cut-off (:func:`axis_step`; ``v_max`` infinite: none): (position m, velocity m/s)."""
    op = np.empty(3)
    ov = np.empty(3)
    for i in range(3):
        a = min(max(u[i], -u_max[i]), u_max[i]) - delta[i]
        op[i], ov[i] = axis_step(p[i], v[i], a, dt, v_max[i])
    return op, ov


@ieee_kernel
def model_step(
    p: Array, v: Array, u: Array, dt: float, u_max: Array, v_max: Array
) -> tuple[Array, Array]:
    """:func:`integrate` without disturbance (the controller's predictions)."""
    return integrate(p, v, u, np.zeros(3), dt, u_max, v_max)


@ieee_kernel
def bound_rows(
    p: Array, v: Array, low: Array, high: Array, u_max: Array, alpha: Array, rate: float
) -> tuple[Array, Array, Array, NDArray[np.int64]]:
    """The faces of the map's bounds whose barrier row can bind
    (:func:`navstack.robots.quad.laws.bound_rows`): ``(c, grad, h, axis)``, shapes (m,),
    (m, 3), (m,), (m,), in the order high then low face of x, y, z."""
    cs = np.empty(6)
    gs = np.zeros((6, 3))
    hs = np.empty(6)
    ax = np.empty(6, dtype=np.int64)
    m = 0
    for i in range(3):
        decel = max(u_max[i] - alpha[i], 1e-9)
        vi = v[i]
        reach = abs(vi) * (1.0 + (u_max[i] + alpha[i]) / decel) / rate + 0.05
        for j in range(2):
            side = 1.0 if j == 0 else -1.0
            d = high[i] - p[i] if j == 0 else p[i] - low[i]
            w = side * vi
            h = d - w * abs(w) / (2.0 * decel)
            if h > reach:
                continue
            gs[m, i] = -abs(w) / decel * side
            cs[m] = -w
            hs[m] = h
            ax[m] = i
            m += 1
    return cs[:m].copy(), gs[:m].copy(), hs[:m].copy(), ax[:m].copy()


@ieee_kernel
def bounds_clip(
    u: Array, c: Array, grad: Array, h: Array, u_max: Array, alpha: Array, rate: float
) -> Array:
    """``u`` held to the bounds' rows ``ḣ_j >= -κ h_j`` under every δ: ``u`` clipped per axis
    (:func:`navstack.robots.quad.laws.bounds_filter`), m/s²."""
    lo = np.empty(3)
    hi = np.empty(3)
    for i in range(3):
        lo[i] = -u_max[i]
        hi[i] = u_max[i]
    for j in range(c.shape[0]):
        i = 0  # argmax |g|: the first largest
        for k in range(1, 3):
            if abs(grad[j, k]) > abs(grad[j, i]):
                i = k
        k_ = grad[j, i]  # -(|w| / D_i) s
        if k_ == 0.0:
            continue  # at rest along the axis: no command changes the rate
        limit = (-rate * h[j] - c[j] + abs(k_) * alpha[i]) / k_
        if k_ < 0.0:  # s = +1 (a high face): u_i <= limit
            hi[i] = min(hi[i], limit)
        else:
            lo[i] = max(lo[i], limit)
    out = np.empty(3)
    for i in range(3):
        top = max(hi[i], lo[i])
        out[i] = min(max(u[i], lo[i]), top)
    return out


@ieee_kernel
def margin_rate(
    p: Array, v: Array, points: Array, u_max: Array, alpha_max: float
) -> tuple[Array, Array]:
    """``ġ_k = c_k + G_k · a`` of the braking margins at fixed points (central differences;
    :func:`navstack.robots.quad.laws.margin_rate`): ``c`` (m,), m/s, and ``G`` (m, 3), s."""
    n = points.shape[0]
    pp = np.empty(3)
    pm = np.empty(3)
    for i in range(3):
        pp[i] = p[i] + TAU * v[i]
        pm[i] = p[i] - TAU * v[i]
    gp, _ = margins(pp, v, points, u_max, alpha_max)
    gm, _ = margins(pm, v, points, u_max, alpha_max)
    c = (gp - gm) / (2.0 * TAU)
    grad = np.empty((n, 3))
    vp = np.empty(3)
    vm = np.empty(3)
    for i in range(3):
        for j in range(3):
            step = TAU if j == i else 0.0
            vp[j] = v[j] + step
            vm[j] = v[j] - step
        hp, _ = margins(p, vp, points, u_max, alpha_max)
        hm, _ = margins(p, vm, points, u_max, alpha_max)
        for k in range(n):
            grad[k, i] = (hp[k] - hm[k]) / (2.0 * TAU)
    return c, grad


@ieee_kernel
def _row_dot_abs(g: Array, k: int, x: Array) -> float:
    """``|g_k| · x``, summed in order."""
    return float(abs(g[k, 0]) * x[0] + abs(g[k, 1]) * x[1] + abs(g[k, 2]) * x[2])


@ieee_kernel
def _row_dot(g: Array, k: int, x: Array) -> float:
    """``g_k · x``, summed in order."""
    return float(g[k, 0] * x[0] + g[k, 1] * x[1] + g[k, 2] * x[2])


@ieee_kernel
def shared_avoidance(
    p: Array,
    v: Array,
    u_n: Array,
    points: Array,
    g: Array,
    u_max: Array,
    alpha: Array,
    alpha_max: float,
    rate: float,
    hold_pn: bool,
    has_wish: bool,
    wish: Array,
    b_c: Array,
    b_grad: Array,
    b_h: Array,
) -> tuple[Array, int]:
    """The avoidance command with obstacles near their thresholds
    (:func:`navstack.robots.quad.laws.shared_avoidance_command`): ``(u, how)``, m/s² and a
    ``HOW_*`` code. ``b_*`` are the bounds' rows (none: zero rows).

    Raises
    ------
    ValueError
        When the max-min QP has no solution (as ``quadprog`` would).
    """
    m = g.shape[0]
    for k in range(m):
        if not math.isfinite(g[k]):  # ||U_k,max|| <= α somewhere: no finite margin (5.2)
            return u_n.copy(), HOW_THESIS
    c, grad = margin_rate(p, v, points, u_max, alpha_max)
    for k in range(m):
        if not math.isfinite(c[k]):
            return u_n.copy(), HOW_THESIS
        for i in range(3):
            if not math.isfinite(grad[k, i]):
                return u_n.copy(), HOW_THESIS
    nb = b_c.shape[0]
    rows = m + nb
    need = np.empty(rows)
    allg = np.empty((rows, 3))
    for k in range(m):
        floor = -rate * g[k]
        wd = _row_dot_abs(grad, k, alpha)  # max over |δ_i| <= α_i
        if k == 0 and (not hold_pn or g[0] < 0.0):  # p_n: no worse than (5.9) itself
            floor = min(floor, c[0] + _row_dot(grad, 0, u_n) - wd)
        need[k] = floor - c[k] + wd
        allg[k] = grad[k]
    for j in range(nb):
        need[m + j] = -rate * b_h[j] - b_c[j] + _row_dot_abs(b_grad, j, alpha)
        allg[m + j] = b_grad[j]
    if not has_wish:
        target = u_n
        ok = True
        for k in range(rows):
            if not (_row_dot(allg, k, u_n) >= need[k] - 1e-12):
                ok = False
                break
        if ok:
            return u_n.copy(), HOW_THESIS
    else:
        target = wish
        ok = True
        for i in range(3):
            if not (abs(wish[i]) <= u_max[i]):
                ok = False
        if ok:
            for k in range(rows):
                if not (_row_dot(allg, k, wish) >= need[k] - 1e-12):
                    ok = False
                    break
        if ok:
            return wish.copy(), HOW_SLIDE
    scale = np.empty(3)
    for i in range(3):
        scale[i] = 1.0 / (u_max[i] * u_max[i])  # distance to the target in units of u_max
    cons = rows + 6
    bvec = np.empty(cons)
    cmat = np.zeros((3, cons))
    for k in range(rows):
        bvec[k] = need[k]
        for i in range(3):
            cmat[i, k] = allg[k, i]
    for i in range(3):
        cmat[i, rows + i] = 1.0
        cmat[i, rows + 3 + i] = -1.0
        bvec[rows + i] = -u_max[i]
        bvec[rows + 3 + i] = -u_max[i]
    gmat = np.zeros((3, 3))
    avec = np.empty(3)
    for i in range(3):
        gmat[i, i] = scale[i]
        avec[i] = scale[i] * target[i]
    sol, _, code = qp_solve(gmat, avec, cmat, bvec, 0)
    how = HOW_CLOSEST
    if code != QP_OK:  # no command meets them all: maximise the smallest slack
        how = HOW_MAXMIN
        eps = 1e-4
        gq = np.zeros((4, 4))
        aq = np.empty(4)
        for i in range(3):
            gq[i, i] = eps * scale[i]
            aq[i] = eps * scale[i] * u_n[i]
        gq[3, 3] = eps
        aq[3] = 1.0
        cq = np.zeros((4, cons))
        for k in range(rows):
            for i in range(3):
                cq[i, k] = allg[k, i]
            cq[3, k] = -1.0
        for i in range(3):
            cq[i, rows + i] = 1.0
            cq[i, rows + 3 + i] = -1.0
        full, _, code = qp_solve(gq, aq, cq, bvec, 0)
        if code == 1:
            raise ValueError("constraints are inconsistent, no solution")
        if code == 2:
            raise ValueError("matrix G is not positive definite")
        sol = full[:3].copy()
    out = np.empty(3)
    for i in range(3):
        out[i] = min(max(sol[i], -u_max[i]), u_max[i])
    return out, how


@ieee_kernel
def _tangent(x: Array, n: Array) -> Array:
    """``x - (x · n) n``."""
    s = dot3(x, n)
    out = np.empty(3)
    for i in range(3):
        out[i] = x[i] - s * n[i]
    return out


@ieee_kernel
def slide_faces(p: Array, low: Array, high: Array) -> Array:
    """Outward unit normals of the bounds' faces within :data:`SLIDE_FACE` of ``p``, shape
    (k, 3), k <= 3 (a box's centre is near at most one face per axis); in the order x, y, z."""
    faces = np.zeros((3, 3))
    k = 0
    for i in range(3):
        if high[i] - p[i] <= SLIDE_FACE:
            faces[k, i] = 1.0
            k += 1
        elif p[i] - low[i] <= SLIDE_FACE:
            faces[k, i] = -1.0
            k += 1
    return faces[:k].copy()


@ieee_kernel
def _cone_tangent(x: Array, n: Array, faces: Array) -> Array:
    """The projection of ``x`` onto the cone ``{t : t · n = 0, t · f_j <= 0}``, ``f_j`` the rows
    of ``faces`` (shape (k, 3), k <= 3): the tangent directions that do not leave the box.

    The projection onto a polyhedral cone is the projection onto the span of one of its faces;
    each subset of the ``f_j`` held as equalities gives one, and the longest feasible one is the
    closest point of the cone (``||x - t||² = ||x||² - ||t||²`` for orthogonal projections).
    With no faces it is :func:`_tangent`.
    """
    k = faces.shape[0]
    if k == 0:
        return _tangent(x, n)
    best = np.zeros(3)
    best_len = -1.0
    basis = np.empty((4, 3))
    for mask in range(1 << k):
        basis[0] = n  # Gram-Schmidt on n and the faces held as equalities
        m = 1
        for j in range(k):
            if mask & (1 << j):
                b = faces[j].copy()
                for q in range(m):
                    b = _tangent(b, basis[q])
                lb = norm3(b)
                if lb > 1e-9:
                    basis[m] = b / lb
                    m += 1
        t = x.copy()
        for q in range(m):
            t = _tangent(t, basis[q])
        ok = True
        for j in range(k):
            if not (mask & (1 << j)) and dot3(t, faces[j]) > 1e-12:
                ok = False
        lt = norm3(t)
        if ok and lt > best_len:
            best = t
            best_len = lt
    return best


@ieee_kernel
def slide_direction(
    normal: Array,
    p: Array,
    goal: Array,
    has_previous: bool,
    previous: Array,
    has_interior: bool,
    interior: Array,
    faces: Array,
) -> Array:
    """Unit direction of the slide along the surface at p_n (beyond the thesis;
    :func:`navstack.robots.quad.laws.slide_direction`); every candidate is projected onto the
    tangent directions that do not leave the box through ``faces`` (:func:`slide_faces`)."""
    nn = norm3(normal)
    n = np.empty(3)
    for i in range(3):
        n[i] = normal[i] / nn
    if has_previous:
        t = _cone_tangent(previous, n, faces)
        if norm3(t) >= SLIDE_KEEP:
            return t / norm3(t)
    to_goal = goal - p
    gl = norm3(to_goal)
    ghat = to_goal / gl if gl > 1e-9 else np.zeros(3)
    t = _cone_tangent(ghat, n, faces)
    length = norm3(t)
    if length >= SLIDE_PICK:
        return t / length
    if has_interior:
        t = _cone_tangent(p - interior, n, faces)
        length = norm3(t)
        if length >= SLIDE_OFFSET:
            return t / length
    k = faces.shape[0]
    if k > 0:  # into the box, away from the faces it is near
        inward = np.zeros(3)
        for j in range(k):
            inward -= faces[j]
        t = _cone_tangent(inward, n, faces)
        length = norm3(t)
        if length >= SLIDE_PICK:
            return t / length
    left = np.empty(3)  # e_z × ĝ
    left[0], left[1], left[2] = -ghat[1], ghat[0], 0.0
    t = _cone_tangent(left, n, faces)
    length = norm3(t)
    if length >= 1e-3:
        return t / length
    ex = np.zeros(3)
    ex[0] = 1.0
    ey = np.zeros(3)
    ey[1] = 1.0
    if k == 0:
        t = _tangent(ex, n)
        length = norm3(t)
        if length >= 0.1:
            return t / length
        t = _tangent(ey, n)  # n along e_x: e_y is in the plane
        return t / norm3(t)
    best = np.zeros(3)  # near faces: the longest of the axes' projections that stay inside
    best_len = 0.0
    for i in range(6):
        axis = np.zeros(3)
        axis[i % 3] = 1.0 if i < 3 else -1.0
        t = _cone_tangent(axis, n, faces)
        length = norm3(t)
        if length > best_len:
            best = t
            best_len = length
    if best_len > 1e-9:
        return best / best_len
    t = _tangent(ex, n)  # boxed in (no tangent direction stays inside): the faces ignored
    if norm3(t) < 0.1:
        t = _tangent(ey, n)
    return t / norm3(t)


@ieee_kernel
def slide_wish(
    u_n: Array,
    direction: Array,
    normal: Array,
    p: Array,
    p_n: Array,
    v: Array,
    speed: float,
    gain: float,
) -> Array:
    """``β U_n,max + gain (speed t - v_T) - gain max(v · n, 0) n``, m/s²
    (:func:`navstack.robots.quad.laws.slide_wish`)."""
    w = p_n - p
    d = norm3(w)
    toward = dot3(v, w) / d if d > 1e-9 else -dot3(v, normal)
    beta = min(max(toward / SLIDE_BRAKE, 0.0), 1.0)
    v_n = dot3(v, normal)
    out = np.empty(3)
    for i in range(3):
        v_t = v[i] - v_n * normal[i]
        retreat = max(v_n, 0.0) * normal[i]
        out[i] = beta * u_n[i] + gain * (speed * direction[i] - v_t - retreat)
    return out


@ieee_kernel
def lyapunov6(error: Array) -> float:
    """V(ε) = ½ ||ε||² of (5.7), ε shape (6,), m², summed in order."""
    s = 0.0
    for i in range(6):
        s += error[i] * error[i]
    return 0.5 * s
