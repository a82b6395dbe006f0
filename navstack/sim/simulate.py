"""The closed loop: sense, control, integrate, check exit; one plain fixed-step loop."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from navstack.control.shared import SharedController
from navstack.errors import ConfigError
from navstack.robots.unicycle import Disturbance, Unicycle, UnicycleState
from navstack.sensors.range_sensor import RangeSensor
from navstack.sim.result import ExitStatus, SimResult
from navstack.world.fcl_world import World


class GoalSource(Protocol):
    """Hands the controller its goal every tick (a static goal, a sequencer, a tele-operator).

    Attributes
    ----------
    final_goal : tuple of float
        Where the run ends, m.
    """

    @property
    def final_goal(self) -> tuple[float, ...]:
        """Where the run ends, m."""
        ...

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The goal at time ``t`` (s) for a robot at ``position`` (m)."""
        ...


@dataclass(frozen=True)
class StaticGoal:
    """A goal that never moves: the goal is fed straight to the shared controller."""

    final_goal: tuple[float, ...]

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        return self.final_goal


@dataclass(frozen=True, kw_only=True)
class SimConfig:
    """Settings of :func:`simulate`.

    Attributes
    ----------
    dt : float
        Control and integration period, s.
    duration : float
        Time limit, s; the run ends with ``TIMEOUT`` after it.
    goal_tolerance : float
        The run ends with ``REACHED_GOAL`` once the robot is this close to the final goal, m.
    violation_tolerance : float
        Clearance below ``r - violation_tolerance`` counts as entering the avoidance region, m.
    stop_on_violation : bool
        End the run at the first avoidance-region violation (otherwise it is recorded and the
        run goes on; the exit status still says ``AVOIDANCE_VIOLATION``).
    stall_window, stall_progress : float
        The run ends with ``STALLED`` when the best distance to the goal has not improved by
        ``stall_progress`` m over the last ``stall_window`` s.
    """

    dt: float = 0.01
    duration: float = 120.0
    goal_tolerance: float = 0.1
    violation_tolerance: float = 1e-3
    stop_on_violation: bool = False
    stall_window: float = 30.0
    stall_progress: float = 0.25

    def __post_init__(self) -> None:
        for n in ("dt", "duration", "goal_tolerance", "stall_window", "stall_progress"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"sim {n} must be a positive number, got {v}")
        if self.dt > self.duration:
            raise ConfigError(
                f"sim dt ({self.dt} s) is longer than the duration ({self.duration} s)"
            )
        if not (math.isfinite(self.violation_tolerance) and self.violation_tolerance >= 0):
            raise ConfigError("sim violation_tolerance must be >= 0 m")


def simulate(
    *,
    world: World,
    robot: Unicycle,
    controller: SharedController,
    sensor: RangeSensor,
    start: UnicycleState,
    goal: Sequence[float] | GoalSource,
    disturbance: Disturbance,
    rng: np.random.Generator,
    config: SimConfig | None = None,
) -> SimResult:
    """Run the shared controller on the unicycle until an exit condition.

    Each tick: the sensor sees ``world`` around the robot, the goal source gives the goal, the
    controller computes the command from the detections only, the robot integrates it with
    this tick's disturbance realisation, and the exit conditions are checked.

    Parameters
    ----------
    world : World
        Every obstacle that exists (static and unplanned).
    robot : Unicycle
        The robot model.
    controller : SharedController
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

    Returns
    -------
    SimResult
        Every tick's time, state, command, ζ, V, clearance and goal distance, and the exit
        status. Clearance is measured from the true geometry, not from the sensor.
    """
    cfg = config or SimConfig()
    src: GoalSource = goal if callable(goal) else StaticGoal(tuple(float(g) for g in goal))
    r = controller.config.radius
    dt = cfg.dt
    n_max = math.ceil(cfg.duration / dt) + 1
    deltas = disturbance.sample(rng, n_max)
    rec = SimResult.allocate(n_max, r=r, dt=dt)
    state = start
    memory = controller.initial_memory()
    final = src.final_goal
    stall_n = max(1, round(cfg.stall_window / dt))
    best_hist: list[float] = []
    best = math.inf
    status = ExitStatus.TIMEOUT
    violated = False
    k = 0
    for k in range(n_max):
        t = k * dt
        pos = (state.x, state.y)
        reading = sensor.sense(world, pos, rng)
        if reading.exact:
            clearance = reading.exact[0].distance
        else:
            c = world.clearance(pos)
            clearance = c.distance if c is not None else math.inf
        g = src(t, pos)
        cmd, memory, info = controller.step(state, g, reading.detections, dt, memory)
        goal_dist = math.dist(pos, final[:2])
        rec.record(k, t, state, cmd, info, clearance, goal_dist, g)
        if clearance <= 0.0:
            status = ExitStatus.COLLISION
            break
        if clearance < r - cfg.violation_tolerance:
            violated = True
            if cfg.stop_on_violation:
                break
        if goal_dist <= cfg.goal_tolerance:
            status = ExitStatus.REACHED_GOAL
            break
        best = min(best, goal_dist)
        best_hist.append(best)
        if len(best_hist) > stall_n and best_hist[-stall_n - 1] - best < cfg.stall_progress:
            status = ExitStatus.STALLED
            break
        if k == n_max - 1:
            break
        d = deltas[k]
        state = robot.step(state, cmd, dt, (float(d[0]), float(d[1]), float(d[2])))
    if violated and status is not ExitStatus.COLLISION:
        reached = status is ExitStatus.REACHED_GOAL
        return rec.finish(k + 1, ExitStatus.AVOIDANCE_VIOLATION, reached_goal=reached)
    return rec.finish(k + 1, status, reached_goal=status is ExitStatus.REACHED_GOAL)
