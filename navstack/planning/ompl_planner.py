"""OMPL RRT / RRT* over an FCL :class:`~navstack.world.World`: the only module that imports ompl.

OMPL's split is kept: a real-vector state space over the map bounds, a space information whose
state validity checker and motion validator query the FCL world with the planning radius
``r + margin``, a problem (start, goal, tolerance), and a planner. Pitfalls of the OMPL 2.0
bindings handled here (see the project's OMPL notes):

- the validity callbacks return a real ``bool`` (anything else raises ``std::bad_cast``);
- OMPL's RNG is seeded *before* the setup and planner are built, otherwise paths differ between
  processes; reseeding logs an error that is silenced here (objects built after it are
  deterministic anyway);
- ``bool(status)`` is also true for approximate solutions: the exact flag decides;
- RRT* ignores the exact-solution stop: a cost threshold of infinity stops it at its first path;
- every path and tree is copied out into numpy before the OMPL objects go out of scope;
- the solve ends at the effort budget (validity checks counted by the callbacks,
  :mod:`navstack.planning.effort`), an iteration budget, the planner's own stop, or the
  wall-clock fail-safe, and the result says which (:class:`~navstack.planning.types.StopReason`).

Motions are checked exactly (an FCL capsule swept along the segment), not by sampling, so the
resolution setting does not matter and RRT calls the state checker on the start only.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from navstack.errors import NavstackError
from navstack.planning.algorithms import resolve, setter_name
from navstack.planning.config import PlannerConfig
from navstack.planning.effort import ProgressCallback, SolveBudget
from navstack.planning.types import PlannerTree, PlanResult, PlanStatus, StopReason
from navstack.world.checks import MAX_MAGNITUDE
from navstack.world.fcl_world import World

__all__ = ["PlanningError", "ProgressCallback", "hugs_bounds", "path_is_valid", "plan"]


class PlanningError(NavstackError):
    """A planning query that cannot be posed (bad start or goal, no bounds)."""


def _state_tuple(state: Any, dim: int) -> tuple[float, ...]:
    return tuple(state[0:dim])  # slices need explicit ends; list(state) segfaults


def _state_to_array(state: Any, dim: int) -> NDArray[np.float64]:
    return np.array(state[0:dim], dtype=float)


def _path_array(path: og.PathGeometric, dim: int) -> NDArray[np.float64]:
    return np.array([_state_to_array(s, dim) for s in path.getStates()], dtype=float).reshape(
        -1, dim
    )


class _FclMotionValidator(ob.MotionValidator):  # type: ignore[misc]
    """Exact segment check: a capsule of radius ``r + margin`` swept from ``a`` to ``b``; each
    check is counted in ``budget``."""

    def __init__(
        self, si: ob.SpaceInformation, world: World, radius: float, dim: int, budget: SolveBudget
    ) -> None:
        super().__init__(si)
        self._world, self._radius, self._dim, self._budget = world, radius, dim, budget

    def checkMotion(self, a: Any, b: Any) -> bool:
        self._budget.count()
        pa, pb = _state_tuple(a, self._dim), _state_tuple(b, self._dim)
        return bool(self._world.segment_valid(pa, pb, self._radius))


def _in_range(v: object) -> bool:
    """Whether ``v`` is a finite number within ±:data:`MAX_MAGNITUDE`."""
    try:
        x = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        return False
    return math.isfinite(x) and abs(x) <= MAX_MAGNITUDE


def planning_box(
    world: World, start: Sequence[float], goal: Sequence[float], inset: float
) -> tuple[list[float], list[float]]:
    """The box the planner samples in: the map's bounds moved in by ``inset`` (m) on each side,
    less where the start or the goal lies closer to that side.

    Returns
    -------
    (list of float, list of float)
        Low and high corners, m.
    """
    assert world.bounds_low is not None and world.bounds_high is not None
    low, high = [], []
    for i, (a, b) in enumerate(zip(world.bounds_low, world.bounds_high, strict=True)):
        ends = (float(start[i]), float(goal[i]))
        low.append(float(a) + max(0.0, min(inset, min(ends) - float(a))))
        high.append(float(b) - max(0.0, min(inset, float(b) - max(ends))))
    return low, high


def hugs_bounds(
    world: World,
    path: NDArray[np.float64],
    start: Sequence[float],
    goal: Sequence[float],
    inset: float,
) -> bool:
    """Whether a vertex of ``path`` lies outside :func:`planning_box` (closer than ``inset`` m
    to a side of the bounds than the start and goal make it)."""
    if path.shape[0] == 0 or inset <= 0:
        return False
    low, high = planning_box(world, start, goal, inset)
    tol = 1e-9
    return bool(np.any(path < np.asarray(low) - tol) or np.any(path > np.asarray(high) + tol))


def _check_endpoint(world: World, p: Sequence[float], radius: float, what: str) -> None:
    if not all(math.isfinite(float(v)) for v in p):
        raise PlanningError(f"{what} {tuple(p)} is not a finite position")
    if not world.in_bounds(p):
        raise PlanningError(f"{what} {tuple(round(float(v), 3) for v in p)} is outside the bounds")
    if world.is_valid(p, radius):
        return
    c = world.clearance(p)
    near = f"{c.distance:.3f} m from obstacle {c.obstacle_id!r}" if c else "in collision"
    raise PlanningError(
        f"{what} {tuple(round(float(v), 3) for v in p)} is {near}, inside the planning radius "
        f"r + margin = {radius:g} m (lower the planner's margin or move the {what})"
    )


def _tree(si: ob.SpaceInformation, ss: og.SimpleSetup, dim: int) -> PlannerTree:
    pd = ob.PlannerData(si)
    ss.getPlannerData(pd)
    n = pd.numVertices()
    vertices = np.array(
        [_state_to_array(pd.getVertex(i).getState(), dim) for i in range(n)], dtype=float
    ).reshape(-1, dim)
    edges = np.array([(i, j) for i in range(n) for j in pd.getEdges(i)], dtype=np.int64).reshape(
        -1, 2
    )
    return PlannerTree(vertices=vertices, edges=edges)


def _no_tree(dim: int) -> PlannerTree:
    return PlannerTree(vertices=np.zeros((0, dim)), edges=np.zeros((0, 2), dtype=np.int64))


def plan(
    world: World,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    radius: float,
    config: PlannerConfig | None = None,
    seed: int = 0,
    progress: ProgressCallback | None = None,
    inset: float = 0.0,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` through the obstacles of ``world``.

    Parameters
    ----------
    world : World
        The planner's world: the static obstacles only (build it with
        ``World.from_map(spec)``, which leaves the unplanned ones out). Must have bounds.
    start, goal : sequence of float, shape (dim,)
        Positions, m.
    radius : float
        The robot's avoidance radius r, m; states keep ``radius + config.margin`` clearance.
    config : PlannerConfig, optional
        Algorithm and parameters (default: RRT, goal bias 0.05).
    seed : int
        Seed of OMPL's random number generator: the same seed (and configuration) gives the
        same path unless the wall-clock ``time_budget`` ends the solve (the result's ``stop``
        is then :attr:`~navstack.planning.types.StopReason.TIME`) or the planner grows its
        roadmap in a thread (the PRM family).
    progress : callable, optional
        Called about every 0.25 s during the solve with (elapsed s, best length m or NaN).
    inset : float
        Sample in the bounds moved in by this much, m (:func:`planning_box`); 0 (default): the
        bounds themselves.

    Returns
    -------
    PlanResult
        Status, path, tree, timings, what stopped the solve and its validity checks.

    Raises
    ------
    PlanningError
        The world has no bounds, the start, goal or radius is not finite or beyond ±1e6
        (checked before OMPL or FCL sees it), or the start or goal is invalid for the planning
        radius.
    """
    cfg = config or PlannerConfig()
    if cfg.state_space != "real":
        raise PlanningError(
            f"plan() joins positions by straight segments; a {cfg.state_space} state space is "
            "planned by navstack.planning.turning.plan_turning (or plan_with_margins)"
        )
    if world.bounds_low is None or world.bounds_high is None:
        raise PlanningError("the planner needs a world with bounds")
    dim = world.dim
    if len(start) != dim or len(goal) != dim:
        raise PlanningError(f"start and goal must have {dim} coordinates for a {dim}-D world")
    for what, p in (("start", start), ("goal", goal)):
        if not all(_in_range(v) for v in p):
            raise PlanningError(
                f"{what} {tuple(p)!r:.80} is not a finite position within ±{MAX_MAGNITUDE:g} m"
            )
    if not (_in_range(radius) and radius > 0.0):
        raise PlanningError(f"radius {radius!r:.40} m: expected a finite number > 0")
    r_plan = radius + cfg.margin
    _check_endpoint(world, start, r_plan, "start")
    _check_endpoint(world, goal, r_plan, "goal")

    ou.setLogLevel(ou.LOG_NONE)  # reseeding logs an error that does not apply (see above)
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL wants a positive seed; before any object
    ou.setLogLevel(ou.LOG_WARN)  # OMPL's default is debug chatter on stdout
    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    low, high = planning_box(world, start, goal, inset)
    for i in range(dim):
        bounds.setLow(i, low[i])
        bounds.setHigh(i, high[i])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()

    algorithm = resolve(cfg.algorithm)

    def best_cost() -> float:  # `planner` is bound below, before the solve calls this
        if not hasattr(planner, "bestCost"):
            return math.nan
        c = float(planner.bestCost().value())
        return c if math.isfinite(c) else math.nan

    solving: list[Any] = []  # the solve's termination condition, while it runs

    def terminate() -> None:
        solving[0].terminate()

    budget = SolveBudget(
        cfg,
        iterations=lambda: int(planner.numIterations()),
        progress=progress,
        best_cost=best_cost,
        on_exhausted=terminate if algorithm.threaded else None,
    )

    def state_valid(s: Any) -> bool:
        budget.count()
        return bool(world.is_valid(_state_tuple(s, dim), r_plan))

    ss.setStateValidityChecker(state_valid)
    si.setMotionValidator(_FclMotionValidator(si, world, r_plan, dim, budget))
    s0, s1 = space.allocState(), space.allocState()
    for i in range(dim):
        s0[i], s1[i] = float(start[i]), float(goal[i])
    ss.setStartAndGoalStates(s0, s1, cfg.goal_tolerance)

    planner = getattr(og, algorithm.ompl_class)(si)
    if not hasattr(planner, "numIterations"):
        budget.drop_iterations()
    if hasattr(planner, "setGoalBias"):
        planner.setGoalBias(cfg.goal_bias)
    if cfg.range is not None and hasattr(planner, "setRange"):
        planner.setRange(cfg.range)
    for key, value in cfg.params:
        getattr(planner, setter_name(key))(value)
    ss.setPlanner(planner)
    objective = ob.PathLengthOptimizationObjective(si)
    if algorithm.optimizing and cfg.stop_at_first:
        objective.setCostThreshold(ob.Cost(math.inf))  # RRT* ignores the exact-solution stop
    ss.setOptimizationObjective(objective)
    ss.setup()
    planning_time, exact, checks, stop = solve_within(ss, cfg, budget, solving)
    have = bool(ss.haveSolutionPath())
    tree = _tree(si, ss, dim) if algorithm.tree else _no_tree(dim)
    empty = np.zeros((0, dim))
    if not have:
        return PlanResult(
            status=PlanStatus.FAILED,
            path=empty,
            raw_path=empty,
            simplified=False,
            planning_time=planning_time,
            simplify_time=0.0,
            vertex_count=int(tree.vertices.shape[0]),
            planner=cfg.algorithm,
            seed=seed,
            goal_distance=math.nan,
            stop=stop,
            checks=checks,
            tree=tree,
            margin=cfg.margin,
        )
    solution = og.PathGeometric(ss.getSolutionPath())  # an owned copy
    raw = _path_array(solution, dim)
    path, simplified, t_simp = raw, False, 0.0
    if cfg.simplify and raw.shape[0] > 2:
        t1 = time.perf_counter()
        smooth = og.PathGeometric(solution)
        og.PathSimplifier(si).simplifyMax(smooth)
        candidate = _path_array(smooth, dim)
        if path_is_valid(world, candidate, r_plan) and np.allclose(candidate[0], raw[0]):
            path, simplified = candidate, True
        t_simp = time.perf_counter() - t1
    cost = best_cost()
    return PlanResult(
        status=PlanStatus.EXACT if exact else PlanStatus.APPROXIMATE,
        path=path,
        raw_path=raw,
        simplified=simplified,
        planning_time=planning_time,
        simplify_time=t_simp,
        vertex_count=int(tree.vertices.shape[0]),
        planner=cfg.algorithm,
        seed=seed,
        goal_distance=float(np.linalg.norm(path[-1] - np.asarray(goal, dtype=float))),
        stop=stop,
        checks=checks,
        best_cost=cost,
        tree=tree,
        margin=cfg.margin,
    )


def solve_within(
    ss: og.SimpleSetup, cfg: PlannerConfig, budget: SolveBudget, solving: list[Any]
) -> tuple[float, bool, int, StopReason]:
    """Run the set-up solve under ``budget``'s limits (and the exact-solution stop where
    ``cfg.stop_at_first`` needs it): ``(planning time s, exact, validity checks, stop)``.
    ``solving`` holds the termination condition while the solve runs (the budget's
    ``on_exhausted`` terminates it there)."""
    algorithm = resolve(cfg.algorithm)
    if algorithm.threaded:
        # no Python condition: the planner's thread would call it while the caller holds the
        # interpreter (a deadlock seen with PRM*); the budget stops it through terminate()
        ptc = ob.timedPlannerTerminationCondition(cfg.time_budget)
    else:
        ptc = ob.PlannerTerminationCondition(budget.should_stop)
    if cfg.stop_at_first and algorithm.name not in ("rrt", "rrtstar"):
        # planners that keep going after a first path (AORRTC, PRM's roadmap growth) stop at
        # it; RRT stops by itself and RRT* by its cost threshold, so theirs stays as it was
        exact_stop = ob.exactSolnPlannerTerminationCondition(ss.getProblemDefinition())
        ptc = ob.plannerOrTerminationCondition(ptc, exact_stop)
    solving.append(ptc)
    t0 = time.perf_counter()
    budget.start()
    try:
        ss.solve(ptc)
    finally:
        budget.finish()
        solving.clear()
    planning_time = time.perf_counter() - t0
    del ptc
    exact = bool(ss.haveExactSolutionPath())
    return planning_time, exact, budget.checks, budget.outcome(exact, planning_time)


def path_is_valid(world: World, path: NDArray[np.float64], radius: float) -> bool:
    """Whether every state of ``path`` (n, dim) and every segment keeps ``radius`` m clearance."""
    if path.shape[0] == 0:
        return False
    points = [tuple(float(v) for v in p) for p in path]
    if not all(world.is_valid(p, radius) for p in points):
        return False
    return all(world.segment_valid(a, b, radius) for a, b in pairwise(points))
