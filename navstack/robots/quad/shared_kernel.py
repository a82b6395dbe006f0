"""The compiled tick of the quad-rotor's shared controller (the one implementation of its rules).

:class:`navstack.robots.quad.shared.QuadSharedController` documents the rules (the switch
(5.2) sampled or with its look-ahead hysteresis, the worst-point searches with their culling
balls, the sticky p_n basin, the near obstacles and their barrier rows, the slide, the map's
bounds, the velocity cut-off) and wraps :func:`shared_step` and :func:`sensing_ball`, which
run them on arrays.

Candidates travel as arrays, one row per obstacle in the sensor's order (nearest first):
``params`` (k, R_SIZE) region parameters (:mod:`~navstack.robots.quad.search_kernel`),
``samples`` (S, 3) every candidate's coarse samples one after another with ``s_start`` /
``s_count`` (k,), ``clear`` (k,) clearances from ``origin`` (3,), ``vel`` (k, 3) and ``moving``
(k,) the obstacles' velocities, and ``ids`` (k,) integer obstacle keys (the caller's interning
of the obstacle ids). A worst point is a float array laid out by the ``W_*`` indices; the
controller's memory and the tick's outputs are float arrays laid out by ``M_*`` and ``O_*``.
Settings travel in one float array laid out by the ``P_*`` indices
(:func:`navstack.robots.quad.shared.controller_params` fills it).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import ieee_kernel
from navstack.robots.quad.laws_kernel import TAU as RATE_STEP
from navstack.robots.quad.laws_kernel import (
    accel_along,
    avoidance,
    bound_rows,
    bounds_clip,
    cutoff,
    dot3,
    model_step,
    norm3,
    shared_avoidance,
    slide_direction,
    slide_faces,
    slide_wish,
    tracking,
)
from navstack.robots.quad.search_cache import Cache, cached_at_most, cached_search, new_cache
from navstack.robots.quad.search_kernel import (
    R_CENTER,
    R_SHIFTED,
    coarse_error_bound,
    margin_at,
    margins,
    normal_at,
    refine_from,
    signed_distance,
    speed_of,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

TIE = 0.05
"""Margins closer than this count as equal when keeping the previous p_n's basin, m."""

ROW_PRECISION = 0.1
"""Tolerance of a barrier row's point relative to the robot's distance from that surface:
the point is refined to ``min(1 cm, ROW_PRECISION d)``."""

ROW_DEPTH = 1.0
"""Distance of the virtual point behind the surface that linearises a row from inside its
region, m (:func:`barrier_row_point`)."""

CULL_SLACK = 1e-6
"""Margin of the near obstacles' exact ball test, m: a surface point ``ε`` outside the ball
of threshold ``c`` has a margin above ``c + ε`` (the ball of ``c + ε`` holds every point up
to that), so 1 µm covers the rounding of a margin (~1e-14 m) many times over."""

INERT_SLACK = 1e-6
"""Margin of :func:`_inert`'s test, m/s: covers the rounding of the central differences of
``margin_rate`` (~1e-10 m/s for margins under 100 m) many times over."""

COARSE, BAND, FULL, ANY = 0, 1, 2, 3
"""Search modes of :func:`worst_point`."""

# settings array layout
P_RADIUS = 0
P_DECEL = 1  # min_i u_i,max - α_max (1e-9 if not positive)
P_ALPHA_MAX = 2
P_VCAP = 3  # ||v_max|| (inf without a cut-off)
P_REACH_GAIN = 4  # ||u_max + α||
P_LITERAL = 5
P_ENTRY = 6
P_EXIT = 7
P_EXIT_HORIZON = 8
P_EXIT_STEPS = 9
P_LATENCY = 10
P_SHARED = 11
P_HOLD_PN = 12
P_SLIDE = 13
P_RATE = 14
P_SLIDE_SPEED = 15
P_SLIDE_GAIN = 16
P_SLIDE_MEMORY = 17
P_HAS_BOUNDS = 18
P_LOW = 19  # 3 entries
P_HIGH = 22  # 3 entries
P_UMAX = 25  # 3 entries
P_ALPHA = 28  # 3 entries
P_VMAX = 31  # 3 entries (inf without a cut-off)
P_SIZE = 34

# worst point layout
W_FOUND = 0
W_POINT = 1  # 3 entries
W_MARGIN = 4
W_DISTANCE = 5
W_CAND = 6  # candidate row
W_SPACING = 7
W_SIZE = 8

# memory layout
M_ZETA = 0
M_HAS_PN = 1
M_PN = 2  # 3 entries
M_ID = 5  # obstacle key of p_n (-1: none)
M_HAS_SLIDE = 6
M_SLIDE = 7  # 3 entries
M_SLIDE_TIME = 10
M_SIZE = 11

# outputs layout
O_U = 0  # 3 entries
O_ZETA = 3
O_MARGIN = 4
O_PN = 5  # 3 entries
O_DN = 8
O_DM = 9
O_CAND = 10  # candidate row of p_n (-1: none)
O_US = 11  # 3 entries
O_ERROR = 14  # 6 entries
O_V = 20
O_SIZE = 21


def initial_memory() -> Array:
    """The memory at the start of a run (tracking, no p_n, no slide)."""
    m = np.zeros(M_SIZE)
    m[M_ID] = -1.0
    m[M_SLIDE_TIME] = -math.inf
    return m


@ieee_kernel
def _ball(prm: Array, q: Array, w: Array, threshold: float) -> tuple[Array, float]:
    """Ball holding every point with margin <= ``threshold`` for the state ``(q, w)`` (centre,
    m; radius, m).

    ``d_k - ||w||² cos θ_k / (2 (||U_k|| - α)) <= c`` implies, with ``D = min_i u_i,max -
    α_max``, ``x = p_k - q`` and ``κ = ||w|| / (2 D)``: ``||x||² <= c ||x|| + κ (w · x)⁺``,
    hence ``||x - κ w / 2|| <= κ ||w|| / 2 + c``: a ball ahead of the robot of radius
    ``||w||² / (4 D) + c``, centred ``||w|| w / (4 D)`` ahead of it. For ``c < 0`` the same
    steps give the radius at ``c = 0`` only: callers cull with ``max(c, 0)``.
    """
    speed = speed_of(w)
    k = speed / (2.0 * prm[P_DECEL])
    centre = np.empty(3)
    for i in range(3):
        centre[i] = q[i] + 0.5 * k * w[i]
    return centre, 0.5 * k * speed + threshold


@ieee_kernel
def _dist3(a: Array, b: Array) -> float:
    """``||a - b||``, m."""
    x0, x1, x2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)


@ieee_kernel
def _set_worst(
    out: Array, point: Array, margin: float, distance: float, cand: int, spacing: float
) -> None:
    out[W_FOUND] = 1.0
    out[W_POINT], out[W_POINT + 1], out[W_POINT + 2] = point[0], point[1], point[2]
    out[W_MARGIN] = margin
    out[W_DISTANCE] = distance
    out[W_CAND] = cand
    out[W_SPACING] = spacing


@ieee_kernel
def worst_point(
    prm: Array,
    p: Array,
    v: Array,
    params: Array,
    samples: Array,
    s_start: IntArray,
    s_count: IntArray,
    clear: Array,
    origin: Array,
    vel: Array,
    moving: BoolArray,
    threshold: float,
    mode: int,
    tau: float,
    cache: Cache,
) -> Array:
    """Worst point over the candidates for the α_max margin (``W_FOUND`` 0: all clearly safe).

    ``(p, v)`` is the state ``tau`` s after the candidates were sensed. A moving candidate
    (velocity ``v_o``) is searched in its own frame: (5.2) with ``p - p_o`` and ``v - v_o``
    (the relative motion of a constant-velocity obstacle obeys the same double
    integrator), i.e. the robot at ``p - tau v_o`` and ``v - v_o`` against the region where
    it was sensed; the point returned is moved back by ``tau v_o``. Static candidates:
    unchanged.

    Obstacles that cannot have a margin below ``threshold`` (or below the best found so
    far) are skipped (:func:`_ball`). Each remaining one gets a coarse search
    (an upper bound of its minimum, with the error bound
    :func:`~navstack.robots.quad.geometry.coarse_error_bound`); then ``mode``:
    ``COARSE``: no refinement; ``FULL``: refine every candidate whose coarse value less
    its bound could still be the smallest (1 cm final step: the brake direction);
    ``BAND``: refine only where the coarse value lies within its bound above the
    threshold, the only case in which refining can change the decision; ``ANY``: whether
    the ``COARSE`` result's margin is at most ``threshold``, stopping at the first candidate
    that shows it (``W_FOUND`` and ``W_MARGIN`` then decide ``W_MARGIN <= threshold`` as the
    ``COARSE`` result would; the point is not the worst; each candidate's coarse search
    there skips the samples proved above the threshold,
    :func:`~navstack.robots.quad.search_cache.cached_at_most`). The searches go through the
    tick's memo ``cache`` (:mod:`~navstack.robots.quad.search_cache`).
    """
    out = np.zeros(W_SIZE)
    n = params.shape[0]
    if n == 0:
        return out
    u_max = prm[P_UMAX : P_UMAX + 3]
    a_max = prm[P_ALPHA_MAX]
    r = prm[P_RADIUS]
    decel = prm[P_DECEL]
    speed = speed_of(v)
    centre, rad = _ball(prm, p, v, 0.0)
    # every candidate was sensed from the same origin: one offset bounds them all
    shift = _dist3(centre, origin)
    moved = _dist3(p, origin)
    pts = np.empty((n, 3))
    gs = np.empty(n)
    ds = np.empty(n)
    hs = np.empty(n)
    bounds = np.empty(n)
    rows = np.empty(n, dtype=np.int64)
    qs = np.empty((n, 3))
    ws = np.empty((n, 3))
    count = 0
    best = math.inf
    for c in range(n):  # nearest first (FCL order)
        q = p
        w = v
        c_shift, c_moved, c_speed, c_rad = shift, moved, speed, rad
        if moving[c]:  # (5.2) in the obstacle's frame: p - p_o, v - v_o
            q = p - tau * vel[c]
            w = v - vel[c]
            c_speed = speed_of(w)
            c_centre, c_rad = _ball(prm, q, w, 0.0)
            c_shift = _dist3(c_centre, origin)
            c_moved = _dist3(q, origin)
        # a lower bound of the distance from the ball's centre to the obstacle surface
        # against the ball that holds every point with margin <= min(threshold, best); for a
        # negative margin c the ball's radius is _ball's at c = 0, not smaller (its proof
        # bounds c ||x|| by c (||x - κ w / 2|| + κ ||w|| / 2) only for c >= 0)
        if clear[c] - c_shift > c_rad + max(min(threshold, best), 0.0) + r:
            continue
        smp = samples[s_start[c] : s_start[c] + s_count[c]]
        if mode == ANY:  # only whether the margin is at most the threshold counts
            pt, g, d, h = cached_at_most(cache, c, params[c], smp, q, w, u_max, a_max, threshold)
        else:
            pt, g, d, h = cached_search(
                cache, c, params[c], smp, q, w, u_max, a_max, False, 2, 5e-5
            )
        if mode == ANY:
            # the COARSE result keeps the first candidate's margin if that is NaN (no later
            # one compares below it), else the smallest: this one decides it already
            if count == 0 and math.isnan(g):
                _set_worst(out, pt, g, d, c, h)
                return out
            if g <= threshold:
                _set_worst(out, pt, g, d, c, h)
                return out
        bound = coarse_error_bound(h, c_speed, max(clear[c] - c_moved - r, 0.0), decel)
        pts[count] = pt
        gs[count] = g
        ds[count] = d
        hs[count] = h
        bounds[count] = bound
        rows[count] = c
        qs[count] = q
        ws[count] = w
        count += 1
        best = min(best, g)
    for j in range(count):
        c = rows[j]
        pt = pts[j]
        g, d, h = gs[j], ds[j], hs[j]
        smp = samples[s_start[c] : s_start[c] + s_count[c]]
        if mode == FULL and g - bounds[j] <= best:  # 1 cm steps: the brake direction
            pt, g, d, h = cached_search(
                cache, c, params[c], smp, qs[j], ws[j], u_max, a_max, True, 1, 1e-2
            )
        elif mode == BAND and threshold < g and g <= threshold + bounds[j]:
            pt, g, d, h = cached_search(
                cache, c, params[c], smp, qs[j], ws[j], u_max, a_max, True, 2, 5e-5
            )
        if moving[c] and tau != 0.0:  # the point where the obstacle stands at that state
            pt = pt + tau * vel[c]
        if out[W_FOUND] == 0.0 or g < out[W_MARGIN]:
            _set_worst(out, pt, g, d, c, h)
    return out


@ieee_kernel
def _sticky(
    prm: Array,
    p: Array,
    v: Array,
    params: Array,
    samples: Array,
    s_start: IntArray,
    s_count: IntArray,
    clear: Array,
    origin: Array,
    vel: Array,
    moving: BoolArray,
    ids: IntArray,
    mem: Array,
    cache: Cache,
) -> Array:
    """The previous p_n's basin (refined from it) if its margin is within :data:`TIE` of the
    best coarse sample over all candidates; ``W_FOUND`` 0: search afresh."""
    out = np.zeros(W_SIZE)
    if mem[M_HAS_PN] == 0.0:
        return out
    u_max = prm[P_UMAX : P_UMAX + 3]
    for c in range(params.shape[0]):
        if ids[c] != int(mem[M_ID]):
            continue
        sd, _ = signed_distance(params[c], p)
        if sd <= 0.0:
            return out  # inside the region: the exact nearest point is the one
        w = v - vel[c] if moving[c] else v  # (5.2) relative to a moving obstacle
        pn = mem[M_PN : M_PN + 3].copy()
        q, g, dk = refine_from(params[c], p, w, u_max, prm[P_ALPHA_MAX], pn, 0.05, 1e-2)
        coarse = worst_point(
            prm, p, v, params, samples, s_start, s_count, clear, origin, vel, moving,
            math.inf, COARSE, 0.0, cache,
        )  # fmt: skip
        if coarse[W_FOUND] == 0.0 or g <= coarse[W_MARGIN] + TIE:
            _set_worst(out, q, g, dk, c, 0.05)
        return out
    return out


@ieee_kernel
def _inert(prm: Array, speed: float, low: float, distance: float) -> bool:
    """Whether a barrier row of another obstacle is satisfied by every command in the box of
    limits, whichever of its surface points it is built at, given a lower bound ``low`` (m)
    of the margin of every point it could be built at and a lower bound ``distance`` (m) of
    their distance from the robot (``speed`` = ``||v||``, m/s).

    The row (``shared_avoidance``) asks ``c + G · (u - δ) >= -κ g`` of ``ġ = c + G · a``
    at a fixed point (``margin_rate``'s central differences over ``p ± τ v`` and ``v ± τ
    e_i``, τ = ``laws_kernel.TAU``). With ``g = d - B``, ``B = ||v|| (v · e) s(e) / 2``
    (5.2), ``s = 1 / (||U(e)|| - α)`` where the robot moves toward the point and ``s = 1 /
    ||U(e)||`` elsewhere, ``D = min_i u_i - α`` (``P_DECEL``): ``ḋ = -(v · e) >= -||v||``;
    the factor ``v · e`` of ``B`` only falls as the robot moves (``-(||v||² - (v · e)²) /
    d``), which raises ``g``; ``1 / ||U(e)|| = max_i |e_i| / u_i`` is ``1 / u_min``-Lipschitz
    in ``e``, ``e`` turns at ``<= ||v|| / d`` and ``ds / d(1 / ||U||) <= u_min² / D²``, so
    ``B``'s change through ``s`` is at most ``||v||³ u_min / (2 D² d)``; and ``||∂B / ∂v||
    <= ||v|| / D``, so ``|G · (u - δ)| <= ||v|| ||u_max + α|| / D``. Hence ``ġ >= -(R + T)``
    with ``R = ||v|| (1 + ||u_max + α|| / D)`` and ``T = ||v||³ u_min / (2 D² d)`` (the
    differences' steps counted in ``||v||`` and ``d``), and the row cannot bind where ``κ
    g > R + T``. An inert row leaves the set of commands meeting the rows, hence the
    command, unchanged.
    """
    decel = prm[P_DECEL]
    rate = prm[P_RATE]
    d = distance - RATE_STEP * speed
    if not (rate > 0.0 and decel > 1e-6 and d > 0.0 and math.isfinite(low)):
        return False
    u_max = prm[P_UMAX : P_UMAX + 3]
    u_min = min(abs(u_max[0]), abs(u_max[1]), abs(u_max[2]))
    s = speed + 2.0 * RATE_STEP
    reach = s * (1.0 + prm[P_REACH_GAIN] / decel)
    turn = s * s * s * u_min / (2.0 * decel * decel * d)
    return bool(rate * low > reach + turn + INERT_SLACK)


@ieee_kernel
def _near(
    prm: Array,
    p: Array,
    v: Array,
    params: Array,
    samples: Array,
    s_start: IntArray,
    s_count: IntArray,
    clear: Array,
    origin: Array,
    moving: BoolArray,
    ids: IntArray,
    worst: Array,
    cache: Cache,
) -> tuple[Array, Array]:
    """(p_n, the worst points of the other obstacles whose condition can bind, shape (m,
    W_SIZE)).

    Another obstacle's barrier condition ``ġ_k >= -κ g_k`` can bind only when ``g_k <
    R / κ``, where ``R = ||v|| (1 + ||u_max + α|| / D)`` (``D = min_i u_i,max - α_max``)
    bounds ``|ġ_k| <= ||v|| + ||∇_v g_k|| ||u - δ||`` with ``||∇_v g_k|| <= ||v|| / D``.
    The obstacles kept are those whose margin (by its coarse lower bound, then refined to
    1 cm) is below p_n's margin plus ``band = 2 R / κ + 5 cm``: the factor 2 covers the
    direction dependence of ``||U_k,max||``, and the band covers ``R / κ`` whenever p_n's
    margin is above ``-(R / κ + 5 cm)``. If one of them is below p_n's margin by more than
    :data:`TIE`, it becomes p_n (the previous basin was kept on a coarse comparison).

    A static obstacle whose margins are bounded below, above p_n's margin, by a bound that
    proves its row inert (:func:`_inert`) is not refined: by the braking ball's bound
    (``sd - ρ`` from the ball's centre), one surface point (the nearest to that centre) with
    a margin within ``limit`` keeps it at that point, without a search; else by its coarse
    lower bound, a coarse margin within ``limit`` keeps it at its best coarse sample. Either
    way it is kept exactly when its refined point would be (whose margin is at most those),
    it cannot become p_n or the lowest margin (both at most p_n's), and its row, inert at
    any of its points, leaves the command unchanged.
    """
    n = params.shape[0]
    u_max = prm[P_UMAX : P_UMAX + 3]
    a_max = prm[P_ALPHA_MAX]
    r = prm[P_RADIUS]
    speed = speed_of(v)
    gain = prm[P_REACH_GAIN] / prm[P_DECEL]
    band = 2.0 * speed * (1.0 + gain) / prm[P_RATE] + 0.05
    limit = worst[W_MARGIN] + band
    centre, rad = _ball(prm, p, v, 0.0)
    shift = _dist3(centre, origin) if n > 0 else 0.0
    moved = _dist3(p, origin) if n > 0 else 0.0
    found = np.zeros((n, W_SIZE))
    m = 0
    wid = ids[int(worst[W_CAND])]
    for c in range(n):
        if ids[c] == wid:
            continue
        if clear[c] - shift > rad + max(limit, 0.0) + r:
            continue
        # every surface point with margin <= limit lies in the ball: a region wholly outside
        # it cannot be kept, whatever its search would give (CULL_SLACK: rounding)
        sd_c, near_c = signed_distance(params[c], centre)
        if sd_c > rad + max(limit, 0.0) + CULL_SLACK:
            continue
        # every surface point's margin is at least sd_c - rad (braking_ball): where that
        # proves the row inert, one surface point with a margin within the limit shows the
        # obstacle kept, and stands in for its worst point (no search)
        least = sd_c - rad - CULL_SLACK
        if (
            not moving[c]
            and least > max(worst[W_MARGIN], 0.0)
            and _inert(prm, speed, least, clear[c] - moved - r)
        ):
            g_s, d_s = margin_at(p, v, speed, near_c[0], near_c[1], near_c[2], u_max, a_max)
            if g_s <= limit:
                _set_worst(found[m], near_c, g_s, d_s, c, 0.0)
                m += 1
                continue
        smp = samples[s_start[c] : s_start[c] + s_count[c]]
        pt, g, d, h = cached_search(cache, c, params[c], smp, p, v, u_max, a_max, False, 2, 5e-5)
        bound = coarse_error_bound(h, speed, max(clear[c] - moved - r, 0.0), prm[P_DECEL])
        if g - bound > limit:
            continue
        inert = (
            h > 0.0
            and not moving[c]
            and g <= limit
            and g - bound > worst[W_MARGIN]
            and _inert(prm, speed, g - bound, clear[c] - moved - r)
        )
        if h > 0.0 and not inert:  # outside the region: refine (inside, it is exact)
            pt, g, d, h = cached_search(cache, c, params[c], smp, p, v, u_max, a_max, True, 1, 1e-2)
        if g <= limit:
            _set_worst(found[m], pt, g, d, c, h)
            m += 1
    near = found[:m].copy()
    if m == 0:
        return worst, near
    low = 0
    for j in range(1, m):
        if near[j, W_MARGIN] < near[low, W_MARGIN]:
            low = j
    if near[low, W_MARGIN] < worst[W_MARGIN] - TIE:
        out = np.empty((m, W_SIZE))
        k = 0
        for j in range(m):
            if j != low:
                out[k] = near[j]
                k += 1
        out[k] = worst
        return near[low].copy(), out
    return worst, near


@ieee_kernel
def _bounded(prm: Array, u: Array, p: Array, v: Array) -> Array:
    """The tracking command held to the bounds' rows (with the slide and the shared
    avoidance command; unchanged without, or where no face can bind)."""
    if prm[P_HAS_BOUNDS] == 0.0 or prm[P_SLIDE] == 0.0 or prm[P_SHARED] == 0.0:
        return u
    u_max = prm[P_UMAX : P_UMAX + 3]
    alpha = prm[P_ALPHA : P_ALPHA + 3]
    c, g, h, _ = bound_rows(
        p, v, prm[P_LOW : P_LOW + 3], prm[P_HIGH : P_HIGH + 3], u_max, alpha, prm[P_RATE]
    )
    if c.shape[0] == 0:
        return u
    return bounds_clip(u, c, g, h, u_max, alpha, prm[P_RATE])


@ieee_kernel
def _entry_state(
    prm: Array, p: Array, v: Array, ref: Array, dt: float
) -> tuple[Array, Array, Array]:
    """(U_s, predicted position, predicted velocity) that the entry test checks."""
    u_max = prm[P_UMAX : P_UMAX + 3]
    v_max = prm[P_VMAX : P_VMAX + 3]
    u_s = _bounded(
        prm, tracking(p, v, ref[0:3], ref[3:6], ref[6:9], prm[P_ALPHA : P_ALPHA + 3], u_max), p, v
    )
    u_c = cutoff(u_s, v, dt, v_max, u_max)
    p1, v1 = model_step(p, v, u_c, dt + prm[P_LATENCY], u_max, v_max)
    return u_s, p1, v1


@ieee_kernel
def sensing_ball(
    prm: Array, p: Array, v: Array, ref: Array, dt: float, zeta: int, obstacle_speed: float
) -> tuple[Array, float]:
    """Where to look for obstacles this tick: a centre (shape (3,), m) and a range (m) from
    it to an obstacle surface (:meth:`~navstack.robots.quad.shared.QuadSharedController.
    sensing_ball`)."""
    r = prm[P_RADIUS]
    s = obstacle_speed
    if prm[P_LITERAL] == 0.0 and zeta == 0:
        _, p1, v1 = _entry_state(prm, p, v, ref, dt)
        if s > 0.0:  # the relative ball lies within ||w||²/(2 D) + c of p1, ||w|| <= |v1|+s
            w = norm3(v1) + s
            rad = w * w / (2.0 * prm[P_DECEL]) + prm[P_ENTRY]
            return p1, rad + s * (dt + prm[P_LATENCY]) + r + 0.05
        centre, rad = _ball(prm, p1, v1, prm[P_ENTRY])
        return centre, rad + r + 0.05
    speed = norm3(v)
    horizon = prm[P_EXIT_HORIZON] if prm[P_LITERAL] == 0.0 else dt
    reach = speed + prm[P_REACH_GAIN] * horizon
    vmax = max(speed, min(reach, prm[P_VCAP])) + s
    rng = r + prm[P_EXIT] + vmax * vmax / (2.0 * prm[P_DECEL]) + vmax * horizon
    return p.copy(), rng + 0.05


@ieee_kernel
def _exit_test(
    prm: Array,
    p: Array,
    v: Array,
    refs: Array,
    params: Array,
    samples: Array,
    s_start: IntArray,
    s_count: IntArray,
    clear: Array,
    origin: Array,
    vel: Array,
    moving: BoolArray,
    ids: IntArray,
    dt: float,
    u_s: Array,
    mem: Array,
    cache: Cache,
) -> tuple[float, int, Array]:
    """(margin one tick ahead under tracking, ζ, worst point there): ζ = 0 only if the
    look-ahead under the tracking law stays above ``exit_margin`` (the last p_n tried first
    at each look-ahead state)."""
    u_max = prm[P_UMAX : P_UMAX + 3]
    v_max = prm[P_VMAX : P_VMAX + 3]
    alpha = prm[P_ALPHA : P_ALPHA + 3]
    em = prm[P_EXIT]
    p1, v1 = model_step(p, v, u_s, dt, u_max, v_max)
    first = worst_point(
        prm, p1, v1, params, samples, s_start, s_count, clear, origin, vel, moving,
        em, BAND, dt, cache,
    )  # fmt: skip
    margin = first[W_MARGIN] if first[W_FOUND] != 0.0 else math.inf
    if margin <= em:
        return margin, 1, first
    steps = int(prm[P_EXIT_STEPS])
    tau = prm[P_EXIT_HORIZON] / steps
    qs = np.empty((steps, 3))
    ws = np.empty((steps, 3))
    q, w = p1, v1
    for j in range(steps):
        ref = refs[1 + j]
        u = tracking(q, w, ref[0:3], ref[3:6], ref[6:9], alpha, u_max)
        q, w = model_step(q, w, u, tau, u_max, v_max)
        qs[j] = q
        ws[j] = w
    last = mem[M_HAS_PN] != 0.0
    for c in range(params.shape[0]):
        if moving[c] and ids[c] == int(mem[M_ID]):
            last = False  # the last p_n moved with its obstacle: no shortcut
    pn = np.empty((1, 3))
    pn[0, 0], pn[0, 1], pn[0, 2] = mem[M_PN], mem[M_PN + 1], mem[M_PN + 2]
    for j in range(steps - 1, -1, -1):  # the farthest state fails first, usually
        ahead = dt + (j + 1) * tau
        if last:
            g, _ = margins(qs[j], ws[j], pn, u_max, prm[P_ALPHA_MAX])
            if g[0] <= em:
                return margin, 1, first
        cp = worst_point(
            prm, qs[j], ws[j], params, samples, s_start, s_count, clear, origin, vel, moving,
            em, ANY, ahead, cache,
        )  # fmt: skip
        if cp[W_FOUND] != 0.0 and cp[W_MARGIN] <= em:
            return margin, 1, first
    return margin, 0, first


@ieee_kernel
def barrier_row_point(
    region: Array, p: Array, v: Array, point: Array, margin: float, u_max: Array, a_max: float
) -> Array:
    """The fixed point whose margin rate is the rate of ``g_k`` (the minimum over the
    region's surface), m: the searched ``point`` refined to ``min(1 cm, ROW_PRECISION d)``
    near the surface, or ``ROW_DEPTH`` behind the surface inside the region
    (:func:`navstack.robots.quad.shared.barrier_row_point`)."""
    sd, near = signed_distance(region, p)
    if sd <= 0.0:
        n0, n1, n2 = normal_at(region, near[0], near[1], near[2])
        out = np.empty(3)
        out[0], out[1], out[2] = p[0] - ROW_DEPTH * n0, p[1] - ROW_DEPTH * n1, p[2] - ROW_DEPTH * n2
        return out
    tol = ROW_PRECISION * sd
    if tol >= 1e-2:
        return point.copy()
    q, g, _ = refine_from(region, p, v, u_max, a_max, point, 2e-2, max(tol, 1e-8))
    return q if g <= margin else point.copy()


@ieee_kernel
def shared_step(
    prm: Array,
    p: Array,
    v: Array,
    t: float,
    dt: float,
    refs: Array,
    ref_moving: bool,
    ref_path: bool,
    params: Array,
    samples: Array,
    s_start: IntArray,
    s_count: IntArray,
    clear: Array,
    origin: Array,
    vel: Array,
    moving: BoolArray,
    ids: IntArray,
    mem: Array,
) -> tuple[Array, Array]:
    """One control tick: ``(outputs, memory)`` laid out by ``O_*`` and ``M_*``.

    ``refs`` rows hold the reference (position, velocity, acceleration; shape (9,)) at
    ``t`` and, for the exit test, at ``t + dt + j τ``, ``j < exit_steps``,
    ``τ = exit_horizon / exit_steps``. ``ref_moving``: a moving target (no slide);
    ``ref_path``: a target moving along a plan (the slide's side is picked afresh from it on
    each new obstacle and each new episode).
    """
    u_max = prm[P_UMAX : P_UMAX + 3]
    v_max = prm[P_VMAX : P_VMAX + 3]
    alpha = prm[P_ALPHA : P_ALPHA + 3]
    a_max = prm[P_ALPHA_MAX]
    ref = refs[0]
    r_p = ref[0:3]
    u_s = _bounded(prm, tracking(p, v, r_p, ref[3:6], ref[6:9], alpha, u_max), p, v)
    mem_zeta = int(mem[M_ZETA])
    cache = new_cache(params, s_count)
    if prm[P_LITERAL] != 0.0:
        worst = worst_point(
            prm, p, v, params, samples, s_start, s_count, clear, origin, vel, moving,
            0.0, BAND, 0.0, cache,
        )  # fmt: skip
        margin = worst[W_MARGIN] if worst[W_FOUND] != 0.0 else math.inf
        zeta = 1 if margin <= 0.0 else 0
    elif mem_zeta == 0:
        _, p1, v1 = _entry_state(prm, p, v, ref, dt)
        worst = worst_point(
            prm, p1, v1, params, samples, s_start, s_count, clear, origin, vel, moving,
            prm[P_ENTRY], BAND, dt + prm[P_LATENCY], cache,
        )  # fmt: skip
        margin = worst[W_MARGIN] if worst[W_FOUND] != 0.0 else math.inf
        zeta = 1 if margin <= prm[P_ENTRY] else 0
    else:
        margin, zeta, worst = _exit_test(
            prm, p, v, refs, params, samples, s_start, s_count, clear, origin, vel, moving,
            ids, dt, u_s, mem, cache,
        )  # fmt: skip
    near = np.zeros((0, W_SIZE))
    has_slide = False
    slide = np.zeros(3)
    shared = prm[P_SHARED] != 0.0
    if zeta == 1:  # the avoidance law needs p_n at the current state
        if mem_zeta == 1:
            worst = _sticky(
                prm, p, v, params, samples, s_start, s_count, clear, origin, vel, moving,
                ids, mem, cache,
            )  # fmt: skip
        else:
            worst = np.zeros(W_SIZE)
        if worst[W_FOUND] == 0.0:
            worst = worst_point(
                prm, p, v, params, samples, s_start, s_count, clear, origin, vel, moving,
                math.inf, FULL, 0.0, cache,
            )  # fmt: skip
        if worst[W_FOUND] != 0.0 and shared:
            worst, near = _near(
                prm, p, v, params, samples, s_start, s_count, clear, origin, moving, ids, worst,
                cache,
            )  # fmt: skip
    out = np.empty(O_SIZE)
    found = worst[W_FOUND] != 0.0
    v_o = np.zeros(3)
    if found:
        cand = int(worst[W_CAND])
        p_n = worst[W_POINT : W_POINT + 3].copy()
        w = p_n - p
        e = w / max(norm3(w), 1e-12)
        u_norm = norm3(accel_along(e, u_max))
        if moving[cand]:
            v_o = vel[cand].copy()
        v_rel = v - v_o  # (5.2) with v - v_o
        toward = dot3(v_rel, e)
        d_n = worst[W_DISTANCE]
        denom = max(u_norm - a_max, 1e-9)
        d_m = norm3(v_rel) * toward / (2.0 * denom)
    else:
        cand = -1
        p_n = np.full(3, np.nan)
        e = np.full(3, np.nan)
        d_n = math.nan
        d_m = math.nan
    error = np.empty(6)
    if zeta == 1 and found:
        region = params[cand]
        n0, n1, n2 = normal_at(region, p_n[0], p_n[1], p_n[2])
        normal = np.empty(3)
        normal[0], normal[1], normal[2] = n0, n1, n2
        u = avoidance(p, p_n, normal, u_max)
        # p_n's own margin held too (the box makes ||U_n,max|| turn with p - p_n); not for a
        # moving p_n, whose margin rate would need v - v_o (outside the proof)
        still = v_o[0] == 0.0 and v_o[1] == 0.0 and v_o[2] == 0.0
        hold = shared and prm[P_HOLD_PN] != 0.0 and still
        m = near.shape[0]
        if m > 0 or hold:  # obstacles near their thresholds
            has_wish = False
            wish = np.zeros(3)
            lowest = worst[W_MARGIN]
            near_moving = False
            for j in range(m):
                lowest = min(lowest, near[j, W_MARGIN])
                if moving[int(near[j, W_CAND])]:
                    near_moving = True
            # the slide (beyond the thesis): static obstacles and a static goal only, and not
            # once p_n's margin is negative ((5.2) has failed)
            if (
                prm[P_SLIDE] != 0.0
                and not ref_moving
                and lowest >= 0.0
                and still
                and not near_moving
            ):
                if ref_path:  # the plan has picked the side: kept on one obstacle only
                    keep = mem[M_HAS_SLIDE] != 0.0 and mem_zeta == 1 and mem[M_ID] == ids[cand]
                else:
                    keep = mem[M_HAS_SLIDE] != 0.0 and (
                        mem_zeta == 1 or t - mem[M_SLIDE_TIME] <= prm[P_SLIDE_MEMORY]
                    )
                interior = region[R_CENTER : R_CENTER + 3].copy()
                if prm[P_HAS_BOUNDS] != 0.0:
                    faces = slide_faces(p, prm[P_LOW : P_LOW + 3], prm[P_HIGH : P_HIGH + 3])
                else:
                    faces = np.zeros((0, 3))
                slide = slide_direction(
                    normal, p, r_p, keep, mem[M_SLIDE : M_SLIDE + 3].copy(),
                    region[R_SHIFTED] == 0.0, interior, faces,
                )  # fmt: skip
                has_slide = True
                wish = slide_wish(
                    u, slide, normal, p, p_n, v, prm[P_SLIDE_SPEED], prm[P_SLIDE_GAIN]
                )
                has_wish = True
            points = np.empty((m + 1, 3))
            gs = np.empty(m + 1)
            for j in range(m + 1):
                row = worst if j == 0 else near[j - 1]
                c = int(row[W_CAND])
                pt = row[W_POINT : W_POINT + 3].copy()
                if prm[P_SLIDE] != 0.0 and not moving[c]:
                    pt = barrier_row_point(params[c], p, v, pt, row[W_MARGIN], u_max, a_max)
                points[j] = pt
                gs[j] = row[W_MARGIN]
            if prm[P_HAS_BOUNDS] != 0.0 and prm[P_SLIDE] != 0.0 and shared:
                b_c, b_g, b_h, _ = bound_rows(
                    p, v, prm[P_LOW : P_LOW + 3], prm[P_HIGH : P_HIGH + 3], u_max, alpha,
                    prm[P_RATE],
                )  # fmt: skip
            else:
                b_c, b_g, b_h = np.zeros(0), np.zeros((0, 3)), np.zeros(0)
            u, _ = shared_avoidance(
                p, v, u, points, gs, u_max, alpha, a_max, prm[P_RATE], hold, has_wish, wish,
                b_c, b_g, b_h,
            )  # fmt: skip
        # reference of the unsafe mode: p_n moving with the tangential velocity (section 5.2)
        ve = dot3(v, e)
        for i in range(3):
            error[i] = p_n[i] - p[i]
            error[3 + i] = -ve * e[i]
    else:
        zeta = 0
        u = u_s
        for i in range(3):
            error[i] = ref[i] - p[i]
            error[3 + i] = ref[3 + i] - v[i]
    u = cutoff(u, v, dt, v_max, u_max)
    lyap = 0.0
    for i in range(6):
        lyap += error[i] * error[i]
    out[O_U : O_U + 3] = u
    out[O_ZETA] = zeta
    out[O_MARGIN] = margin
    out[O_PN : O_PN + 3] = p_n
    out[O_DN] = d_n
    out[O_DM] = d_m
    out[O_CAND] = cand
    out[O_US : O_US + 3] = u_s
    out[O_ERROR : O_ERROR + 6] = error
    out[O_V] = 0.5 * lyap
    new = np.zeros(M_SIZE)
    new[M_ID] = -1.0
    new[M_SLIDE_TIME] = -math.inf
    if zeta == 1:
        new[M_ZETA] = 1.0
        new[M_HAS_PN] = 1.0
        new[M_PN : M_PN + 3] = p_n
        new[M_ID] = ids[cand]
        if has_slide:
            new[M_HAS_SLIDE] = 1.0
            new[M_SLIDE : M_SLIDE + 3] = slide
            new[M_SLIDE_TIME] = t
    else:
        new[M_HAS_SLIDE] = mem[M_HAS_SLIDE]
        new[M_SLIDE : M_SLIDE + 3] = mem[M_SLIDE : M_SLIDE + 3]
        new[M_SLIDE_TIME] = mem[M_SLIDE_TIME]
    return out, new
