"""Compiled core of the flying quad-rotor: rotations, rotor mixing, the rigid body (4.7)/(4.12)
with its RK4 step, the inner loop, and the sub-step loop of one outer tick.

Every function here is a :func:`navstack.kernels.jit.kernel` over floats and arrays; the public
Python API (:mod:`navstack.robots.quad.rigid`, :mod:`navstack.robots.quad.inner`,
:class:`navstack.robots.quad.plant.RigidBodyPlant`) wraps them, so each equation has one
implementation. Frames, rotor layout and units are documented in
:mod:`navstack.robots.quad.rigid`, the inner loop's structure in :mod:`navstack.robots.quad.inner`.

Packed parameters
-----------------
``params`` (shape (11,)): mass (kg), I_xx, I_yy, I_zz (kg m²), K_F (N), K_M (N m), arm length
(m), rotor speed min and max (normalised), g (m/s²), rotor time constant (s); see
:func:`pack_params`. ``gains`` (shape (12,)): the fields of
:class:`~navstack.robots.quad.inner.InnerLoopConfig` in the order of :data:`GAIN_FIELDS`.
The rigid state is packed as ``y = [p (3), v (3), R row-major (9), ω (3)]``, shape (18,).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel

Vec = NDArray[np.float64]

MASS, IXX, IYY, IZZ, KF, KM, ARM, W_MIN, W_MAX, GRAVITY, TAU = range(11)
"""Indices into the packed parameter vector."""

GAIN_FIELDS = (
    "position_gain",
    "max_velocity_correction",
    "velocity_gain",
    "velocity_integral_gain",
    "integral_limit",
    "max_tilt",
    "min_thrust_fraction",
    "attitude_gain",
    "yaw_gain",
    "rate_gain",
    "yaw_rate_gain",
    "max_rate",
)
"""Order of the inner-loop gains in the packed gain vector."""

(
    K_P,
    V_CAP,
    K_V,
    K_I,
    I_LIM,
    TILT,
    MIN_THRUST,
    K_ATT,
    K_YAW,
    K_RATE,
    K_YAW_RATE,
    MAX_RATE,
) = range(12)


# -- rotations ----------------------------------------------------------------------------------


@kernel
def cross(a: Vec, b: Vec) -> Vec:
    """``a × b`` for shape (3,) vectors."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


@kernel
def hat(w: Vec) -> Vec:
    """Skew matrix ``[w]×`` with ``hat(w) @ v == cross(w, v)``, shape (3, 3)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


@kernel
def vee(m: Vec) -> Vec:
    """Inverse of :func:`hat` for a skew matrix, shape (3,)."""
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


@kernel
def norm3(v: Vec) -> float:
    """Euclidean norm of a shape (3,) vector."""
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@kernel
def matmul3(a: Vec, b: Vec) -> Vec:
    """``a @ b`` for shape (3, 3) matrices."""
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]
    return out


@kernel
def so3_log(rotation: Vec) -> Vec:
    """Rotation vector ``w`` (angle ``|w|`` in [0, π], rad) with ``exp([w]×) == rotation``.

    At an angle of exactly π the axis sign is ambiguous; one of the two is returned.
    """
    r = rotation
    c = max(-1.0, min(1.0, 0.5 * (r[0, 0] + r[1, 1] + r[2, 2] - 1.0)))
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])  # 2 sin(a) axis
    a = math.atan2(0.5 * norm3(skew), c)  # well conditioned near 0 and π
    if a < 1e-6:
        return 0.5 * skew
    if a < math.pi - 1e-4:
        return (a / (2.0 * math.sin(a))) * skew
    # near π: axis from the symmetric part, R + R^T = 2 I cos a + 2 (1 - cos a) n n^T
    b = (r + r.T - 2.0 * c * np.eye(3)) / (2.0 * (1.0 - c))
    i = 0
    for k in (1, 2):
        if b[k, k] > b[i, i]:
            i = k
    n: Vec = b[:, i] / math.sqrt(max(b[i, i], 1e-300))
    if n[0] * skew[0] + n[1] * skew[1] + n[2] * skew[2] < 0.0:
        n = -n
    return a * n / norm3(n)


@kernel
def orthonormalize(rotation: Vec) -> Vec:
    """Nearest rotation to a nearly orthonormal ``rotation``: one Newton step of the polar
    decomposition, ``R (3 I - R^T R) / 2`` (error ε becomes O(ε²)), shape (3, 3)."""
    r = rotation
    return 1.5 * r - 0.5 * matmul3(r, matmul3(r.T.copy(), r))


# -- rotors ---------------------------------------------------------------------------------------


@kernel
def mixing_matrix(params: Vec) -> Vec:
    """``A`` of (4.4)-(4.5), yaw typo fixed: ``[T, M_x, M_y, M_z] = A @ Ω²``, shape (4, 4)."""
    kf, km, ell = params[KF], params[KM], params[ARM]
    return np.array(
        [
            [kf, kf, kf, kf],
            [-kf * ell, 0.0, kf * ell, 0.0],
            [0.0, -kf * ell, 0.0, kf * ell],
            [km, -km, km, -km],
        ]
    )


@kernel
def inverse_mixing_matrix(params: Vec) -> Vec:
    """``A⁻¹`` in closed form: ``Ω² = A⁻¹ @ [T, M_x, M_y, M_z]``, shape (4, 4)."""
    kf, km, ell = params[KF], params[KM], params[ARM]
    a, b, c = 1.0 / (4.0 * kf), 1.0 / (2.0 * kf * ell), 1.0 / (4.0 * km)
    return np.array(
        [
            [a, -b, 0.0, c],
            [a, 0.0, -b, -c],
            [a, b, 0.0, c],
            [a, 0.0, b, -c],
        ]
    )


@kernel
def wrench(params: Vec, rotor_speeds: Vec) -> Vec:
    """Body thrust and moments ``[T, M_x, M_y, M_z]`` (4.3)-(4.5) of rotor speeds used as given,
    shape (4,), N and N m."""
    mix = mixing_matrix(params)
    out = np.zeros(4)
    for i in range(4):
        for j in range(4):
            out[i] += mix[i, j] * (rotor_speeds[j] * rotor_speeds[j])
    return out


@kernel
def clip_rotor_speeds(params: Vec, rotor_speeds: Vec) -> Vec:
    """Rotor speeds limited to ``[rotor_speed_min, rotor_speed_max]``, shape (4,)."""
    out = np.empty(4)
    for i in range(4):
        out[i] = min(max(rotor_speeds[i], params[W_MIN]), params[W_MAX])
    return out


@kernel
def allocate(params: Vec, thrust: float, moment: Vec) -> tuple[Vec, Vec, bool]:
    """Rotor speeds for a wrench within the speed limits, keeping the body upright first.

    Inverts (4.4)-(4.5). When that is infeasible the yaw moment is scaled down first, then the
    collective thrust moved into the range that leaves the roll/pitch moments intact, and only
    if those alone do not fit are the roll/pitch moments scaled down.

    Returns
    -------
    speeds : ndarray, shape (4,)
        Feasible normalised rotor speeds.
    requested : ndarray, shape (4,)
        ``sqrt(max(Ω², 0))`` of the exact inverse, before the limits.
    saturated : bool
        Whether the delivered wrench differs from the requested one.
    """
    lo, hi = params[W_MIN] ** 2, params[W_MAX] ** 2
    inv = inverse_mixing_matrix(params)
    want = np.array([thrust, moment[0], moment[1], moment[2]])
    exact = np.zeros(4)
    for i in range(4):
        for j in range(4):
            exact[i] += inv[i, j] * want[j]
    requested = np.sqrt(np.maximum(exact, 0.0))
    if np.all(exact >= lo) and np.all(exact <= hi):
        return requested, requested.copy(), False
    collective = thrust / (4.0 * params[KF])
    d_rp = inv[:, 1] * moment[0] + inv[:, 2] * moment[1]
    span = d_rp.max() - d_rp.min()
    if span > hi - lo:
        d_rp = d_rp * ((hi - lo) / span)
    c = min(max(collective, lo - d_rp.min()), hi - d_rp.max())
    base = c + d_rp
    d_y = inv[:, 3] * moment[2]
    scale = 1.0
    for k in range(4):
        b, d = base[k], d_y[k]
        if d > 0.0:
            scale = min(scale, max(hi - b, 0.0) / d)
        elif d < 0.0:
            scale = min(scale, max(b - lo, 0.0) / -d)
    w2 = np.minimum(np.maximum(base + scale * d_y, lo), hi)
    return np.sqrt(w2), requested, True


@kernel
def rotor_response(params: Vec, speeds: Vec, command: Vec, t: float) -> Vec:
    """Rotor speeds ``t`` s after ``speeds`` under a held ``command`` (exact first-order lag of
    time constant ``params[TAU]``; the clipped command itself when it is 0), shape (4,)."""
    c = clip_rotor_speeds(params, command)
    tau = params[TAU]
    if tau == 0.0:
        return c
    return c + (speeds - c) * math.exp(-t / tau)


# -- rigid body -----------------------------------------------------------------------------------


@kernel
def derivative(y: Vec, thrust_per_mass: float, lin_acc: Vec, moment: Vec, inertia: Vec) -> Vec:
    """Time derivative of the packed state (18,) under a held wrench, (4.7) and (4.12), z up:
    ``p' = v``, ``v' = (T/m) R e_z + lin_acc``, ``R' = R [ω]×``, ``J ω' = M - ω × J ω``."""
    r = y[6:15].reshape(3, 3)
    w = y[15:18]
    out = np.empty(18)
    out[0:3] = y[3:6]
    out[3:6] = thrust_per_mass * r[:, 2] + lin_acc
    out[6:15] = matmul3(r, hat(w)).ravel()
    out[15:18] = (moment - cross(w, inertia * w)) / inertia
    return out


@kernel
def rk4(params: Vec, y: Vec, start: Vec, mid: Vec, end: Vec, dt: float, force: Vec) -> Vec:
    """One classical RK4 step of :func:`derivative` with the rotor speeds at the start, middle
    and end of the step and a world-frame force (N) held over it; the rotation is
    re-orthonormalised after the step. Returns the packed state (18,)."""
    mass = params[MASS]
    inertia = params[IXX : IZZ + 1].copy()
    w0, w1, w2 = wrench(params, start), wrench(params, mid), wrench(params, end)
    lin_acc = np.array([0.0, 0.0, -params[GRAVITY]]) + force / mass
    k1 = derivative(y, w0[0] / mass, lin_acc, w0[1:], inertia)
    k2 = derivative(y + (0.5 * dt) * k1, w1[0] / mass, lin_acc, w1[1:], inertia)
    k3 = derivative(y + (0.5 * dt) * k2, w1[0] / mass, lin_acc, w1[1:], inertia)
    k4 = derivative(y + dt * k3, w2[0] / mass, lin_acc, w2[1:], inertia)
    y1 = y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
    y1[6:15] = orthonormalize(y1[6:15].reshape(3, 3).copy()).ravel()
    return y1


# -- inner loop -----------------------------------------------------------------------------------


@kernel
def cap_norm(v: Vec, limit: float) -> Vec:
    """``v`` scaled down to norm ``limit`` if longer."""
    n = math.sqrt(np.sum(v * v))
    return v * (limit / n) if n > limit else v


@kernel
def clip_thrust_vector(params: Vec, gains: Vec, force: Vec) -> Vec:
    """World-frame thrust vector (N) limited to the tilt cone and the rotors' total thrust: the
    vertical part to ``[min_thrust_fraction m g, max_thrust]`` first, then the horizontal part to
    ``min(tan(max_tilt) f_z, sqrt(max_thrust² - f_z²))``."""
    f_max = 4.0 * params[KF] * params[W_MAX] ** 2
    weight = params[MASS] * params[GRAVITY]
    fz = min(max(force[2], gains[MIN_THRUST] * weight), f_max)
    h_lim = min(math.tan(gains[TILT]) * fz, math.sqrt(max(f_max * f_max - fz * fz, 0.0)))
    fh = cap_norm(force[:2].copy(), h_lim)
    return np.array([fh[0], fh[1], fz])


@kernel
def attitude_from_thrust(direction: Vec, yaw: float) -> Vec:
    """R_d (3, 3) whose third column is ``direction`` normalised (z component > 0) and whose
    body x axis, projected on the world x-y plane, points at ``yaw`` (rad)."""
    b3 = direction / norm3(direction)
    b1c = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    b2 = cross(b3, b1c)
    b2 = b2 / norm3(b2)
    b1 = cross(b2, b3)
    out = np.empty((3, 3))
    out[:, 0] = b1
    out[:, 1] = b2
    out[:, 2] = b3
    return out


@kernel
def inner_loop(
    params: Vec,
    gains: Vec,
    y: Vec,
    position_ref: Vec,
    velocity_ref: Vec,
    acceleration_ref: Vec,
    yaw_ref: float,
    integral: Vec,
    dt: float,
) -> tuple[Vec, Vec, bool, Vec, float, Vec, Vec, Vec]:
    """The cascade of :mod:`navstack.robots.quad.inner` for one control period ``dt`` (s).

    Returns
    -------
    tuple
        (rotor speeds (4,), requested rotor speeds (4,), saturated, new integral (3,) m/s²,
        thrust N, moment (3,) N m, R_d (3, 3), delivered acceleration command (3,) m/s²).
    """
    mass = params[MASS]
    e_p = position_ref - y[0:3]
    v_sp = velocity_ref + cap_norm(gains[K_P] * e_p, gains[V_CAP])
    e_v = v_sp - y[3:6]
    acc = acceleration_ref + gains[K_V] * e_v + integral
    g = np.array([0.0, 0.0, params[GRAVITY]])
    force = mass * (acc + g)
    f = clip_thrust_vector(params, gains, force)
    limited = bool(np.any(np.abs(f - force) > 1e-12))

    new_integral = integral.copy()
    if not limited and gains[K_I] > 0.0:
        lim = gains[I_LIM]
        new_integral = np.minimum(np.maximum(integral + gains[K_I] * dt * e_v, -lim), lim)

    r = y[6:15].reshape(3, 3)
    w = y[15:18]
    r_d = attitude_from_thrust(f, yaw_ref)
    thrust = max(f[0] * r[0, 2] + f[1] * r[1, 2] + f[2] * r[2, 2], 0.0)
    e_r = so3_log(matmul3(r_d.T.copy(), r.copy()))
    k_att = np.array([gains[K_ATT], gains[K_ATT], gains[K_YAW]])
    k_rate = np.array([gains[K_RATE], gains[K_RATE], gains[K_YAW_RATE]])
    w_sp = np.minimum(np.maximum(-k_att * e_r, -gains[MAX_RATE]), gains[MAX_RATE])
    inertia = params[IXX : IZZ + 1].copy()
    moment = inertia * (k_rate * (w_sp - w)) + cross(w, inertia * w)
    speeds, requested, sat = allocate(params, thrust, moment)
    return speeds, requested, limited or sat, new_integral, thrust, moment, r_d, f / mass - g


# -- one outer tick -------------------------------------------------------------------------------


@kernel
def fly(
    params: Vec,
    controller_params: Vec,
    gains: Vec,
    y: Vec,
    integral: Vec,
    motors: Vec,
    p_d: Vec,
    v_d: Vec,
    a_d: Vec,
    yaw: float,
    n: int,
    h: float,
    ramp: float,
    force: Vec,
) -> tuple[Vec, Vec, Vec, Vec, Vec, int]:
    """``n`` sub-steps of ``h`` s: the inner loop recomputes the rotor speeds each sub-step
    against the reference ``p_d + v_d τ + a_d τ²/2``, ``v_d + a_d τ`` (τ = i h ramp) and the rigid
    body integrates them by RK4 (the rotors lag their commands when ``params[TAU] > 0``).

    Parameters
    ----------
    params : ndarray, shape (11,)
        Packed parameters of the body that flies.
    controller_params : ndarray, shape (11,)
        Packed parameters the inner loop believes (a model mismatch when they differ).
    gains : ndarray, shape (12,)
        Packed inner-loop gains.
    y : ndarray, shape (18,)
        Packed rigid state at the start.
    integral : ndarray, shape (3,)
        Inner-loop integral, m/s².
    motors : ndarray, shape (4,)
        Actual rotor speeds at the start (used when the rotors lag).
    p_d, v_d, a_d : ndarray, shape (3,)
        Desired position (m), velocity (m/s) and acceleration (m/s²) at the start of the tick.
    yaw : float
        Desired yaw, rad.
    n : int
        Number of sub-steps.
    h : float
        Sub-step, s.
    ramp : float
        1 to propagate the reference within the tick, 0 to hold it.
    force : ndarray, shape (3,)
        World-frame disturbance force held over the tick, N.

    Returns
    -------
    tuple
        (packed state (18,), integral (3,), last rotor speeds (4,), last requested rotor speeds
        (4,), actual rotor speeds (4,), number of saturated sub-steps).
    """
    lagged = params[TAU] > 0.0
    rotors = motors.copy()
    requested = motors.copy()
    n_sat = 0
    for i in range(n):
        tau = i * h * ramp
        out = inner_loop(
            controller_params,
            gains,
            y,
            p_d + tau * v_d + (0.5 * tau * tau) * a_d,
            v_d + tau * a_d,
            a_d,
            yaw,
            integral,
            h,
        )
        rotors, requested, sat, integral = out[0], out[1], out[2], out[3]
        n_sat += int(sat)
        if lagged:
            mid = rotor_response(params, motors, rotors, 0.5 * h)
            end = rotor_response(params, motors, rotors, h)
            y = rk4(params, y, motors, mid, end, h, force)
            motors = end
        else:
            w = clip_rotor_speeds(params, rotors)
            y = rk4(params, y, w, w, w, h, force)
            motors = w
    return y, integral, rotors, requested, motors, n_sat
