"""The one closed loop: every robot runs in it, tick by tick.

The loop owns what every robot needs: the tick order (goal, then the robot's sense-and-control,
then record, check exit, integrate), the finite-value guard (``NUMERIC_ERROR`` with the tick),
the stall rule, the goal and collision checks, the exit statuses and the time limit. A robot
plugs in through :class:`LoopRobot`: it measures its position, senses and controls one tick,
records it, integrates, and freezes its record into its result type (a :class:`RunResult`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Protocol, TypeVar, runtime_checkable

import numpy as np

from navstack.errors import ConfigError
from navstack.sim.stall import stall_rule
from navstack.sim.status import ExitStatus

MAX_TICKS = 5_000_000
"""Most ticks a run may have (records are preallocated)."""

S = TypeVar("S")
R = TypeVar("R", covariant=True)


def _inside(
    p: Sequence[float], bounds: tuple[Sequence[float], Sequence[float]], tol: float
) -> bool:
    """Whether ``p`` lies within the box ``bounds`` = (low, high) grown by ``tol``, m."""
    lo, hi = bounds
    return all(a - tol <= x <= b + tol for x, a, b in zip(p, lo, hi, strict=False))


def finite(values: Sequence[float]) -> bool:
    """Whether every value is a finite number (no NaN, no infinity)."""
    return all(math.isfinite(v) for v in values)


class GoalSource(Protocol):
    """Hands the controller its goal every tick: a static goal, the waypoint sequencer, a
    tele-operator, a moving target.

    Attributes
    ----------
    final_goal : tuple of float or None
        Where the run ends, m; ``None`` for a run without a destination (tele-operation, a
        moving target), which runs to its time limit.
    """

    @property
    def final_goal(self) -> tuple[float, ...] | None:
        """Where the run ends, m (``None``: no destination)."""
        ...

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The goal at time ``t`` (s) for a robot at ``position`` (m)."""
        ...


@runtime_checkable
class ProgressSource(Protocol):
    """A goal source that reports which waypoint it is on (recorded as ``goal_index``)."""

    @property
    def progress(self) -> int:
        """Index of the waypoint handed out by the last call."""
        ...


@runtime_checkable
class Observer(Protocol):
    """A goal source that is told, every tick, which obstacles the robot's sensor detected
    (the navigator's obstacle memory)."""

    def observe(self, obstacle_ids: Iterable[str]) -> None:
        """The ids of the obstacles detected this tick."""
        ...


@runtime_checkable
class MovingGoal(Protocol):
    """A goal source whose goal moves (a path-following target): it tells its velocity, which a
    robot's tracking law may use as the reference velocity."""

    def goal_velocity(self) -> tuple[float, ...]:
        """The goal's velocity at the last call, m/s."""
        ...


@runtime_checkable
class StallMeasure(Protocol):
    """A goal source that says how far the robot still has to go (a path follower: along the
    path); the stall rule then measures progress on it instead of the distance to the goal
    handed out, which moves with the robot."""

    def distance_to_go(self, position: Sequence[float]) -> float:
        """Distance left to the final goal for a robot at ``position``, m."""
        ...


@runtime_checkable
class EndJudge(Protocol):
    """A goal source without a destination that judges the end of the run (a moving target:
    reached when the robot ends within the goal tolerance of it)."""

    def end_status(self, t: float, position: tuple[float, ...], tolerance: float) -> ExitStatus:
        """``REACHED_GOAL`` or ``TIMEOUT`` for a robot at ``position`` (m) at the end ``t`` (s)."""
        ...


@dataclass(frozen=True)
class StaticGoal:
    """A goal that never moves: the goal is fed straight to the controller."""

    final_goal: tuple[float, ...]

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        return self.final_goal


def as_goal_source(goal: Sequence[float] | GoalSource) -> GoalSource:
    """A goal source from a goal point (a :class:`StaticGoal`) or a goal source as it is."""
    if callable(goal):
        return goal
    return StaticGoal(tuple(float(g) for g in goal))


@dataclass(frozen=True, kw_only=True)
class SimConfig:
    """Settings of the closed loop (every robot).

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
        The run ends with ``STALLED`` when the best distance to the goal being tracked has not
        improved by ``stall_progress`` m over the last ``stall_window`` s (with a waypoint
        sequencer, each new waypoint starts the measure afresh).
    inclusive_end : bool
        Whether a tick is taken at ``t = duration`` itself (``ceil(duration / dt) + 1`` ticks;
        the unicycle's convention) or the last tick comes before it (``ceil(duration / dt)``;
        the quad-rotor's). Kept per robot so that every committed result reproduces.
    """

    dt: float = 0.01
    duration: float = 120.0
    goal_tolerance: float = 0.1
    violation_tolerance: float = 1e-3
    stop_on_violation: bool = False
    stall_window: float = 30.0
    stall_progress: float = 0.25
    inclusive_end: bool = True

    def __post_init__(self) -> None:
        for n in ("dt", "duration", "goal_tolerance", "stall_window", "stall_progress"):
            v = getattr(self, n)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ConfigError(f"sim {n} must be a positive number, got {v}")
        if self.dt > self.duration:
            raise ConfigError(
                f"sim dt ({self.dt} s) is longer than the duration ({self.duration} s)"
            )
        if not (math.isfinite(self.violation_tolerance) and self.violation_tolerance >= 0):
            raise ConfigError("sim violation_tolerance must be >= 0 m")
        if self.duration / self.dt > MAX_TICKS:  # the record is preallocated
            raise ConfigError(
                f"sim duration / dt = {self.duration / self.dt:.3g} ticks exceeds {MAX_TICKS:.0e}"
                ": shorten the duration or lengthen dt"
            )

    @property
    def max_ticks(self) -> int:
        """Number of ticks of a run that reaches its time limit."""
        if self.inclusive_end:
            return math.ceil(self.duration / self.dt) + 1
        return math.ceil(self.duration / self.dt - 1e-9)


@dataclass(frozen=True, slots=True)
class Tick:
    """What a robot's sense-and-control step hands back to the loop.

    Attributes
    ----------
    command : object
        The command to integrate (robot-specific).
    info : object
        The controller's diagnostics for the record (robot-specific).
    clearance : float
        Distance from the robot centre to the nearest obstacle surface at this tick, m, on the
        true geometry.
    nonfinite : str
        ``""``, or what was not finite (``"detection"``, ``"command"``): the loop ends the run
        with ``NUMERIC_ERROR`` before recording the tick.
    sensed : sequence
        What the sensor delivered this tick (robot-specific; :meth:`LoopRobot.obstacle_ids`
        names the obstacles in it).
    """

    command: Any
    info: Any
    clearance: float
    nonfinite: str = ""
    sensed: Sequence[Any] = ()


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """How the loop ended, handed to the robot to freeze its record.

    Attributes
    ----------
    ticks : int
        Recorded ticks.
    status : ExitStatus
        Final status (a violation overrides every status but collision and numeric error).
    reached_goal : bool
        Whether the goal was reached (a moving target: ended within the goal tolerance).
    time_to_goal : float
        Time of the tick within the goal tolerance, s (NaN otherwise and for a moving target).
    numeric_tick : int or None
        Tick at which a NaN or infinity appeared.
    numeric_what : str
        What was not finite: ``"state"``, ``"goal"``, ``"detection"`` or ``"command"``.
    moving_goal : bool
        Whether the run followed a goal source without a destination that judged its end.
    """

    ticks: int
    status: ExitStatus
    reached_goal: bool
    time_to_goal: float
    numeric_tick: int | None
    numeric_what: str
    moving_goal: bool


class LoopRobot(Protocol[S, R]):
    """A robot plugged into the loop: its model, sensor and controller behind five calls.

    ``radius`` is the avoidance radius r, m; ``bounds`` the map's ``(low, high)`` corners, m,
    which the robot centre may not leave (``None``: unbounded). The robot draws its own random
    numbers from the generator it was built with (the disturbance for the whole run first,
    then sensor noise).
    """

    radius: float
    bounds: tuple[tuple[float, ...], tuple[float, ...]] | None

    def position(self, state: S) -> tuple[float, ...]:
        """The measured position of ``state``, m (goal source, goal and stall checks)."""
        ...

    def is_finite(self, state: S) -> bool:
        """Whether ``state`` holds only finite numbers."""
        ...

    def tick(self, k: int, t: float, state: S, goal: tuple[float, ...], source: GoalSource) -> Tick:
        """Sense and control tick ``k`` at time ``t`` (s) toward ``goal`` (m)."""
        ...

    def record(
        self,
        k: int,
        t: float,
        state: S,
        tick: Tick,
        goal: tuple[float, ...],
        goal_distance: float,
        goal_index: int,
    ) -> None:
        """Store tick ``k`` in the preallocated record."""
        ...

    def advance(self, k: int, state: S, tick: Tick) -> S:
        """Integrate tick ``k``'s command over one period (with its disturbance)."""
        ...

    def obstacle_ids(self, tick: Tick) -> Iterable[str]:
        """The ids of the obstacles in what the sensor delivered at ``tick``."""
        ...

    def finish(self, outcome: Outcome) -> R:
        """The record frozen into the robot's result type."""
        ...


@runtime_checkable
class FastForward(Protocol):
    """A loop robot that can run ticks in compiled code (the unicycle's and the quad-rotor's
    compiled loops, ``robots/*/fast.py``)."""

    def fast_forward(self, sim: Simulation[Any, Any]) -> int:
        """Run compiled ticks from ``sim``'s next tick until one needs the Python loop;
        return how many ran (0: the next tick is the Python loop's)."""
        ...


class RunResult(Protocol):
    """What every robot's run result offers (the unicycle's ``SimResult``, the quad-rotor's
    ``QuadResult``)."""

    @property
    def status(self) -> ExitStatus:
        """How the run ended."""
        ...

    @property
    def r(self) -> float:
        """Avoidance radius, m."""
        ...

    @property
    def dt(self) -> float:
        """Control period, s."""
        ...

    @property
    def ticks(self) -> int:
        """Recorded ticks."""
        ...

    @property
    def t(self) -> Any:
        """Time at the start of each tick, s, shape (ticks,)."""
        ...

    @property
    def goal_index(self) -> Any:
        """Waypoint index per tick (``-1`` without a sequencer), shape (ticks,)."""
        ...

    @property
    def numeric_tick(self) -> int | None:
        """Tick at which a NaN or infinity appeared (``NUMERIC_ERROR``), else ``None``."""
        ...

    def metrics(self) -> Any:
        """The run's metrics (a :class:`~navstack.sim.metrics.RunMetrics`)."""
        ...

    def to_columns(self) -> dict[str, Any]:
        """Per-tick columns by name."""
        ...

    def to_pandas(self) -> Any:
        """The per-tick columns as a ``pandas.DataFrame``."""
        ...

    def summary(self, label: str) -> str:
        """One line: status, time to goal, path, clearance, switches."""
        ...


class Simulation(Generic[S, R]):
    """The closed loop as a stepper: one :meth:`step` is one control tick.

    :meth:`run` steps it to the end; an interactive front end (tele-operation) calls
    :meth:`step` from its timer and reads :attr:`state` in between.

    Parameters
    ----------
    robot : LoopRobot
        The robot with its model, sensor and controller.
    start : object
        The robot's initial state.
    goal : sequence of float or GoalSource
        A static goal, or a source of goals.
    config : SimConfig
        Time step, limits and tolerances.
    """

    def __init__(
        self,
        robot: LoopRobot[S, R],
        start: S,
        goal: Sequence[float] | GoalSource,
        config: SimConfig,
    ) -> None:
        self.robot = robot
        self.config = config
        self.goal_source: GoalSource = as_goal_source(goal)
        self.max_ticks = config.max_ticks
        """Ticks of a run that reaches its time limit."""
        # checked once: isinstance with a runtime protocol costs microseconds per call
        self.reports_progress = isinstance(self.goal_source, ProgressSource)
        """Whether the goal source reports a waypoint index (recorded)."""
        self._judge = self.goal_source if isinstance(self.goal_source, EndJudge) else None
        self._observer = self.goal_source if isinstance(self.goal_source, Observer) else None
        self.bounds = robot.bounds
        """The map's (low, high) corners the robot centre may not leave (None: unbounded)."""
        self._to_go = (
            self.goal_source.distance_to_go if isinstance(self.goal_source, StallMeasure) else None
        )
        self.stall_n = max(1, round(config.stall_window / config.dt))
        """Ticks in the stall window."""
        self.stall_ring = np.zeros(self.stall_n + 1)
        """Ring buffer of the stall rule (:func:`navstack.sim.stall.stall_rule`)."""
        self.stall_count = 0
        self.stall_best = math.inf
        self.stall_index = -1
        self._violated = False
        self._reached = False
        self._time_to_goal = math.nan
        self.state: S = start
        """State at the start of the next tick."""
        self.k = 0
        """Number of ticks recorded so far."""
        self.status: ExitStatus | None = None
        """How the run ended; ``None`` while it goes on."""
        self.numeric_tick: int | None = None
        """Tick at which a NaN or infinity appeared (``NUMERIC_ERROR``), else ``None``."""
        self.numeric_what = ""
        """What was not finite: ``"state"``, ``"goal"``, ``"detection"`` or ``"command"``."""

    @property
    def t(self) -> float:
        """Time of the next tick, s."""
        return self.k * self.config.dt

    @property
    def done(self) -> bool:
        """Whether the run has ended."""
        return self.status is not None

    def step(self) -> bool:
        """Run one tick: goal, sense and control, record, check exit, integrate.

        A NaN or infinity in the state, the goal, a detection or the command ends the run with
        ``ExitStatus.NUMERIC_ERROR`` before the tick is recorded; :attr:`numeric_tick` and
        :attr:`numeric_what` say where.

        Returns
        -------
        bool
            ``True`` while the run goes on, ``False`` once it has ended.
        """
        if self.status is not None:
            return False
        cfg, k, state, robot = self.config, self.k, self.state, self.robot
        t = k * cfg.dt
        if not robot.is_finite(state):
            return self._numeric("state")
        pos = robot.position(state)
        src = self.goal_source
        g = src(t, pos)
        if not finite(g):
            return self._numeric("goal")
        index = src.progress if self.reports_progress else -1  # type: ignore[attr-defined]
        tick = robot.tick(k, t, state, g, src)
        if tick.nonfinite:
            return self._numeric(tick.nonfinite)
        if self._observer is not None:
            self._observer.observe(robot.obstacle_ids(tick))
        final = src.final_goal
        goal_dist = math.dist(pos, final[: len(pos)]) if final is not None else math.nan
        robot.record(k, t, state, tick, g, goal_dist, index)
        self.k = k + 1
        clearance = tick.clearance
        if clearance <= 0.0:
            return self._end(ExitStatus.COLLISION)
        if self.bounds is not None and not _inside(pos, self.bounds, cfg.violation_tolerance):
            return self._end(ExitStatus.OUT_OF_BOUNDS)
        if clearance < robot.radius - cfg.violation_tolerance:
            self._violated = True
            if cfg.stop_on_violation:
                return self._end(ExitStatus.TIMEOUT)
        if final is not None:
            if goal_dist <= cfg.goal_tolerance:
                self._reached, self._time_to_goal = True, t
                return self._end(ExitStatus.REACHED_GOAL)
            to_go = self._to_go(pos) if self._to_go is not None else math.dist(pos, g[: len(pos)])
            if self._stalled(index, to_go):
                return self._end(ExitStatus.STALLED)
        self.state = robot.advance(k, state, tick)
        if self.k == self.max_ticks:
            if final is None and self._judge is not None:  # a moving target: where it ended
                status = self._judge.end_status(
                    self.k * cfg.dt, robot.position(self.state), cfg.goal_tolerance
                )
                self._reached = status is ExitStatus.REACHED_GOAL
                return self._end(status)
            return self._end(ExitStatus.TIMEOUT if final is not None else ExitStatus.ENDED)
        return True

    def _stalled(self, index: int, waypoint_distance: float) -> bool:
        """The stall rule: no ``stall_progress`` m of best distance over ``stall_window`` s."""
        stalled, self.stall_count, self.stall_best, self.stall_index = stall_rule(
            self.stall_ring,
            self.stall_count,
            self.stall_best,
            self.stall_index,
            int(index),
            float(waypoint_distance),
            self.stall_n,
            float(self.config.stall_progress),
        )
        return bool(stalled)

    def _end(self, status: ExitStatus) -> bool:
        self.status = status
        return False

    def _numeric(self, what: str) -> bool:
        """End the run: a non-finite ``what`` at tick :attr:`k` (which is not recorded)."""
        self.numeric_tick, self.numeric_what = self.k, what
        return self._end(ExitStatus.NUMERIC_ERROR)

    def result(self) -> R:
        """The record so far (the final one once :attr:`done`)."""
        status = self.status or ExitStatus.TIMEOUT
        if self._violated and status not in (ExitStatus.COLLISION, ExitStatus.NUMERIC_ERROR):
            status = ExitStatus.AVOIDANCE_VIOLATION
        return self.robot.finish(
            Outcome(
                ticks=self.k,
                status=status,
                reached_goal=self._reached,
                time_to_goal=self._time_to_goal,
                numeric_tick=self.numeric_tick,
                numeric_what=self.numeric_what,
                moving_goal=self._judge is not None and self.goal_source.final_goal is None,
            )
        )

    def run(self) -> R:
        """Step to the end and return the result.

        A robot that can run ticks compiled (:class:`FastForward`) runs as many as it can
        between the ticks this loop runs itself; the result is the same bit for bit.
        """
        fast = self.robot.fast_forward if isinstance(self.robot, FastForward) else None
        while True:
            if fast is not None:
                fast(self)
            if not self.step():
                break
        return self.result()
