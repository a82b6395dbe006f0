"""The metrics every run reports, and the one summary line format."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True, kw_only=True)
class RunMetrics:
    """Per-run numbers of every robot (units: s, m); a robot may add its own in a subclass.

    Attributes
    ----------
    status : str
        :class:`~navstack.sim.status.ExitStatus` value.
    reached_goal : bool
        Whether the robot got within the goal tolerance.
    time_to_goal : float
        Time at which it did, s (NaN if it did not).
    duration : float
        Simulated time, s.
    path_length : float
        Length of the driven path, m.
    min_clearance : float
        Smallest distance from the robot centre to an obstacle surface over all ticks, m.
    min_clearance_minus_r : float
        ``min_clearance - r``, m: negative means the avoidance region was entered.
    switches : int
        Number of tracking -> avoidance transitions of ζ.
    fraction_unsafe : float
        Fraction of ticks with ζ = 1.
    ticks : int
        Number of control ticks.
    """

    status: str
    reached_goal: bool
    time_to_goal: float
    duration: float
    path_length: float
    min_clearance: float
    min_clearance_minus_r: float
    switches: int
    fraction_unsafe: float
    ticks: int

    def to_dict(self) -> dict[str, Any]:
        """The metrics as a plain dict (JSON-ready)."""
        return asdict(self)


def summary_line(label: str, m: RunMetrics, *, goal: str | None = None, extra: str = "") -> str:
    """The one summary line of a run: status, time to goal, path, clearance, switches.

    Parameters
    ----------
    label : str
        What the run was (law, layer, plant), right-aligned in 13 characters.
    m : RunMetrics
        Its metrics.
    goal : str, optional
        Replaces the time-to-goal text (e.g. a moving target's tracking error).
    extra : str
        Appended after the time unsafe (e.g. the rigid body's desired-flown gap).
    """
    if goal is None:
        goal = (
            f"goal t = {m.time_to_goal:.2f} s"
            if m.reached_goal and math.isfinite(m.time_to_goal)
            else f"goal not reached ({m.duration:.1f} s)"
        )
    return (
        f"{label:>13}: {m.status:<19} {goal}; path {m.path_length:.2f} m; "
        f"min clearance - r = {m.min_clearance_minus_r:+.4f} m; {m.switches} switch(es); "
        f"unsafe {100 * m.fraction_unsafe:.1f}% of the time{extra}"
    )
