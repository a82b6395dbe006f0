"""The planner-comparison figure (``navstack plan MAP --compare ...``), from plan results
only: success rate with its Wilson 95 % interval, planning time and path length per preset.

Artists carry gids: ``"success:<preset>"`` (each bar), ``"time:<preset>"`` and
``"length:<preset>"`` (each preset's run values, drawn as points over its box).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from navstack.experiments.stats import wilson_interval
from navstack.planning import PlanResult, PlanStatus
from navstack.world.spec import MapSpec


def comparison_figure(spec: MapSpec, results: Mapping[str, Sequence[PlanResult]]) -> Figure:
    """Three panels side by side, one column of each per preset: success rate (bar, Wilson
    95 % interval as an error bar), planning time of every run (log axis, ms) and path length
    of every run with an exact path (m), each over its box plot.

    Parameters
    ----------
    spec : MapSpec
        The map (its name heads the figure).
    results : mapping of str to sequence of PlanResult
        The runs by preset.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes: success, time, length.
    """
    names = list(results)
    n = len(names)
    fig = Figure(figsize=(max(9.0, 1.2 * n + 6.0), 4.2), layout="constrained")
    ax_s, ax_t, ax_l = fig.subplots(1, 3)
    x = np.arange(n)
    rng = np.random.default_rng(0)  # horizontal jitter of the points only
    for i, name in enumerate(names):
        runs = results[name]
        ok = [r for r in runs if r.status is PlanStatus.EXACT]
        rate = len(ok) / len(runs) if runs else 0.0
        lo, hi = wilson_interval(len(ok), len(runs))
        ax_s.bar([i], [100 * rate], color=f"C{i}", gid=f"success:{name}")
        ax_s.errorbar([i], [100 * rate], yerr=[[100 * (rate - lo)], [100 * (hi - rate)]],
                      color="black", capsize=4, linewidth=1.0)  # fmt: skip
        times = np.array([1000 * r.planning_time for r in runs])
        lengths = np.array([r.length for r in ok])
        for ax, values, what in ((ax_t, times, "time"), (ax_l, lengths, "length")):
            if values.size:
                ax.boxplot([values], positions=[i], widths=0.5, showfliers=False)
                jitter = i + rng.uniform(-0.15, 0.15, values.size)
                ax.plot(jitter, values, "o", color=f"C{i}", markersize=3, alpha=0.7,
                        gid=f"{what}:{name}")  # fmt: skip
    for ax in (ax_s, ax_t, ax_l):
        ax.set_xticks(x, names, rotation=30, ha="right")
        ax.set_xlim(-0.6, n - 0.4)
        ax.grid(True, axis="y", linewidth=0.3, alpha=0.6)
    ax_s.set_ylim(0, 105)
    ax_s.set_ylabel("success (%, Wilson 95 %)")
    ax_t.set_yscale("log")
    ax_t.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax_t.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax_t.yaxis.set_minor_formatter(NullFormatter())
    ax_t.set_ylabel("planning time (ms)")
    ax_l.set_ylabel("path length (m, exact paths)")
    runs_n = max((len(v) for v in results.values()), default=0)
    fig.suptitle(f"{spec.name}: planner comparison, {runs_n} seeded runs per preset")
    return fig
