"""Planner settings: :class:`PlannerConfig` (one named preset in ``planners/`` is one of these)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from navstack.errors import ConfigError
from navstack.planning.algorithms import check_params, resolve

MAX_TIME_BUDGET = 86400.0
"""Longest planning time accepted, s (OMPL's timed stop condition overflows at ~1e10 s and
then stops at once)."""


DEFAULT_EFFORT = 300_000
"""Default effort budget, validity checks (``benchmarks/results/effort.txt``: solves that find
nothing or keep refining, per CPU-second on a shared 2-core x86-64 machine): RRT through the
liveness windows at margin 0.25 m, 16,600-21,000 checks/s (170,000-208,000 in the old 10 s
budget); RRT* 10,500 (``fig6_3``, 3-D) to 19,800; Dubins RRT* 22,000-34,000. So a solve that
used to stop by itself within 10 s stops the same way, and the default planner's solve that
finds nothing stops at it after 14-18 CPU-s here."""

DEFAULT_TIME_BUDGET = 300.0
"""Default wall-clock fail-safe, s: 10x the slowest measured solve of :data:`DEFAULT_EFFORT`
checks (RRT* in 3-D, about 28 CPU-s), room for a machine several times slower or loaded."""


STATE_SPACES = ("real", "dubins", "reeds_shepp")
"""The planner's state spaces: positions, or poses joined by Dubins / Reeds-Shepp curves."""


@dataclass(frozen=True, kw_only=True)
class PlannerConfig:
    """How to plan.

    Attributes
    ----------
    algorithm : str
        The OMPL planner: a name of :data:`~navstack.planning.algorithms.ALGORITHMS` (``rrt``,
        ``rrtstar``, ``rrtconnect``, ``prmstar``, ``bitstar``, ...) or the name of any
        ``ompl.geometric`` planner class.
    goal_bias : float
        Fraction of samples drawn at the goal (thesis section 3.1: 0.05); set on planners
        that have one (the RRT family, KPIECE1), ignored by the others.
    range : float or None
        Longest tree edge, m, on planners that have one; ``None`` lets OMPL choose (a fifth
        of the space's extent).
    time_budget : float
        Wall-clock limit of the solve, s: a fail-safe. A solve it ends reports
        :attr:`~navstack.planning.types.StopReason.TIME`, and its plan depends on the
        machine's speed; the effort budget is meant to end a solve first.
    effort : int or None
        Effort budget, validity checks: stop the solve once OMPL has asked navstack's
        callbacks this many state and motion checks (:mod:`navstack.planning.effort`). The
        same seed and effort give the same checks, so the same plan on any machine (for
        single-threaded planners; the PRM family grows its roadmap in a thread and stays
        machine-dependent). ``None``: no effort limit (the time budget decides).
    stop_at_first : bool
        Stop at the first exact solution. RRT does so by itself; for an optimizing planner
        (RRT*, PRM*, BIT*, ...) this sets the cost threshold to infinity ("any path is good
        enough") and adds OMPL's exact-solution stop.
    iterations : int or None
        If set, stop after this many iterations instead of (or before) the time budget: the
        same seed then gives the same path whatever the machine's speed (planners that count
        iterations: the RRT* family).
    params : tuple of (str, value) pairs
        Further planner parameters, each set through OMPL's setter
        (``("samples_per_batch", 200)`` calls ``setSamplesPerBatch(200)``); a preset writes
        them as a mapping.
    margin : float
        Planning margin, m: states and segments keep ``r + margin`` from every static
        obstacle, so the shared controller tracks the plan without switching to avoidance.
    adapt_margin : bool
        When the start, the goal or the only passage needs it, plan again with smaller margins
        (half, a quarter, then 0) and report the one used (:func:`~navstack.planning.margins.
        plan_with_margins`); ``False`` plans with ``margin`` alone.
    goal_tolerance : float
        A path ending this close to the goal is exact, m.
    simplify : bool
        Shorten the path with OMPL's simplifier (``simplifyMax``: shortcutting and vertex
        reduction until no gain, no time limit, so it is repeatable); the result is re-checked
        against the world and dropped (the raw path kept) if any state or segment is invalid.
    state_space : {"real", "dubins", "reeds_shepp"}
        ``"real"`` (default): positions only, straight segments. ``"dubins"`` (forward only)
        or ``"reeds_shepp"`` (forward and reverse): 2-D poses (x, y, θ) joined by OMPL's
        curves of bounded curvature, starting at the map's start heading, any goal heading
        (:mod:`navstack.planning.turning`).
    turning_radius : float or None
        Smallest turning radius of the curves, m; ``None``: the robot's own (the unicycle:
        its speed limit over its turn-rate limit), filled in by the caller.
    """

    algorithm: str = "rrt"
    goal_bias: float = 0.05
    range: float | None = None
    time_budget: float = DEFAULT_TIME_BUDGET
    effort: int | None = DEFAULT_EFFORT
    stop_at_first: bool = True
    iterations: int | None = None
    margin: float = 0.25
    adapt_margin: bool = True
    goal_tolerance: float = 0.05
    simplify: bool = True
    params: tuple[tuple[str, float | int | bool], ...] = ()
    state_space: str = "real"
    turning_radius: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.algorithm, str):
            raise ConfigError(f"planner algorithm must be a name, got {self.algorithm!r}")
        algorithm = resolve(self.algorithm)
        check_params(algorithm, dict(self.params))
        if not (math.isfinite(self.goal_bias) and 0.0 <= self.goal_bias <= 1.0):
            raise ConfigError(f"planner goal_bias must be in [0, 1], got {self.goal_bias}")
        if self.range is not None and not (math.isfinite(self.range) and self.range > 0):
            raise ConfigError(f"planner range must be a positive number of m, got {self.range}")
        for name in ("time_budget", "goal_tolerance"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"planner {name} must be a positive number, got {v}")
        if self.time_budget > MAX_TIME_BUDGET:  # OMPL's timed stop overflows on huge values
            raise ConfigError(
                f"planner time_budget must be at most {MAX_TIME_BUDGET:g} s, got {self.time_budget}"
            )
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ConfigError(f"planner margin must be >= 0 m, got {self.margin}")
        if self.state_space not in STATE_SPACES:
            raise ConfigError(
                f"planner state_space must be one of {', '.join(STATE_SPACES)}, got "
                f"{self.state_space!r}"
            )
        r = self.turning_radius
        if r is not None and not (math.isfinite(r) and r > 0):
            raise ConfigError(f"planner turning_radius must be a positive number of m, got {r}")
        e = self.effort
        if e is not None and (isinstance(e, bool) or not isinstance(e, int) or e < 1):
            raise ConfigError(f"planner effort must be a whole number of checks >= 1, got {e!r}")
        if self.iterations is not None and self.iterations < 1:
            raise ConfigError(f"planner iterations must be >= 1, got {self.iterations}")
        if self.iterations is not None and not counts_iterations(self.algorithm):
            raise ConfigError(
                f"planner iterations: {self.algorithm} does not count iterations (the RRT* "
                "family does); use time_budget"
            )


def counts_iterations(algorithm: str) -> bool:
    """Whether the OMPL planner ``algorithm`` reports ``numIterations`` (the RRT* family)."""
    from ompl import geometric as og

    return hasattr(getattr(og, resolve(algorithm).ompl_class), "numIterations")
