"""Path following: a virtual target that moves along the plan's polyline.

The waypoint sequencer hands out the plan's vertices one by one and moves on within an
acceptance radius, so the robot drives the chords between the radii and cuts the plan's corners
(and, in 3-D, can accept a waypoint in a window from the wrong side of the wall). The
:class:`PathFollower` instead hands out a point that moves *along* the polyline: the virtual
target of the thesis's tracking problem (2.13), advancing at a set speed while the robot keeps
up with it (within a leash), waiting while it does not (the robot is avoiding, or slowed), and
jumping ahead when the robot's projection onto the path passes it. Progress is measured along
the path, so the robot follows the plan's segments and the margin the planner kept.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError

FollowMode = Literal["path", "waypoints"]
FOLLOW_MODES: tuple[FollowMode, ...] = ("path", "waypoints")
"""How a plan becomes goals: a target along the path, or the thesis's waypoints."""


@dataclass(frozen=True, kw_only=True)
class FollowerConfig:
    """How the virtual target moves along the path.

    Attributes
    ----------
    speed : float
        Speed of the target along the path while the robot keeps up, m/s.
    leash : float
        The target waits while the robot is farther than this from it, m.
    window : float
        How far ahead of the target, along the path, the robot's projection is searched, m
        (the target never jumps back, nor past this window: a path that doubles back on
        itself is followed in order).
    decel : float
        The target slows toward the goal so that it could stop there at this deceleration,
        m/s²: its speed is ``min(speed, sqrt(2 decel (L - s)))`` with ``L - s`` the path
        left (``inf``: no slowing; a robot with inertia needs it to stop at the goal).
    """

    speed: float = 0.5
    leash: float = 1.0
    window: float = 3.0
    decel: float = math.inf

    def __post_init__(self) -> None:
        for n in ("speed", "leash", "window", "decel"):
            v = getattr(self, n)
            ok = isinstance(v, int | float) and v > 0 and (math.isfinite(v) or n == "decel")
            if not ok:
                raise ConfigError(f"follower {n} must be a positive number, got {v!r}")


class PathFollower:
    """A goal source that moves a virtual target along a polyline (module docstring).

    Parameters
    ----------
    path : array_like, shape (n, dim)
        The plan's vertices from the start to the goal, m (``n >= 1``, finite).
    config : FollowerConfig, optional
        Speed, leash and search window.

    Notes
    -----
    Its memory (the target's arc length, the last call's time) only moves forward: build a new
    follower for every run. ``progress`` is the index of the vertex that ends the target's
    segment (recorded as the waypoint index); :meth:`distance_to_go` is what the stall rule
    measures (the path left after the target, plus the robot's distance to it).
    """

    def __init__(
        self,
        path: NDArray[np.float64] | Sequence[Sequence[float]],
        config: FollowerConfig | None = None,
    ) -> None:
        arr = np.array(path, dtype=float)
        if arr.ndim != 2 or arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
            raise ConfigError(
                f"a path follower needs a path of shape (n, dim) with n >= 1 finite vertices, "
                f"got shape {arr.shape}"
            )
        arr.setflags(write=False)
        self.path = arr
        self.config = config or FollowerConfig()
        seg = np.linalg.norm(np.diff(arr, axis=0), axis=1) if arr.shape[0] > 1 else np.zeros(0)
        self._cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = float(self._cum[-1])
        self._pts = [tuple(float(v) for v in row) for row in arr]
        self._cl = [float(c) for c in self._cum]
        self._dim = int(arr.shape[1])
        self._s = 0.0
        self._t: float | None = None
        self._target = self._pts[0]
        self._velocity: tuple[float, ...] = (0.0,) * self._dim

    @property
    def final_goal(self) -> tuple[float, ...]:
        """The last vertex, m."""
        return self._pts[-1]

    @property
    def arc(self) -> float:
        """The target's arc length along the path, m."""
        return self._s

    @property
    def progress(self) -> int:
        """Index of the vertex that ends the target's segment."""
        n = len(self._pts)
        if n == 1:
            return 0
        return min(max(bisect.bisect_right(self._cl, self._s), 1), n - 1)

    def _segment(self, s: float) -> int:
        """Index i of the segment [i, i + 1] holding arc length ``s``."""
        return min(max(bisect.bisect_right(self._cl, s) - 1, 0), len(self._pts) - 2)

    def _at(self, s: float) -> tuple[float, ...]:
        """The point at arc length ``s`` (clamped to the path), m."""
        pts = self._pts
        if len(pts) == 1 or s <= 0.0:
            return pts[0]
        if s >= self.length:
            return pts[-1]
        i = self._segment(s)
        span = self._cl[i + 1] - self._cl[i]
        f = (s - self._cl[i]) / span if span > 0 else 0.0
        a, b = pts[i], pts[i + 1]
        return tuple(x + f * (y - x) for x, y in zip(a, b, strict=True))

    def point(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` (m, clamped to the path), shape (dim,)."""
        return np.array(self._at(s), dtype=float)

    def project(self, position: Sequence[float], start: float, stop: float) -> float:
        """Arc length in ``[start, stop]`` (m) of the path point nearest ``position``."""
        pts, cl = self._pts, self._cl
        p = tuple(float(v) for v in position[: self._dim])
        best_s, best_d = start, math.inf
        if len(pts) == 1:
            return start
        for i in range(self._segment(start), len(pts) - 1):
            s0, s1 = cl[i], cl[i + 1]
            if s0 > stop:
                break
            a, b = pts[i], pts[i + 1]
            ab = [y - x for x, y in zip(a, b, strict=True)]
            den = sum(c * c for c in ab)
            f = sum((q - x) * c for q, x, c in zip(p, a, ab, strict=True)) / den if den else 0.0
            s = min(max(s0 + f * (s1 - s0), start, s0), stop, s1)
            d = math.dist(self._at(s), p)
            if d < best_d:
                best_s, best_d = s, d
        return best_s

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The target for a robot at ``position`` (m) at time ``t`` (s)."""
        cfg = self.config
        dt = 0.0 if self._t is None else max(t - self._t, 0.0)
        self._t = t
        s = self._s
        ahead = self.project(position, s, min(s + cfg.window, self.length))
        s = max(s, ahead)  # the robot passed the target: it jumps to the robot's projection
        here = tuple(float(v) for v in position[: self._dim])
        self._velocity = (0.0,) * self._dim
        if s < self.length and math.dist(self._at(s), here) <= cfg.leash:
            v = min(cfg.speed, math.sqrt(2.0 * cfg.decel * (self.length - s)))
            s = min(s + v * dt, self.length)
            if s < self.length:
                self._velocity = tuple(v * c for c in self._tangent(s))
        self._s = s
        self._target = self._at(s)
        return self._target

    def remaining(self) -> NDArray[np.float64]:
        """The path still ahead of the target: the target, then the vertices after it, shape
        (k, dim)."""
        i = bisect.bisect_right(self._cl, self._s)
        return np.vstack([self.point(self._s), self.path[i:]])

    def goal_velocity(self) -> tuple[float, ...]:
        """The target's velocity at the last call, m/s (zero while it waits or at the end)."""
        return self._velocity

    def _tangent(self, s: float) -> tuple[float, ...]:
        """The unit direction of the segment at arc length ``s``."""
        i = self._segment(s)
        a, b = self._pts[i], self._pts[i + 1]
        n = math.dist(a, b)
        return tuple((y - x) / n if n > 0 else 0.0 for x, y in zip(a, b, strict=True))

    def distance_to_go(self, position: Sequence[float]) -> float:
        """The path left after the target plus the robot's distance to it, m."""
        here = tuple(float(v) for v in position[: self._dim])
        return (self.length - self._s) + math.dist(self._target, here)
