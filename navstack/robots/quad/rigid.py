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
from navstack.robots.quad import flight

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


hat = flight.hat
cross = flight.cross
vee = flight.vee
so3_log = flight.so3_log
orthonormalize = flight.orthonormalize


def so3_exp(w: Vec) -> Vec:
    """Rotation ``exp([w]×)`` by angle ``|w|`` about ``w`` (Rodrigues), shape (3, 3)."""
    a = float(np.linalg.norm(w))
    k = hat(np.asarray(w, dtype=float))
    if a < 1e-8:
        return np.eye(3) + k + 0.5 * (k @ k)
    return np.eye(3) + (math.sin(a) / a) * k + ((1.0 - math.cos(a)) / (a * a)) * (k @ k)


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
    return flight.mixing_matrix(pack_params(params))


def inverse_mixing_matrix(params: QuadParams) -> Vec:
    """``A⁻¹`` in closed form: ``Ω² = A⁻¹ @ [T, M_x, M_y, M_z]``, shape (4, 4)."""
    return flight.inverse_mixing_matrix(pack_params(params))


def clip_rotor_speeds(params: QuadParams, rotor_speeds: Vec) -> Vec:
    """Rotor speeds limited to ``[rotor_speed_min, rotor_speed_max]``, shape (4,)."""
    return flight.clip_rotor_speeds(pack_params(params), np.asarray(rotor_speeds, dtype=float))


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
    w = flight.wrench(pack_params(params), np.asarray(rotor_speeds, dtype=float))
    return float(w[0]), w[1:].copy()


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
    speeds, requested, saturated = flight.allocate(
        pack_params(params), float(thrust), np.asarray(moment, dtype=float)
    )
    return Allocation(speeds, requested, bool(saturated))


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
    y = pack_state(state)
    lin_acc = np.asarray(force, dtype=float) / params.mass - np.array([0.0, 0.0, params.gravity])
    inertia = np.asarray(params.inertia, dtype=float)
    d = flight.derivative(
        y, thrust / params.mass, lin_acc, np.asarray(moment, dtype=float), inertia
    )
    return RigidState(d[0:3], d[3:6], d[6:15].reshape(3, 3), d[15:18])


def pack_params(params: QuadParams) -> Vec:
    """The parameters as the compiled core takes them (:mod:`navstack.robots.quad.flight`),
    shape (11,)."""
    return np.array(
        [
            params.mass,
            *params.inertia,
            params.k_force,
            params.k_moment,
            params.arm_length,
            params.rotor_speed_min,
            params.rotor_speed_max,
            params.gravity,
            params.rotor_time_constant,
        ],
        dtype=np.float64,
    )


def pack_state(state: RigidState) -> Vec:
    """``[p, v, R (row-major), ω]``, shape (18,)."""
    return np.concatenate(
        [state.position, state.velocity, np.ravel(state.rotation), state.angular_velocity]
    ).astype(np.float64)


def unpack_state(y: Vec) -> RigidState:
    """Inverse of :func:`pack_state`."""
    return RigidState(y[0:3].copy(), y[3:6].copy(), y[6:15].reshape(3, 3).copy(), y[15:18].copy())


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
    p = pack_params(params)
    w = flight.clip_rotor_speeds(p, np.asarray(rotor_speeds, dtype=float))
    f = np.zeros(3) if force is None else np.asarray(force, dtype=float)
    return unpack_state(flight.rk4(p, pack_state(state), w, w, w, float(dt), f))


def rotor_response(params: QuadParams, speeds: Vec, command: Vec, t: float) -> Vec:
    """Rotor speeds ``t`` s after ``speeds`` under a held ``command`` (exact first-order lag).

    The command is clipped to the limits first; with ``rotor_time_constant == 0`` the answer
    is the clipped command. Shape (4,).
    """
    return flight.rotor_response(
        pack_params(params),
        np.asarray(speeds, dtype=float),
        np.asarray(command, dtype=float),
        float(t),
    )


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
    p = pack_params(params)
    speeds = np.asarray(speeds, dtype=float)
    command = np.asarray(command, dtype=float)
    mid = flight.rotor_response(p, speeds, command, 0.5 * dt)
    end = flight.rotor_response(p, speeds, command, dt)
    start = flight.clip_rotor_speeds(p, command) if params.rotor_time_constant == 0.0 else speeds
    f = np.zeros(3) if force is None else np.asarray(force, dtype=float)
    return unpack_state(flight.rk4(p, pack_state(state), start, mid, end, float(dt), f)), end
