"""Which goal sources the robots' compiled loops run, and the code each loop's kernel reads.

The unicycle's and the quad-rotor's whole-run kernels (``navstack/robots/*/fast.py``) run a
static goal (:class:`~navstack.sim.loop.StaticGoal`) or a :class:`PathFollower` of the run's
dimension, either one alone or behind a :class:`Navigator` with nothing pending (a path
follower only); every other goal source runs in the Python loop.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from navstack.sequencing.follower import PathFollower
from navstack.sequencing.navigator import Navigator
from navstack.sim.loop import StaticGoal

GOAL_STATIC, GOAL_FOLLOWER = 0, 1
"""Goal-source codes of the compiled loops' ``run_ticks``."""


class CompiledGoal(NamedTuple):
    """A goal source as a compiled loop runs it."""

    kind: int
    """:data:`GOAL_STATIC` or :data:`GOAL_FOLLOWER`."""
    final: tuple[float, ...]
    """Where the run ends, m."""
    navigator: Navigator | None
    """The navigator the follower runs behind, if any."""
    follower: PathFollower | None
    """The path follower (``None`` for a static goal)."""


def compiled_goal(source: Any, dim: int) -> CompiledGoal | None:
    """``source`` (the simulation's goal source) as a compiled loop of dimension ``dim`` runs
    it, or ``None`` when the Python loop must run its next tick (module docstring)."""
    final = source.final_goal
    if final is None:
        return None
    nav = source if isinstance(source, Navigator) else None
    inner = nav.source if nav is not None else source
    if isinstance(inner, PathFollower):
        if inner.path.shape[1] != dim:
            return None
        kind, follower = GOAL_FOLLOWER, inner
    elif isinstance(inner, StaticGoal) and nav is None:
        kind, follower = GOAL_STATIC, None
    else:
        return None
    if nav is not None and nav.pending:
        return None
    return CompiledGoal(kind, final, nav, follower)
