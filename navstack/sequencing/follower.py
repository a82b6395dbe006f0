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
from navstack.kernels.jit import kernel
from navstack.kernels.scalar import dist_rows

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


@kernel
def _segment(cum: NDArray[np.float64], s: float) -> int:
    """Index i of the segment [i, i + 1] holding arc length ``s`` (``n >= 2`` vertices)."""
    i = int(np.searchsorted(cum, s, side="right")) - 1
    return min(max(i, 0), int(cum.shape[0]) - 2)


@kernel
def path_point(
    pts: NDArray[np.float64], cum: NDArray[np.float64], s: float, out: NDArray[np.float64]
) -> None:
    """Write the point at arc length ``s`` (m, clamped to the path) into ``out[:dim]``.

    Parameters
    ----------
    pts : ndarray, shape (n, dim)
        The path's vertices, m.
    cum : ndarray, shape (n,)
        Arc length at each vertex, m (``cum[0] = 0``).
    s : float
        Arc length, m.
    out : ndarray, shape (>= dim,)
        Where the point goes, m.
    """
    n, dim = pts.shape
    if n == 1 or s <= 0.0:
        out[:dim] = pts[0]
        return
    if s >= cum[n - 1]:
        out[:dim] = pts[n - 1]
        return
    i = _segment(cum, s)
    span = cum[i + 1] - cum[i]
    f = (s - cum[i]) / span if span > 0 else 0.0
    for j in range(dim):
        out[j] = pts[i, j] + f * (pts[i + 1, j] - pts[i, j])


@kernel
def path_project(
    pts: NDArray[np.float64],
    cum: NDArray[np.float64],
    p: NDArray[np.float64],
    start: float,
    stop: float,
) -> float:
    """Arc length in ``[start, stop]`` (m) of the path point nearest ``p`` (m, shape (dim,))."""
    n, dim = pts.shape
    best_s, best_d = start, math.inf
    if n == 1:
        return start
    at = np.empty(dim)
    for i in range(_segment(cum, start), n - 1):
        s0, s1 = cum[i], cum[i + 1]
        if s0 > stop:
            break
        den = 0.0
        num = 0.0
        for j in range(dim):
            c = pts[i + 1, j] - pts[i, j]
            den += c * c
            num += (p[j] - pts[i, j]) * c
        f = num / den if den else 0.0
        s = min(max(s0 + f * (s1 - s0), start, s0), stop, s1)
        path_point(pts, cum, s, at)
        d = dist_rows(at, p, dim)
        if d < best_d:
            best_s, best_d = s, d
    return best_s


@kernel
def follow_step(
    pts: NDArray[np.float64],
    cum: NDArray[np.float64],
    speed: float,
    leash: float,
    window: float,
    decel: float,
    state: NDArray[np.float64],
    t: float,
    p: NDArray[np.float64],
) -> None:
    """Move the virtual target for a robot at ``p`` (m) at time ``t`` (s) (module docstring).

    ``state`` (updated in place) is ``[s, t_prev, target (dim), velocity (dim)]``: the target's
    arc length (m), the last call's time (s; NaN before the first call), the target (m) and its
    velocity (m/s).
    """
    n, dim = pts.shape
    length = cum[n - 1]
    dt = 0.0 if math.isnan(state[1]) else max(t - state[1], 0.0)
    state[1] = t
    s = state[0]
    ahead = path_project(pts, cum, p, s, min(s + window, length))
    s = max(s, ahead)  # the robot passed the target: it jumps to the robot's projection
    vel = state[2 + dim : 2 + 2 * dim]
    vel[:] = 0.0
    if s < length:
        here = state[2 : 2 + dim]
        path_point(pts, cum, s, here)
        if dist_rows(here, p, dim) <= leash:
            v = min(speed, math.sqrt(2.0 * decel * (length - s)))
            s = min(s + v * dt, length)
            if s < length:
                i = _segment(cum, s)
                seg = dist_rows(pts[i + 1], pts[i], dim)
                for j in range(dim):
                    vel[j] = v * ((pts[i + 1, j] - pts[i, j]) / seg if seg > 0 else 0.0)
    state[0] = s
    path_point(pts, cum, s, state[2 : 2 + dim])


@kernel
def follow_progress(cum: NDArray[np.float64], s: float) -> int:
    """Index of the vertex that ends the segment holding arc length ``s``."""
    n = int(cum.shape[0])
    if n == 1:
        return 0
    return min(max(int(np.searchsorted(cum, s, side="right")), 1), n - 1)


@kernel
def follow_to_go(
    cum: NDArray[np.float64], state: NDArray[np.float64], p: NDArray[np.float64]
) -> float:
    """The path left after the target plus the robot's distance to it, m."""
    dim = p.shape[0]
    left = float(cum[cum.shape[0] - 1] - state[0])
    return left + dist_rows(state[2 : 2 + dim], p, dim)


class PathFollower:
    """A goal source that moves a virtual target along a polyline (module docstring).

    Its arithmetic is the kernels above (:func:`follow_step` and the rest), which the
    unicycle's compiled loop calls too.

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
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        """Arc length at each vertex, m, shape (n,)."""
        self.length = float(self.cum[-1])
        self._dim = int(arr.shape[1])
        self._pts = np.ascontiguousarray(arr)
        self.state = np.full(2 + 2 * self._dim, 0.0)
        """``[s, t_prev, target (dim), velocity (dim)]`` (see :func:`follow_step`)."""
        self.state[1] = math.nan
        self.state[2 : 2 + self._dim] = arr[0]
        self._p = np.empty(self._dim)

    @property
    def vertices(self) -> NDArray[np.float64]:
        """The path's vertices as the kernels read them, m, shape (n, dim)."""
        return self._pts

    @property
    def final_goal(self) -> tuple[float, ...]:
        """The last vertex, m."""
        return tuple(float(v) for v in self.path[-1])

    @property
    def arc(self) -> float:
        """The target's arc length along the path, m."""
        return float(self.state[0])

    @property
    def progress(self) -> int:
        """Index of the vertex that ends the target's segment."""
        return int(follow_progress(self.cum, float(self.state[0])))

    def point(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` (m, clamped to the path), shape (dim,)."""
        out = np.empty(self._dim)
        path_point(self._pts, self.cum, float(s), out)
        return out

    def _here(self, position: Sequence[float]) -> NDArray[np.float64]:
        p = self._p
        for j in range(self._dim):
            p[j] = position[j]
        return p

    def project(self, position: Sequence[float], start: float, stop: float) -> float:
        """Arc length in ``[start, stop]`` (m) of the path point nearest ``position``."""
        return float(
            path_project(self._pts, self.cum, self._here(position), float(start), float(stop))
        )

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The target for a robot at ``position`` (m) at time ``t`` (s)."""
        cfg = self.config
        follow_step(
            self._pts, self.cum, cfg.speed, cfg.leash, cfg.window, cfg.decel, self.state,
            float(t), self._here(position),
        )  # fmt: skip
        return tuple(self.state[2 : 2 + self._dim].tolist())

    def remaining(self) -> NDArray[np.float64]:
        """The path still ahead of the target: the target, then the vertices after it, shape
        (k, dim)."""
        s = float(self.state[0])
        i = int(np.searchsorted(self.cum, s, side="right"))
        return np.vstack([self.point(s), self.path[i:]])

    def goal_velocity(self) -> tuple[float, ...]:
        """The target's velocity at the last call, m/s (zero while it waits or at the end)."""
        return tuple(self.state[2 + self._dim :].tolist())

    def distance_to_go(self, position: Sequence[float]) -> float:
        """The path left after the target plus the robot's distance to it, m."""
        return float(follow_to_go(self.cum, self.state, self._here(position)))
