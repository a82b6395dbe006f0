"""Pure statistics of Monte Carlo trials: the Wilson interval and the per-group numbers that
the report writers and the figures (:mod:`navstack.viz`) share. No file output, no plotting."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]

VIOLATION_TOLERANCE = 1e-3
"""Clearance below ``r - tolerance`` counts as entering the avoidance region, m (the
simulator's default ``violation_tolerance``)."""

Z95 = 1.959963984540054
"""The standard normal quantile of 0.975."""


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % by default).

    Parameters
    ----------
    successes, n : int
        Successes and trials (``0 <= successes <= n``).
    z : float
        Normal quantile of the confidence level.

    Returns
    -------
    (float, float)
        Lower and upper bounds; ``(nan, nan)`` when ``n == 0``.
    """
    if n == 0:
        return math.nan, math.nan
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in [0, {n}], got {successes}")
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


NO_TRIALS = "no trials"
"""What a count cell says for a group in which no trial ran (every one raised): a count of 0
there would read as a result."""


@dataclass(frozen=True, kw_only=True)
class GroupStats:
    """The numbers of one group of trials.

    Attributes
    ----------
    spec, kind, scenario, law, planner : str
        What the group ran.
    within : bool
        Whether its trials ran within the thesis's assumptions.
    reasons : tuple of str
        Distinct reasons its trials are outside them (empty when ``within``).
    n : int
        Trials (errors included).
    errors : int
        Trials that raised.
    statuses : dict of str to int
        Trials per exit status (``error`` included).
    successes : int
        Trials that reached the goal (status ``reached_goal``).
    success_low, success_high : float
        Wilson 95 % interval of the success rate over the trials that did not raise.
    collisions : int
        Trials with status ``collision``.
    violations : int
        Trials that entered an avoidance region (status ``avoidance_violation`` or
        ``collision``, or min clearance minus r below -:data:`VIOLATION_TOLERANCE`).
    worst_clearance_minus_r : float
        Smallest min clearance minus r over the group, m (NaN if no trial has one).
    worst_trial : int
        Index of the trial with that clearance (-1 if none).
    violating : tuple of dict
        Index, seeds and clearance of every violating trial.
    samples : dict of str to ndarray
        Per-metric samples: ``min_clearance_minus_r`` (every trial that ran), ``time_to_goal``
        and ``path_length`` (successful trials), ``switches``, ``planning_time`` (s),
        ``compute_time_per_tick`` (s).
    """

    spec: str
    kind: str
    scenario: str
    law: str
    planner: str
    within: bool
    reasons: tuple[str, ...]
    n: int
    errors: int
    statuses: dict[str, int]
    successes: int
    success_low: float
    success_high: float
    collisions: int
    violations: int
    worst_clearance_minus_r: float
    worst_trial: int
    violating: tuple[dict[str, Any], ...]
    samples: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    @property
    def ran(self) -> int:
        """Trials that did not raise."""
        return self.n - self.errors

    @property
    def success_rate(self) -> float:
        """Successes over the trials that did not raise (NaN if none)."""
        return self.successes / self.ran if self.ran else math.nan

    @property
    def label(self) -> str:
        """``scenario / law / planner`` plus an ``(outside)`` mark."""
        base = f"{self.scenario} / {self.law} / {self.planner}"
        return base if self.within else f"{base} (outside)"


@dataclass(frozen=True, kw_only=True)
class FaultStats:
    """One fault and size in one combination.

    Attributes
    ----------
    spec, scenario, law, planner : str
        What the trials ran.
    fault : str
        The fault's name (``"none"`` for the unfaulted trials; several joined by ``+``).
    size : float
        Its size (the first switch's value; 0 for ``"none"``).
    label : str
        The full label, e.g. ``"dropout=10"``.
    n : int
        Trials that ran (errors excluded).
    errors : int
        Trials that raised.
    violations : int
        Trials that entered the avoidance region (collisions included).
    violation_low, violation_high : float
        Wilson 95 % interval of the violation rate.
    collisions : int
        Trials that collided.
    worst_clearance_minus_r : float
        Smallest min clearance minus r, m (NaN if none).
    successes : int
        Trials that reached the goal.
    success_low, success_high : float
        Wilson 95 % interval of the success rate.
    """

    spec: str
    scenario: str
    law: str
    planner: str
    fault: str
    size: float
    label: str
    n: int
    errors: int
    violations: int
    violation_low: float
    violation_high: float
    collisions: int
    worst_clearance_minus_r: float
    successes: int
    success_low: float
    success_high: float

    @property
    def violation_rate(self) -> float:
        """Violations over the trials that ran (NaN if none)."""
        return self.violations / self.n if self.n else math.nan

    @property
    def success_rate(self) -> float:
        """Successes over the trials that ran (NaN if none)."""
        return self.successes / self.n if self.n else math.nan


@dataclass(frozen=True, kw_only=True)
class LayerStats:
    """The numbers of one scenario and layer.

    Attributes
    ----------
    robot, spec, scenario, layer, planner : str
        What the trials ran (``robot`` is ``unicycle`` or ``quad``).
    within : bool
        Whether they ran within the kind's assumptions.
    planned : int
        Trials the spec plans for the cell.
    n, errors, successes, collisions, violations : int
        Stored trials, those that raised, reached the goal, collided, entered a region.
    success_low, success_high : float
        Wilson 95 % interval of the success rate (over the trials that did not raise).
    statuses : dict of str to int
        Trials per exit status.
    samples : dict of str to ndarray
        ``clearance`` (min clearance - r, m, every trial that ran), ``time_to_goal`` (s),
        ``path_ratio`` (successful trials), ``intervened`` (fraction of ticks),
        ``compute_per_tick`` (s).
    """

    robot: str
    spec: str
    scenario: str
    layer: str
    planner: str
    within: bool
    planned: int
    n: int
    errors: int
    successes: int
    success_low: float
    success_high: float
    collisions: int
    violations: int
    statuses: dict[str, int]
    samples: dict[str, F64] = field(default_factory=dict)

    @property
    def ran(self) -> int:
        """Trials that did not raise."""
        return self.n - self.errors

    @property
    def success_rate(self) -> float:
        """Successes over the trials that ran (NaN if none)."""
        return self.successes / self.ran if self.ran else math.nan

    @property
    def label(self) -> str:
        """``scenario / layer`` (plus ``(outside)`` outside the assumptions)."""
        base = f"{self.scenario} / {self.layer}"
        return base if self.within else f"{base} (outside)"


def row_clearance(row: Mapping[str, Any]) -> float | None:
    """A trial row's min clearance minus r, m; ``-inf`` when it was not finite; ``None`` when
    the trial measured none (nothing was executed).

    SQLite stores a NaN as NULL, so a NULL column is looked up in the row's ``metrics`` JSON,
    which keeps NaN and inf: a clearance the trial measured but that is not a finite number is
    never counted as safe.
    """
    m = row.get("min_clearance_minus_r")
    if m is None:
        text = row.get("metrics")
        try:
            metrics = json.loads(text) if isinstance(text, str) else text
        except ValueError:
            metrics = None
        if not isinstance(metrics, Mapping) or "min_clearance_minus_r" not in metrics:
            return None
        m = metrics["min_clearance_minus_r"]
        if m is None:
            return -math.inf
    try:
        value = float(m)
    except (TypeError, ValueError):
        return -math.inf
    return value if math.isfinite(value) else -math.inf


def is_violation(row: Mapping[str, Any]) -> bool:
    """Whether a trial entered an avoidance region: status ``avoidance_violation`` or
    ``collision``, or a min clearance minus r below -:data:`VIOLATION_TOLERANCE` or not
    finite (see :func:`row_clearance`)."""
    if row["status"] in ("avoidance_violation", "collision"):
        return True
    m = row_clearance(row)
    return m is not None and m < -VIOLATION_TOLERANCE
