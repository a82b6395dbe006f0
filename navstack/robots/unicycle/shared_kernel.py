"""The compiled tick of the unicycle's shared controller (the one implementation of its rules).

:class:`navstack.robots.unicycle.shared.SharedController` documents the rules (the switch
(2.4) with hysteresis, the guard's hand-over, the avoidance target (2.6)-(2.9) with its side
choice, tilt and blocked-mode recovery, the feedforward of (2.13), the laws (2.19)/(2.25) and
the discrete-time guard) and wraps :func:`shared_step`, which runs one tick on arrays.

Pieces are named by integer keys (the caller's interning of ``(obstacle_id, piece)``);
"none" is -1 for a key and NaN for an angle or a point.

Settings travel in one float array laid out by the ``P_*`` indices below
(:func:`navstack.robots.unicycle.shared.controller_params` fills it).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel
from navstack.kernels.scalar import hypot2, wrap_angle
from navstack.robots.unicycle.closing import advance_kernel
from navstack.robots.unicycle.guard import guard_kernel
from navstack.robots.unicycle.laws import (
    lyapunov_value,
    saturation_command,
    sensor_noise_command,
)
from navstack.robots.unicycle.vectors import (
    heading_unsafe,
    null_space_projection,
    obstacle_vector,
    project,
    tracking_error,
    unified_vector,
)

MOVER_SPEED = 0.05
"""Speed of a detected piece along its tangent, m/s, above which the avoidance side is chosen
to pass behind it."""

AMBIGUOUS = 0.5
"""|N_L ∇φ_s| / |∇φ_s| below which (the goal within 30° of the obstacle normal) the side of
(2.8) is taken as ambiguous and last tick's direction is kept."""

ESCAPE_HEADINGS = 36
"""Headings tried by the blocked mode's free-direction search (every 10°)."""

STEP_ROOM = 0.5
"""Fraction of ``r + hysteresis`` of room that is enough for a step on the chosen side in the
blocked mode's search when no heading there has the full room (a passage about
``2 (r + hysteresis)`` wide has none at its corners)."""

SIDE_MEMORY = 4
"""Primary pieces whose avoidance side is remembered during a spell of avoidance."""

HANDOVER_HOLD = 1e-6
"""Guard cut, m/s, above which avoidance entered by the guard hand-over is kept."""

TRACKING, AVOIDANCE, BLOCKED = 0, 1, 2
"""Mode codes."""

FF_GOAL, FF_TARGET, FF_NONE = 0, 1, 2
"""Feedforward codes (``SharedControllerConfig.feedforward``)."""

LAW_SENSOR_NOISE, LAW_SATURATION = 0, 1
"""Law codes."""

# settings array layout
P_RADIUS = 0
P_HYSTERESIS = 1
P_MIN_LOOKAHEAD = 2
P_ESCAPE_ANGLE = 3
P_FEEDFORWARD = 4
P_LITERAL_EXIT = 5
P_V_LIMIT = 6
P_OMEGA_LIMIT = 7
P_GOAL_JUMP = 8
P_HORIZON = 9
P_HANDOVER = 10
P_HANDOVER_CUT = 11
P_GUARD_ENABLED = 12
P_GUARD_RATE = 13
P_GUARD_FORWARD = 14
P_GUARD_LATERAL = 15
P_GUARD_ANGULAR = 16
P_GUARD_NOISE = 17
P_LAW = 18
P_KX = 19
P_KY = 20
P_KTHETA = 21
P_ALPHA = 22
P_LAM_C1 = 23
P_C2 = 24
P_V_MAX = 25
P_OMEGA_MAX = 26
P_TARGET_SPEED = 27  # constant forward speed added to nu_d (2.13): TargetSpeedLaw, 0 by default
N_PARAMS = 28


@kernel
def _law(
    cp: NDArray[np.float64], ex: float, ey: float, et: float, nu_d: float, omega_d: float
) -> tuple[float, float]:
    """The configured law's (ν, ω) for error ε and feedforward (ν_d, ω_d)."""
    nu_d = nu_d + cp[P_TARGET_SPEED]
    if cp[P_LAW] == LAW_SENSOR_NOISE:
        return sensor_noise_command(
            ex, ey, et, nu_d, omega_d, cp[P_KX], cp[P_KY], cp[P_KTHETA], cp[P_ALPHA],
            cp[P_LAM_C1], cp[P_V_MAX], cp[P_OMEGA_MAX],
        )  # fmt: skip
    return saturation_command(
        ex, ey, et, nu_d, omega_d, cp[P_KX], cp[P_KY], cp[P_KTHETA], cp[P_ALPHA],
        cp[P_LAM_C1], cp[P_C2], cp[P_V_MAX], cp[P_OMEGA_MAX],
    )  # fmt: skip


@kernel
def _guard(
    cp: NDArray[np.float64],
    v: float,
    w: float,
    theta: float,
    px: float,
    py: float,
    pts: NDArray[np.float64],
    dist: NDArray[np.float64],
    vel: NDArray[np.float64],
    dt: float,
    binding: NDArray[np.int64],
) -> tuple[float, int]:
    return guard_kernel(
        v, w, theta, px, py, pts, dist, vel, cp[P_RADIUS], dt, cp[P_V_LIMIT],
        cp[P_GUARD_ENABLED] != 0.0, cp[P_GUARD_RATE], cp[P_GUARD_FORWARD],
        cp[P_GUARD_LATERAL], cp[P_GUARD_ANGULAR], cp[P_GUARD_NOISE], binding,
    )  # fmt: skip


@kernel
def _feedforward(
    cp: NDArray[np.float64],
    m_zeta: int,
    m_theta_d: float,
    m_gx: float,
    m_gy: float,
    m_tx: float,
    m_ty: float,
    zeta: int,
    gx: float,
    gy: float,
    tx: float,
    ty: float,
    theta_d: float,
    dt: float,
    has_gv: bool,
    gvx: float,
    gvy: float,
) -> tuple[float, float]:
    """(ν_d, ω_d) of (2.13) by the configured rule (see the controller's docstring)."""
    ff = cp[P_FEEDFORWARD]
    if ff == FF_NONE:
        return 0.0, 0.0
    ct, st = math.cos(theta_d), math.sin(theta_d)
    if math.isnan(m_gx) or math.isnan(m_theta_d) or m_zeta != zeta:
        return 0.0, 0.0
    if hypot2(gx - m_gx, gy - m_gy) > cp[P_GOAL_JUMP]:
        return 0.0, 0.0
    if ff == FF_TARGET:
        prx, pry = (m_tx, m_ty) if not math.isnan(m_tx) else (tx, ty)
        vx, vy = (tx - prx) / dt, (ty - pry) / dt
    elif has_gv:
        vx, vy = gvx, gvy
    else:
        vx, vy = (gx - m_gx) / dt, (gy - m_gy) / dt
    nu_d = vx * ct + vy * st
    omega_d = wrap_angle(theta_d - m_theta_d) / dt
    lim = cp[P_OMEGA_LIMIT]
    return nu_d, min(max(omega_d, -lim), lim)


@kernel
def _command(
    cp: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    dpx: float,
    dpy: float,
    zeta: int,
    gx: float,
    gy: float,
    m_zeta: int,
    m_theta_d: float,
    m_gx: float,
    m_gy: float,
    m_tx: float,
    m_ty: float,
    dt: float,
    has_gv: bool,
    gvx: float,
    gvy: float,
    pts: NDArray[np.float64],
    dist: NDArray[np.float64],
    vel: NDArray[np.float64],
    binding: NDArray[np.int64],
) -> tuple[float, float, float, float, float, float, float, float, float, float, float, float, int]:
    """Error (2.10)-(2.11), feedforward, law and guard for target Δp in mode ζ.

    Returns (ν guarded, ω, ν nominal, ε_x, ε_y, ε_θ, p_d x, p_d y, θ_d, ν_d, ω_d, cut, number
    of binding pieces written to ``binding``).
    """
    tx, ty = x + dpx, y + dpy  # (2.10)
    ex, ey, et = tracking_error(theta, (dpx, dpy))  # (2.11)
    theta_d = wrap_angle(theta + et)
    nu_d, omega_d = _feedforward(
        cp, m_zeta, m_theta_d, m_gx, m_gy, m_tx, m_ty, zeta, gx, gy, tx, ty, theta_d, dt,
        has_gv, gvx, gvy,
    )  # fmt: skip
    v, w = _law(cp, ex, ey, et, nu_d, omega_d)
    vl, wl = cp[P_V_LIMIT], cp[P_OMEGA_LIMIT]
    v = min(max(v, -vl), vl)
    w = min(max(w, -wl), wl)
    speed, nb = _guard(cp, v, w, theta, x, y, pts, dist, vel, dt, binding)
    return speed, w, v, ex, ey, et, tx, ty, theta_d, nu_d, omega_d, abs(v - speed), nb


@kernel
def _room(cp: NDArray[np.float64], rows: NDArray[np.float64], m: int, h: float) -> float:
    """How far along heading ``h`` the robot can drive before a tangent-plane bound reaches r."""
    c, s = math.cos(h), math.sin(h)
    out = math.inf
    r = cp[P_RADIUS]
    for i in range(m):
        k = -(rows[i, 0] * c + rows[i, 1] * s)
        if k > 0.0:
            out = min(out, max(rows[i, 2] - r, 0.0) / k)
    return out


@kernel
def _free_direction(
    cp: NDArray[np.float64],
    x: float,
    y: float,
    gsx: float,
    gsy: float,
    pts: NDArray[np.float64],
    dist: NDArray[np.float64],
    previous: float,
    has_around: bool,
    around: float,
) -> tuple[bool, float]:
    """Heading of the blocked-mode escape, rad, and whether there is one (beyond the thesis).

    ``room(u)`` is how far the robot can drive along the unit vector ``u`` before its
    tangent-plane bound on any sensed convex piece reaches r: with ``n_i`` the piece's outward
    normal, ``d_i + s n_i·u >= r`` for ``s <= (d_i - r) / max(-n_i·u, 0)`` (the guard's own
    bound, so the true clearance is at least that). Of ``ESCAPE_HEADINGS`` evenly spaced
    headings, those with ``room >= r + hysteresis`` are free; the free one nearest the goal
    direction is taken (turning in place toward the side with room, or backing out the way
    the robot came when only that is free); with none free, the one with the most room. The
    previous escape (``previous``, NaN: none) is kept while it is still free, so the robot does
    not dither between two openings. With ``has_around``, only headings within 90° of
    ``around`` (rad) count; when none of them is free, the one nearest the goal direction with
    ``room >= STEP_ROOM (r + hysteresis)`` is taken (a step on that side), and (False, 0) is
    returned when there is none.
    """
    need = cp[P_RADIUS] + cp[P_HYSTERESIS]
    n = dist.shape[0]
    rows = np.empty((n, 3))
    m = 0
    for i in range(n):
        d = dist[i]
        if d > 0.0:
            rows[m, 0] = (x - pts[i, 0]) / d
            rows[m, 1] = (y - pts[i, 1]) / d
            rows[m, 2] = d
            m += 1
    if (
        not math.isnan(previous)
        and (not has_around or math.cos(previous - around) > 0.0)
        and _room(cp, rows, m, previous) >= need
    ):
        return True, previous
    goal_h = math.atan2(gsy, gsx) if (gsx or gsy) else 0.0
    best = math.nan
    k0, k1 = -math.inf, -math.inf
    for j in range(ESCAPE_HEADINGS):
        h = wrap_angle(goal_h + 2.0 * math.pi * j / ESCAPE_HEADINGS)
        if has_around and not math.cos(h - around) > 0.0:
            continue
        free = _room(cp, rows, m, h)
        if free >= need:
            a, b = 2.0, math.cos(h - goal_h)
        elif has_around and free >= STEP_ROOM * need:
            a, b = 1.0, math.cos(h - goal_h)  # a step on the chosen side
        else:
            a, b = 0.0, free
        if a > k0 or (a == k0 and b > k1):
            best, k0, k1 = h, a, b
    if has_around and k0 < 1.0:
        return False, 0.0
    return True, best


@kernel
def _tilt(
    cp: NDArray[np.float64], ux: float, uy: float, nx: float, ny: float, h: float
) -> tuple[float, float]:
    """Tangent ``u`` turned toward the outward normal ``n`` when the clearance ``h`` to the
    region is inside the hysteresis band (by up to ``escape_angle`` at ``h = 0``)."""
    band = cp[P_HYSTERESIS]
    if band <= 0.0 or h >= band:
        return ux, uy
    beta = cp[P_ESCAPE_ANGLE] * min(1.0, (band - h) / band)
    cb, sb = math.cos(beta), math.sin(beta)
    return cb * ux + sb * nx, cb * uy + sb * ny


@kernel
def _any_unsafe(
    x: float,
    y: float,
    heading: float,
    pts: NDArray[np.float64],
    keys: NDArray[np.int64],
    skip_key: int,
    idx: NDArray[np.int64],
    n_idx: int,
    rr: float,
    horizon: float,
) -> bool:
    """Whether the heading comes within ``rr`` of any listed point (``idx[:n_idx]``, or every
    row when ``n_idx < 0``, skipping rows whose key is ``skip_key``)."""
    n = n_idx if n_idx >= 0 else pts.shape[0]
    for j in range(n):
        i = idx[j] if n_idx >= 0 else j
        if n_idx < 0 and keys[i] == skip_key:
            continue
        if heading_unsafe((x, y), heading, (pts[i, 0], pts[i, 1]), rr, horizon):
            return True
    return False


@kernel
def _avoidance_target(
    cp: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    gsx: float,
    gsy: float,
    pts: NDArray[np.float64],
    dist: NDArray[np.float64],
    vel: NDArray[np.float64],
    keys: NDArray[np.int64],
    active: NDArray[np.int64],
    n_active: int,
    reach: float,
    m_zeta: int,
    m_tx: float,
    m_ty: float,
    m_sides: NDArray[np.int64],
    m_escape: float,
) -> tuple[float, float, int, int]:
    """Δp in avoidance from the nearest active piece (2.6)-(2.8) and the controller's rules.

    Returns (Δp x m, Δp y m, mode code, side: +1 counter-clockwise, -1 clockwise, 0 none).
    """
    r = cp[P_RADIUS]
    rr = r + cp[P_HYSTERESIS]
    i0 = active[0]
    g = obstacle_vector((x, y), (pts[i0, 0], pts[i0, 1]))
    proj = project(null_space_projection(g), (gsx, gsy))  # (2.8)
    norm = hypot2(proj[0], proj[1])
    floor = min(reach, cp[P_MIN_LOOKAHEAD])  # reach = |∇φ_s|
    d = hypot2(g[0], g[1])
    tan_x, tan_y = -g[1] / d, g[0] / d  # counter-clockwise about the obstacle point
    if norm > 1e-9 * max(1.0, floor):
        ux, uy = proj[0] / norm, proj[1] / norm
    else:  # head-on: the tangent nearer the heading, ties to the left
        ch, sh = math.cos(theta), math.sin(theta)
        side = tan_x * ch + tan_y * sh
        if abs(side) < 1e-12:  # exactly head-on: the tangent to the left of the heading
            side = ch * tan_y - sh * tan_x
        ux, uy = (tan_x, tan_y) if side > 0.0 else (-tan_x, -tan_y)
    length = max(norm, floor)
    nhx, nhy = g[0] / d, g[1] / d
    # only pieces within r + hysteresis of the tangent's next r + hysteresis metres block it
    horizon = min(reach, rr)
    ccw = 1 if ux * tan_x + uy * tan_y > 0 else -1
    flip = False  # True: try (-u, -ccw) first
    key0 = keys[i0]
    kept = 0
    for j in range(m_sides.shape[0]):
        if m_sides[j, 0] == key0:
            kept = int(m_sides[j, 1])
            break
    v_tan = vel[i0, 0] * ux + vel[i0, 1] * uy  # the piece's own speed along the tangent
    if abs(v_tan) > MOVER_SPEED:
        flip = v_tan > 0.0  # a moving piece: pass behind it
    elif kept != 0:
        flip = kept == -ccw  # keep going round the way we went round this piece
    elif m_zeta == 1 and norm < AMBIGUOUS * reach and (m_tx - x) * ux + (m_ty - y) * uy < 0.0:
        flip = True  # nearly head-on at a new primary piece: keep last tick's direction
    for k in range(2):
        first = k == 0
        # the order is [(u, ccw), (-u, -ccw)], reversed when ``flip``
        neg = first == flip
        tx, ty = (-ux, -uy) if neg else (ux, uy)
        side = -ccw if neg else ccw
        cx, cy = _tilt(cp, tx, ty, nhx, nhy, d - r)
        heading = math.atan2(cy, cx)
        # the chosen side is tested against the other active pieces; the other tangent
        # against every sensed piece but the primary one
        if first:
            rest = active[1:]
            blocked = _any_unsafe(x, y, heading, pts, keys, -1, rest, n_active - 1, rr, horizon)
        else:
            blocked = _any_unsafe(x, y, heading, pts, keys, key0, active, -1, rr, horizon)
        if not blocked:
            return length * cx, length * cy, AVOIDANCE, side
        if first:
            ok, e = _free_direction(cp, x, y, gsx, gsy, pts, dist, m_escape, True, heading)
            if ok:
                return floor * math.cos(e), floor * math.sin(e), BLOCKED, side
    ok, e = _free_direction(cp, x, y, gsx, gsy, pts, dist, m_escape, False, 0.0)
    if not ok:
        e = math.atan2(gsy, gsx)
    return floor * math.cos(e), floor * math.sin(e), BLOCKED, 0


@kernel
def _handover(
    cp: NDArray[np.float64],
    cut: float,
    nb: int,
    m_zeta: int,
    x: float,
    y: float,
    theta_g: float,
    reach: float,
    pts: NDArray[np.float64],
    dist: NDArray[np.float64],
    vel: NDArray[np.float64],
    dt: float,
    binding: NDArray[np.int64],
) -> int:
    """How many sensed pieces (``binding[:k]``, overwritten when recomputed) hand the tick
    over to avoidance (0: track).

    Entering (previous tick tracking) needs the guard to cut the tracking command by more
    than ``handover_cut``. Staying (previous tick avoidance) needs any cut of the tracking
    command, or of driving straight along the goal heading at the law's speed for the goal's
    distance: that is where the tracking law would turn the robot next, so leaving while it is
    braked would only hand straight back (the same two headings as the switch's exit test).
    """
    if cp[P_HANDOVER] == 0.0:
        return 0
    if m_zeta == 0:
        return nb if cut > cp[P_HANDOVER_CUT] else 0
    if cut > HANDOVER_HOLD:
        return nb
    vl = cp[P_V_LIMIT]
    v = min(max(_law(cp, reach, 0.0, 0.0, 0.0, 0.0)[0], -vl), vl)
    speed, nb2 = _guard(cp, v, 0.0, theta_g, x, y, pts, dist, vel, dt, binding)
    return nb2 if abs(v - speed) > HANDOVER_HOLD else 0


@kernel
def _near_either(
    x: float, y: float, theta: float, theta_g: float, qx: float, qy: float, rr: float, reach: float
) -> bool:
    """Whether the current or the goal heading comes within ``rr`` of the point ``q``."""
    q = (qx, qy)
    return heading_unsafe((x, y), theta, q, rr, reach) or heading_unsafe(
        (x, y), theta_g, q, rr, reach
    )


@kernel
def _has(keys: NDArray[np.int64], key: int) -> bool:
    return bool((keys == key).any())


@kernel
def _keep_primary(
    active: NDArray[np.int64],
    n_act: int,
    keys: NDArray[np.int64],
    dist: NDArray[np.float64],
    last: int,
    band: float,
) -> None:
    """Hysteresis on the primary piece: last tick's primary (key ``last``), if still active
    and at most ``band`` (the switch's hysteresis, m) farther than the nearest active piece,
    is moved to the front of ``active`` (in place; the others keep their order). Without it
    two pieces at nearly equal distance can take turns as the primary tick by tick, each with
    its remembered side, and the robot turns back and forth between the two tangents."""
    if n_act < 2 or keys[active[0]] == last:
        return
    for j in range(1, n_act):
        if keys[active[j]] == last:
            if dist[active[j]] <= dist[active[0]] + band:
                kept = active[j]
                for i in range(j, 0, -1):
                    active[i] = active[i - 1]
                active[0] = kept
            return


@kernel
def shared_step(
    cp: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    gx: float,
    gy: float,
    has_gv: bool,
    gvx: float,
    gvy: float,
    dt: float,
    pts_s: NDArray[np.float64],
    dist_s: NDArray[np.float64],
    vel_s: NDArray[np.float64],
    keys_s: NDArray[np.int64],
    m_zeta: int,
    m_theta_d: float,
    m_gx: float,
    m_gy: float,
    m_tx: float,
    m_ty: float,
    m_escape: float,
    m_sides: NDArray[np.int64],
    m_active: NDArray[np.int64],
    out: NDArray[np.float64],
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """One tick of the shared controller.

    Parameters
    ----------
    cp : ndarray, shape (N_PARAMS,)
        Settings (the ``P_*`` layout).
    x, y, theta : float
        Pose, m, m, rad.
    gx, gy : float
        Goal p_g of (2.5), m.
    has_gv, gvx, gvy : bool, float, float
        Whether the goal's velocity is given, and that velocity, m/s.
    dt : float
        Control period, s.
    pts_s, dist_s, vel_s, keys_s : ndarray, shapes (n, 2), (n,), (n, 2), (n,)
        The sensor's detections, nearest first: closest points m, distances m, velocities
        m/s, piece keys.
    m_zeta, m_theta_d, m_gx, m_gy, m_tx, m_ty, m_escape
        The previous tick's ζ, θ_d (rad), goal (m), target p_d (m) and blocked-mode escape
        heading (rad); NaN where there was none.
    m_sides : ndarray of int64, shape (SIDE_MEMORY, 2)
        (key, side) of the last primary pieces, most recent first; key -1: empty.
    m_active : ndarray of int64, shape (k,)
        Keys of the pieces active in the previous tick's avoidance.
    out : ndarray, shape (>= 17,)
        Filled with ν, ω (m/s, rad/s), ζ, mode code, V (m²), ε_x, ε_y, ε_θ, p_d x, p_d y,
        ν_d, ω_d, ν nominal, θ_d, primary key (-1: none), side, escape heading (NaN: none).

    Returns
    -------
    sides : ndarray of int64, shape (SIDE_MEMORY, 2)
        The new side memory.
    active : ndarray of int64, shape (k',)
        Keys of this tick's active pieces (empty in tracking).
    """
    n = dist_s.shape[0]
    r = cp[P_RADIUS]
    hyst = cp[P_HYSTERESIS]
    rr = r + hyst
    # the switch and the avoidance law see moving detections advanced (closing.py); the guard
    # sees the true ones
    pts, dist, order, _ = advance_kernel(x, y, pts_s, dist_s, vel_s, cp[P_HORIZON])
    keys = keys_s[order]
    vel = vel_s[order]
    gsx, gsy = gx - x, gy - y  # (2.5)
    reach = hypot2(gsx, gsy)
    theta_g = math.atan2(gsy, gsx) if reach > 0 else theta
    flags = np.zeros(n, dtype=np.bool_)
    zeta = 0
    # switch (2.4), with hysteresis on the way back
    if m_zeta == 0 or cp[P_LITERAL_EXIT] != 0.0:
        for i in range(n):
            if heading_unsafe((x, y), theta, (pts[i, 0], pts[i, 1]), r, reach):
                zeta = 1
                break
        if zeta:
            for i in range(n):
                flags[i] = _near_either(x, y, theta, theta_g, pts[i, 0], pts[i, 1], rr, reach)
    else:
        for i in range(n):
            flags[i] = _near_either(x, y, theta, theta_g, pts[i, 0], pts[i, 1], rr, reach)
            if flags[i]:
                zeta = 1
    binding = np.empty(n, dtype=np.int64)
    mode = TRACKING
    primary = -1
    side = 0
    n_act = 0
    active = np.empty(n, dtype=np.int64)
    if not zeta:
        res = _command(
            cp, x, y, theta, gsx, gsy, 0, gx, gy, m_zeta, m_theta_d, m_gx, m_gy, m_tx, m_ty,
            dt, has_gv, gvx, gvy, pts_s, dist_s, vel_s, binding,
        )  # fmt: skip
        nh = _handover(
            cp, res[11], res[12], m_zeta, x, y, theta_g, reach, pts_s, dist_s, vel_s, dt,
            binding,
        )  # fmt: skip
        if nh > 0:
            # guard hand-over: the pieces that brake the tracking command become active
            for i in range(n):
                hit = False
                for j in range(nh):
                    if keys_s[binding[j]] == keys[i]:
                        hit = True
                        break
                flags[i] = hit
                if hit:
                    zeta = 1
    if zeta:
        if m_active.shape[0] > 0:
            # a piece active last tick stays active while either heading comes within
            # r + 2 hysteresis of it
            wide = rr + hyst
            for i in range(n):
                if not flags[i] and _has(m_active, keys[i]):
                    flags[i] = _near_either(x, y, theta, theta_g, pts[i, 0], pts[i, 1], wide, reach)
        for i in range(n):
            if flags[i]:
                active[n_act] = i
                n_act += 1
        if m_zeta == 1 and m_sides[0, 0] >= 0:
            _keep_primary(active, n_act, keys, dist, m_sides[0, 0], hyst)
        dpx, dpy, mode, side = _avoidance_target(
            cp, x, y, theta, gsx, gsy, pts, dist, vel, keys, active, n_act, reach, m_zeta,
            m_tx, m_ty, m_sides, m_escape,
        )  # fmt: skip
        primary = keys[active[0]]
        dpx, dpy = unified_vector(1, (dpx, dpy), (gsx, gsy))  # (2.9)
        res = _command(
            cp, x, y, theta, dpx, dpy, 1, gx, gy, m_zeta, m_theta_d, m_gx, m_gy, m_tx, m_ty,
            dt, has_gv, gvx, gvy, pts_s, dist_s, vel_s, binding,
        )  # fmt: skip
    else:
        dpx, dpy = gsx, gsy
    speed, w, v_nom, ex, ey, et, tx, ty, theta_d, nu_d, omega_d = res[:11]
    out[0], out[1], out[2], out[3] = speed, w, zeta, mode
    out[4] = lyapunov_value(ex, ey, et, cp[P_KY])
    out[5], out[6], out[7], out[8], out[9] = ex, ey, et, tx, ty
    out[10], out[11], out[12], out[13] = nu_d, omega_d, v_nom, theta_d
    out[14], out[15] = primary, side
    out[16] = math.atan2(dpy, dpx) if mode == BLOCKED and (dpx or dpy) else math.nan
    sides = np.full((SIDE_MEMORY, 2), -1, dtype=np.int64)
    if primary >= 0:
        sides[0, 0], sides[0, 1] = primary, side
        j = 1
        for i in range(m_sides.shape[0]):
            if j >= SIDE_MEMORY:
                break
            if m_sides[i, 0] >= 0 and m_sides[i, 0] != primary:
                sides[j, 0], sides[j, 1] = m_sides[i, 0], m_sides[i, 1]
                j += 1
    act = np.empty(n_act, dtype=np.int64)
    for i in range(n_act):
        act[i] = keys[active[i]]
    return sides, act
