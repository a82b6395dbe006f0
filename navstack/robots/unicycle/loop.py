"""The unicycle in the one closed loop (:mod:`navstack.sim.loop`): sense, control, integrate."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from navstack.robots.unicycle.fast import FastLoop
from navstack.robots.unicycle.layer import AvoidanceLayer
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.sensors.range_sensor import RangeSensor
from navstack.sim.loop import GoalSource, Outcome, SimConfig, Simulation, Tick, finite
from navstack.world.fcl_world import World


class UnicycleLoop:
    """The unicycle's part of a tick: the range sensor over the world, the avoidance layer,
    exact SE(2) integration with this tick's disturbance, and the record.

    Parameters
    ----------
    world : World
        Every obstacle that exists (static and unplanned); clearance is measured on it.
    robot : Unicycle
        The robot model.
    controller : AvoidanceLayer
        The controller; its ``config.radius`` is the avoidance radius r.
    sensor : RangeSensor
        The only source of obstacle information for the controller.
    disturbance : Disturbance
        Bounds of the velocity disturbance; the whole run's realisations are drawn from
        ``rng`` first, then the sensor noise.
    rng : numpy.random.Generator
        The run's only source of randomness.
    n : int
        Ticks to preallocate (``SimConfig.max_ticks``).
    dt : float
        Control period, s.
    compiled : bool
        Run the ticks it can in compiled code (:mod:`navstack.robots.unicycle.fast`; the same
        result bit for bit); False runs every tick in the Python loop.
    """

    def __init__(
        self,
        *,
        world: World,
        robot: Unicycle,
        controller: AvoidanceLayer,
        sensor: RangeSensor,
        disturbance: Disturbance,
        rng: np.random.Generator,
        n: int,
        dt: float,
        compiled: bool = True,
    ) -> None:
        self.world, self.robot, self.controller, self.sensor = world, robot, controller, sensor
        self.rng = rng
        self.dt = dt
        self.radius = controller.config.radius
        lo, hi = world.bounds_low, world.bounds_high
        self.bounds = (tuple(lo), tuple(hi)) if lo is not None and hi is not None else None
        self.deltas = disturbance.sample(rng, n)
        """The run's disturbance realisations, shape (n, 3)."""
        self.recorder = SimResult.allocate(n, r=self.radius, dt=dt)
        """The run's preallocated record."""
        self.memory = controller.initial_memory()
        """The controller's memory after the last tick."""
        self._fast = FastLoop(self) if compiled and FastLoop.eligible(self) else None

    @property
    def compiled_ticks(self) -> int:
        """Ticks of this run that ran compiled so far."""
        return self._fast.ticks if self._fast is not None else 0

    def fast_forward(self, sim: Simulation[UnicycleState, SimResult]) -> int:
        """Compiled ticks from ``sim``'s next one (:class:`navstack.robots.unicycle.fast.FastLoop`;
        0 when the run is not one it implements)."""
        return self._fast(sim) if self._fast is not None else 0

    def position(self, state: UnicycleState) -> tuple[float, ...]:
        return (state.x, state.y)

    def is_finite(self, state: UnicycleState) -> bool:
        return finite(state)

    def tick(
        self,
        k: int,
        t: float,
        state: UnicycleState,
        goal: tuple[float, ...],
        source: GoalSource,
    ) -> Tick:
        pos = (state.x, state.y)
        self.world.set_time(t)  # moving obstacles to where they stand at this tick
        reading = self.sensor.sense(self.world, pos, self.rng)
        if not all(finite(d.point) and math.isfinite(d.distance) for d in reading.detections):
            return Tick(None, None, math.nan, "detection")
        exact = reading.exact
        clearance = exact[0].distance if exact else self.world.nearest_distance(pos)
        cmd, self.memory, info = self.controller.step(
            state, goal, reading.detections, self.dt, self.memory
        )
        if not finite(cmd):
            return Tick(None, None, math.nan, "command")
        return Tick(cmd, info, clearance, sensed=reading.detections)

    def obstacle_ids(self, tick: Tick) -> Iterable[str]:
        return {d.obstacle_id for d in tick.sensed}

    def record(
        self,
        k: int,
        t: float,
        state: UnicycleState,
        tick: Tick,
        goal: tuple[float, ...],
        goal_distance: float,
        goal_index: int,
    ) -> None:
        self.recorder.record(
            k, t, state, tick.command, tick.info, tick.clearance, goal_distance, goal, goal_index
        )

    def advance(self, k: int, state: UnicycleState, tick: Tick) -> UnicycleState:
        d = self.deltas[k]
        delta = (float(d[0]), float(d[1]), float(d[2]))
        return self.robot.step(state, tick.command, self.dt, delta)

    def finish(self, outcome: Outcome) -> SimResult:
        return self.recorder.finish(
            outcome.ticks,
            outcome.status,
            reached_goal=outcome.reached_goal,
            numeric_tick=outcome.numeric_tick,
            numeric_what=outcome.numeric_what,
        )


def unicycle_simulation(
    *,
    world: World,
    robot: Unicycle,
    controller: AvoidanceLayer,
    sensor: RangeSensor,
    start: UnicycleState,
    goal: Sequence[float] | GoalSource,
    disturbance: Disturbance,
    rng: np.random.Generator,
    config: SimConfig | None = None,
    compiled: bool = True,
) -> Simulation[UnicycleState, SimResult]:
    """The unicycle's closed loop as a stepper (parameters as :func:`simulate`)."""
    cfg = config or SimConfig()
    part = UnicycleLoop(
        world=world,
        robot=robot,
        controller=controller,
        sensor=sensor,
        disturbance=disturbance,
        rng=rng,
        n=cfg.max_ticks,
        dt=cfg.dt,
        compiled=compiled,
    )
    return Simulation(part, start, goal, cfg)


def simulate(
    *,
    world: World,
    robot: Unicycle,
    controller: AvoidanceLayer,
    sensor: RangeSensor,
    start: UnicycleState,
    goal: Sequence[float] | GoalSource,
    disturbance: Disturbance,
    rng: np.random.Generator,
    config: SimConfig | None = None,
    compiled: bool = True,
) -> SimResult:
    """Run a unicycle avoidance layer in the closed loop until an exit condition.

    Each tick: the goal source gives the goal, the world's moving obstacles are put where they
    stand at the tick's time (``World.set_time``), the sensor sees ``world`` around the robot,
    the controller computes the command from the detections only, the tick is recorded and the
    exit conditions are checked, and the robot integrates the command with this tick's
    disturbance realisation.

    Parameters
    ----------
    world : World
        Every obstacle that exists (static and unplanned).
    robot : Unicycle
        The robot model.
    controller : AvoidanceLayer
        The controller; its ``config.radius`` is the avoidance radius r.
    sensor : RangeSensor
        The only source of obstacle information for the controller.
    start : UnicycleState
        Initial pose.
    goal : sequence of float, shape (2,), or GoalSource
        A static goal, or a source of goals.
    disturbance : Disturbance
        Bounds of the velocity disturbance; realisations come from ``rng``.
    rng : numpy.random.Generator
        The only source of randomness (disturbance, then sensor noise).
    config : SimConfig, optional
        Time step, limits and tolerances.
    compiled : bool
        Run the ticks it can in compiled code (default; the same result bit for bit).

    Returns
    -------
    SimResult
        Every tick's time, state, command, ζ, V, clearance and goal distance, and the exit
        status. Clearance is measured from the true geometry at the tick instants, with moving
        obstacles where they stand at each tick.
    """
    return unicycle_simulation(
        world=world,
        robot=robot,
        controller=controller,
        sensor=sensor,
        start=start,
        goal=goal,
        disturbance=disturbance,
        rng=rng,
        config=config,
        compiled=compiled,
    ).run()
