"""The unicycle's fault wrappers: the switches of :class:`~navstack.sim.faults.FaultConfig`
applied to its sensor, layer and disturbance without touching the closed loop."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle.layer import AvoidanceLayer, LayerConfig
from navstack.robots.unicycle.model import Disturbance, UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo
from navstack.sensors.range_sensor import Detection, RangeSensor, SensorReading
from navstack.sim.faults import DropoutLatency, FaultConfig
from navstack.world.fcl_world import World


@dataclass(frozen=True)
class HeldDisturbance(Disturbance):
    """A unicycle disturbance held for the whole run: every component at ± its bound, the
    signs drawn once (the ``disturbance_hold`` fault; :class:`Disturbance` draws afresh)."""

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` equal rows, shape (n, 3): ``(±forward, ±lateral, ±angular)``."""
        signs = rng.choice([-1.0, 1.0], size=3)
        row = signs * np.asarray(self.bounds, dtype=float)
        return np.asarray(np.tile(row, (n, 1)), dtype=np.float64)


def held(disturbance: Disturbance, faults: FaultConfig) -> Disturbance:
    """``disturbance`` as a :class:`HeldDisturbance` if ``faults.disturbance_hold``, else as is."""
    if not faults.disturbance_hold:
        return disturbance
    return HeldDisturbance(
        forward=disturbance.forward, lateral=disturbance.lateral, angular=disturbance.angular
    )


class FaultySensor(RangeSensor):
    """A range sensor whose detections arrive late or not at all (dropout, latency).

    The exact values (:attr:`SensorReading.exact`) are always the current ones: the metrics
    measure the true clearance whatever the controller gets.

    Parameters
    ----------
    inner : RangeSensor
        The sensor (with the faulted noise bound already, if any).
    faults : FaultConfig
        The faults.
    rng : numpy.random.Generator
        The fault stream (:func:`fault_rng`).
    """

    def __init__(self, inner: RangeSensor, faults: FaultConfig, rng: np.random.Generator) -> None:
        super().__init__(inner.config)
        self.inner = inner
        self._pattern = DropoutLatency(faults, rng)

    def sense(
        self, world: World, position: tuple[float, ...], rng: np.random.Generator | None = None
    ) -> SensorReading:
        """This tick's reading through the fault pattern (see :class:`DropoutLatency`)."""
        reading = self.inner.sense(world, position, rng)
        got = self._pattern.deliver(reading.detections)
        dets: tuple[Detection, ...] = got if isinstance(got, tuple) else ()
        return SensorReading(dets, reading.exact)


class HeldMemory(NamedTuple):
    """Memory of :class:`HeldCommandLayer`: the inner layer's, the tick count, the held output."""

    inner: Any
    tick: int
    command: UnicycleCommand | None
    info: ControlInfo | None


class HeldCommandLayer:
    """Recompute the inner layer's command every ``period`` ticks and hold it in between.

    The inner layer gets ``period dt`` as its control period (the time its command is held).

    Parameters
    ----------
    inner : AvoidanceLayer
        The layer.
    period : int
        Ticks per control update (>= 1).
    """

    def __init__(self, inner: AvoidanceLayer, period: int) -> None:
        if period < 1:
            raise ConfigError(f"fault period must be >= 1, got {period}")
        self.inner = inner
        self.period = period

    @property
    def config(self) -> LayerConfig:
        """The inner layer's config (its radius is r)."""
        return self.inner.config

    def initial_memory(self) -> HeldMemory:
        """Tick 0 recomputes."""
        return HeldMemory(self.inner.initial_memory(), 0, None, None)

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: HeldMemory,
    ) -> tuple[UnicycleCommand, HeldMemory, ControlInfo]:
        """The held command, recomputed on ticks ``0, m, 2m, ...``."""
        if memory.tick % self.period == 0 or memory.command is None or memory.info is None:
            cmd, inner, info = self.inner.step(
                state, goal, detections, dt * self.period, memory.inner
            )
        else:
            cmd, inner, info = memory.command, memory.inner, memory.info
        return cmd, HeldMemory(inner, memory.tick + 1, cmd, info), info


class RateLimitedLayer:
    """The delivered command follows the inner layer's within acceleration limits.

    ``ν_k`` moves from ``ν_{k-1}`` toward the command by at most ``accel_v dt`` per tick, ``ω``
    by ``accel_omega dt``; the robot starts at rest. The recorded command is the delivered one.

    Parameters
    ----------
    inner : AvoidanceLayer
        The layer.
    accel_v, accel_omega : float
        Limits, m/s² and rad/s² (> 0).
    """

    def __init__(self, inner: AvoidanceLayer, accel_v: float, accel_omega: float) -> None:
        for n, v in (("accel_v", accel_v), ("accel_omega", accel_omega)):
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"rate limit {n} must be > 0, got {v}")
        self.inner = inner
        self.accel_v = accel_v
        self.accel_omega = accel_omega

    @property
    def config(self) -> LayerConfig:
        """The inner layer's config."""
        return self.inner.config

    def initial_memory(self) -> tuple[Any, UnicycleCommand]:
        """The inner memory and the delivered command (at rest)."""
        return (self.inner.initial_memory(), UnicycleCommand(0.0, 0.0))

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: tuple[Any, UnicycleCommand],
    ) -> tuple[UnicycleCommand, tuple[Any, UnicycleCommand], ControlInfo]:
        """The inner command, rate-limited from the last delivered one."""
        inner_mem, last = memory
        cmd, inner_mem, info = self.inner.step(state, goal, detections, dt, inner_mem)
        dv, dw = self.accel_v * dt, self.accel_omega * dt
        out = UnicycleCommand(
            min(max(cmd.v, last.v - dv), last.v + dv),
            min(max(cmd.omega, last.omega - dw), last.omega + dw),
        )
        return out, (inner_mem, out), info


def wrap_unicycle_layer(
    layer: AvoidanceLayer,
    faults: FaultConfig,
    *,
    dt: float,
    v_limit: float,
    omega_limit: float,
) -> AvoidanceLayer:
    """``layer`` with the period and accel faults applied (itself when neither is on).

    The period hold is inside the rate limit: the actuators follow the held command tick by
    tick. The accel fault's limits are ``accel * 2 v_limit / dt`` and ``accel * 2 ω_limit / dt``
    (the proof's need: any admissible command within one tick).
    """
    out: AvoidanceLayer = layer
    if faults.period > 1:
        out = HeldCommandLayer(out, faults.period)
    if faults.accel is not None:
        out = RateLimitedLayer(
            out, faults.accel * 2.0 * v_limit / dt, faults.accel * 2.0 * omega_limit / dt
        )
    return out
