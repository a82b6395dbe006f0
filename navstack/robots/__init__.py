"""Robot models.

Contract: a robot is a pure function of state in, state out:
``robot.step(state, command, dt, disturbance) -> state``. It clamps the command to its own
velocity limits, adds the given disturbance realisation and integrates exactly over ``dt``.
Disturbance realisations are drawn by the caller (:meth:`Disturbance.sample`) from an explicit
``numpy.random.Generator``.
"""

from navstack.robots.unicycle import (
    Disturbance,
    Unicycle,
    UnicycleCommand,
    UnicycleConfig,
    UnicycleState,
    se2_step,
)

__all__ = [
    "Disturbance",
    "Unicycle",
    "UnicycleCommand",
    "UnicycleConfig",
    "UnicycleState",
    "se2_step",
]
