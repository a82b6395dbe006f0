"""What every avoidance layer offers the simulation: the :class:`AvoidanceLayer` protocol.

The shared controller (:class:`~navstack.robots.unicycle.shared.SharedController`) is one
layer; other layers (potential fields, the dynamic window, a CBF safety filter) implement the
same three things, so the planner, sequencer, sensor, robot and seeds stay the same when the
layer is swapped:

- ``config.radius``: the avoidance radius r the layer keeps, m;
- ``initial_memory()``: the layer's memory for the first tick (any immutable value);
- ``step(state, goal, detections, dt, memory)`` -> ``(command, memory, info)``: one tick,
  from the sensor's detections only; ``info`` is a
  :class:`~navstack.robots.unicycle.shared.ControlInfo` whose ``zeta`` is 1 on the ticks
  where the layer changed the tracking command (intervened).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo
from navstack.sensors.range_sensor import Detection


class LayerConfig(Protocol):
    """The one setting the simulation reads from a layer's config."""

    @property
    def radius(self) -> float:
        """Avoidance radius r, m."""
        ...


class AvoidanceLayer(Protocol):
    """A unicycle avoidance layer (see the module docstring)."""

    @property
    def config(self) -> LayerConfig:
        """The layer's settings; ``config.radius`` is r."""
        ...

    def initial_memory(self) -> Any:
        """Memory for the first tick."""
        ...

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: Any,
    ) -> tuple[UnicycleCommand, Any, ControlInfo]:
        """One tick: the command, the new memory, the diagnostics."""
        ...
