"""The loop's stall rule as a kernel (the Python loop and the compiled unicycle loop both run it).

The run ends with ``STALLED`` when the best distance to go has not improved by
``stall_progress`` m over the last ``stall_window`` s (``n`` ticks); a new waypoint index starts
the measure afresh. The best distances of the last ``n + 1`` ticks are kept in a ring buffer.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navstack.kernels.jit import kernel


@kernel
def stall_rule(
    ring: NDArray[np.float64],
    count: int,
    best: float,
    stall_index: int,
    index: int,
    distance: float,
    n: int,
    progress: float,
) -> tuple[bool, int, float, int]:
    """One tick of the stall rule.

    Parameters
    ----------
    ring : ndarray, shape (n + 1,)
        The best distance of the last ``n + 1`` ticks (updated in place), m.
    count : int
        Ticks measured since the last reset.
    best : float
        Best distance so far since the last reset, m (``inf`` after a reset).
    stall_index : int
        Waypoint index the measure belongs to.
    index : int
        This tick's waypoint index.
    distance : float
        This tick's distance to go, m.
    n : int
        Ticks in the stall window (>= 1).
    progress : float
        Improvement needed over the window, m.

    Returns
    -------
    stalled : bool
        Whether the rule ends the run.
    count, best, stall_index
        The measure's new state.
    """
    if index != stall_index:  # a new waypoint: progress is measured afresh
        stall_index, best, count = index, math.inf, 0
    best = min(best, distance)
    ring[count % (n + 1)] = best
    count += 1
    # the best distance n ticks ago sits in the slot the next tick overwrites
    stalled = count > n and ring[count % (n + 1)] - best < progress
    return stalled, count, best, stall_index
