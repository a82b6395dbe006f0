"""The per-tick record of a unicycle run and its metrics."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared import ControlInfo
from navstack.sim.metrics import RunMetrics, summary_line
from navstack.sim.status import ExitStatus, unsafe_intervals

_MODES = ("tracking", "avoidance", "blocked")


@dataclass(frozen=True, kw_only=True)
class SimResult:
    """Everything a run recorded, one row per control tick.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time, s.
    state : ndarray, shape (n, 3)
        Pose (x m, y m, θ rad) at the start of the tick.
    command : ndarray, shape (n, 2)
        Command (ν m/s, ω rad/s) sent during the tick (after the guard).
    v_nominal : ndarray, shape (n,)
        Forward speed from the law before the guard, m/s.
    zeta : ndarray of int8, shape (n,)
        Switch signal: 0 tracking, 1 avoidance.
    mode : ndarray of int8, shape (n,)
        Index into ``("tracking", "avoidance", "blocked")``.
    lyapunov : ndarray, shape (n,)
        V(ε) of (2.17), m².
    error : ndarray, shape (n, 3)
        ε of (2.11).
    clearance : ndarray, shape (n,)
        True distance from the robot centre to the nearest obstacle surface, m, at the tick
        instants, with moving obstacles where they stand at each tick. Between ticks the
        distance is 1-Lipschitz in the relative displacement, so over a tick it can dip below
        the smaller of its two end values by at most ``(ν_max + δ̄ + s_o) dt / 2``, with ``s_o``
        the fastest obstacle's speed (``World.max_speed``): 1.5 cm for ν_max = 1.5 m/s,
        s_o = 1.5 m/s at dt = 0.01 s. Static maps have the same bound with ``s_o = 0``.
    goal_distance : ndarray, shape (n,)
        Distance to the final goal, m (NaN when the run has no destination).
    goal : ndarray, shape (n, 2)
        Goal the controller was given, m.
    goal_index : ndarray of int32, shape (n,)
        Index of the waypoint being tracked when the goal came from a sequencer (see
        :class:`~navstack.sim.loop.ProgressSource`), else -1.
    waypoint_distance : ndarray, shape (n,)
        Distance from the robot to the goal it was given this tick, m.
    target : ndarray, shape (n, 2)
        Virtual target p_d (2.10), m.
    status : ExitStatus
        How the run ended.
    reached_goal : bool
        Whether the goal tolerance was met (also true for a violation run that got there).
    r : float
        Avoidance radius, m.
    dt : float
        Tick period, s.
    numeric_tick : int or None
        With ``NUMERIC_ERROR``: index of the tick at which the non-finite value appeared
        (that tick is not recorded, so it equals ``ticks``); ``None`` otherwise.
    numeric_what : str
        With ``NUMERIC_ERROR``: ``"state"``, ``"goal"``, ``"detection"`` or ``"command"``.
    """

    t: NDArray[np.float64]
    state: NDArray[np.float64]
    command: NDArray[np.float64]
    v_nominal: NDArray[np.float64]
    zeta: NDArray[np.int8]
    mode: NDArray[np.int8]
    lyapunov: NDArray[np.float64]
    error: NDArray[np.float64]
    clearance: NDArray[np.float64]
    goal_distance: NDArray[np.float64]
    goal: NDArray[np.float64]
    goal_index: NDArray[np.int32]
    waypoint_distance: NDArray[np.float64]
    target: NDArray[np.float64]
    status: ExitStatus
    reached_goal: bool
    r: float
    dt: float
    numeric_tick: int | None = None
    numeric_what: str = ""

    @staticmethod
    def allocate(n: int, *, r: float, dt: float) -> _Recorder:
        """A recorder for up to ``n`` ticks (used by
        :class:`~navstack.robots.unicycle.loop.UnicycleLoop`)."""
        return _Recorder(n, r, dt)

    @property
    def ticks(self) -> int:
        """Number of recorded ticks."""
        return int(self.t.shape[0])

    def metrics(self) -> RunMetrics:
        """The per-run metrics of this result."""
        xy = self.state[:, :2]
        path = float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))) if self.ticks > 1 else 0.0
        z = self.zeta.astype(int)
        switches = int(np.sum((z[1:] == 1) & (z[:-1] == 0))) + int(z[0] == 1) if z.size else 0
        min_c = float(np.min(self.clearance)) if self.ticks else math.inf
        duration = float(self.t[-1]) if self.ticks else 0.0
        return RunMetrics(
            status=self.status.value,
            reached_goal=self.reached_goal,
            time_to_goal=duration if self.reached_goal else math.nan,
            duration=duration,
            path_length=path,
            min_clearance=min_c,
            min_clearance_minus_r=min_c - self.r,
            switches=switches,
            fraction_unsafe=float(np.mean(z)) if z.size else 0.0,
            ticks=self.ticks,
        )

    def unsafe_intervals(self) -> list[tuple[float, float]]:
        """Time intervals (s) with ζ = 1, as (start, end) pairs."""
        return unsafe_intervals(self.t, self.zeta, self.dt)

    def to_columns(self) -> dict[str, NDArray[Any]]:
        """Per-tick columns by name (``x``, ``y``, ``theta``, ``v``, ``omega``, ...)."""
        return {
            "t": self.t,
            "x": self.state[:, 0],
            "y": self.state[:, 1],
            "theta": self.state[:, 2],
            "v": self.command[:, 0],
            "omega": self.command[:, 1],
            "v_nominal": self.v_nominal,
            "zeta": self.zeta,
            "mode": np.array([_MODES[m] for m in self.mode]),
            "V": self.lyapunov,
            "eps_x": self.error[:, 0],
            "eps_y": self.error[:, 1],
            "eps_theta": self.error[:, 2],
            "clearance": self.clearance,
            "goal_distance": self.goal_distance,
            "goal_x": self.goal[:, 0],
            "goal_y": self.goal[:, 1],
            "goal_index": self.goal_index,
            "waypoint_distance": self.waypoint_distance,
            "target_x": self.target[:, 0],
            "target_y": self.target[:, 1],
        }

    def to_pandas(self) -> Any:
        """The per-tick columns as a ``pandas.DataFrame`` (needs pandas installed)."""
        import pandas as pd  # optional dependency

        return pd.DataFrame(self.to_columns())

    def summary(self, label: str) -> str:
        """One line: status, time to goal, path, clearance, switches, time unsafe."""
        return summary_line(label, self.metrics())


class _Recorder:
    """Preallocated per-tick arrays, filled by the loop and frozen into a :class:`SimResult`."""

    def __init__(self, n: int, r: float, dt: float) -> None:
        self.r, self.dt = r, dt
        self.t = np.zeros(n)
        self.state = np.zeros((n, 3))
        self.command = np.zeros((n, 2))
        self.v_nominal = np.zeros(n)
        self.zeta = np.zeros(n, dtype=np.int8)
        self.mode = np.zeros(n, dtype=np.int8)
        self.lyapunov = np.zeros(n)
        self.error = np.zeros((n, 3))
        self.clearance = np.zeros(n)
        self.goal_distance = np.zeros(n)
        self.goal = np.zeros((n, 2))
        self.goal_index = np.full(n, -1, dtype=np.int32)
        self.waypoint_distance = np.zeros(n)
        self.target = np.zeros((n, 2))

    def record(
        self,
        k: int,
        t: float,
        state: UnicycleState,
        cmd: UnicycleCommand,
        info: ControlInfo,
        clearance: float,
        goal_distance: float,
        goal: tuple[float, ...],
        goal_index: int = -1,
    ) -> None:
        self.t[k] = t
        self.state[k] = state
        self.command[k] = cmd
        self.v_nominal[k] = info.v_nominal
        self.zeta[k] = info.zeta
        self.mode[k] = _MODES.index(info.mode)
        self.lyapunov[k] = info.lyapunov
        self.error[k] = info.error
        self.clearance[k] = clearance
        self.goal_distance[k] = goal_distance
        self.goal[k] = goal[:2]
        self.goal_index[k] = goal_index
        self.waypoint_distance[k] = math.dist(state[:2], goal[:2])
        self.target[k] = info.target

    def finish(
        self,
        n: int,
        status: ExitStatus,
        *,
        reached_goal: bool,
        numeric_tick: int | None = None,
        numeric_what: str = "",
    ) -> SimResult:
        return SimResult(
            t=self.t[:n].copy(),
            state=self.state[:n].copy(),
            command=self.command[:n].copy(),
            v_nominal=self.v_nominal[:n].copy(),
            zeta=self.zeta[:n].copy(),
            mode=self.mode[:n].copy(),
            lyapunov=self.lyapunov[:n].copy(),
            error=self.error[:n].copy(),
            clearance=self.clearance[:n].copy(),
            goal_distance=self.goal_distance[:n].copy(),
            goal=self.goal[:n].copy(),
            goal_index=self.goal_index[:n].copy(),
            waypoint_distance=self.waypoint_distance[:n].copy(),
            target=self.target[:n].copy(),
            status=status,
            reached_goal=reached_goal,
            r=self.r,
            dt=self.dt,
            numeric_tick=numeric_tick,
            numeric_what=numeric_what,
        )
