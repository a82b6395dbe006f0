"""The waypoint sequencer: a planned path handed to the shared controller one goal at a time."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.sequencing.follower import (
    FOLLOW_MODES,
    FollowerConfig,
    FollowMode,
    PathFollower,
)


@dataclass(frozen=True, kw_only=True)
class SequencerConfig:
    """How a plan becomes the controller's goals.

    Attributes
    ----------
    follow : {"path", "waypoints"}
        ``"path"`` (default): a virtual target moves along the plan's polyline
        (:class:`~navstack.sequencing.follower.PathFollower`); ``"waypoints"``: the thesis's
        sequencer, one vertex at a time (:class:`WaypointSequencer`).
    acceptance_radius : float
        Waypoints: the robot moves on to the next waypoint once it is this close to the
        current one, m. Larger values cut corners earlier (the plan's margin should cover the
        cut); smaller ones make the unicycle slow down at every waypoint.
    speed : float or None
        Path: the target's speed along the path, m/s (``None``: the robot's own default,
        ``RobotKind.follower``).
    leash : float
        Path: the target waits while the robot is farther than this from it, m.
    """

    follow: FollowMode = "path"
    acceptance_radius: float = 1.0
    speed: float | None = None
    leash: float = 1.0

    def __post_init__(self) -> None:
        if self.follow not in FOLLOW_MODES:
            raise ConfigError(
                f"sequencer follow must be 'path' or 'waypoints', got {self.follow!r}"
            )
        FollowerConfig(speed=0.5 if self.speed is None else self.speed, leash=self.leash)
        if not (math.isfinite(self.acceptance_radius) and self.acceptance_radius > 0):
            raise ConfigError(
                f"sequencer acceptance_radius must be a positive number of m, "
                f"got {self.acceptance_radius}"
            )


def next_index(
    path: NDArray[np.float64], index: int, position: Sequence[float], acceptance_radius: float
) -> int:
    """The waypoint to track after ``index`` for a robot at ``position`` (a pure function).

    Advances past every waypoint, in order, that lies within ``acceptance_radius`` of the
    robot; never past the last one (the goal), never backwards.

    Parameters
    ----------
    path : ndarray, shape (n, dim)
        Waypoints, m; ``path[0]`` is the start.
    index : int
        Current waypoint index.
    position : sequence of float
        Robot position, m (its first ``dim`` coordinates are used).
    acceptance_radius : float
        m.
    """
    last = path.shape[0] - 1
    dim = path.shape[1]
    p = tuple(float(v) for v in position[:dim])
    while index < last and math.dist(p, path[index]) <= acceptance_radius:
        index += 1
    return index


class WaypointSequencer:
    """Hands out the waypoints of a path as the shared controller's goal, one at a time.

    A goal source for the closed loop (:class:`~navstack.sim.loop.Simulation`) (it also reports
    ``progress``, which the
    simulation records as ``goal_index`` every tick). Its one piece of memory, the current
    index, only moves forward; build a new sequencer for every run.

    Parameters
    ----------
    path : array_like, shape (n, dim)
        Waypoints from the start to the goal, m (``n >= 1``). The first waypoint handed out is
        ``path[1]`` (``path[0]`` is the start), the last is the goal: the run ends within the
        simulation's goal tolerance of it, not within the acceptance radius.
    config : SequencerConfig, optional
        Acceptance radius.
    """

    def __init__(
        self,
        path: NDArray[np.float64] | Sequence[Sequence[float]],
        config: SequencerConfig | None = None,
    ) -> None:
        arr = np.array(path, dtype=float)
        if arr.ndim != 2 or arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
            raise ConfigError(
                f"a sequencer needs a path of shape (n, dim) with n >= 1 finite waypoints, "
                f"got shape {arr.shape}"
            )
        arr.setflags(write=False)
        self.path = arr
        self.config = config or SequencerConfig()
        self._index: int = min(1, int(arr.shape[0]) - 1)

    @property
    def final_goal(self) -> tuple[float, ...]:
        """The last waypoint, m."""
        return tuple(float(v) for v in self.path[-1])

    @property
    def progress(self) -> int:
        """Index of the waypoint being tracked."""
        return self._index

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The waypoint to track for a robot at ``position`` (m) at time ``t`` (s)."""
        self._index = next_index(self.path, self._index, position, self.config.acceptance_radius)
        return tuple(float(v) for v in self.path[self._index])


def goal_source(
    path: NDArray[np.float64] | Sequence[Sequence[float]],
    config: SequencerConfig | None = None,
    *,
    follower: FollowerConfig | None = None,
) -> PathFollower | WaypointSequencer:
    """The goal source ``config`` names for a plan: a :class:`PathFollower` (the robot's
    ``follower`` settings, with ``config.speed`` and ``config.leash`` in place of its own) or a
    :class:`WaypointSequencer`."""
    cfg = config or SequencerConfig()
    if cfg.follow == "waypoints":
        return WaypointSequencer(path, cfg)
    base = follower or FollowerConfig()
    speed = cfg.speed if cfg.speed is not None else base.speed
    return PathFollower(path, replace(base, speed=speed, leash=cfg.leash))
