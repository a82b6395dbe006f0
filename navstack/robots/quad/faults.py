"""Fault injection for the quad-rotor loop (:mod:`navstack.sim.faults` describes the faults).

- :class:`FaultyQuadSensor`: dropout, latency and noise of the obstacle candidates (the
  true clearance the metrics use is always current).
- :class:`HeldQuadController`: the control-period fault, holding the chapter-5 command for
  ``m`` ticks.

The disturbance fault scales the preset's α in the drawn
:class:`~navstack.robots.quad.translational.InputDisturbance`, the accel fault the plant's
``u_max`` (:func:`~navstack.robots.quad.scenario.run_quad`), and ``disturbance_hold`` makes the
disturbance kind ``"constant"``.

Noise: the quad's assumptions have exact sensing (its controller has no noise margin). The
noise fault ``s`` perceives each candidate obstacle displaced by a vector drawn uniformly in
the ball of radius ``s`` × :data:`~navstack.sim.faults.STATED_NOISE_FRACTION` ``r`` (the
unicycle's stated bound as the unit), fresh each reading, from the fault stream; the
candidate's clearance bound is lowered by the displacement, so the controller's skipping
stays consistent with what it is told. Any ``s > 0`` is outside the assumptions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad.laws import ReferenceSource
from navstack.robots.quad.layer import QuadAvoidanceLayer, QuadLayerConfig
from navstack.robots.quad.sensing import Candidate, QuadObstacleSensor, ShiftedRegion
from navstack.robots.quad.shared import QuadControlInfo
from navstack.sim.faults import STATED_NOISE_FRACTION, DropoutLatency, FaultConfig

Array = NDArray[np.float64]

__all__ = ["FaultyQuadSensor", "HeldQuadController", "HeldQuadMemory"]


class FaultyQuadSensor(QuadObstacleSensor):
    """The quad's obstacle queries through a dropout and latency pattern, with noise.

    :meth:`sense` must be called once per tick (the loop does). During a dropout it returns
    no candidates; with latency ``k`` it returns the candidates sensed ``k`` ticks ago (their
    ``origin`` is where the robot was then, so the controller's bounds stay consistent); with
    noise each candidate is displaced (module docstring).

    Parameters
    ----------
    inner : QuadObstacleSensor
        The sensor.
    faults : FaultConfig
        ``dropout``, ``dropout_rate``, ``latency``, ``noise``.
    rng : numpy.random.Generator
        The fault stream (:func:`~navstack.sim.faults.fault_rng`).
    """

    def __init__(
        self, inner: QuadObstacleSensor, faults: FaultConfig, rng: np.random.Generator
    ) -> None:
        # the inner sensor's regions are reused, not rebuilt
        self.world, self.r, self.step, self.regions = (
            inner.world,
            inner.r,
            inner.step,
            inner.regions,
        )
        self.inner = inner
        self._pattern = DropoutLatency(faults, rng)
        self._rng = rng
        scale = 0.0 if faults.noise is None else faults.noise
        self._noise = scale * STATED_NOISE_FRACTION * inner.r  # m

    def sense(self, position: Sequence[float] | np.ndarray, horizon: float) -> list[Candidate]:
        """This tick's candidates through the fault pattern."""
        got = self._pattern.deliver(self._noisy(self.inner.sense(position, horizon)))
        return list(got) if isinstance(got, list) else []

    def _noisy(self, cands: list[Candidate]) -> list[Candidate]:
        """Each candidate displaced uniformly within the noise ball (none: unchanged)."""
        if self._noise <= 0.0:
            return cands
        out = []
        for c in cands:
            x = self._rng.normal(size=3)
            x *= self._noise * float(self._rng.random()) ** (1.0 / 3.0) / np.linalg.norm(x)
            region = ShiftedRegion(c.region, x)
            off = float(np.linalg.norm(x))
            out.append(replace(c, region=region, clearance=c.clearance - off))
        return out


class HeldQuadMemory(NamedTuple):
    """Memory of :class:`HeldQuadController`."""

    inner: Any
    tick: int
    command: Array | None
    info: QuadControlInfo | None


class HeldQuadController:
    """A quad avoidance layer (the chapter-5 controller by default) recomputing every
    ``period`` ticks, holding ``u`` in between.

    It offers what :func:`~navstack.robots.quad.loop.simulate_quad` reads (``config``,
    ``model``, ``initial_memory``, ``sensing_ball``, ``step``); the inner controller gets the
    true period ``period dt``. On a hold tick the sensing ball is empty (nothing to decide).

    Parameters
    ----------
    inner : QuadAvoidanceLayer
        The controller (any :data:`~navstack.robots.quad.scenario.QUAD_LAYERS` layer).
    period : int
        Ticks per update (>= 1).
    """

    def __init__(self, inner: QuadAvoidanceLayer, period: int) -> None:
        if period < 1:
            raise ConfigError(f"fault period must be >= 1, got {period}")
        self.inner = inner
        self.period = period
        self.config: QuadLayerConfig = inner.config
        self.model = inner.model

    def initial_memory(self) -> HeldQuadMemory:
        """Tick 0 recomputes."""
        return HeldQuadMemory(self.inner.initial_memory(), 0, None, None)

    def _due(self, memory: HeldQuadMemory) -> bool:
        return memory.tick % self.period == 0 or memory.command is None

    def sensing_ball(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        dt: float,
        memory: HeldQuadMemory,
        obstacle_speed: float = 0.0,
    ) -> tuple[Array, float]:
        """The inner ball on an update tick, else a zero radius at the robot."""
        if self._due(memory):
            return self.inner.sensing_ball(
                position,
                velocity,
                t,
                reference,
                dt * self.period,
                memory.inner,
                obstacle_speed=obstacle_speed,
            )
        return np.asarray(position, dtype=float), 0.0

    def step(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        candidates: Sequence[Candidate],
        dt: float,
        memory: HeldQuadMemory,
    ) -> tuple[Array, HeldQuadMemory, QuadControlInfo]:
        """The held command, recomputed on ticks ``0, m, 2m, ...``."""
        if self._due(memory) or memory.info is None or memory.command is None:
            u, inner, info = self.inner.step(
                position, velocity, t, reference, candidates, dt * self.period, memory.inner
            )
        else:
            u, inner, info = memory.command, memory.inner, memory.info
        return u, HeldQuadMemory(inner, memory.tick + 1, u, info), info
