"""Kinematic unicycle, thesis (2.1), with bounded body-frame velocity disturbance.

``wrap_angle`` is :func:`navstack.kernels.scalar.wrap_angle`, re-exported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.kernels.jit import kernel
from navstack.kernels.scalar import wrap_angle


class UnicycleState(NamedTuple):
    """Pose ``q = [x, y, θ]`` of (2.1): position in m, heading in rad (wrapped to (-π, π])."""

    x: float
    y: float
    theta: float


class UnicycleCommand(NamedTuple):
    """Inputs of (2.1): forward velocity ``v`` in m/s and turn rate ``omega`` in rad/s."""

    v: float
    omega: float


def _finite_nonneg(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0):
        raise ConfigError(f"{name} must be a finite number >= 0, got {value}")


@dataclass(frozen=True, kw_only=True)
class Disturbance:
    """Bounded velocity disturbance, drawn uniformly and independently every tick.

    The thesis adds δ_1, δ_2, δ_3 to the error dynamics (2.15); physically they are body-frame
    velocity errors: δ_1 on the forward speed, δ_2 a lateral slip, δ_3 on the turn rate. Input
    disturbance has no lateral part (δ_2 = 0, section 2.5.2); the sensor-noise case of Fig 3.1
    bounds all three.

    Attributes
    ----------
    forward : float
        Bound on δ_1, m/s.
    lateral : float
        Bound on δ_2, m/s.
    angular : float
        Bound on δ_3, rad/s.
    """

    forward: float = 0.0
    lateral: float = 0.0
    angular: float = 0.0

    def __post_init__(self) -> None:
        for name in ("forward", "lateral", "angular"):
            _finite_nonneg(f"disturbance {name} bound", getattr(self, name))

    @property
    def bounds(self) -> tuple[float, float, float]:
        """``(forward, lateral, angular)`` bounds."""
        return (self.forward, self.lateral, self.angular)

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` realisations, shape (n, 3): columns δ_1 (m/s), δ_2 (m/s), δ_3 (rad/s)."""
        b = np.asarray(self.bounds, dtype=float)
        return np.asarray(rng.uniform(-1.0, 1.0, size=(n, 3)) * b, dtype=np.float64)


@dataclass(frozen=True, kw_only=True)
class UnicycleConfig:
    """Physical limits of the unicycle.

    Attributes
    ----------
    v_limit : float
        Largest forward speed the wheels deliver, m/s (commands are clamped to ±v_limit).
    omega_limit : float
        Largest turn rate, rad/s.
    """

    v_limit: float = 1.5
    omega_limit: float = math.pi

    def __post_init__(self) -> None:
        for name in ("v_limit", "omega_limit"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"{name} must be a positive finite number, got {v}")


@kernel
def se2_pose(
    x: float, y: float, theta: float, v_forward: float, v_lateral: float, omega: float, dt: float
) -> tuple[float, float, float]:
    """:func:`se2_step` on floats: the pose ``(x m, y m, θ rad)`` after ``dt`` s."""
    phi = omega * dt
    if abs(phi) > 1e-6:
        s, c1 = math.sin(phi) / phi, (1.0 - math.cos(phi)) / phi
    else:  # series of sin(phi)/phi and (1 - cos(phi))/phi
        s, c1 = 1.0 - phi * phi / 6.0, phi / 2.0 - math.pow(phi, 3.0) / 24.0
    bx = (v_forward * s - v_lateral * c1) * dt
    by = (v_forward * c1 + v_lateral * s) * dt
    ct, st = math.cos(theta), math.sin(theta)
    return x + ct * bx - st * by, y + st * bx + ct * by, wrap_angle(theta + phi)


def se2_step(
    state: UnicycleState, v_forward: float, v_lateral: float, omega: float, dt: float
) -> UnicycleState:
    """Exact pose after holding a constant body-frame twist for ``dt`` (SE(2) exponential).

    Parameters
    ----------
    state : UnicycleState
        Pose at the start, (m, m, rad).
    v_forward, v_lateral : float
        Body-frame velocity, m/s.
    omega : float
        Turn rate, rad/s.
    dt : float
        Duration, s.

    Returns
    -------
    UnicycleState
        Pose at the end; the path in between is a circular arc (a line when ``omega = 0``).
    """
    x, y, th = se2_pose(
        float(state.x), float(state.y), float(state.theta),
        float(v_forward), float(v_lateral), float(omega), float(dt),
    )  # fmt: skip
    return UnicycleState(x, y, th)


class Unicycle:
    """The kinematic unicycle (2.1) with velocity limits and bounded disturbance.

    Parameters
    ----------
    config : UnicycleConfig, optional
        Velocity limits.
    """

    def __init__(self, config: UnicycleConfig | None = None) -> None:
        self.config = config or UnicycleConfig()

    def clamp(self, command: UnicycleCommand) -> UnicycleCommand:
        """The command limited to ``|v| <= v_limit`` and ``|omega| <= omega_limit``."""
        vl, wl = self.config.v_limit, self.config.omega_limit
        return UnicycleCommand(min(max(command.v, -vl), vl), min(max(command.omega, -wl), wl))

    def step(
        self,
        state: UnicycleState,
        command: UnicycleCommand,
        dt: float,
        disturbance: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> UnicycleState:
        """Integrate (2.1) exactly over ``dt`` seconds.

        Parameters
        ----------
        state : UnicycleState
            Current pose.
        command : UnicycleCommand
            Commanded (v, omega); clamped to the limits first.
        dt : float
            Time step, s.
        disturbance : tuple of float, shape (3,)
            (δ_1 m/s, δ_2 m/s, δ_3 rad/s) added to the body-frame velocity, held over the step.

        Returns
        -------
        UnicycleState
            The pose after ``dt``.
        """
        c = self.clamp(command)
        return se2_step(state, c.v + disturbance[0], disturbance[1], c.omega + disturbance[2], dt)
