"""The sweep figure of an experiment: a metric of each swept run against the swept setting.

Built from plain numbers (a :class:`~navstack.reproduce.runner.SweepResult`'s series) without
pyplot; the caller saves it. One panel per metric; each run is one line; the value from
which a thesis result holds is a dashed vertical line. Artists carry a ``gid``:
``"series:<metric>:<run>"`` for the curves and ``"threshold:<metric>"`` for the line.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from matplotlib.figure import Figure


def sweep_figure(
    setting: str,
    values: Sequence[float],
    panels: Mapping[str, Mapping[str, Sequence[float]]],
    thresholds: Mapping[str, float | None],
    *,
    unit: str = "",
) -> Figure:
    """Each panel's runs against the swept values.

    Parameters
    ----------
    setting : str
        Name of the swept setting (the x-axis label).
    values : sequence of float, shape (n,)
        The swept values.
    panels : mapping
        Metric name -> (run label -> its n values of that metric).
    thresholds : mapping
        Metric name -> the swept value from which the thesis result on it holds (None: none).
    unit : str, optional
        Unit of the swept setting, for the axis label.

    Returns
    -------
    Figure
        One row of panels.
    """
    if not panels:
        raise ValueError("no metrics to draw")
    fig = Figure(figsize=(4.2 * len(panels) + 0.4, 3.6), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (metric, series) in zip(axes, panels.items(), strict=True):
        for label, ys in series.items():
            if len(ys) != len(values):
                raise ValueError(
                    f"run {label!r} has {len(ys)} values of {metric}, not {len(values)}"
                )
            (line,) = ax.plot(values, ys, marker=".", label=label)
            line.set_gid(f"series:{metric}:{label}")
        x = thresholds.get(metric)
        if x is not None and math.isfinite(x):
            ax.axvline(x, color="0.3", linestyle="--", linewidth=1.0, gid=f"threshold:{metric}")
            ax.annotate(
                f"{x:.3g}", (x, 1.0), xycoords=("data", "axes fraction"), ha="left", va="top"
            )
        ax.set_xlabel(f"{setting} ({unit})" if unit else setting)
        ax.set_ylabel(metric)
        ax.grid(True, linewidth=0.3, alpha=0.6)
        ax.legend(fontsize="small")
    return fig
