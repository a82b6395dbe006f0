"""A virtual target moving forward at a constant speed: ν_d of (2.13) set by hand.

With a static goal or waypoint the package's feedforward gives ν_d = 0 (the goal does not
move), so (2.25)'s forward speed is at most ``k_x + α`` (α the law's own bound, 0.3 m/s):
0.6 m/s. The thesis does not say which ν_d its Fig 3.1 ran with. :class:`TargetSpeedLaw`
adds a constant forward speed to whatever ν_d the controller's feedforward gives, in both
modes, so a sweep can find the ν_d at which the thesis's ordering of the laws appears. It is
a what-if, off by default (``RunSpec.target_speed = 0`` builds the law unwrapped).
"""

from __future__ import annotations

import math

from navstack.errors import ConfigError
from navstack.robots.unicycle.laws import Error, TrackingLaw


class TargetSpeedLaw:
    """A tracking law fed ``ν_d + speed`` instead of ν_d (2.13).

    Parameters
    ----------
    law : TrackingLaw
        The law wrapped (its ``name``, ``ky`` and ``gains`` are passed through).
    speed : float
        Forward speed added to the virtual target's, m/s (finite).
    """

    def __init__(self, law: TrackingLaw, speed: float) -> None:
        if not math.isfinite(speed):
            raise ConfigError(f"target speed must be a finite number of m/s, got {speed}")
        self.inner = law
        self.speed = float(speed)
        self.name = law.name
        self.ky = law.ky
        self.gains = getattr(law, "gains", None)

    def command(self, eps: Error, nu_d: float, omega_d: float) -> tuple[float, float]:
        """The wrapped law's (ν m/s, ω rad/s) with ν_d raised by ``speed``."""
        return self.inner.command(eps, nu_d + self.speed, omega_d)
