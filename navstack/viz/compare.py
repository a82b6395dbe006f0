"""Figures of the avoidance-layer comparison (:class:`~navstack.experiments.compare.LayerStats`).

Each function builds a new :class:`matplotlib.figure.Figure` without pyplot and returns it;
one row per scenario and layer, coloured by layer, the rows of a scenario together.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from navstack.experiments.stats import LayerStats

LAYER_COLORS = {"shared": "tab:blue", "apf": "tab:orange", "dwa": "tab:green", "cbf": "tab:purple"}


def _color(layer: str) -> str:
    return LAYER_COLORS.get(layer, "tab:gray")


def _label(g: LayerStats) -> str:
    spec = g.spec.removeprefix("compare_")
    return f"{spec}: {g.label}"


def _legend(fig: Figure, groups: Sequence[LayerStats]) -> None:
    layers = list(dict.fromkeys(g.layer for g in groups))
    fig.legend(
        handles=[Patch(color=_color(k), label=k) for k in layers],
        loc="outside upper center",
        ncols=len(layers),
        fontsize=8,
    )


def success_by_layer(groups: Sequence[LayerStats]) -> Figure:
    """Success rate with Wilson 95 % error bars, one horizontal bar per scenario and layer."""
    fig = Figure(figsize=(8, max(3.0, 1.0 + 0.3 * len(groups))), layout="constrained")
    ax = fig.add_subplot()
    for i, g in enumerate(groups):
        rate = 100 * g.success_rate if g.ran else 0.0
        ax.barh(i, rate, color=_color(g.layer), height=0.7, hatch=None if g.within else "//")
        if g.ran:
            lo, hi = 100 * g.success_low, 100 * g.success_high
            ax.errorbar(rate, i, xerr=[[rate - lo], [hi - rate]], color="k", capsize=3)
            ax.text(min(hi + 1, 101), i, f"{rate:.1f} % (n = {g.ran})", va="center", fontsize=7)
    ax.set_yticks(np.arange(len(groups)), [_label(g) for g in groups], fontsize=7)
    ax.set_xlim(0, 120)
    ax.set_xlabel("reached the goal, % of trials (Wilson 95 % interval)")
    ax.invert_yaxis()
    _legend(fig, groups)
    return fig


def clearance_by_layer(groups: Sequence[LayerStats]) -> Figure:
    """Box plots of each trial's minimum clearance less r, the region's edge at 0."""
    fig = Figure(figsize=(8, max(3.0, 1.0 + 0.3 * len(groups))), layout="constrained")
    ax = fig.add_subplot()
    data = [g.samples["clearance"] for g in groups]
    kept = [i for i, d in enumerate(data) if d.size]
    if kept:
        box = ax.boxplot(
            [data[i] for i in kept],
            positions=kept,
            orientation="horizontal",
            widths=0.6,
            patch_artist=True,
            showfliers=True,
            flierprops={"markersize": 2},
        )
        for i, patch in zip(kept, box["boxes"], strict=True):
            patch.set_facecolor(_color(groups[i].layer))
    ax.axvline(0.0, color="red", linewidth=1.0, gid="zero")
    ax.set_xscale("symlog", linthresh=0.05)
    ax.set_yticks(np.arange(len(groups)), [_label(g) for g in groups], fontsize=7)
    ax.set_ylim(len(groups) - 0.5, -0.5)
    ax.set_xlabel("min clearance − r over the run, m (symlog; left of the red line: the region)")
    _legend(fig, groups)
    return fig
