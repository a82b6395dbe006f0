"""Figures of a plan and its execution (thesis Fig 3.5 and 3.6).

- :func:`plan_figure`: the map (static obstacles black, unplanned red), the planner's tree in
  light grey, the planned path with its waypoints, and, when given, the driven path in blue
  with its avoidance stretches; start and goal asterisks.
- :func:`components_figure`: x and y of the driven path over time with the waypoint reference
  the sequencer handed out (orange, dotted), avoidance intervals shaded.

Artists carry gids: ``"tree"``, ``"plan"``, ``"plan:raw"``, ``"path:<label>"``,
``"reference:x"`` / ``"reference:y"``, ``"position:x"`` / ``"position:y"``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.artist import Artist
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.planning.types import PlanResult, path_length
from navstack.robots.unicycle.figures import (
    PATH_COLORS,
    draw_run_path,
    map_legend_handles,
    outcome_text,
    set_time_limits,
    shade_unsafe,
    unsafe_handle,
)
from navstack.robots.unicycle.result import SimResult
from navstack.viz.map_artist import draw_map
from navstack.world.spec import MapSpec

TREE_COLOR = "0.8"
"""Light grey of the planner's tree (thesis Fig 3.5)."""
PLAN_COLOR = "black"
"""Colour of the planned path (dotted)."""
RAW_COLOR = "0.45"
"""Colour of the planner's raw path before simplification (grey, fine dots)."""
REFERENCE_COLOR = "tab:orange"
"""Colour of the waypoint reference in the components figure (dotted)."""
REPLAN_COLOR = "tab:purple"
"""Colour of the paths found by replanning."""


MAX_MARKED_WAYPOINTS = 60
"""Paths with more vertices than this (a sampled curve) are drawn without waypoint dots."""


def waypoint_marker(path: NDArray[np.float64]) -> str:
    """``"o"`` for a path of waypoints, ``""`` for a densely sampled curve (Dubins,
    Reeds-Shepp), whose dots would hide the line."""
    return "o" if path.shape[0] <= MAX_MARKED_WAYPOINTS else ""


def plan_figure(
    spec: MapSpec,
    plan: PlanResult,
    run: SimResult | None = None,
    replans: Sequence[NDArray[np.float64]] = (),
) -> Figure:
    """The map, the planner's tree, the plan, the replanned paths and (optionally) the driven
    path.

    Parameters
    ----------
    spec : MapSpec
        The 2-D map (its unplanned obstacles are drawn red though the planner never saw them).
    plan : PlanResult
        The plan, with its tree.
    run : SimResult, optional
        The execution of the plan.
    replans : sequence of ndarray, shape (n, 2)
        The paths found by replanning during the run, in order.

    Returns
    -------
    matplotlib.figure.Figure
        One equal-aspect axes with a legend outside on the right.
    """
    if spec.dim != 2:
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; plan_figure draws 2-D maps only")
    fig = Figure(figsize=(9.0, 6.4), layout="constrained")
    ax = fig.add_subplot()
    segs = plan.tree.segments[:, :, :2]
    ax.add_collection(LineCollection(list(segs), colors=TREE_COLOR, linewidths=0.6, gid="tree"))
    draw_map(ax, spec)
    if plan.simplified and plan.raw_path.shape[0]:
        ax.plot(
            plan.raw_path[:, 0],
            plan.raw_path[:, 1],
            color=RAW_COLOR,
            linewidth=0.7,
            linestyle=(0, (1, 2)),
            alpha=0.8,
            gid="plan:raw",
            zorder=2,
        )
    if plan.path.shape[0]:
        ax.plot(
            plan.path[:, 0],
            plan.path[:, 1],
            color=PLAN_COLOR,
            linewidth=1.0,
            linestyle=":",
            marker=waypoint_marker(plan.path),
            markersize=3,
            gid="plan",
            zorder=2,
        )
    handles: list[Artist] = [
        Line2D([], [], color=TREE_COLOR, linewidth=1.0, label=f"{plan.planner} tree"),
        Line2D(
            [],
            [],
            color=PLAN_COLOR,
            linestyle=":",
            marker=waypoint_marker(plan.path),
            markersize=3,
            label=f"plan ({plan.status.value}, {plan.length:.1f} m)",
        ),
    ]
    if plan.simplified and plan.raw_path.shape[0]:
        handles.append(
            Line2D(
                [],
                [],
                color=RAW_COLOR,
                linewidth=0.7,
                linestyle=(0, (1, 2)),
                alpha=0.8,
                label=f"raw {plan.planner} path, before simplifying "
                f"({path_length(plan.raw_path):.1f} m)",
            )
        )
    for i, path in enumerate(replans):
        ax.plot(
            path[:, 0],
            path[:, 1],
            color=REPLAN_COLOR,
            linewidth=1.0,
            linestyle="--",
            marker="s",
            markersize=2.5,
            gid=f"replan:{i}",
            zorder=2,
        )
    if replans:
        handles.append(
            Line2D(
                [],
                [],
                color=REPLAN_COLOR,
                linestyle="--",
                marker="s",
                markersize=2.5,
                label=f"replanned ({len(replans)})",
            )
        )
    if run is not None:
        draw_run_path(ax, "run", run, PATH_COLORS[0], f"driven: {outcome_text(run)}")
        handles.insert(0, next(h for h in ax.get_lines() if h.get_gid() == "path:run"))
    ax.legend(
        handles=[*handles, *map_legend_handles(spec, [run] if run is not None else [])],
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
        fontsize=8,
    )
    ax.set_title(f"{spec.name}: {plan.planner} plan, {plan.vertex_count} vertices")
    return fig


def components_figure(
    run: SimResult, *, reference_label: str = "waypoint reference", title: str | None = None
) -> Figure:
    """x and y over time with the reference the controller was given (thesis Fig 3.6).

    Parameters
    ----------
    run : SimResult
        The run; its per-tick ``goal`` is the reference (the sequencer's waypoint, or the
        tele-operator's point).
    reference_label : str
        Legend text of the reference.
    title : str, optional
        Title above the plots (default: the run's outcome).

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes sharing time.
    """
    fig = Figure(figsize=(8.0, 5.6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, column, name in ((axes[0], 0, "x"), (axes[1], 1, "y")):
        shade_unsafe(ax, run)
        ax.plot(
            run.t,
            run.goal[:, column],
            color=REFERENCE_COLOR,
            linestyle=":",
            linewidth=1.6,
            drawstyle="steps-post",
            gid=f"reference:{name}",
        )
        ax.plot(
            run.t, run.state[:, column], color=PATH_COLORS[0], linewidth=1.4, gid=f"position:{name}"
        )
        ax.set_ylabel(f"{name} (m)")
        ax.grid(True, linewidth=0.3, alpha=0.6)
        set_time_limits(ax, run)
    axes[1].set_xlabel("t (s)")
    axes[0].set_title(title if title is not None else outcome_text(run), fontsize=10)
    handles = [
        Line2D([], [], color=PATH_COLORS[0], linewidth=1.4, label="robot"),
        Line2D([], [], color=REFERENCE_COLOR, linestyle=":", linewidth=1.6, label=reference_label),
        unsafe_handle(),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8)
    return fig
