"""Margins that adapt: plan with the preset's margin, then smaller ones when that is what
stands between the robot and a path.

A margin keeps the plan ``r + margin`` from the static obstacles so the controller follows it
without switching, but a start or goal closer than that, or a passage narrower than
``2 (r + margin)``, makes the query unplannable although a path with clearance ``r`` exists.
:func:`plan_with_margins` tries ``margin``, ``margin / 2``, ``margin / 4`` and 0, in that order,
and returns the first exact plan, its margin recorded in :attr:`PlanResult.margin` and the
reasons the larger ones were refused in :attr:`PlanResult.margin_notes`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from navstack.planning.config import PlannerConfig
from navstack.planning.ompl_planner import PlanningError, ProgressCallback, hugs_bounds
from navstack.planning.ompl_planner import plan as plan_straight
from navstack.planning.turning import plan_turning
from navstack.planning.types import PlanResult, PlanStatus, StopReason
from navstack.world.fcl_world import World


def margins(config: PlannerConfig) -> list[float]:
    """The margins to try, largest first, m."""
    if not config.adapt_margin or config.margin == 0:
        return [config.margin]
    m = config.margin
    return [m, m / 2, m / 4, 0.0]


def _stopped(res: PlanResult, cfg: PlannerConfig) -> str:
    """What ended a solve that found no exact path, in words."""
    if res.stop is StopReason.EFFORT:
        return f"stopped at the effort budget, {res.checks} validity checks"
    if res.stop is StopReason.TIME:
        return f"stopped at the time budget, {cfg.time_budget:g} s, after {res.checks} checks"
    if res.stop is StopReason.ITERATIONS:
        return f"stopped at {cfg.iterations} iterations, {res.checks} checks"
    return f"the planner gave up after {res.checks} checks"


def plan_with_margins(
    world: World,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    radius: float,
    config: PlannerConfig | None = None,
    seed: int = 0,
    progress: ProgressCallback | None = None,
    start_heading: float | None = None,
) -> PlanResult:
    """:func:`~navstack.planning.ompl_planner.plan` (or, for a Dubins or Reeds-Shepp state
    space, :func:`~navstack.planning.turning.plan_turning` from ``start_heading``, rad), with
    the margin lowered where needed.

    Parameters are those of :func:`~navstack.planning.ompl_planner.plan`. Each margin gets the
    full time budget and the same seed.

    Returns
    -------
    PlanResult
        The first exact plan (``margin`` says which margin it keeps), else the last attempt's
        result, with ``margin_notes`` naming what refused each larger margin.

    Raises
    ------
    PlanningError
        The start or the goal is invalid even with margin 0 (inside r of an obstacle, outside
        the bounds); the message names which, the obstacle and the distance.
    """
    cfg = config or PlannerConfig()
    if cfg.state_space != "real":
        if start_heading is None:
            raise PlanningError(f"a {cfg.state_space} plan needs the start heading")
        heading = float(start_heading)

        def plan(
            world: World,
            start: Sequence[float],
            goal: Sequence[float],
            *,
            radius: float,
            config: PlannerConfig,
            seed: int,
            progress: ProgressCallback | None = None,
            inset: float = 0.0,
        ) -> PlanResult:
            return plan_turning(
                world, start, goal, start_heading=heading, radius=radius, config=config,
                seed=seed, inset=inset,
            )  # fmt: skip
    else:
        plan = plan_straight
    notes: list[str] = []
    refused: list[StopReason] = []
    last: PlanResult | None = None
    tries = margins(cfg)
    for i, m in enumerate(tries):
        try:
            res = plan(
                world,
                start,
                goal,
                radius=radius,
                config=replace(cfg, margin=m),
                seed=seed,
                progress=progress,
            )
        except PlanningError as err:
            if i == len(tries) - 1:
                raise
            notes.append(f"margin {m:g} m: {err}")
            continue
        res = replace(res, margin=m, margin_notes=tuple(notes), refused_stops=tuple(refused))
        if res.status is PlanStatus.EXACT and hugs_bounds(world, res.path, start, goal, m):
            # the bounds end a run: keep the margin from them too, when a plan does
            inside = plan(
                world,
                start,
                goal,
                radius=radius,
                config=replace(cfg, margin=m),
                seed=seed,
                progress=progress,
                inset=m,
            )
            if inside.status is PlanStatus.EXACT:
                note = f"margin {m:g} m from the bounds too (the first plan ran closer)"
                res = replace(
                    inside,
                    margin=m,
                    margin_notes=(*notes, note),
                    refused_stops=(*refused, res.stop),
                )
            else:
                res = replace(res, refused_stops=(*refused, inside.stop))
        if res.status is PlanStatus.EXACT:
            return res
        notes.append(f"margin {m:g} m: no exact path ({_stopped(res, cfg)})")
        refused.append(res.stop)
        last = replace(res, margin_notes=tuple(notes), refused_stops=tuple(refused[:-1]))
    assert last is not None
    return last
