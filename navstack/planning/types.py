"""What a planner returns: :class:`PlanStatus`, :class:`PlannerTree`, :class:`PlanResult`.

Plain numpy data, no OMPL objects: a result outlives the planner that made it.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray


class PlanStatus(enum.Enum):
    """How planning ended."""

    EXACT = "exact"
    """A path that reaches the goal within its tolerance; every state and segment valid."""
    APPROXIMATE = "approximate"
    """The solve stopped (effort, iteration or time budget) without an exact path; the path
    ends at the tree's vertex nearest the goal."""
    FAILED = "failed"
    """No path at all (e.g. no valid motion out of the start)."""


class StopReason(enum.Enum):
    """What ended an OMPL solve.

    Every reason but :attr:`TIME` is a function of the seed and the configuration alone; a
    solve stopped by :attr:`TIME` did as much work as the machine managed in the wall-clock
    budget, so its plan depends on the machine's speed and load.
    """

    SOLVED = "solved"
    """The planner stopped by its own rule at a path (RRT's first exact solution, RRT*'s cost
    threshold, OMPL's exact-solution stop)."""
    FINISHED = "finished"
    """The planner returned by itself without an exact path (a batch planner's batch done,
    no valid motion out of the start)."""
    EFFORT = "effort"
    """The effort budget: :attr:`PlannerConfig.effort` validity checks were used."""
    ITERATIONS = "iterations"
    """The iteration budget :attr:`PlannerConfig.iterations` (the RRT* family)."""
    TIME = "time"
    """The wall-clock fail-safe :attr:`PlannerConfig.time_budget`: machine-dependent."""


@dataclass(frozen=True, kw_only=True)
class PlannerTree:
    """The planner's search tree, for figures.

    Attributes
    ----------
    vertices : ndarray, shape (n, dim)
        Vertex positions, m.
    edges : ndarray of int, shape (m, 2)
        Parent -> child vertex index pairs.
    """

    vertices: NDArray[np.float64]
    edges: NDArray[np.int64]

    @property
    def segments(self) -> NDArray[np.float64]:
        """Edges as line segments, shape (m, 2, dim), m (for ``LineCollection``)."""
        if self.edges.size == 0:
            return np.zeros((0, 2, self.vertices.shape[1] if self.vertices.ndim == 2 else 2))
        return self.vertices[self.edges]


def path_length(path: NDArray[np.float64]) -> float:
    """Length of a polyline ``path`` of shape (n, dim), m."""
    if path.shape[0] < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


@dataclass(frozen=True, kw_only=True)
class PlanResult:
    """The outcome of one planning query.

    Attributes
    ----------
    status : PlanStatus
        Exact, approximate or failed.
    path : ndarray, shape (n, dim)
        Waypoints from the start to the goal (or to the nearest vertex for an approximate
        result), m; empty (shape (0, dim)) when failed. Simplified if the planner asked for it
        and the simplified path passed the validity re-check.
    raw_path : ndarray, shape (k, dim)
        The planner's path before simplification, m.
    simplified : bool
        Whether ``path`` is the simplified one.
    planning_time : float
        Wall-clock time of the solve, s (simplification excluded).
    simplify_time : float
        Wall-clock time of the simplification and its re-check, s.
    vertex_count : int
        Vertices in the planner's tree.
    planner : str
        Planner name (e.g. ``"rrt"``).
    seed : int
        Seed OMPL's random number generator was given.
    goal_distance : float
        Distance from the path's last state to the goal, m.
    best_cost : float
        The planner's best path length when it reports one (RRT*), m; NaN otherwise.
    tree : PlannerTree
        The search tree.
    margin : float
        The planning margin the path keeps beyond r, m (NaN when unknown).
    margin_notes : tuple of str
        Why larger margins were not used (one line each), when the planner had to lower it.
    stop : StopReason
        What ended the solve that made this result.
    checks : int
        Validity checks (states and motions) OMPL asked of navstack's callbacks during that
        solve: the count the effort budget is measured in.
    refused_stops : tuple of StopReason
        What ended each other solve this result's choice rests on, in order
        (:func:`~navstack.planning.margins.plan_with_margins`: each larger margin that found no
        exact path, and a plan kept off the bounds or the one it replaced); empty for a single
        solve.
    """

    status: PlanStatus
    path: NDArray[np.float64]
    raw_path: NDArray[np.float64]
    simplified: bool
    planning_time: float
    simplify_time: float
    vertex_count: int
    planner: str
    seed: int
    goal_distance: float
    stop: StopReason
    checks: int
    best_cost: float = math.nan
    margin: float = math.nan
    margin_notes: tuple[str, ...] = ()
    refused_stops: tuple[StopReason, ...] = ()
    tree: PlannerTree = field(
        default_factory=lambda: PlannerTree(
            vertices=np.zeros((0, 2)), edges=np.zeros((0, 2), dtype=np.int64)
        )
    )

    @property
    def solved(self) -> bool:
        """Whether an exact path was found."""
        return self.status is PlanStatus.EXACT

    @property
    def time_limited(self) -> bool:
        """Whether the wall clock ended this solve or a refused margin's: the plan then
        depends on the machine's speed, not on the seed alone."""
        return StopReason.TIME in (self.stop, *self.refused_stops)

    @property
    def length(self) -> float:
        """Length of :attr:`path`, m."""
        return path_length(self.path)

    def to_dict(self) -> dict[str, Any]:
        """Scalar summary (JSON-ready): status, length, times, counts, seed, what stopped the
        solve (``plan_stop``, a :class:`StopReason` value), its validity checks
        (``plan_checks``) and whether the wall clock decided the plan (``plan_time_limited``)."""
        return {
            "planner": self.planner,
            "plan_status": self.status.value,
            "plan_length": self.length,
            "raw_plan_length": path_length(self.raw_path),
            "waypoints": int(self.path.shape[0]),
            "simplified": self.simplified,
            "planning_time": self.planning_time,
            "simplify_time": self.simplify_time,
            "vertex_count": self.vertex_count,
            "plan_goal_distance": self.goal_distance,
            "best_cost": self.best_cost,
            "planner_seed": self.seed,
            "plan_margin": self.margin,
            "plan_stop": self.stop.value,
            "plan_checks": self.checks,
            "plan_time_limited": self.time_limited,
        }
