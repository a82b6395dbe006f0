"""Inner-loop controller of the flying quad-rotor (section 6.2, the architecture of Fig 6.5).

The shared controller runs on the translational model (4.1) and hands the body a desired
position, velocity and acceleration each tick; this cascade turns them into rotor speeds, in
the spirit of the Quanser PIV loop of section 6.2 (the thesis gives no gains or structure
beyond "proportional integral velocity"):

1. position -> velocity set-point: ``v_sp = v_d + sat(k_p (p_d - p))`` (correction capped at
   ``max_velocity_correction``);
2. velocity -> acceleration (PI): ``a = a_d + k_v (v_sp - v) + I``, ``I' = k_i (v_sp - v)``;
   ``a_d`` is the feed-forward. The integral ``I`` (m/s²) rejects constant force disturbances
   and is the controller's memory; it is frozen while the command is clipped (anti-windup) and
   bounded by ``integral_limit``;
3. acceleration -> thrust vector ``f = m (a + g e_z)``, clipped to a cone of half-angle
   ``max_tilt`` and to the rotors' total thrust, with at least ``min_thrust_fraction m g``
   upward (vertical first, then horizontal);
4. thrust vector and desired yaw -> desired attitude ``R_d`` (body z along ``f``);
   attitude error ``e_R = log(R_d^T R)`` (rotation vector, body frame; to first order the
   usual ``vee(R_d^T R - R^T R_d) / 2``, but it does not vanish at a 180° error, so a yaw
   turn of π does not stall) -> body-rate set-point
   ``ω_sp = -k_att e_R`` -> angular acceleration ``k_rate (ω_sp - ω)`` -> moment
   ``M = J α + ω × J ω``; thrust ``T = f · R e_z``;
5. (T, M) -> rotor speeds by :func:`navstack.robots.quad.rigid.allocate_rotor_speeds`, which
   clips to the rotor-speed limits and gives up yaw, then collective thrust, before tilt.

Linearised about hover (no clipping), steps 1-2 are a PID on the position error
``e = p_d - p``: ``a - a_d = (k_v + k_i / s)(s + k_p) e``, so the error obeys
``s³ + k_v s² + (k_v k_p + k_i) s + k_i k_p = 0``, with poles at -2.61 ± 3.02j and -0.79 1/s for
the defaults. The roll/pitch loop, ``s² + k_rate s + k_rate k_att = 0``, has poles at -20 and
-30 1/s, well above them, and runs at the plant's sub-step rate (500 Hz by default).

Measured with the defaults on the Q-Drone (tests in ``tests/robots/quad/test_quad_rigid_plant.py``
assert looser bounds): a 1 m step from hover overshoots 0.5 % and is within 2 cm after 2.1 s; the
Fig 6.6 circle (radius 1 m, 0.4 rad/s, 0.5 m high) started from rest is tracked with 8 mm RMS over
20 s and at most 0.34 mm after 5 s; a constant 1.1 N disturbance displaces the body by at most 5 cm
and is rejected to 1 cm within 2.6 s. The gains assume instantaneous rotors, as (4.3) does; they
tolerate a first-order motor lag up to about 30 ms (tested: overshoot 0.9 %), degrade at 50 ms (19 %
overshoot) and go unstable near 80 ms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad import flight
from navstack.robots.quad.rigid import QuadParams, RigidState, pack_params, pack_state

Vec = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class InnerLoopConfig:
    """Gains and limits of the cascaded inner loop.

    Attributes
    ----------
    position_gain : float
        k_p, velocity set-point per metre of position error, 1/s.
    max_velocity_correction : float
        Cap on the norm of ``k_p (p_d - p)``, m/s.
    velocity_gain : float
        k_v, acceleration per m/s of velocity error, 1/s.
    velocity_integral_gain : float
        k_i, rate of the integral acceleration per m/s of velocity error, 1/s².
    integral_limit : float
        Bound on each component of the integral acceleration, m/s².
    max_tilt : float
        Largest commanded tilt of the thrust from vertical, rad (< π/2).
    min_thrust_fraction : float
        Least commanded vertical thrust, as a fraction of m g (in (0, 1)).
    attitude_gain : float
        k_att for roll and pitch, body-rate set-point per rad of attitude error, 1/s.
    yaw_gain : float
        k_att for yaw, 1/s.
    rate_gain : float
        k_rate for roll and pitch, angular acceleration per rad/s of rate error, 1/s.
    yaw_rate_gain : float
        k_rate for yaw, 1/s.
    max_rate : float
        Cap on each component of the body-rate set-point, rad/s.
    """

    position_gain: float = 2.5
    max_velocity_correction: float = 1.0
    velocity_gain: float = 6.0
    velocity_integral_gain: float = 5.0
    integral_limit: float = 3.0
    max_tilt: float = math.radians(35.0)
    min_thrust_fraction: float = 0.2
    attitude_gain: float = 12.0
    yaw_gain: float = 3.0
    rate_gain: float = 50.0
    yaw_rate_gain: float = 10.0
    max_rate: float = 6.0

    def __post_init__(self) -> None:
        for name in (
            "position_gain",
            "max_velocity_correction",
            "velocity_gain",
            "integral_limit",
            "attitude_gain",
            "yaw_gain",
            "rate_gain",
            "yaw_rate_gain",
            "max_rate",
        ):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"{name} must be a positive finite number, got {v}")
        ki = self.velocity_integral_gain
        if not (math.isfinite(ki) and ki >= 0):
            raise ConfigError(f"velocity_integral_gain must be finite and >= 0, got {ki}")
        if not (0.0 < self.max_tilt < 0.5 * math.pi):
            raise ConfigError(f"max_tilt must be in (0, pi/2) rad, got {self.max_tilt}")
        if not (0.0 < self.min_thrust_fraction < 1.0):
            raise ConfigError(
                f"min_thrust_fraction must be in (0, 1), got {self.min_thrust_fraction}"
            )


class InnerLoopOutput(NamedTuple):
    """One evaluation of the inner loop.

    Attributes
    ----------
    rotor_speeds : ndarray, shape (4,)
        Feasible (clipped) normalised rotor speeds to apply.
    requested_rotor_speeds : ndarray, shape (4,)
        What the exact rotor mixing asked for before the speed limits.
    saturated : bool
        True when the acceleration command or the rotor speeds were clipped.
    integral : ndarray, shape (3,)
        Updated integral acceleration (controller memory), m/s².
    thrust : float
        Requested total thrust, N.
    moment : ndarray, shape (3,)
        Requested body moment, N m.
    desired_rotation : ndarray, shape (3, 3)
        Attitude set-point R_d (body to world).
    acceleration_command : ndarray, shape (3,)
        Acceleration the thrust vector delivers after clipping (gravity removed), m/s².
    """

    rotor_speeds: Vec
    requested_rotor_speeds: Vec
    saturated: bool
    integral: Vec
    thrust: float
    moment: Vec
    desired_rotation: Vec
    acceleration_command: Vec


def pack_gains(config: InnerLoopConfig) -> Vec:
    """The gains as the compiled core takes them (:data:`navstack.robots.quad.flight.GAIN_FIELDS`
    order), shape (12,)."""
    return np.array([getattr(config, name) for name in flight.GAIN_FIELDS], dtype=np.float64)


def clip_thrust_vector(params: QuadParams, config: InnerLoopConfig, force: Vec) -> Vec:
    """World-frame thrust vector limited to the tilt cone and the rotors' total thrust, N.

    The vertical part is clipped to ``[min_thrust_fraction m g, max_thrust]`` first; the
    horizontal part is then scaled down to fit both ``tan(max_tilt) f_z`` and
    ``sqrt(max_thrust² - f_z²)``.
    """
    return flight.clip_thrust_vector(
        pack_params(params), pack_gains(config), np.asarray(force, dtype=float)
    )


def attitude_from_thrust(direction: Vec, yaw: float) -> Vec:
    """R_d whose third column is ``direction`` (unit, pointing up) and whose heading is ``yaw``.

    Parameters
    ----------
    direction : ndarray, shape (3,)
        Desired body z axis in the world frame (any positive length, ``z`` component > 0).
    yaw : float
        Desired heading, rad: the body x axis projected on the world x-y plane points at it.

    Returns
    -------
    ndarray, shape (3, 3)
    """
    return flight.attitude_from_thrust(np.asarray(direction, dtype=float), float(yaw))


def inner_loop(
    params: QuadParams,
    config: InnerLoopConfig,
    state: RigidState,
    position_ref: Vec,
    velocity_ref: Vec,
    acceleration_ref: Vec,
    yaw_ref: float,
    integral: Vec,
    dt: float,
) -> InnerLoopOutput:
    """Rotor speeds that make the body follow the reference; one control period ``dt``.

    Parameters
    ----------
    params : QuadParams
    config : InnerLoopConfig
    state : RigidState
        Current rigid-body state (full-state feedback).
    position_ref, velocity_ref, acceleration_ref : ndarray, shape (3,)
        Desired position (m), velocity (m/s) and acceleration (m/s², the feed-forward), world.
    yaw_ref : float
        Desired yaw, rad.
    integral : ndarray, shape (3,)
        Integral acceleration from the previous period, m/s².
    dt : float
        Control period, s (the integral advances by it).

    Returns
    -------
    InnerLoopOutput
    """
    out = flight.inner_loop(
        pack_params(params),
        pack_gains(config),
        pack_state(state),
        np.asarray(position_ref, dtype=float),
        np.asarray(velocity_ref, dtype=float),
        np.asarray(acceleration_ref, dtype=float),
        float(yaw_ref),
        np.asarray(integral, dtype=float),
        float(dt),
    )
    speeds, requested, saturated, new_integral, thrust, moment, r_d, acc = out
    return InnerLoopOutput(
        rotor_speeds=speeds,
        requested_rotor_speeds=requested,
        saturated=bool(saturated),
        integral=new_integral,
        thrust=float(thrust),
        moment=moment,
        desired_rotation=r_d,
        acceleration_command=acc,
    )
