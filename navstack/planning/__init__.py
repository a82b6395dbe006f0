"""Global planning over the static map.

Contract: :func:`plan` (OMPL RRT / RRT* and the other geometric planners, in
:mod:`navstack.planning.ompl_planner`; curves of bounded curvature in
:mod:`navstack.planning.turning`, reached through
:func:`~navstack.planning.margins.plan_with_margins`) takes a
:class:`~navstack.world.World` built from the **static** obstacles only, a start, a goal, the
avoidance radius r and a :class:`PlannerConfig`, and returns a :class:`PlanResult` (status
exact / approximate / failed, the path as a numpy array, timings, the search tree, what
stopped the solve). Every state and segment of a returned path keeps ``r + margin`` from every
static obstacle. The same seed gives the same path unless the wall-clock fail-safe ends a
solve (``PlanResult.stop``). Presets by name live in the repository's ``planners/`` folder
(:func:`load_preset`).
"""

from navstack.planning.algorithms import ALGORITHMS
from navstack.planning.config import PlannerConfig
from navstack.planning.ompl_planner import PlanningError, path_is_valid, plan
from navstack.planning.presets import load_preset, preset_names
from navstack.planning.types import PlannerTree, PlanResult, PlanStatus, StopReason, path_length

__all__ = [
    "ALGORITHMS",
    "PlanResult",
    "PlanStatus",
    "PlannerConfig",
    "PlannerTree",
    "PlanningError",
    "StopReason",
    "load_preset",
    "path_is_valid",
    "path_length",
    "plan",
    "preset_names",
]
