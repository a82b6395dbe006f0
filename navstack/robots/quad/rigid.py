"""Quad-rotor rigid-body model, thesis (4.2)-(4.13), in a world frame with z up.

Conventions (decided here; the thesis is loose or has typos where noted)
-----------------------------------------------------------------------
Frames
    World frame x, y horizontal, z up; gravity is ``-g e_z``. The body frame (x forward, y
    left, z up) has its z axis along the rotor thrust. The thesis's (4.12)-(4.13) write the
    thrust as ``-U_1`` in a z-down frame (its (4.4) equates ``K_F ΣΩ²`` with ``-U_1``, a sign
    slip); with z up the translational dynamics (4.7)/(4.12) read
    ``m r'' = -m g e_z + R [0, 0, T]^T + f_dist`` with ``T = U_1 = K_F ΣΩ² >= 0``.
Rotation
    ``R`` maps body to world coordinates. Euler angles are the 1-2-3 sequence of section 4.2
    (roll φ about x, then pitch θ about y, then yaw ψ about z, all about the world axes), so
    ``R = R_z(ψ) R_y(θ) R_x(φ)``. The thesis prints that matrix with typos: in both (4.2) and
    (4.11) entry (1,1) reads ``cθ sψ`` for ``cθ cψ``, entry (2,2) ``sφ sθ sψ + cθ cψ`` for
    ``sφ sθ sψ + cφ cψ`` and entry (1,2) lacks its ``- cφ sψ`` term; (4.2) also has ``cθ cψ``
    for ``cθ sψ`` in entry (2,1). The printed matrices are not rotations. Their third column,
    the one (4.13) uses, is right. We use the proper rotation (orthonormal, det 1). The thesis
    also calls φ "pitch" and θ "roll"; here φ is the angle about x and θ the angle about y.
Rotor layout ("+" frame, as (4.5) implies)
    Rotor 1 at ``(0, -l)``, rotor 2 at ``(+l, 0)``, rotor 3 at ``(0, +l)``, rotor 4 at
    ``(-l, 0)`` in the body x-y plane (counter-clockwise order seen from above). Rotors 1 and 3
    spin clockwise seen from above, so their drag reaction yaws the body counter-clockwise
    (+z); rotors 2 and 4 spin counter-clockwise. With ``F_k = K_F Ω_k²`` and
    ``Q_k = K_M Ω_k²`` (4.3) the body wrench is::

        T   = K_F (Ω1² + Ω2² + Ω3² + Ω4²)            (4.4)
        M_x = K_F l (Ω3² - Ω1²)                      (4.5)
        M_y = K_F l (Ω4² - Ω2²)
        M_z = K_M (Ω1² - Ω2² + Ω3² - Ω4²)

    The thesis prints ``M_z = K_M (Ω1² - Ω3² + Ω3² - Ω4²)``, which cancels rotor 3 and omits
    rotor 2: a typo for the alternating sum above, the only form in which equal rotor speeds
    give zero yaw moment and opposite rotors spin the same way. ``M_x`` and ``M_y`` are as
    printed, read in our z-up body frame; they equal ``Σ p_k × F_k`` for the positions above.
    (Read in a z-down frame the same formulas describe the mirror-image frame; that relabels
    rotors, it does not change the dynamics.)
K_F and K_M
    Section 6.2 gives ``K_F = 5.11 N`` and ``K_M = 0.0487 N m``: a force and a moment, not
    ``N s²`` and ``N m s²``. We therefore read Ω as a *normalised* rotor command, dimensionless,
    in ``[0, 1]`` (1 = full speed), and ``K_F`` / ``K_M`` as the thrust and drag moment of one
    rotor at full speed. The thesis states no rotor-speed limits; the normalised reading gives
    them naturally: speeds are clipped to ``[rotor_speed_min, rotor_speed_max]`` (default
    ``[0, 1]``: rotors do not reverse and cannot exceed full speed). This gives a
    full-throttle thrust of ``4 K_F = 20.44 N`` against a weight of ``m g = 11.0 N``
    (thrust/weight 1.86, hover command ``Ω ≈ 0.73``), and a drag-to-thrust ratio
    ``K_M / K_F = 9.5 mm``, both typical of a 1 kg quad-rotor, which is why we believe this
    reading.
Arm length
    The thesis gives no ``l``. We take ``l = 0.15 m``: a "+" frame whose rotors and propellers
    fit inside the quoted 0.363 m x 0.403 m footprint. It is a field of :class:`QuadParams`.
Rotor dynamics
    (4.3) makes the rotor speeds inputs. Optionally (``rotor_time_constant > 0``) each speed
    lags its command by a first-order motor model, integrated exactly
    (:func:`rigid_step_lagged`); the default, 0, is the thesis's model.
Dynamics
    (4.7) is used in full, ``J ω' = M - ω × J ω`` with the body rate ω and
    ``R' = R [ω]×``, instead of the small-angle Euler-rate form (4.9)-(4.10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError

Vec = NDArray[np.float64]

# Rotor geometry of the "+" layout, unit arm: body (x, y) of rotors 1..4 and their drag sign
# (+1: reaction moment about +z, i.e. the rotor spins clockwise seen from above).
_ROTOR_XY = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
_ROTOR_DRAG_SIGN = np.array([1.0, -1.0, 1.0, -1.0])


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} must be a positive finite number, got {value}")


@dataclass(frozen=True, kw_only=True)
class QuadParams:
    """Physical parameters of the quad-rotor; defaults are the Q-Drone of section 6.2.

    Attributes
    ----------
    mass : float
        Total mass m, kg.
    inertia : tuple of float, shape (3,)
        Principal moments of inertia (I_xx, I_yy, I_zz) of (4.8), kg m².
    k_force : float
        K_F of (4.3): thrust of one rotor at normalised speed 1, N.
    k_moment : float
        K_M of (4.3): drag (yaw) moment of one rotor at normalised speed 1, N m.
    arm_length : float
        l of (4.5): body centre to rotor centre, m (assumed; the thesis gives none).
    rotor_speed_min, rotor_speed_max : float
        Limits of the normalised rotor speed Ω (dimensionless).
    size : tuple of float, shape (3,)
        Bounding box (L, W, H) of the body, m (geometry only, not used by the dynamics).
    gravity : float
        g, m/s².
    rotor_time_constant : float
        τ of a first-order lag ``Ω' = (Ω_cmd - Ω) / τ`` of each rotor's speed behind its
        command, s. 0 (default) means the speeds follow their commands at once, as in (4.3);
        the thesis models no motor dynamics.
    """

    mass: float = 1.121
    inertia: tuple[float, float, float] = (0.01, 0.0082, 0.0148)
    k_force: float = 5.11
    k_moment: float = 0.0487
    arm_length: float = 0.15
    rotor_speed_min: float = 0.0
    rotor_speed_max: float = 1.0
    size: tuple[float, float, float] = (0.363, 0.403, 0.139)
    gravity: float = 9.81
    rotor_time_constant: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "k_force", "k_moment", "arm_length", "rotor_speed_max", "gravity"):
            _positive(name, getattr(self, name))
        if len(self.inertia) != 3:
            raise ConfigError(f"inertia must have 3 entries, got {self.inertia}")
        for i, v in enumerate(self.inertia):
            _positive(f"inertia[{i}]", v)
        if len(self.size) != 3:
            raise ConfigError(f"size must have 3 entries, got {self.size}")
        for i, v in enumerate(self.size):
            _positive(f"size[{i}]", v)
        tau = self.rotor_time_constant
        if not (math.isfinite(tau) and tau >= 0.0):
            raise ConfigError(f"rotor_time_constant must be finite and >= 0 s, got {tau}")
        lo = self.rotor_speed_min
        if not (math.isfinite(lo) and 0.0 <= lo < self.rotor_speed_max):
            raise ConfigError(
                f"rotor_speed_min must be finite, >= 0 and < rotor_speed_max, got {lo}"
            )
        if self.max_thrust <= self.mass * self.gravity:
            raise ConfigError(
                f"k_force must let 4 rotors lift the weight, got k_force={self.k_force}"
            )

    @property
    def inertia_matrix(self) -> Vec:
        """J of (4.8), shape (3, 3), kg m²."""
        return np.diag(np.asarray(self.inertia, dtype=float))

    @property
    def weight(self) -> float:
        """m g, N."""
        return self.mass * self.gravity

    @property
    def max_thrust(self) -> float:
        """Total thrust with every rotor at ``rotor_speed_max``, N."""
        return 4.0 * self.k_force * self.rotor_speed_max**2

    @property
    def min_thrust(self) -> float:
        """Total thrust with every rotor at ``rotor_speed_min``, N."""
        return 4.0 * self.k_force * self.rotor_speed_min**2

    @property
    def hover_rotor_speed(self) -> float:
        """Normalised speed at which four equal rotors carry exactly m g."""
        return math.sqrt(self.weight / (4.0 * self.k_force))


# ---------------------------------------------------------------------------------------------
# Rotations


def rot_x(a: float) -> Vec:
    """Rotation by ``a`` rad about x, shape (3, 3)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> Vec:
    """Rotation by ``a`` rad about y, shape (3, 3)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> Vec:
    """Rotation by ``a`` rad about z, shape (3, 3)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_to_rotation(roll: float, pitch: float, yaw: float) -> Vec:
    """Body-to-world rotation of the 1-2-3 sequence, corrected (4.2): ``R_z R_y R_x``.

    Parameters
    ----------
    roll, pitch, yaw : float
        φ about x, θ about y, ψ about z, rad.

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[cθcψ, sφsθcψ - cφsψ, cφsθcψ + sφsψ],
        [cθsψ, sφsθsψ + cφcψ, cφsθsψ - sφcψ], [-sθ, sφcθ, cφcθ]]``.
    """
    cf, sf = math.cos(roll), math.sin(roll)
    ct, st = math.cos(pitch), math.sin(pitch)
    cp, sp = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct],
        ]
    )


def rotation_to_euler(rotation: Vec) -> tuple[float, float, float]:
    """(roll, pitch, yaw) in rad of a rotation built by :func:`euler_to_rotation`.

    Pitch is returned in [-π/2, π/2]; at exactly ±π/2 (gimbal lock) roll is set to 0.
    """
    r = rotation
    pitch = math.asin(max(-1.0, min(1.0, -float(r[2, 0]))))
    if abs(float(r[2, 0])) < 1.0 - 1e-12:
        roll = math.atan2(float(r[2, 1]), float(r[2, 2]))
        yaw = math.atan2(float(r[1, 0]), float(r[0, 0]))
    else:
        roll = 0.0
        yaw = math.atan2(-float(r[0, 1]), float(r[1, 1]))
    return roll, pitch, yaw


def hat(w: Vec) -> Vec:
    """Skew matrix ``[w]×`` with ``hat(w) @ v == cross(w, v)``, shape (3, 3)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def cross(a: Vec, b: Vec) -> Vec:
    """``a × b`` for shape (3,) vectors (``numpy.cross`` without its axis handling)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def vee(m: Vec) -> Vec:
    """Inverse of :func:`hat` for a skew matrix, shape (3,)."""
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


def so3_exp(w: Vec) -> Vec:
    """Rotation ``exp([w]×)`` by angle ``|w|`` about ``w`` (Rodrigues), shape (3, 3)."""
    a = float(np.linalg.norm(w))
    k = hat(w)
    if a < 1e-8:
        return np.eye(3) + k + 0.5 * (k @ k)
    return np.eye(3) + (math.sin(a) / a) * k + ((1.0 - math.cos(a)) / (a * a)) * (k @ k)


def so3_log(rotation: Vec) -> Vec:
    """Rotation vector ``w`` (angle ``|w|`` in [0, π], rad) with ``so3_exp(w) == rotation``.

    At an angle of exactly π the axis sign is ambiguous; one of the two is returned.
    """
    r = rotation
    c = max(-1.0, min(1.0, 0.5 * (float(np.trace(r)) - 1.0)))
    skew = vee(r - r.T)  # = 2 sin(a) axis
    a = math.atan2(0.5 * float(np.linalg.norm(skew)), c)  # well conditioned near 0 and π
    if a < 1e-6:
        return 0.5 * skew
    if a < math.pi - 1e-4:
        return (a / (2.0 * math.sin(a))) * skew
    # near π: axis from the symmetric part, R + R^T = 2 I cos a + 2 (1 - cos a) n n^T
    b = (r + r.T - 2.0 * c * np.eye(3)) / (2.0 * (1.0 - c))
    i = int(np.argmax(np.diag(b)))
    n = b[:, i] / math.sqrt(max(float(b[i, i]), 1e-300))
    if float(n @ skew) < 0.0:
        n = -n
    return a * n / float(np.linalg.norm(n))


def orthonormalize(rotation: Vec) -> Vec:
    """Nearest rotation to a nearly orthonormal ``rotation`` (one Newton step of the polar
    decomposition, ``R (3 I - R^T R) / 2``; error ε becomes O(ε²))."""
    r = rotation
    return np.asarray(1.5 * r - 0.5 * (r @ (r.T @ r)), dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# Rotors


def rotor_positions(params: QuadParams) -> Vec:
    """Body-frame rotor centres of rotors 1..4, shape (4, 3), m (the "+" layout above)."""
    xy = _ROTOR_XY * params.arm_length
    return np.column_stack([xy, np.zeros(4)])


def rotor_drag_signs() -> Vec:
    """+1 where a rotor's drag reaction yaws the body about +z (rotors 1, 3), shape (4,)."""
    return _ROTOR_DRAG_SIGN.copy()


def mixing_matrix(params: QuadParams) -> Vec:
    """``A`` of (4.4)-(4.5) with the yaw typo fixed: ``[T, M_x, M_y, M_z] = A @ Ω²``.

    Returns
    -------
    ndarray, shape (4, 4)
        Rows: thrust (N), roll, pitch and yaw moments (N m); columns: rotors 1..4 (per unit
        of squared normalised speed).
    """
    kf, km, ell = params.k_force, params.k_moment, params.arm_length
    return np.array(
        [
            [kf, kf, kf, kf],
            [-kf * ell, 0.0, kf * ell, 0.0],
            [0.0, -kf * ell, 0.0, kf * ell],
            [km, -km, km, -km],
        ]
    )


def inverse_mixing_matrix(params: QuadParams) -> Vec:
    """``A⁻¹`` in closed form: ``Ω² = A⁻¹ @ [T, M_x, M_y, M_z]``, shape (4, 4)."""
    kf, km, ell = params.k_force, params.k_moment, params.arm_length
    a, b, c = 1.0 / (4.0 * kf), 1.0 / (2.0 * kf * ell), 1.0 / (4.0 * km)
    return np.array(
        [
            [a, -b, 0.0, c],
            [a, 0.0, -b, -c],
            [a, b, 0.0, c],
            [a, 0.0, b, -c],
        ]
    )


def clip_rotor_speeds(params: QuadParams, rotor_speeds: Vec) -> Vec:
    """Rotor speeds limited to ``[rotor_speed_min, rotor_speed_max]``, shape (4,)."""
    w = np.asarray(rotor_speeds, dtype=float)
    return np.asarray(np.clip(w, params.rotor_speed_min, params.rotor_speed_max), dtype=np.float64)


def forces_and_moments(params: QuadParams, rotor_speeds: Vec) -> tuple[float, Vec]:
    """Body thrust and moments (4.3)-(4.5) of the given rotor speeds (used as given).

    Parameters
    ----------
    params : QuadParams
    rotor_speeds : ndarray, shape (4,)
        Normalised rotor speeds Ω_1..Ω_4.

    Returns
    -------
    thrust : float
        Total thrust along body +z, N.
    moment : ndarray, shape (3,)
        Body-frame moment (M_x, M_y, M_z), N m.
    """
    w = np.asarray(rotor_speeds, dtype=float)
    wrench = mixing_matrix(params) @ (w * w)
    return float(wrench[0]), np.asarray(wrench[1:], dtype=np.float64)


class Allocation(NamedTuple):
    """Rotor speeds chosen for a requested wrench.

    Attributes
    ----------
    rotor_speeds : ndarray, shape (4,)
        Feasible normalised speeds (within the limits).
    requested : ndarray, shape (4,)
        Speeds the exact inverse (4.4)-(4.5) asks for, ``sqrt(max(Ω², 0))``, before limits.
    saturated : bool
        True when the delivered wrench differs from the requested one.
    """

    rotor_speeds: Vec
    requested: Vec
    saturated: bool


def allocate_rotor_speeds(params: QuadParams, thrust: float, moment: Vec) -> Allocation:
    """Rotor speeds for a wrench, within the speed limits, keeping the body upright first.

    Inverts (4.4)-(4.5). When the exact answer is infeasible the wrench is given up in this
    order: the yaw moment is scaled down first, then the collective thrust is moved (up or
    down) into the range that leaves the roll/pitch moments intact, and only if those alone do
    not fit are the roll/pitch moments scaled down. So the attitude (tilt) stays controlled when
    thrust saturates, which keeps the body from flipping.

    Parameters
    ----------
    params : QuadParams
    thrust : float
        Requested total thrust, N.
    moment : ndarray, shape (3,)
        Requested body moment, N m.

    Returns
    -------
    Allocation
    """
    lo, hi = params.rotor_speed_min**2, params.rotor_speed_max**2
    inv = inverse_mixing_matrix(params)
    m = np.asarray(moment, dtype=float)
    exact = inv @ np.array([thrust, m[0], m[1], m[2]])
    requested = np.sqrt(np.maximum(exact, 0.0))
    if bool(np.all(exact >= lo)) and bool(np.all(exact <= hi)):
        return Allocation(requested, requested, False)
    collective = thrust / (4.0 * params.k_force)
    d_rp = inv[:, 1:3] @ m[:2]
    span = float(d_rp.max() - d_rp.min())
    if span > hi - lo:
        d_rp = d_rp * ((hi - lo) / span)
    c = min(max(collective, lo - float(d_rp.min())), hi - float(d_rp.max()))
    base = c + d_rp
    d_y = inv[:, 3] * m[2]
    scale = 1.0
    for b, d in zip(base, d_y, strict=True):
        if d > 0.0:
            scale = min(scale, max(hi - b, 0.0) / d)
        elif d < 0.0:
            scale = min(scale, max(b - lo, 0.0) / -d)
    w2 = np.clip(base + scale * d_y, lo, hi)
    return Allocation(np.sqrt(w2), requested, True)


# ---------------------------------------------------------------------------------------------
# Rigid body


class RigidState(NamedTuple):
    """Rigid-body state.

    Attributes
    ----------
    position : ndarray, shape (3,)
        Body centre in the world frame, m.
    velocity : ndarray, shape (3,)
        World-frame velocity, m/s.
    rotation : ndarray, shape (3, 3)
        Body-to-world rotation.
    angular_velocity : ndarray, shape (3,)
        Body-frame angular velocity ω, rad/s.
    """

    position: Vec
    velocity: Vec
    rotation: Vec
    angular_velocity: Vec


def rigid_derivative(
    params: QuadParams, state: RigidState, thrust: float, moment: Vec, force: Vec
) -> RigidState:
    """Time derivative of the state under a constant body wrench, (4.7) and (4.12), z up.

    ``p' = v``, ``m v' = -m g e_z + R [0, 0, T] + f``, ``R' = R [ω]×``,
    ``J ω' = M - ω × J ω``.

    Parameters
    ----------
    params : QuadParams
    state : RigidState
    thrust : float
        Body-z thrust, N.
    moment : ndarray, shape (3,)
        Body moment, N m.
    force : ndarray, shape (3,)
        Extra world-frame force (disturbance), N.

    Returns
    -------
    RigidState
        The derivatives, packed in the same fields (units per second).
    """
    r, w = state.rotation, state.angular_velocity
    inertia = np.asarray(params.inertia, dtype=float)
    acc = (thrust / params.mass) * r[:, 2] + force / params.mass
    acc = acc - np.array([0.0, 0.0, params.gravity])
    w_dot = (moment - cross(w, inertia * w)) / inertia
    return RigidState(state.velocity, acc, r @ hat(w), w_dot)


def _flat_derivative(
    y: Vec, thrust_per_mass: float, lin_acc: Vec, moment: Vec, inertia: Vec
) -> Vec:
    """:func:`rigid_derivative` on the packed state ``[p, v, R (row-major), ω]`` (18,)."""
    r = y[6:15].reshape(3, 3)
    w = y[15:18]
    out = np.empty(18)
    out[0:3] = y[3:6]
    out[3:6] = thrust_per_mass * r[:, 2] + lin_acc
    out[6:15] = (r @ hat(w)).ravel()
    out[15:18] = (moment - cross(w, inertia * w)) / inertia
    return out


def rigid_step(
    params: QuadParams,
    state: RigidState,
    rotor_speeds: Vec,
    dt: float,
    force: Vec | None = None,
) -> RigidState:
    """One classical RK4 step of :func:`rigid_derivative` with rotor speeds held over ``dt``.

    The rotor speeds are clipped to their limits first. The rotation is re-orthonormalised
    after the step (:func:`orthonormalize`), so it stays a rotation over long runs.

    Parameters
    ----------
    params : QuadParams
    state : RigidState
    rotor_speeds : ndarray, shape (4,)
        Normalised rotor speeds.
    dt : float
        Step, s (keep it at a few ms: RK4 is explicit).
    force : ndarray, shape (3,), optional
        World-frame disturbance force held over the step, N.

    Returns
    -------
    RigidState
    """
    w = clip_rotor_speeds(params, rotor_speeds)
    return _rk4(params, state, (w, w, w), dt, force)


def _rk4(
    params: QuadParams,
    state: RigidState,
    speeds: tuple[Vec, Vec, Vec],
    dt: float,
    force: Vec | None,
) -> RigidState:
    """Classical RK4 with the rotor speeds at the start, middle and end of the step."""
    mix = mixing_matrix(params)
    wrench = [mix @ (w * w) for w in speeds]
    tpm = [float(x[0]) / params.mass for x in wrench]
    lin_acc = np.array([0.0, 0.0, -params.gravity])
    if force is not None:
        lin_acc = lin_acc + np.asarray(force, dtype=float) / params.mass
    inertia = np.asarray(params.inertia, dtype=float)
    y = np.concatenate(
        [state.position, state.velocity, state.rotation.ravel(), state.angular_velocity]
    )
    k1 = _flat_derivative(y, tpm[0], lin_acc, wrench[0][1:], inertia)
    k2 = _flat_derivative(y + (0.5 * dt) * k1, tpm[1], lin_acc, wrench[1][1:], inertia)
    k3 = _flat_derivative(y + (0.5 * dt) * k2, tpm[1], lin_acc, wrench[1][1:], inertia)
    k4 = _flat_derivative(y + dt * k3, tpm[2], lin_acc, wrench[2][1:], inertia)
    y1 = y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
    return RigidState(y1[0:3], y1[3:6], orthonormalize(y1[6:15].reshape(3, 3)), y1[15:18])


def rotor_response(params: QuadParams, speeds: Vec, command: Vec, t: float) -> Vec:
    """Rotor speeds ``t`` s after ``speeds`` under a held ``command`` (exact first-order lag).

    The command is clipped to the limits first; with ``rotor_time_constant == 0`` the answer
    is the clipped command. Shape (4,).
    """
    c = clip_rotor_speeds(params, command)
    tau = params.rotor_time_constant
    if tau == 0.0:
        return c
    return np.asarray(c + (np.asarray(speeds, dtype=float) - c) * math.exp(-t / tau))


def rigid_step_lagged(
    params: QuadParams,
    state: RigidState,
    speeds: Vec,
    command: Vec,
    dt: float,
    force: Vec | None = None,
) -> tuple[RigidState, Vec]:
    """RK4 step of the rigid body whose rotors lag their command (``rotor_time_constant``).

    The rotor speeds follow the exact solution of ``Ω' = (Ω_cmd - Ω) / τ``
    (:func:`rotor_response`), evaluated at the RK4 stage times; the rigid body is integrated
    as in :func:`rigid_step`. With ``τ = 0`` this is :func:`rigid_step` with ``command``.

    Parameters
    ----------
    params : QuadParams
    state : RigidState
    speeds : ndarray, shape (4,)
        Actual rotor speeds at the start of the step.
    command : ndarray, shape (4,)
        Commanded rotor speeds, held over the step (clipped to the limits).
    dt : float
        Step, s.
    force : ndarray, shape (3,), optional
        World-frame disturbance force held over the step, N.

    Returns
    -------
    state : RigidState
        Rigid-body state after ``dt``.
    speeds : ndarray, shape (4,)
        Actual rotor speeds after ``dt``.
    """
    mid = rotor_response(params, speeds, command, 0.5 * dt)
    end = rotor_response(params, speeds, command, dt)
    start = clip_rotor_speeds(params, command) if params.rotor_time_constant == 0.0 else speeds
    return _rk4(params, state, (np.asarray(start, dtype=float), mid, end), dt, force), end
