"""The limits of one OMPL solve and what stopped it: :class:`SolveBudget`.

OMPL's own stops (RRT's first exact solution, RRT*'s cost threshold) and an iteration count
are repeatable from the seed; a wall-clock limit is not: how much a solve does before it
depends on the machine's speed and load. The **effort budget** counts the work OMPL asks of
navstack's Python validity callbacks (one per state check and one per motion check) and stops
the solve once the count reaches :attr:`~navstack.planning.config.PlannerConfig.effort`. A
single-threaded planner asks for the same checks in the same order for the same seed, so the
count, the moment it stops and the plan are the same on every machine. The wall-clock
``time_budget`` stays as a fail-safe; a solve it ends reports :attr:`StopReason.TIME`.

This module builds no OMPL object: the planner modules wrap :meth:`SolveBudget.should_stop`
in OMPL's ``PlannerTerminationCondition`` and call :meth:`SolveBudget.count` from their
validity callbacks.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from navstack.planning.config import PlannerConfig
from navstack.planning.types import StopReason

PROGRESS_PERIOD = 0.25
"""Seconds between two progress reports of a solve."""

ProgressCallback = Callable[[float, float], None]
"""Called about every 0.25 s of a solve with (elapsed s, best path length m or NaN)."""


def _no_cost() -> float:
    return math.nan


class SolveBudget:
    """The effort, iteration and time limits of one solve, its check count and its stop.

    Parameters
    ----------
    config : PlannerConfig
        ``effort`` (validity checks), ``iterations`` and ``time_budget`` (s) are read.
    iterations : callable, optional
        The planner's iteration count (``planner.numIterations``), for planners that have one.
    progress : callable, optional
        Called about every :data:`PROGRESS_PERIOD` s with (elapsed s, best cost m or NaN).
    best_cost : callable, optional
        The planner's best path length so far, m (NaN without one), passed to ``progress``.
    on_exhausted : callable, optional
        Called once, from :meth:`count`, when the check count reaches the effort budget (a
        planner that cannot be stopped by a Python condition is stopped through it).

    Attributes
    ----------
    checks : int
        Validity checks counted so far.
    stop : StopReason or None
        The limit that ended the solve, once :meth:`should_stop` has returned true (or
        :meth:`count` reached the effort budget); ``None`` while none has.
    """

    def __init__(
        self,
        config: PlannerConfig,
        *,
        iterations: Callable[[], int] | None = None,
        progress: ProgressCallback | None = None,
        best_cost: Callable[[], float] | None = None,
        on_exhausted: Callable[[], None] | None = None,
    ) -> None:
        self.checks = 0
        self.stop: StopReason | None = None
        self._effort = config.effort if config.effort is not None else math.inf
        self._iteration_limit = config.iterations
        self._iterations = iterations
        self._time_budget = config.time_budget
        self._progress = progress
        self._best_cost = best_cost or _no_cost
        self._on_exhausted = on_exhausted
        self._t0 = time.perf_counter()
        self._deadline = self._t0 + config.time_budget
        self._next_report = self._t0 + PROGRESS_PERIOD

    def drop_iterations(self) -> None:
        """Forget the iteration count (the planner has none: an ``iterations`` limit cannot
        apply)."""
        self._iterations = None

    def start(self) -> None:
        """Start the clock (just before the solve): elapsed time and the deadline count from
        here."""
        self._t0 = time.perf_counter()
        self._deadline = self._t0 + self._time_budget
        self._next_report = self._t0 + PROGRESS_PERIOD

    def finish(self) -> None:
        """End of the solve: drop the callables (they hold the planner, which holds the
        validity callbacks that hold this budget: a cycle through OMPL's C++ objects that
        Python's collector cannot break); later checks (the simplifier's) are still counted
        but stop nothing."""
        self._on_exhausted = None
        self._iterations = None
        self._progress = None
        self._best_cost = _no_cost

    def count(self) -> None:
        """Count one validity check (called by the state checker and the motion validator)."""
        self.checks += 1
        if self.checks == self._effort and self._on_exhausted is not None:
            self.stop = StopReason.EFFORT
            self._on_exhausted()

    @property
    def exhausted(self) -> bool:
        """Whether the effort budget is used up."""
        return self.checks >= self._effort

    def should_stop(self) -> bool:
        """OMPL's termination test: true once the iteration budget, the effort budget or the
        time budget is reached (checked in that order; the first recorded in :attr:`stop`)."""
        now = time.perf_counter()
        if self._progress is not None and now >= self._next_report:
            self._next_report = now + PROGRESS_PERIOD
            self._progress(now - self._t0, self._best_cost())
        if self.stop is not None:
            return True
        if (
            self._iteration_limit is not None
            and self._iterations is not None
            and self._iterations() >= self._iteration_limit
        ):
            self.stop = StopReason.ITERATIONS
        elif self.checks >= self._effort:
            self.stop = StopReason.EFFORT
        elif now >= self._deadline:
            self.stop = StopReason.TIME
        return self.stop is not None

    def outcome(self, exact: bool, elapsed: float) -> StopReason:
        """What ended the solve, given whether it found an exact path and how long it ran, s.

        A limit :meth:`should_stop` or :meth:`count` recorded wins; otherwise a solve that ran
        the whole time budget was stopped by OMPL's own timer (the planners given no Python
        condition), and any other one by the planner itself: :attr:`StopReason.SOLVED` with an
        exact path, :attr:`StopReason.FINISHED` without.
        """
        if self.stop is not None:
            return self.stop
        if self.exhausted:
            return StopReason.EFFORT
        if elapsed >= self._time_budget:
            return StopReason.TIME
        return StopReason.SOLVED if exact else StopReason.FINISHED
