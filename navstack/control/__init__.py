"""Control: switch rule, tracking vectors, control laws, safety guard, shared controller.

Contract: :meth:`SharedController.step` takes the robot state, the goal, the sensor's
detections, the control period and the memory it returned last tick, and gives back a command,
its new memory and per-tick diagnostics (ζ, V, ε, ...). It never reads the world directly.
"""

from navstack.control.guard import GuardConfig, guard_speed
from navstack.control.laws import (
    LAWS,
    SaturationGains,
    SaturationLaw,
    SensorNoiseGains,
    SensorNoiseLaw,
    TrackingLaw,
    lyapunov,
    lyapunov_rate,
    make_law,
)
from navstack.control.saturation import sigma
from navstack.control.shared import (
    ControlInfo,
    ControllerMemory,
    SharedController,
    SharedControllerConfig,
)

__all__ = [
    "LAWS",
    "ControlInfo",
    "ControllerMemory",
    "GuardConfig",
    "SaturationGains",
    "SaturationLaw",
    "SensorNoiseGains",
    "SensorNoiseLaw",
    "SharedController",
    "SharedControllerConfig",
    "TrackingLaw",
    "guard_speed",
    "lyapunov",
    "lyapunov_rate",
    "make_law",
    "sigma",
]
