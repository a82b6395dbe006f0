"""Figures of a tele-operated run (thesis Fig 3.3 and Fig 3.4), from a SimResult only.

The reference of a tele-operated run is the goal the controller was given each tick
(``SimResult.goal``): the robot position plus 1 m in the direction of the last key, so it jumps
where the operator changes key. Functions build a new :class:`matplotlib.figure.Figure`
without pyplot and return it.

Artists carry a ``gid``: ``"path"``, ``"reference"``, ``"avoidance"``, ``"start"`` and
``"final"`` in the path figure; ``"x"``, ``"y"``, ``"x_ref"``, ``"y_ref"`` and ``"unsafe"``
(each shaded ζ = 1 interval) in the components figure.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from navstack.errors import ConfigError
from navstack.robots.unicycle.figures import AVOIDANCE_COLOR, outcome_text
from navstack.robots.unicycle.result import SimResult
from navstack.viz.map_artist import ASTERISK, GOAL_COLOR, draw_map
from navstack.viz.planning import components_figure
from navstack.world.spec import MapSpec

PATH_COLOR = "tab:blue"
"""Colour of the robot's path (thesis: blue)."""
REFERENCE_PATH_COLOR = "black"
"""Colour of the reference in the path figure (thesis Fig 3.3: dotted black)."""


def _check(result: SimResult) -> None:
    if result.ticks == 0:
        raise ConfigError("the run has no ticks to plot")


def draw_map_without_goal(ax: Axes, spec: MapSpec) -> None:
    """:func:`~navstack.viz.map_artist.draw_map` less the goal marker (a teleop run has none)."""
    draw_map(ax, spec)
    for line in list(ax.get_lines()):
        if line.get_gid() == "goal":
            line.remove()


def teleop_path_figure(spec: MapSpec, result: SimResult, *, title: str | None = None) -> Figure:
    """Thesis Fig 3.3: the map, the tele-operation reference and the robot's path.

    Parameters
    ----------
    spec : MapSpec
        The 2-D map of the run.
    result : SimResult
        A tele-operated run.
    title : str, optional
        Axes title; default: the map name and how the run ended.

    Returns
    -------
    matplotlib.figure.Figure
        Reference dotted black, path blue with its ζ = 1 stretches overdrawn orange, the start
        as a green asterisk and the final position as a magenta one.

    Raises
    ------
    ConfigError
        If the map is not 2-D or the run is empty.
    """
    _check(result)
    fig = Figure(figsize=(8.6, 6.0), layout="constrained")
    ax = fig.add_subplot()
    draw_map_without_goal(ax, spec)
    x, y = result.state[:, 0], result.state[:, 1]
    ax.plot(
        result.goal[:, 0],
        result.goal[:, 1],
        color=REFERENCE_PATH_COLOR,
        linestyle=":",
        linewidth=1.2,
        label="tele-operation reference",
        gid="reference",
        zorder=3,
    )
    ax.plot(x, y, color=PATH_COLOR, linewidth=1.6, label="robot path", gid="path", zorder=4)
    on = result.zeta.astype(bool)
    keep = on.copy()
    keep[1:] |= on[:-1]
    ax.plot(
        np.where(keep, x, np.nan),
        np.where(keep, y, np.nan),
        color=AVOIDANCE_COLOR,
        linewidth=2.6,
        label="avoidance (ζ = 1)",
        gid="avoidance",
        zorder=4.5,
    )
    marker: dict[str, Any] = {
        "marker": ASTERISK,
        "markersize": 12,
        "markeredgewidth": 1.8,
        "linestyle": "none",
    }
    ax.plot([x[-1]], [y[-1]], color=GOAL_COLOR, label="final position", gid="final", **marker)
    handles = [
        *ax.get_lines(),
        Patch(facecolor="black", label="static obstacle"),
        Patch(facecolor="red", label="unplanned obstacle"),
        Line2D([], [], color="gray", linestyle="--", linewidth=1.0, label="avoidance region"),
    ]
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8
    )
    ax.set_title(title if title is not None else f"{spec.name}: {outcome_text(result)}")
    return fig


def teleop_components_figure(result: SimResult) -> Figure:
    """Thesis Fig 3.4: x(t) and y(t) of the robot and of the reference.

    Parameters
    ----------
    result : SimResult
        A tele-operated run.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows sharing the time axis, x (m) and y (m): the robot solid blue, the reference
        dotted orange, ζ = 1 intervals shaded light red.

    Raises
    ------
    ConfigError
        If the run is empty.
    """
    _check(result)
    return components_figure(
        result,
        reference_label="tele-operation reference",
        title=f"tele-operation path components: {outcome_text(result)}",
    )


__all__ = ["draw_map_without_goal", "teleop_components_figure", "teleop_path_figure"]
