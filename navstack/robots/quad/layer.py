"""What every quad-rotor avoidance layer offers the quad loop: :class:`QuadAvoidanceLayer`.

The chapter-5 shared controller (:class:`~navstack.robots.quad.shared.QuadSharedController`)
is one layer; the alternatives in :mod:`navstack.robots.unicycle.layers` (``quad_apf``,
``quad_cbf``) implement the same things, so the plan, reference, sensor, plant and seeds stay
the same when the layer is swapped (:func:`navstack.robots.quad.loop.simulate_quad`):

- ``config.radius`` (r, m) and ``config.model`` (the
  :class:`~navstack.robots.quad.translational.TranslationalConfig`: u_max, v_max, α);
- ``model``: the :class:`~navstack.robots.quad.translational.TranslationalModel` the loop
  re-anchors on the flown state every tick;
- ``initial_memory()``;
- ``sensing_ball(p, v, t, reference, dt, memory)`` -> ``(centre, reach)``: where the loop's
  sensor looks this tick (obstacles whose surface lies within ``reach`` of ``centre``);
- ``step(p, v, t, reference, candidates, dt, memory)`` -> ``(u, memory, info)``: the
  commanded acceleration (shape (3,), m/s²) from the sensed candidates only; ``info`` is a
  :class:`~navstack.robots.quad.shared.QuadControlInfo` whose ``zeta`` is 1 on the ticks the
  layer changed the tracking command (intervened).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from navstack.robots.quad.laws import ReferenceSource
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.shared import QuadControlInfo
from navstack.robots.quad.translational import TranslationalConfig, TranslationalModel

Array = NDArray[np.float64]


class QuadLayerConfig(Protocol):
    """The settings the quad loop reads from a layer's config."""

    @property
    def radius(self) -> float:
        """Avoidance radius r, m."""
        ...

    @property
    def model(self) -> TranslationalConfig:
        """Limits u_max, v_max and disturbance bounds α."""
        ...


class QuadAvoidanceLayer(Protocol):
    """A quad-rotor avoidance layer (see the module docstring)."""

    @property
    def config(self) -> QuadLayerConfig:
        """The layer's settings."""
        ...

    @property
    def model(self) -> TranslationalModel:
        """The translational model (4.1) of the layer's limits."""
        ...

    def initial_memory(self) -> Any:
        """Memory for the first tick."""
        ...

    def sensing_ball(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        dt: float,
        memory: Any,
        obstacle_speed: float = 0.0,
    ) -> tuple[Array, float]:
        """Where to look for obstacles this tick: a centre (shape (3,), m) and a reach (m);
        ``obstacle_speed`` (m/s) bounds the speed of every moving obstacle."""
        ...

    def step(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        candidates: Sequence[Candidate],
        dt: float,
        memory: Any,
    ) -> tuple[Array, Any, QuadControlInfo]:
        """One tick: the commanded acceleration, the new memory, the diagnostics."""
        ...
