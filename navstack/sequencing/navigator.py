"""The navigator: follows a plan and replans over the static map plus what the sensor has seen.

A goal source (:class:`~navstack.sim.loop.GoalSource`) that wraps the path follower (or the
waypoint sequencer) of the current plan. The loop tells it, every tick, which obstacles the
robot's sensor detected (:meth:`Navigator.observe`); those not on the static map go into an
obstacle memory, a :class:`~navstack.world.fcl_world.World` of the sensed obstacles' shapes
(the sensor reports which obstacle a piece belongs to; its shape is taken from the world, as a
mapping layer would fuse the points it returned). It replans from the robot's position over the
static map plus the memory when

- the path ahead is blocked: a remembered obstacle comes within ``r`` of the rest of the plan
  (this covers a target inside a sensed obstacle), checked when the memory grows;
- progress stalls: the distance still to go has not shrunk by ``stall_progress`` m in
  ``stall_window`` s (shorter than the loop's own stall rule, which ends the run).

Attempts are bounded (``max_replans``); each is recorded (:class:`Replan`: time, reason,
outcome, new length, margin). Moving obstacles are never remembered (they do not stay put), and
the planner never sees an obstacle the robot has not sensed.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.kernels.jit import kernel
from navstack.planning.config import PlannerConfig
from navstack.planning.margins import plan_with_margins
from navstack.planning.ompl_planner import PlanningError, path_is_valid
from navstack.planning.types import PlanStatus
from navstack.sequencing.follower import FollowerConfig, PathFollower
from navstack.sequencing.waypoints import SequencerConfig, WaypointSequencer, goal_source
from navstack.world.fcl_world import World
from navstack.world.shapes import Obstacle
from navstack.world.spec import MapSpec


@dataclass(frozen=True, kw_only=True)
class ReplanConfig:
    """When the navigator replans.

    Attributes
    ----------
    enabled : bool
        ``False`` keeps the one plan (the thesis's Algorithm 1).
    max_replans : int
        Most replans in a run.
    stall_window, stall_progress : float
        Replan when the distance still to go has not shrunk by ``stall_progress`` m over
        ``stall_window`` s.
    """

    enabled: bool = True
    max_replans: int = 5
    stall_window: float = 10.0
    stall_progress: float = 0.25

    def __post_init__(self) -> None:
        if isinstance(self.max_replans, bool) or not isinstance(self.max_replans, int):
            raise ConfigError(f"max_replans must be a whole number, got {self.max_replans!r}")
        if self.max_replans < 0:
            raise ConfigError(f"max_replans must be >= 0, got {self.max_replans}")
        for n in ("stall_window", "stall_progress"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"replan {n} must be a positive number, got {v}")


@kernel
def replan_stall(
    t: float,
    to_go: float,
    has_mark: bool,
    mark_t: float,
    mark_d: float,
    progress: float,
    window: float,
) -> tuple[bool, bool, float, float]:
    """The navigator's stall test: no ``progress`` m of improvement of the distance to go in
    ``window`` s.

    Parameters
    ----------
    t : float
        Time, s.
    to_go : float
        Distance still to go, m.
    has_mark, mark_t, mark_d : bool, float, float
        The mark (time s, distance m) the window runs from, if any.
    progress, window : float
        ``ReplanConfig.stall_progress`` (m) and ``stall_window`` (s).

    Returns
    -------
    stalled : bool
        Whether to replan.
    has_mark, mark_t, mark_d
        The new mark (progress starts the window afresh).
    """
    if not has_mark or to_go < mark_d - progress:
        return False, True, t, to_go
    return t - mark_t >= window, has_mark, mark_t, mark_d


@dataclass(frozen=True, kw_only=True)
class Replan:
    """One replanning attempt.

    Attributes
    ----------
    t : float
        Time of the attempt, s.
    reason : str
        ``"blocked"`` (a sensed obstacle on the path ahead) or ``"stalled"``.
    status : str
        The new plan's :class:`~navstack.planning.types.PlanStatus` value, or ``"error"``.
    length : float
        Length of the new plan, m (NaN when none was found).
    margin : float
        Its planning margin, m.
    remembered : int
        Obstacles in the memory at the time.
    path : ndarray, shape (n, dim)
        The new plan (empty when none was found).
    """

    t: float
    reason: str
    status: str
    length: float
    margin: float
    remembered: int
    path: NDArray[np.float64]


class Navigator:
    """Follows a plan, remembers sensed obstacles and replans (module docstring).

    Parameters
    ----------
    spec : MapSpec
        The map: its static obstacles are the planner's world; the shapes of its unplanned
        obstacles are looked up when the sensor reports one.
    path : ndarray, shape (n, dim)
        The first plan.
    planner : PlannerConfig
        How to replan (the first plan's settings).
    sequencer : SequencerConfig, optional
        How a plan becomes goals.
    follower : FollowerConfig, optional
        The robot's path-following settings (``sequencer.speed``, ``.leash`` take precedence).
    seed : int
        OMPL's seed for the first replan (each further one adds 1).
    config : ReplanConfig, optional
        When to replan.
    """

    def __init__(
        self,
        *,
        spec: MapSpec,
        path: NDArray[np.float64],
        planner: PlannerConfig,
        sequencer: SequencerConfig | None = None,
        follower: FollowerConfig | None = None,
        seed: int = 0,
        config: ReplanConfig | None = None,
    ) -> None:
        self.spec = spec
        self.planner = planner
        self.sequencer = sequencer or SequencerConfig()
        self.follower = follower
        self.seed = seed
        self.config = config or ReplanConfig()
        self._static_ids = {ob.id for ob in spec.obstacles}
        self._shapes: dict[str, Obstacle] = {
            ob.id: ob for ob in spec.unplanned if ob.id not in spec.motion
        }
        self._memory: dict[str, Obstacle] = {}
        self._memory_world: World | None = None
        self._dirty = False
        self._source: PathFollower | WaypointSequencer = goal_source(
            path, self.sequencer, follower=follower
        )
        self._mark: tuple[float, float] | None = None  # (time, distance to go)
        self._index_offset = 0
        self.replans: list[Replan] = []
        """Every replanning attempt, in order."""

    # -- the goal-source protocol -------------------------------------------------------------

    @property
    def final_goal(self) -> tuple[float, ...]:
        """The map's goal (the last vertex of every plan), m."""
        return self._source.final_goal

    @property
    def progress(self) -> int:
        """Index of the vertex being approached, counted over every plan so far."""
        return self._index_offset + self._source.progress

    def distance_to_go(self, position: Sequence[float]) -> float:
        """Distance left along the current plan, m (the loop's stall rule measures it)."""
        if isinstance(self._source, PathFollower):
            return self._source.distance_to_go(position)
        here = tuple(float(v) for v in position)
        i = self._source.progress
        rest = self._source.path[i:]
        along = float(np.sum(np.linalg.norm(np.diff(rest, axis=0), axis=1))) if len(rest) > 1 else 0
        return along + math.dist(here[: rest.shape[1]], rest[0])

    def goal_velocity(self) -> tuple[float, ...]:
        """The path-following target's velocity, m/s (zeros for waypoints)."""
        if isinstance(self._source, PathFollower):
            return self._source.goal_velocity()
        return (0.0,) * int(self._source.path.shape[1])

    def observe(self, obstacle_ids: Iterable[str]) -> None:
        """Remember the unplanned obstacles the sensor detected this tick."""
        for oid in obstacle_ids:
            if oid in self._memory or oid in self._static_ids:
                continue
            shape = self._shapes.get(oid)
            if shape is not None:
                self._memory[oid] = shape
                self._dirty = True

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The goal for a robot at ``position`` (m) at time ``t`` (s), replanning first when
        the path ahead is blocked or progress has stalled."""
        cfg = self.config
        if cfg.enabled and len(self.replans) < cfg.max_replans:
            if self._dirty:
                self._dirty = False
                self._memory_world = World(
                    list(self._memory.values()),
                    self.spec.dim,
                    self.spec.bounds_low,
                    self.spec.bounds_high,
                )
                if self._blocked(position):
                    self._replan(t, position, "blocked")
            elif self._stalled(t, position):
                self._replan(t, position, "stalled")
        return self._source(t, position)

    @property
    def source(self) -> PathFollower | WaypointSequencer:
        """The current plan's goal source."""
        return self._source

    @property
    def pending(self) -> bool:
        """Whether the memory grew since the last check against the plan."""
        return self._dirty

    @property
    def index_offset(self) -> int:
        """Vertices of the earlier plans, added to the current source's progress."""
        return self._index_offset

    @property
    def mark(self) -> tuple[float, float] | None:
        """(time s, distance to go m) the stall window runs from (None: not started)."""
        return self._mark

    @mark.setter
    def mark(self, value: tuple[float, float] | None) -> None:
        self._mark = value

    def would_remember(self, obstacle_id: str) -> bool:
        """Whether :meth:`observe` would add ``obstacle_id`` to the memory now."""
        return (
            obstacle_id not in self._memory
            and obstacle_id not in self._static_ids
            and obstacle_id in self._shapes
        )

    @property
    def memory(self) -> tuple[str, ...]:
        """Ids of the remembered obstacles, in the order they were first sensed."""
        return tuple(self._memory)

    # -- internals ----------------------------------------------------------------------------

    def _rest(self, position: Sequence[float]) -> NDArray[np.float64]:
        """The plan still ahead: from the target (or the current waypoint) to the goal."""
        src = self._source
        if isinstance(src, PathFollower):
            return src.remaining()
        return np.asarray(src.path[max(src.progress - 1, 0) :], dtype=float)

    def _blocked(self, position: Sequence[float]) -> bool:
        world = self._memory_world
        if world is None:
            return False
        rest = self._rest(position)
        if rest.shape[0] < 2:
            return not world.is_valid(tuple(float(v) for v in rest[0]), self.spec.robot_radius)
        return not path_is_valid(world, rest, self.spec.robot_radius)

    def _stalled(self, t: float, position: Sequence[float]) -> bool:
        """No ``stall_progress`` m of improvement of the distance to go in ``stall_window`` s."""
        to_go = self.distance_to_go(position)
        m = self._mark
        stalled, has, mt, md = replan_stall(
            float(t), float(to_go), m is not None, *(m or (0.0, 0.0)),
            self.config.stall_progress, self.config.stall_window,
        )  # fmt: skip
        self._mark = (float(mt), float(md)) if has else None
        return bool(stalled)

    def _replan(self, t: float, position: Sequence[float], reason: str) -> None:
        spec = self.spec
        world = World(
            [*spec.obstacles, *self._memory.values()], spec.dim, spec.bounds_low, spec.bounds_high
        )
        start = tuple(float(v) for v in position[: spec.dim])
        seed = self.seed + len(self.replans)
        self._mark = None
        config = self.planner
        if config.state_space != "real":  # the goal source sees no heading: straight replans
            config = replace(config, state_space="real", turning_radius=None)
        try:
            res = plan_with_margins(
                world, start, spec.goal, radius=spec.robot_radius, config=config, seed=seed
            )
        except PlanningError:
            self.replans.append(self._record(t, reason, "error", math.nan, math.nan, None))
            return
        ok = res.status is PlanStatus.EXACT
        self.replans.append(
            self._record(
                t, reason, res.status.value, res.length, res.margin, res.path if ok else None
            )
        )
        if ok:
            self._index_offset += self._source.progress
            self._source = goal_source(res.path, self.sequencer, follower=self.follower)

    def _record(
        self,
        t: float,
        reason: str,
        status: str,
        length: float,
        margin: float,
        path: NDArray[np.float64] | None,
    ) -> Replan:
        empty = np.zeros((0, self.spec.dim))
        return Replan(
            t=t,
            reason=reason,
            status=status,
            length=length if path is not None else math.nan,
            margin=margin,
            remembered=len(self._memory),
            path=path if path is not None else empty,
        )


def replan_summary(replans: Sequence[Replan]) -> dict[str, float | int]:
    """The replanning metrics of a run: attempts, successes and the last new length, m."""
    done = [r for r in replans if r.status == PlanStatus.EXACT.value]
    return {
        "replans": len(replans),
        "replans_found": len(done),
        "replan_length": done[-1].length if done else math.nan,
    }


__all__ = ["Navigator", "Replan", "ReplanConfig", "replan_summary"]
