"""Exit statuses of every run, and the unsafe intervals of a switch signal."""

from __future__ import annotations

import enum

import numpy as np
from numpy.typing import NDArray


def unsafe_intervals(
    t: NDArray[np.float64], zeta: NDArray[np.int8], dt: float
) -> list[tuple[float, float]]:
    """Time intervals (s) with ζ = 1, as (start, end) pairs; a stretch still open at the last
    tick ends one period ``dt`` after it.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Tick times, s.
    zeta : ndarray, shape (n,)
        Switch signal per tick.
    dt : float
        Tick period, s.
    """
    out: list[tuple[float, float]] = []
    start: float | None = None
    for k in range(int(t.shape[0])):
        if zeta[k] and start is None:
            start = float(t[k])
        elif not zeta[k] and start is not None:
            out.append((start, float(t[k])))
            start = None
    if start is not None:
        out.append((start, float(t[-1]) + dt))
    return out


class ExitStatus(enum.Enum):
    """How a run ended."""

    REACHED_GOAL = "reached_goal"
    """Within the goal tolerance of the final goal, never inside the avoidance region."""
    COLLISION = "collision"
    """The robot centre touched an obstacle (clearance <= 0); the run stops there."""
    AVOIDANCE_VIOLATION = "avoidance_violation"
    """Clearance fell below r (less the tolerance) at some tick; see ``reached_goal``."""
    STALLED = "stalled"
    """No progress toward the goal over the stall window (e.g. trapped in a local minimum)."""
    TIMEOUT = "timeout"
    """The time limit passed first."""
    ENDED = "ended"
    """A run without a destination (tele-operation) ran to its end, never inside the
    avoidance region."""
    PLANNER_FAILED = "planner_failed"
    """The global planner found no exact path; nothing was executed."""
    NUMERIC_ERROR = "numeric_error"
    """A NaN or infinite value appeared in the state, the goal, a detection or the command;
    the run stopped at that tick (``SimResult.numeric_tick``, ``SimResult.numeric_what``)."""
    OUT_OF_BOUNDS = "out_of_bounds"
    """The robot centre left the map's bounds (they constrain execution as well as the
    planner); the run stops there."""

    @property
    def exit_code(self) -> int:
        """Process exit code for the CLI: 0 for ``REACHED_GOAL`` and ``ENDED``; 3 timeout,
        4 stalled, 5 collision or avoidance-region violation, 6 planner failure, 7 numeric
        error, 9 out of the map's bounds."""
        codes = {
            "reached_goal": 0,
            "ended": 0,
            "timeout": 3,
            "stalled": 4,
            "planner_failed": 6,
            "numeric_error": 7,
            "out_of_bounds": 9,
        }
        return codes.get(self.value, 5)
