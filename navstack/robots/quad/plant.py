"""The flying quad-rotor: rigid body (4.7)-(4.13) under its inner loop, stepped per outer tick.

This is the plant of Fig 6.5 as the outer loop sees it. Each tick the shared controller, running
on the translational model (4.1), hands over a :class:`DesiredTranslational`;
:meth:`RigidBodyPlant.step` then runs the inner loop
(:func:`navstack.robots.quad.inner.inner_loop`) and the rigid body
(:func:`navstack.robots.quad.rigid.rigid_step`, RK4) together at a fixed sub-step (2 ms by
default), the inner loop recomputing the rotor speeds every sub-step (500 Hz) and holding them
over it.

Within a tick the reference is the desired state propagated with its own constant
acceleration, ``p_d + v_d τ + a_d τ²/2`` and ``v_d + a_d τ`` for ``τ`` in ``[0, dt)`` (so pass
the desired state at the *start* of the tick), which is exactly how the double integrator (4.1)
moves under a command held over the tick. Conventions (frames, rotor layout, units of the rotor
speeds) are documented in :mod:`navstack.robots.quad.rigid`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad import flight
from navstack.robots.quad.inner import InnerLoopConfig, pack_gains
from navstack.robots.quad.rigid import (
    QuadParams,
    RigidState,
    euler_to_rotation,
    pack_params,
    pack_state,
    rotation_to_euler,
    unpack_state,
)

Vec = NDArray[np.float64]


def _vec(name: str, value: object, n: int) -> Vec:
    a = np.asarray(value, dtype=float)
    if a.shape != (n,) or not bool(np.all(np.isfinite(a))):
        raise ConfigError(f"{name} must be {n} finite numbers, got {value!r}")
    return a


@dataclass(frozen=True, kw_only=True)
class DesiredTranslational:
    """What the outer loop (shared controller on the translational model) hands the flying body
    each tick, in the world frame (z up).

    Attributes
    ----------
    position : ndarray, shape (3,)
        Desired position, m.
    velocity : ndarray, shape (3,)
        Desired velocity, m/s.
    acceleration : ndarray, shape (3,)
        Desired acceleration (the feed-forward), m/s².
    yaw : float
        Desired heading, rad.
    """

    position: Vec
    velocity: Vec
    acceleration: Vec
    yaw: float = 0.0

    def __post_init__(self) -> None:
        for name in ("position", "velocity", "acceleration"):
            if np.shape(getattr(self, name)) != (3,):
                raise ConfigError(
                    f"desired {name} must have shape (3,), got {np.shape(getattr(self, name))}"
                )
        if not math.isfinite(self.yaw):
            raise ConfigError(f"desired yaw must be finite, got {self.yaw}")


@dataclass(frozen=True, kw_only=True)
class PlantState:
    """The rigid body's state plus the inner-loop controller's memory (integrators).

    Attributes
    ----------
    position : ndarray, shape (3,)
        Body centre, world frame, m.
    velocity : ndarray, shape (3,)
        World-frame velocity, m/s.
    rotation : ndarray, shape (3, 3)
        Body-to-world rotation.
    angular_velocity : ndarray, shape (3,)
        Body-frame angular velocity, rad/s.
    rotor_speeds : ndarray, shape (4,)
        Last commanded (clipped) normalised rotor speeds Ω_1..Ω_4, in
        ``[rotor_speed_min, rotor_speed_max]`` (see :mod:`navstack.robots.quad.rigid`).
    integral : ndarray, shape (3,)
        Inner-loop integral acceleration (controller memory), m/s².
    requested_rotor_speeds : ndarray, shape (4,)
        What the exact rotor mixing asked for at the last sub-step, before the limits; differs
        from ``rotor_speeds`` when the rotors saturate.
    saturated : bool
        True when the inner loop clipped its acceleration command or the rotor speeds at any
        sub-step of the last :meth:`RigidBodyPlant.step`.
    saturated_fraction : float
        Fraction of the last step's sub-steps that were saturated, in [0, 1].
    motor_speeds : ndarray, shape (4,) or None
        Actual rotor speeds when the rotors lag their commands
        (``QuadParams.rotor_time_constant > 0``); None means they equal ``rotor_speeds``.
    """

    position: Vec
    velocity: Vec
    rotation: Vec
    angular_velocity: Vec
    rotor_speeds: Vec
    integral: Vec = field(default_factory=lambda: np.zeros(3))
    requested_rotor_speeds: Vec = field(default_factory=lambda: np.zeros(4))
    saturated: bool = False
    saturated_fraction: float = 0.0
    motor_speeds: Vec | None = None

    @property
    def euler(self) -> tuple[float, float, float]:
        """(roll, pitch, yaw), rad, of the 1-2-3 sequence ``R = R_z R_y R_x``."""
        return rotation_to_euler(self.rotation)

    @property
    def tilt(self) -> float:
        """Angle between the body z axis and the world z axis, rad (> π/2 means upside down)."""
        return math.acos(max(-1.0, min(1.0, float(self.rotation[2, 2]))))

    @property
    def rigid(self) -> RigidState:
        """The rigid-body part of the state."""
        return RigidState(self.position, self.velocity, self.rotation, self.angular_velocity)


class RigidBodyPlant:
    """Rigid-body quad-rotor with its cascaded inner loop, advanced one outer tick at a time.

    Parameters
    ----------
    params : QuadParams, optional
        Physical parameters (default: the Q-Drone of section 6.2).
    inner : InnerLoopConfig, optional
        Inner-loop gains and limits.
    substeps : int, optional
        Fixed number of sub-steps per :meth:`step`. When omitted, each step of ``dt`` is cut
        into ``ceil(dt / max_substep)`` equal sub-steps.
    max_substep : float
        Longest sub-step (and inner-loop period) when ``substeps`` is omitted, s.
    propagate_reference : bool
        Propagate the desired state within a tick with its acceleration (default); if False,
        hold the desired position and velocity constant over the tick.
    controller_params : QuadParams, optional
        The parameters the inner loop *believes* (mass, inertia, K_F, K_M, arm); defaults to
        ``params``. A mismatch models calibration error; the integral absorbs it.
    """

    def __init__(
        self,
        params: QuadParams | None = None,
        inner: InnerLoopConfig | None = None,
        substeps: int | None = None,
        max_substep: float = 0.002,
        *,
        propagate_reference: bool = True,
        controller_params: QuadParams | None = None,
    ) -> None:
        if substeps is not None and substeps < 1:
            raise ConfigError(f"substeps must be >= 1, got {substeps}")
        if not (math.isfinite(max_substep) and 0.0 < max_substep <= 0.01):
            raise ConfigError(f"max_substep must be in (0, 0.01] s, got {max_substep}")
        self.params = params or QuadParams()
        self.inner = inner or InnerLoopConfig()
        self.substeps = substeps
        self.max_substep = max_substep
        self.propagate_reference = propagate_reference
        self.controller_params = controller_params or self.params

    def initial(self, position: np.ndarray, yaw: float = 0.0) -> PlantState:
        """At rest at ``position``, rotors at hover speed.

        Parameters
        ----------
        position : ndarray, shape (3,)
            Body centre, m.
        yaw : float
            Heading, rad (level attitude).

        Returns
        -------
        PlantState
        """
        hover = np.full(4, self.params.hover_rotor_speed)
        lagged = self.params.rotor_time_constant > 0.0
        return PlantState(
            position=_vec("position", position, 3).copy(),
            velocity=np.zeros(3),
            rotation=euler_to_rotation(0.0, 0.0, float(yaw)),
            angular_velocity=np.zeros(3),
            rotor_speeds=hover,
            requested_rotor_speeds=hover.copy(),
            motor_speeds=hover.copy() if lagged else None,
        )

    def n_substeps(self, dt: float) -> int:
        """Number of sub-steps one :meth:`step` of ``dt`` s takes."""
        if self.substeps is not None:
            return self.substeps
        return max(1, math.ceil(dt / self.max_substep - 1e-9))

    def step(
        self,
        state: PlantState,
        desired: DesiredTranslational,
        dt: float,
        force_disturbance: np.ndarray | None = None,
    ) -> PlantState:
        """Advance ``dt`` s (sub-stepping internally): the inner loop turns ``desired`` into rotor
        speeds, the rigid body (4.7)-(4.13) integrates them.

        Parameters
        ----------
        state : PlantState
            State at the start of the tick.
        desired : DesiredTranslational
            Reference at the start of the tick (propagated within it with its acceleration).
        dt : float
            Tick length, s.
        force_disturbance : ndarray, shape (3,), optional
            World-frame force held over the tick, N.

        Returns
        -------
        PlantState
            State at the end of the tick.
        """
        if not (math.isfinite(dt) and dt > 0):
            raise ConfigError(f"dt must be a positive finite number, got {dt}")
        n = self.n_substeps(dt)
        lagged = self.params.rotor_time_constant > 0.0
        motors = state.motor_speeds if state.motor_speeds is not None else state.rotor_speeds
        force = (
            np.zeros(3) if force_disturbance is None else np.asarray(force_disturbance, dtype=float)
        )
        y, integral, rotors, requested, motors, n_sat = flight.fly(
            pack_params(self.params),
            pack_params(self.controller_params),
            pack_gains(self.inner),
            pack_state(state.rigid),
            np.asarray(state.integral, dtype=float),
            np.asarray(motors, dtype=float),
            np.asarray(desired.position, dtype=float),
            np.asarray(desired.velocity, dtype=float),
            np.asarray(desired.acceleration, dtype=float),
            float(desired.yaw),
            n,
            dt / n,
            1.0 if self.propagate_reference else 0.0,
            force,
        )
        rigid = unpack_state(y)
        return PlantState(
            position=rigid.position.copy(),
            velocity=rigid.velocity.copy(),
            rotation=rigid.rotation.copy(),
            angular_velocity=rigid.angular_velocity.copy(),
            rotor_speeds=rotors,
            integral=integral,
            requested_rotor_speeds=requested,
            saturated=n_sat > 0,
            saturated_fraction=n_sat / n,
            motor_speeds=motors if lagged else None,
        )
