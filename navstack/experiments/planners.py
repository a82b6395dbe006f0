"""Planner comparison: each planner preset run N times (seeded) on one map, and the numbers
per preset (``navstack plan MAP --compare rrt,rrtconnect,prmstar --runs N``).

Computation only: :func:`compare_planners` plans, :func:`planner_stats` summarises; the files
(Planner Arena log and database, table, figure) are written by
:mod:`navstack.experiments.planner_report`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from navstack.errors import ConfigError
from navstack.experiments.stats import wilson_interval
from navstack.mission import plan_map
from navstack.planning import PlanResult, PlanStatus, load_preset
from navstack.world.spec import MapSpec

MAX_RUNS = 10_000
"""Most runs per preset one comparison accepts."""


def parse_presets(text: str) -> list[str]:
    """``"rrt,rrtconnect"`` -> ``["rrt", "rrtconnect"]``: comma-separated preset names (or
    preset files), each once, in order; a one-line error for none or a repeat."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise ConfigError("--compare: expected preset names separated by commas")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ConfigError(f"--compare: preset {repeated[0]!r} is given twice")
    return names


def compare_planners(
    spec: MapSpec,
    presets: Sequence[str],
    *,
    runs: int,
    seed: int = 0,
    time_budget: float | None = None,
    progress: Callable[[str, int], None] | None = None,
    turning_radius: float | None = None,
) -> dict[str, list[PlanResult]]:
    """Plan on ``spec`` with each preset ``runs`` times, seeds ``seed, seed + 1, ...``.

    Each run is :func:`navstack.mission.plan_map` (the static obstacles only, the margin
    lowered where the map needs it), as ``navstack plan`` does.

    Parameters
    ----------
    spec : MapSpec
        The map.
    presets : sequence of str
        Preset names (or preset files), each loaded before any planning starts, so a bad
        name fails at once.
    runs : int
        Runs per preset (1..:data:`MAX_RUNS`).
    seed : int
        Seed of the first run; run ``i`` uses ``seed + i`` (OMPL's RNG).
    time_budget : float, optional
        Overrides every preset's budget, s.
    progress : callable, optional
        Called with (preset, runs done) after each run.
    turning_radius : float, optional
        The robot's turning radius, m, for Dubins / Reeds-Shepp presets without their own.

    Returns
    -------
    dict of str to list of PlanResult
        The runs by preset, in the order given.
    """
    if isinstance(runs, bool) or not 1 <= runs <= MAX_RUNS:
        raise ConfigError(f"--runs must be a whole number in 1..{MAX_RUNS}, got {runs}")
    configs = {name: load_preset(name) for name in presets}
    if time_budget is not None:
        configs = {n: replace(c, time_budget=time_budget) for n, c in configs.items()}
    out: dict[str, list[PlanResult]] = {}
    for name, config in configs.items():
        out[name] = []
        for i in range(runs):
            out[name].append(plan_map(spec, config, seed=seed + i, turning_radius=turning_radius))
            if progress is not None:
                progress(name, i + 1)
    return out


@dataclass(frozen=True, kw_only=True)
class PlannerStats:
    """One preset's numbers over its runs (times in s, lengths in m).

    Attributes
    ----------
    preset : str
        Preset name.
    algorithm : str
        The OMPL planner it runs.
    runs, solved : int
        Runs, and runs with an exact path.
    success_low, success_high : float
        Wilson 95 % interval of the success rate.
    time_median, time_q1, time_q3 : float
        Planning time (OMPL's solve of the plan returned) over all runs: median and
        quartiles.
    length_median, length_q1, length_q3 : float
        Length of the (simplified) path over the solved runs (NaN if none).
    length_min : float
        Shortest path found, m (NaN if none).
    vertices_median : float
        Median vertex count of the planner's graph.
    """

    preset: str
    algorithm: str
    runs: int
    solved: int
    success_low: float
    success_high: float
    time_median: float
    time_q1: float
    time_q3: float
    length_median: float
    length_q1: float
    length_q3: float
    length_min: float
    vertices_median: float

    @property
    def success(self) -> float:
        """Fraction of runs with an exact path."""
        return self.solved / self.runs if self.runs else math.nan


def _quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    if not values:
        return math.nan, math.nan, math.nan
    q1, q2, q3 = np.percentile(np.asarray(values, dtype=np.float64), (25, 50, 75))
    return float(q2), float(q1), float(q3)


def planner_stats(results: Mapping[str, Sequence[PlanResult]]) -> list[PlannerStats]:
    """The per-preset numbers of a comparison, in the order of ``results``."""
    out = []
    for name, runs in results.items():
        exact = [r for r in runs if r.status is PlanStatus.EXACT]
        t = _quartiles([r.planning_time for r in runs])
        length = _quartiles([r.length for r in exact])
        lo, hi = wilson_interval(len(exact), len(runs))
        out.append(
            PlannerStats(
                preset=name,
                algorithm=runs[0].planner if runs else "",
                runs=len(runs),
                solved=len(exact),
                success_low=lo,
                success_high=hi,
                time_median=t[0],
                time_q1=t[1],
                time_q3=t[2],
                length_median=length[0],
                length_q1=length[1],
                length_q3=length[2],
                length_min=min((r.length for r in exact), default=math.nan),
                vertices_median=float(np.median([r.vertex_count for r in runs])) if runs else 0,
            )
        )
    return out
