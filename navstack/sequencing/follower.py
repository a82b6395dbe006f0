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

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError

FollowMode = Literal["path", "waypoints"]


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
        self._s = 0.0
        self._t: float | None = None
        self._velocity = np.zeros(arr.shape[1])

    @property
    def final_goal(self) -> tuple[float, ...]:
        """The last vertex, m."""
        return tuple(float(v) for v in self.path[-1])

    @property
    def arc(self) -> float:
        """The target's arc length along the path, m."""
        return self._s

    @property
    def progress(self) -> int:
        """Index of the vertex that ends the target's segment."""
        if self.path.shape[0] == 1:
            return 0
        i = int(np.searchsorted(self._cum, self._s, side="right"))
        return min(max(i, 1), int(self.path.shape[0]) - 1)

    def point(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` (m, clamped to the path), shape (dim,)."""
        if self.path.shape[0] == 1 or s <= 0.0:
            return np.array(self.path[0], dtype=float)
        if s >= self.length:
            return np.array(self.path[-1], dtype=float)
        i = int(np.searchsorted(self._cum, s, side="right")) - 1
        i = min(i, self.path.shape[0] - 2)
        span = self._cum[i + 1] - self._cum[i]
        f = (s - self._cum[i]) / span if span > 0 else 0.0
        return np.asarray(self.path[i] + f * (self.path[i + 1] - self.path[i]), dtype=float)

    def project(self, position: Sequence[float], start: float, stop: float) -> float:
        """Arc length in ``[start, stop]`` (m) of the path point nearest ``position``."""
        p = np.asarray(position[: self.path.shape[1]], dtype=float)
        best_s, best_d = start, math.inf
        n = self.path.shape[0]
        i0 = max(int(np.searchsorted(self._cum, start, side="right")) - 1, 0)
        for i in range(i0, n - 1):
            s0, s1 = float(self._cum[i]), float(self._cum[i + 1])
            if s0 > stop:
                break
            a, b = self.path[i], self.path[i + 1]
            ab = b - a
            den = float(ab @ ab)
            f = float((p - a) @ ab) / den if den > 0 else 0.0
            s = min(max(s0 + f * (s1 - s0), start, s0), stop, s1)
            d = float(np.linalg.norm(self.point(s) - p))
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
        here = np.asarray(position[: self.path.shape[1]], dtype=float)
        self._velocity = np.zeros(self.path.shape[1])
        if float(np.linalg.norm(self.point(s) - here)) <= cfg.leash and s < self.length:
            v = min(cfg.speed, math.sqrt(2.0 * cfg.decel * (self.length - s)))
            s = min(s + v * dt, self.length)
            if s < self.length:
                self._velocity = v * self._tangent(s)
        self._s = s
        return tuple(float(v) for v in self.point(s))

    def remaining(self) -> NDArray[np.float64]:
        """The path still ahead of the target: the target, then the vertices after it, shape
        (k, dim)."""
        i = int(np.searchsorted(self._cum, self._s, side="right"))
        return np.vstack([self.point(self._s), self.path[i:]])

    def goal_velocity(self) -> tuple[float, ...]:
        """The target's velocity at the last call, m/s (zero while it waits or at the end)."""
        return tuple(float(v) for v in self._velocity)

    def _tangent(self, s: float) -> NDArray[np.float64]:
        """The unit direction of the segment at arc length ``s``."""
        i = int(np.searchsorted(self._cum, s, side="right")) - 1
        i = min(max(i, 0), self.path.shape[0] - 2)
        d = self.path[i + 1] - self.path[i]
        n = float(np.linalg.norm(d))
        return np.asarray(d / n if n > 0 else d, dtype=float)

    def distance_to_go(self, position: Sequence[float]) -> float:
        """The path left after the target plus the robot's distance to it, m."""
        here = np.asarray(position[: self.path.shape[1]], dtype=float)
        return (self.length - self._s) + float(np.linalg.norm(self.point(self._s) - here))
