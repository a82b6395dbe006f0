"""The per-tick record of a quad-rotor run and its metrics."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navstack.sim.metrics import RunMetrics, summary_line
from navstack.sim.status import ExitStatus, unsafe_intervals

Array = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class QuadRunMetrics(RunMetrics):
    """Per-run numbers of a quad-rotor run (units: s, m, m/s, m/s²): every robot's
    :class:`~navstack.sim.metrics.RunMetrics` and the quad-rotor's own.

    Attributes
    ----------
    status : str
        :class:`~navstack.sim.status.ExitStatus` value.
    reached_goal : bool
        Static goal: got within the goal tolerance. Moving target: ended within it.
    time_to_goal : float
        Static goal: first time within tolerance, s (NaN otherwise and for moving targets).
    duration : float
        Simulated time, s.
    path_length : float
        Length of the flown path, m.
    min_clearance : float
        Smallest distance from the flown body centre to an obstacle surface, m.
    min_clearance_minus_r : float
        ``min_clearance - r``, m (negative: the avoidance region was entered).
    switches : int
        Tracking -> avoidance transitions of ζ.
    time_unsafe : float
        Time with ζ = 1, s.
    fraction_unsafe : float
        Fraction of ticks with ζ = 1.
    peak_acceleration : float
        Largest ``max_i |u_i| / u_i,max`` over the run (1 = saturated).
    peak_speed : float
        Largest ``||v||``, m/s.
    peak_velocity_ratio : float
        Largest ``max_i |v_i| / v_i,max`` (NaN without a cut-off).
    tracking_error_rms, tracking_error_max : float
        ``||p - p_ref||`` over the run, m (the moving-target figure of merit).
    desired_gap_rms, desired_gap_max : float
        ``||p_desired - p_flown||``, m (0 for the translational model alone).
    ticks : int
        Control ticks.
    """

    time_unsafe: float
    peak_acceleration: float
    peak_speed: float
    peak_velocity_ratio: float
    tracking_error_rms: float
    tracking_error_max: float
    desired_gap_rms: float
    desired_gap_max: float


@dataclass(frozen=True, kw_only=True)
class QuadResult:
    """Everything a quad-rotor run recorded, one row per control tick.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time at the start of the tick, s.
    position, velocity : ndarray, shape (n, 3)
        Flown body centre and its velocity (the translational model itself when it is the
        plant), m and m/s.
    desired : ndarray, shape (n, 3)
        Where the translational model (whose state is handed to the inner loop) puts the body
        at this tick, m: with ``sense="model"`` its own open-loop state, with ``"flown"`` its
        one-tick prediction from the previous measured state (the translational plant: equal
        to ``position`` up to the disturbance over one tick).
    command : ndarray, shape (n, 3)
        Acceleration command u of the shared controller, m/s².
    zeta : ndarray of int8, shape (n,)
        0 tracking, 1 avoidance.
    margin : ndarray, shape (n,)
        Braking margin the switch tested (inf: nothing in range), m.
    p_n : ndarray, shape (n, 3)
        Worst obstacle point (NaN when none was searched), m.
    lyapunov : ndarray, shape (n,)
        V(ε) (5.7), m².
    error : ndarray, shape (n, 6)
        ε (5.4).
    reference : ndarray, shape (n, 3)
        Goal / moving target position, m.
    clearance : ndarray, shape (n,)
        True distance from the flown body centre to the nearest obstacle surface, m, at the
        tick instants, moving obstacles where they stand at each tick. Between ticks it can
        dip below the smaller end value by at most ``(|v| + s_o) dt / 2`` (|v| the body's
        speed, s_o the fastest obstacle's, ``World.max_speed``).
    status : ExitStatus
        How the run ended.
    reached_goal : bool
        See :class:`QuadRunMetrics`.
    time_to_goal : float
        s (NaN if not reached or a moving target).
    moving : bool
        Whether the reference moved.
    r, dt : float
        Avoidance radius (m) and tick (s).
    u_max : tuple of 3 float
        Acceleration limits, m/s².
    v_max : tuple of 3 float or None
        Velocity cut-off, m/s.
    plant : str
        ``"translational"`` or ``"rigid"``.
    goal_index : ndarray of int32, shape (n,)
        Index of the waypoint being tracked (-1 without a waypoint sequencer).
    numeric_tick : int or None
        Tick at which a NaN or infinity appeared (``NUMERIC_ERROR``), else ``None``.
    numeric_what : str
        What was not finite: ``"state"``, ``"goal"``, ``"detection"`` or ``"command"``.
    """

    t: Array
    position: Array
    velocity: Array
    desired: Array
    command: Array
    zeta: NDArray[np.int8]
    margin: Array
    p_n: Array
    lyapunov: Array
    error: Array
    reference: Array
    clearance: Array
    status: ExitStatus
    reached_goal: bool
    time_to_goal: float
    moving: bool
    r: float
    dt: float
    u_max: tuple[float, float, float]
    v_max: tuple[float, float, float] | None
    plant: str
    goal_index: NDArray[np.int32]
    numeric_tick: int | None = None
    numeric_what: str = ""

    @property
    def ticks(self) -> int:
        """Number of recorded ticks."""
        return int(self.t.shape[0])

    @property
    def switches(self) -> int:
        """Tracking -> avoidance transitions (a run starting unsafe counts one)."""
        z = self.zeta.astype(int)
        if not z.size:
            return 0
        return int(np.sum((z[1:] == 1) & (z[:-1] == 0))) + int(z[0] == 1)

    def unsafe_intervals(self) -> list[tuple[float, float]]:
        """Time intervals (s) with ζ = 1, as (start, end) pairs."""
        return unsafe_intervals(self.t, self.zeta, self.dt)

    def metrics(self) -> QuadRunMetrics:
        """The per-run metrics of this result."""
        n = self.ticks
        path = float(np.sum(np.linalg.norm(np.diff(self.position, axis=0), axis=1))) if n > 1 else 0
        min_c = float(np.min(self.clearance)) if n else math.inf
        z = self.zeta.astype(int)
        err = np.linalg.norm(self.position - self.reference, axis=1) if n else np.zeros(1)
        gap = np.linalg.norm(self.desired - self.position, axis=1) if n else np.zeros(1)
        u_max = np.asarray(self.u_max)
        peak_a = float(np.max(np.abs(self.command) / u_max)) if n else 0.0
        speed = np.linalg.norm(self.velocity, axis=1) if n else np.zeros(1)
        if self.v_max is not None and n:
            peak_v = float(np.max(np.abs(self.velocity) / np.asarray(self.v_max)))
        else:
            peak_v = math.nan
        return QuadRunMetrics(
            status=self.status.value,
            reached_goal=self.reached_goal,
            time_to_goal=self.time_to_goal,
            duration=float(self.t[-1] + self.dt) if n else 0.0,
            path_length=path,
            min_clearance=min_c,
            min_clearance_minus_r=min_c - self.r,
            switches=self.switches,
            time_unsafe=float(np.sum(z)) * self.dt,
            fraction_unsafe=float(np.mean(z)) if n else 0.0,
            peak_acceleration=peak_a,
            peak_speed=float(np.max(speed)),
            peak_velocity_ratio=peak_v,
            tracking_error_rms=float(np.sqrt(np.mean(err**2))),
            tracking_error_max=float(np.max(err)),
            desired_gap_rms=float(np.sqrt(np.mean(gap**2))),
            desired_gap_max=float(np.max(gap)),
            ticks=n,
        )

    def to_columns(self) -> dict[str, NDArray[Any]]:
        """Per-tick columns by name (``t``, ``x``, ``y``, ``z``, ``vx``, ..., ``zeta``, ``V``)."""
        cols: dict[str, NDArray[Any]] = {"t": self.t}
        for k, axis in enumerate("xyz"):
            cols[axis] = self.position[:, k]
        for k, axis in enumerate("xyz"):
            cols[f"v{axis}"] = self.velocity[:, k]
        for k, axis in enumerate("xyz"):
            cols[f"u{axis}"] = self.command[:, k]
        for k, axis in enumerate("xyz"):
            cols[f"desired_{axis}"] = self.desired[:, k]
        for k, axis in enumerate("xyz"):
            cols[f"ref_{axis}"] = self.reference[:, k]
        cols["zeta"] = self.zeta
        cols["margin"] = self.margin
        for k, axis in enumerate("xyz"):
            cols[f"pn_{axis}"] = self.p_n[:, k]
        cols["V"] = self.lyapunov
        for k, name in enumerate(("eps_x", "eps_y", "eps_z", "deps_x", "deps_y", "deps_z")):
            cols[name] = self.error[:, k]
        cols["clearance"] = self.clearance
        cols["goal_index"] = self.goal_index
        return cols

    def to_pandas(self) -> Any:
        """The per-tick columns as a ``pandas.DataFrame`` (needs pandas installed)."""
        import pandas as pd  # optional dependency

        return pd.DataFrame(self.to_columns())

    def summary(self, label: str) -> str:
        """One line: status, time to goal (a moving target: the tracking error), path,
        clearance, switches, time unsafe (the rigid body: the largest desired-flown gap)."""
        m = self.metrics()
        goal = (
            f"tracking error rms {m.tracking_error_rms:.3f} m, max {m.tracking_error_max:.3f} m"
            if self.moving
            else None
        )
        gap = f"; desired-flown gap max {100 * m.desired_gap_max:.1f} cm"
        extra = gap if self.plant == "rigid" else ""
        return summary_line(label, m, goal=goal, extra=extra)
