"""Figures of a Monte Carlo report, drawn from :class:`~navstack.experiments.report.GroupStats`.

Every function takes computed groups, builds a new :class:`matplotlib.figure.Figure` without
pyplot and returns it; the caller saves it. Groups outside the thesis's assumptions are drawn
hatched and labelled ``(outside)``. Artists carry a ``gid``: ``"success:<label>"`` for each
success bar, ``"hist:<label>"`` for each clearance histogram, ``"zero"`` for the r boundary.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from navstack.experiments.stats import GroupStats

_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan")


def _color(i: int) -> str:
    return _COLORS[i % len(_COLORS)]


def _height(n: int) -> float:
    return max(2.5, 0.9 + 0.45 * n)


def success_figure(groups: Sequence[GroupStats]) -> Figure:
    """Horizontal bars of the success rate with Wilson 95 % error bars, one per group."""
    fig = Figure(figsize=(8, _height(len(groups))), layout="constrained")
    ax = fig.add_subplot()
    y = np.arange(len(groups))
    for i, g in enumerate(groups):
        rate = 100 * g.success_rate if g.ran else 0.0
        bar = ax.barh(
            i, rate, color=_color(i), hatch=None if g.within else "//", alpha=0.8, height=0.6
        )
        bar.patches[0].set_gid(f"success:{g.label}")
        if g.ran:
            lo, hi = 100 * g.success_low, 100 * g.success_high
            ax.errorbar(rate, i, xerr=[[rate - lo], [hi - rate]], color="k", capsize=4)
            ax.text(min(hi + 1, 101), i, f"{rate:.1f} % (n = {g.ran})", va="center", fontsize=8)
    ax.set_yticks(y, [g.label for g in groups], fontsize=8)
    ax.set_xlim(0, 115)
    ax.set_xlabel("reached the goal, % of trials (Wilson 95 % interval)")
    ax.invert_yaxis()
    return fig


def clearance_histogram(groups: Sequence[GroupStats], bins: int = 40) -> Figure:
    """Histograms of each trial's minimum clearance minus r, with the boundary at 0."""
    fig = Figure(figsize=(8, 4), layout="constrained")
    ax = fig.add_subplot()
    data = [g.samples["min_clearance_minus_r"] for g in groups]
    finite = np.concatenate([d for d in data if d.size] or [np.zeros(1)])
    lo, hi = min(float(finite.min()), 0.0), float(finite.max())
    edges = np.linspace(lo - 0.01, hi + 0.01, bins + 1)
    for i, (g, d) in enumerate(zip(groups, data, strict=True)):
        if d.size == 0:
            continue
        before = len(ax.patches)
        ax.hist(
            d,
            bins=list(edges),
            histtype="step",
            linewidth=1.5,
            color=_color(i),
            linestyle="-" if g.within else "--",
            label=f"{g.label} (worst {g.worst_clearance_minus_r:+.5f} m)",
        )
        for p in ax.patches[before:]:
            p.set_gid(f"hist:{g.label}")
    ax.axvline(0.0, color="red", linewidth=1.0, gid="zero")
    ax.set_xlabel("min clearance − r over the run, m (left of the red line: avoidance region)")
    ax.set_ylabel("trials")
    ax.legend(fontsize=7)
    return fig


def box_figure(groups: Sequence[GroupStats], key: str, label: str, *, scale: float = 1.0) -> Figure:
    """Box plots of one sample (``GroupStats.samples[key]`` times ``scale``), one per group."""
    fig = Figure(figsize=(8, _height(len(groups))), layout="constrained")
    ax = fig.add_subplot()
    data = [g.samples[key] * scale for g in groups]
    shown = [i for i, d in enumerate(data) if d.size]
    if shown:
        parts = ax.boxplot(
            [data[i] for i in shown],
            positions=shown,
            orientation="horizontal",
            widths=0.6,
            patch_artist=True,
            flierprops={"markersize": 2},
        )
        for i, box in zip(shown, parts["boxes"], strict=True):
            box.set_facecolor(_color(i))
            box.set_alpha(0.5)
            if not groups[i].within:
                box.set_hatch("//")
    ax.set_yticks(
        range(len(groups)),
        [f"{g.label} (n = {d.size})" for g, d in zip(groups, data, strict=True)],
        fontsize=8,
    )
    ax.set_ylim(len(groups) - 0.5, -0.5)
    ax.set_xlabel(label)
    return fig
