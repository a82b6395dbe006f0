"""Moving targets built from the thesis's circle: Fig 6.6 flown from a take-off.

Section 6.2 flies the Q-Drone's circle "after take-off": the robot starts on the ground and
climbs before it tracks (the thesis gives no climb profile). :class:`TakeoffCircle` is that
reference: a vertical climb from the ground below the circle's start point to the circle's
height, with a minimum-jerk profile (position, velocity and acceleration continuous, zero
velocity and acceleration at both ends), then the circle itself, started when the climb ends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navstack.errors import ConfigError
from navstack.robots.quad.laws import CircleTarget, Reference

MIN_JERK_PEAK_SPEED = 1.875
"""Peak of ds/dτ of the minimum-jerk profile ``s(τ) = 10τ³ - 15τ⁴ + 6τ⁵`` (at τ = 1/2)."""
MIN_JERK_PEAK_ACCEL = 10.0 / math.sqrt(3.0)
"""Peak of |d²s/dτ²| of that profile (at τ = 1/2 ∓ √3/6), 5.77."""


@dataclass(frozen=True, kw_only=True)
class TakeoffCircle:
    """Climb from the ground, then follow ``circle`` (Fig 6.6 with its take-off).

    Attributes
    ----------
    circle : CircleTarget
        The circle flown after the climb; its time starts when the climb ends.
    ground : float
        Height the climb starts from, m (below the circle's centre height).
    climb : float
        Duration of the climb, s (> 0).
    """

    circle: CircleTarget
    ground: float
    climb: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.climb) and self.climb > 0):
            raise ConfigError(f"take-off climb must last > 0 s, got {self.climb}")
        if not (math.isfinite(self.ground) and self.ground < self.circle.center[2]):
            raise ConfigError(
                f"take-off ground {self.ground} must be below the circle's height "
                f"{self.circle.center[2]}"
            )

    @property
    def moving(self) -> bool:
        return True

    @property
    def height(self) -> float:
        """Height gained by the climb, m."""
        return self.circle.center[2] - self.ground

    @property
    def climb_peak_speed(self) -> float:
        """Largest vertical speed of the climb, m/s."""
        return MIN_JERK_PEAK_SPEED * self.height / self.climb

    @property
    def climb_peak_acceleration(self) -> float:
        """Largest vertical acceleration of the climb, m/s²."""
        return MIN_JERK_PEAK_ACCEL * self.height / self.climb**2

    @property
    def max_acceleration(self) -> float:
        """Largest horizontal acceleration, the circle's ``R ω²``, m/s²."""
        return self.circle.max_acceleration

    def __call__(self, t: float) -> Reference:
        if t >= self.climb:
            return self.circle(t - self.climb)
        top = self.circle(0.0).position
        tau = max(t, 0.0) / self.climb
        s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        ds = 30.0 * tau**2 * (1.0 - tau) ** 2 / self.climb
        dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / self.climb**2
        h = self.height
        return Reference(
            np.array([top[0], top[1], self.ground + h * s]),
            np.array([0.0, 0.0, h * ds]),
            np.array([0.0, 0.0, h * dds]),
        )
