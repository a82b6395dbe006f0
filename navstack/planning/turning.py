"""Plans a car-like robot can drive: OMPL's Dubins (forward only) or Reeds-Shepp (forward and
reverse) state space over a 2-D FCL world, with a minimum turning radius.

The second module that builds OMPL objects (beside :mod:`navstack.planning.ompl_planner`,
whose checks and helpers it shares). States are poses (x, y, θ); the start pose is the map's
start with its heading, the goal is a position (any heading: a goal region within the goal
tolerance, sampled at every heading so the planner's goal bias works). Motions are OMPL's
curves, checked by OMPL's Dubins / Reeds-Shepp motion validator at a resolution of
:data:`CHECK_STEP` m with the state checker's radius raised by half a step, so every point of
every curve keeps ``r + margin`` (each point lies within half a step of a checked one).

The path handed on is the curve sampled every :data:`PATH_STEP` m as an (n, 2) polyline (the
path follower and the sequencer take polylines), and that polyline is checked exactly, as
straight-segment plans are (:func:`~navstack.planning.ompl_planner.path_is_valid`). The raw
path is the planner's poses' positions; the tree's edges are drawn as chords. The effort budget
counts the state checks (OMPL's curve validator calls the Python state checker along each
curve), as :mod:`navstack.planning.effort` describes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from navstack.planning.algorithms import resolve, setter_name
from navstack.planning.config import PlannerConfig
from navstack.planning.effort import SolveBudget
from navstack.planning.ompl_planner import (
    PlanningError,
    _check_endpoint,
    _in_range,
    path_is_valid,
    planning_box,
    solve_within,
)
from navstack.planning.types import PlannerTree, PlanResult, PlanStatus
from navstack.world.fcl_world import World

CHECK_STEP = 0.05
"""Spacing of the state checks along a curve, m."""
PATH_STEP = 0.1
"""Spacing of the samples of the curve handed on as the plan, m."""


def _space(kind: str, turning_radius: float) -> Any:
    if kind == "dubins":
        return ob.DubinsStateSpace(turning_radius, False)
    return ob.ReedsSheppStateSpace(turning_radius)


def _xy(path: og.PathGeometric) -> NDArray[np.float64]:
    return np.array([(s.getX(), s.getY()) for s in path.getStates()], dtype=float).reshape(-1, 2)


def _tree(si: Any, ss: Any) -> PlannerTree:
    """The planner's graph: vertex positions (n, 2) and edges (chords of the curves)."""
    pd = ob.PlannerData(si)
    ss.getPlannerData(pd)
    n = pd.numVertices()
    vertices = np.array(
        [(pd.getVertex(i).getState().getX(), pd.getVertex(i).getState().getY()) for i in range(n)],
        dtype=float,
    ).reshape(-1, 2)
    edges = np.array([(i, j) for i in range(n) for j in pd.getEdges(i)], dtype=np.int64)
    return PlannerTree(vertices=vertices, edges=edges.reshape(-1, 2))


def plan_turning(
    world: World,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    start_heading: float,
    radius: float,
    config: PlannerConfig,
    seed: int = 0,
    inset: float = 0.0,
) -> PlanResult:
    """Plan curves of bounded curvature from the start pose to the goal position.

    Parameters
    ----------
    world : World
        The planner's 2-D world (static obstacles only), with bounds.
    start, goal : sequence of float, shape (2,)
        Positions, m.
    start_heading : float
        Heading at the start, rad.
    radius : float
        The robot's avoidance radius r, m; every point of the curve keeps ``r + margin``.
    config : PlannerConfig
        With ``state_space`` ``"dubins"`` or ``"reeds_shepp"`` and a ``turning_radius``.
    seed : int
        Seed of OMPL's RNG.
    inset : float
        Sample in the bounds moved in by this much, m.

    Returns
    -------
    PlanResult
        ``path``: the curve sampled every :data:`PATH_STEP` m, shape (n, 2).

    Raises
    ------
    PlanningError
        A 3-D world, no turning radius, a non-finite start heading, or an invalid start or
        goal.
    """
    cfg = config
    if world.dim != 2 or world.bounds_low is None or world.bounds_high is None:
        raise PlanningError(f"a {cfg.state_space} plan needs a 2-D world with bounds")
    if cfg.turning_radius is None:
        raise PlanningError(f"a {cfg.state_space} plan needs a turning radius")
    if not _in_range(start_heading):
        raise PlanningError(f"start heading {start_heading!r:.40} is not a finite angle")
    for what, p in (("start", start), ("goal", goal)):
        if len(p) != 2 or not all(_in_range(v) for v in p):
            raise PlanningError(f"{what} {tuple(p)!r:.80} is not a finite 2-D position")
    r_plan = radius + cfg.margin
    _check_endpoint(world, start, r_plan, "start")
    _check_endpoint(world, goal, r_plan, "goal")
    r_check = r_plan + CHECK_STEP / 2.0  # every curve point is within half a step of a check

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # before any OMPL object, as in plan()
    ou.setLogLevel(ou.LOG_ERROR)  # the simplifier warns about the goal region: harmless
    space = _space(cfg.state_space, float(cfg.turning_radius))
    low, high = planning_box(world, start, goal, inset)
    bounds = ob.RealVectorBounds(2)
    for i in range(2):
        bounds.setLow(i, low[i])
        bounds.setHigh(i, high[i])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()

    algorithm = resolve(cfg.algorithm)

    solving: list[Any] = []  # the solve's termination condition, while it runs

    def terminate() -> None:
        solving[0].terminate()

    budget = SolveBudget(
        cfg,
        iterations=lambda: int(planner.numIterations()),
        on_exhausted=terminate if algorithm.threaded else None,
    )

    def state_valid(s: Any) -> bool:
        budget.count()
        return bool(world.is_valid((s.getX(), s.getY()), r_check))

    ss.setStateValidityChecker(state_valid)
    si.setStateValidityCheckingResolution(CHECK_STEP / space.getMaximumExtent())
    validator = (
        ob.DubinsMotionValidator if cfg.state_space == "dubins" else ob.ReedsSheppMotionValidator
    )
    si.setMotionValidator(validator(si))
    s0 = space.allocState()
    s0.setX(float(start[0]))
    s0.setY(float(start[1]))
    s0.setYaw((float(start_heading) + math.pi) % (2 * math.pi) - math.pi)  # SO(2): [-π, π)
    ss.setStartState(s0)
    gx, gy, tol = float(goal[0]), float(goal[1]), float(cfg.goal_tolerance)

    class _GoalPosition(ob.GoalSampleableRegion):  # type: ignore[misc]
        """The goal position at any heading (sampled by the golden angle)."""

        def __init__(self, info: Any) -> None:
            super().__init__(info)
            self.setThreshold(tol)
            self._k = 0

        def distanceGoal(self, s: Any) -> float:
            return math.hypot(s.getX() - gx, s.getY() - gy)

        def sampleGoal(self, s: Any) -> None:
            self._k += 1
            s.setX(gx)
            s.setY(gy)
            s.setYaw(math.remainder(self._k * 2.399963229728653, 2 * math.pi))

        def maxSampleCount(self) -> int:
            return 2**31 - 1

    ss.setGoal(_GoalPosition(si))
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
        objective.setCostThreshold(ob.Cost(math.inf))
    ss.setOptimizationObjective(objective)
    ss.setup()
    planning_time, exact, checks, stop = solve_within(ss, cfg, budget, solving)
    tree = (
        _tree(si, ss)
        if algorithm.tree
        else PlannerTree(vertices=np.zeros((0, 2)), edges=np.zeros((0, 2), dtype=np.int64))
    )
    empty = np.zeros((0, 2))
    failed = PlanResult(
        status=PlanStatus.FAILED, path=empty, raw_path=empty, simplified=False,
        planning_time=planning_time, simplify_time=0.0, vertex_count=int(tree.vertices.shape[0]),
        planner=cfg.algorithm, seed=seed, goal_distance=math.nan, stop=stop, checks=checks,
        tree=tree, margin=cfg.margin,
    )  # fmt: skip
    if not ss.haveSolutionPath():
        return failed
    solution = og.PathGeometric(ss.getSolutionPath())
    raw = _xy(solution)
    chosen, simplified, t_simp = solution, False, 0.0
    if cfg.simplify and solution.getStateCount() > 2:
        t1 = time.perf_counter()
        smooth = og.PathGeometric(solution)
        og.PathSimplifier(si).simplifyMax(smooth)
        if smooth.check():
            chosen, simplified = smooth, True
        t_simp = time.perf_counter() - t1
    dense = og.PathGeometric(chosen)
    dense.interpolate(max(math.ceil(dense.length() / PATH_STEP) + 1, 2))
    path = _xy(dense)
    if not path_is_valid(world, path, r_plan):  # the polyline the robot follows, exactly
        return failed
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
        tree=tree,
        margin=cfg.margin,
    )
