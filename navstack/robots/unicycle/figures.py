"""Figures of unicycle runs, drawn from :class:`~navstack.sim.SimResult` objects only.

Every function takes finished results (compute first, then plot), builds a new
:class:`matplotlib.figure.Figure` without pyplot (no global state, no window) and returns it;
the caller saves it. ``results`` maps a label (usually the law's name) to its run; runs are
drawn in the mapping's order, one column each where the figure has columns.

Artists that tests and callers may want to find carry a ``gid``: ``"path:<label>"``,
``"avoidance:<label>"`` and ``"final:<label>"`` for the path lines, ``"unsafe"`` for each
shaded ζ = 1 interval, ``"nu"``, ``"omega"``, ``"V"`` and ``"clearance"`` for the time series,
``"boundary"`` for the zero line of the clearance plot, ``"min"`` for its minimum marker and
``"min:label"`` for the minimum's annotation (above the axes, naming the obstacle). Legends
list only what is drawn (:func:`map_legend_handles`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle.result import SimResult
from navstack.sim.status import ExitStatus
from navstack.viz.map_artist import ASTERISK, GOAL_COLOR, START_COLOR, draw_map, track_handle
from navstack.viz.nearest import nearest_obstacle
from navstack.world.spec import MapSpec

PATH_COLORS = (
    "tab:blue",
    "tab:purple",
    "tab:cyan",
    "tab:brown",
    "tab:olive",
    "tab:pink",
    "tab:gray",
    "navy",
)
"""Path colours, in run order (a single run is always blue)."""
AVOIDANCE_COLOR = "tab:orange"
"""Colour of the ζ = 1 (avoidance) stretches overdrawn on a path."""
UNSAFE_COLOR = "#ff9999"
"""Face colour of the shaded ζ = 1 time intervals (light red)."""
UNSAFE_ALPHA = 0.45
"""Opacity of the shaded ζ = 1 time intervals."""

_COLUMN_WIDTH = 4.6
"""Width of one run's column, inches."""


def _check(results: Mapping[str, SimResult]) -> None:
    if not results:
        raise ConfigError("no results to plot")


def _check_map(spec: MapSpec) -> None:
    if spec.dim != 2:
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; unicycle figures need a 2-D map")


def outcome_text(result: SimResult) -> str:
    """How a run ended, in words, e.g. ``"reached goal at t = 27.3 s"``.

    Parameters
    ----------
    result : SimResult
        A finished run.

    Returns
    -------
    str
        ``"reached goal at t = <s> s"`` for a clean run; otherwise the exit status and the time
        the run ended, e.g. ``"stalled at t = 43.5 s"``; a run that entered the avoidance
        region but still got to the goal reads
        ``"avoidance violation, reached goal at t = <s> s"``.
    """
    m = result.metrics()
    if result.status is ExitStatus.REACHED_GOAL:
        return f"reached goal at t = {m.time_to_goal:.1f} s"
    words = result.status.value.replace("_", " ")
    if result.reached_goal:
        return f"{words}, reached goal at t = {m.time_to_goal:.1f} s"
    return f"{words} at t = {m.duration:.1f} s"


def _time_to_goal_text(result: SimResult) -> str:
    m = result.metrics()
    if result.reached_goal:
        extra = "" if result.status is ExitStatus.REACHED_GOAL else " (avoidance violation)"
        return f"time to goal: {m.time_to_goal:.1f} s{extra}"
    return f"goal not reached: {result.status.value.replace('_', ' ')} at t = {m.duration:.1f} s"


def _column_title(label: str, result: SimResult, map_name: str | None = None) -> str:
    head = f"{map_name}: {label}" if map_name else label
    return f"{head}\n{outcome_text(result)}"


def _path_colors(n: int) -> list[str]:
    return [PATH_COLORS[k % len(PATH_COLORS)] for k in range(n)]


def _avoidance_xy(result: SimResult) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """x, y with every point outside a ζ = 1 stretch set to NaN.

    The tick after each stretch is kept so the overdrawn piece reaches the point where the
    robot switched back to tracking.
    """
    on = result.zeta.astype(bool)
    keep = on.copy()
    keep[1:] |= on[:-1]
    x = np.where(keep, result.state[:, 0], np.nan)
    y = np.where(keep, result.state[:, 1], np.nan)
    return x, y


def draw_run_path(ax: Axes, label: str, result: SimResult, color: str, legend_label: str) -> None:
    """A run's path, its avoidance stretches and its final position."""
    x, y = result.state[:, 0], result.state[:, 1]
    ax.plot(x, y, color=color, linewidth=1.6, label=legend_label, gid=f"path:{label}", zorder=3)
    ax_x, ax_y = _avoidance_xy(result)
    ax.plot(ax_x, ax_y, color=AVOIDANCE_COLOR, linewidth=2.6, gid=f"avoidance:{label}", zorder=4)
    if result.ticks:
        ax.plot(
            [x[-1]],
            [y[-1]],
            marker="o",
            markersize=7,
            markerfacecolor=color,
            markeredgecolor="black",
            linestyle="none",
            gid=f"final:{label}",
            zorder=6,
        )


def map_legend_handles(
    spec: MapSpec,
    results: Sequence[SimResult] = (),
    *,
    show_regions: bool = True,
) -> list[Artist]:
    """Proxy legend entries for what :func:`~navstack.viz.map_artist.draw_map` and
    :func:`draw_run_path` drew, and nothing else.

    Parameters
    ----------
    spec : MapSpec
        The map drawn: "static obstacle" only if it has static obstacles, "unplanned
        obstacle" only if it has unplanned ones, the track entry only if one moves.
    results : sequence of SimResult
        The runs drawn: "final position" only with a run, "avoidance (ζ = 1)" only if some
        run has a ζ = 1 tick.
    show_regions : bool
        Whether avoidance regions were outlined.

    Returns
    -------
    list of Artist
        Legend proxies, each with its label.
    """
    marker: dict[str, Any] = {
        "marker": ASTERISK,
        "markersize": 10,
        "markeredgewidth": 1.6,
        "linestyle": "none",
    }
    handles: list[Artist] = []
    if any(bool(np.any(r.zeta)) for r in results):
        handles.append(
            Line2D([], [], color=AVOIDANCE_COLOR, linewidth=2.6, label="avoidance (ζ = 1)")
        )
    if any(r.ticks for r in results):
        handles.append(
            Line2D(
                [],
                [],
                marker="o",
                markersize=7,
                markerfacecolor="white",
                markeredgecolor="black",
                linestyle="none",
                label="final position",
            )
        )
    handles += [
        Line2D([], [], color=START_COLOR, label="start", **marker),
        Line2D([], [], color=GOAL_COLOR, label="goal", **marker),
    ]
    if spec.obstacles:
        handles.append(Patch(facecolor="black", label="static obstacle"))
    if spec.unplanned:
        handles.append(Patch(facecolor="red", label="unplanned obstacle"))
    if spec.motion:
        handles.append(track_handle())
    if show_regions and (spec.obstacles or spec.unplanned):
        handles.append(
            Line2D([], [], color="gray", linestyle="--", linewidth=1.0, label="avoidance region")
        )
    return handles


def unsafe_handle() -> Patch:
    return Patch(facecolor=UNSAFE_COLOR, alpha=UNSAFE_ALPHA, label="ζ = 1 (avoidance)")


def shade_unsafe(ax: Axes, result: SimResult) -> None:
    """Shade each ζ = 1 interval of the run (one ``axvspan`` with gid ``"unsafe"`` each)."""
    for start, end in result.unsafe_intervals():
        ax.axvspan(
            start,
            end,
            facecolor=UNSAFE_COLOR,
            alpha=UNSAFE_ALPHA,
            linewidth=0,
            gid="unsafe",
            zorder=0,
        )


def set_time_limits(ax: Axes, result: SimResult) -> None:
    if result.ticks:
        ax.set_xlim(0.0, max(float(result.t[-1]) + result.dt, result.dt))


def _plot_velocity(ax_nu: Axes, ax_omega: Axes, result: SimResult) -> None:
    for ax, column, gid, color in (
        (ax_nu, 0, "nu", "tab:blue"),
        (ax_omega, 1, "omega", "tab:green"),
    ):
        shade_unsafe(ax, result)
        ax.plot(result.t, result.command[:, column], color=color, linewidth=1.2, gid=gid)
        ax.axhline(0.0, color="black", linewidth=0.5, zorder=1)
        ax.grid(True, linewidth=0.3, alpha=0.6)
        set_time_limits(ax, result)
    ax_nu.set_ylabel("ν (m/s)")
    ax_omega.set_ylabel("ω (rad/s)")


def _log_lyapunov(results: Mapping[str, SimResult]) -> bool:
    """Whether V can go on a log axis: every value of every run finite and positive."""
    return all(bool(np.all(np.isfinite(r.lyapunov) & (r.lyapunov > 0))) for r in results.values())


def _plot_lyapunov(ax: Axes, result: SimResult, *, log: bool) -> None:
    shade_unsafe(ax, result)
    ax.plot(result.t, result.lyapunov, color="tab:purple", linewidth=1.2, gid="V")
    if log:
        ax.set_yscale("log")
    ax.set_ylabel("V (m²)")
    ax.grid(True, which="major", linewidth=0.3, alpha=0.6)
    set_time_limits(ax, result)


def _plot_clearance(ax: Axes, result: SimResult, spec: MapSpec | None = None) -> None:
    """clearance − r over time; the minimum marked, and annotated above the axes (so the
    text hides no data) with its value, its time and, given the map, the obstacle it was
    measured to (gid ``"min:label"``)."""
    shade_unsafe(ax, result)
    margin = result.clearance - result.r
    ax.plot(result.t, margin, color="tab:blue", linewidth=1.2, gid="clearance")
    ax.axhline(
        0.0,
        color="black",
        linestyle="--",
        linewidth=1.0,
        gid="boundary",
        label="avoidance-region boundary",
    )
    finite = np.isfinite(margin)
    if bool(np.any(finite)):
        k = int(np.argmin(np.where(finite, margin, np.inf)))
        t_min, m_min = float(result.t[k]), float(margin[k])
        ax.plot(
            [t_min],
            [m_min],
            marker="v",
            color="tab:red",
            linestyle="none",
            gid="min",
            zorder=5,
            clip_on=False,
        )
        what = f"min {m_min:+.3f} m at t = {t_min:.1f} s"
        if spec is not None:
            oid = nearest_obstacle(spec, tuple(result.state[k, :2]), t_min)
            if oid is not None:
                what += f", to {oid}"
        span = max(float(result.t[-1]) + result.dt, result.dt)
        frac = min(max(t_min / span, 0.2), 0.8)
        ax.annotate(
            what,
            xy=(t_min, m_min),
            xycoords="data",
            xytext=(frac, 1.02),
            textcoords="axes fraction",
            ha="center",
            va="bottom",
            fontsize=8,
            color="tab:red",
            arrowprops={"arrowstyle": "-", "color": "tab:red", "linewidth": 0.6, "alpha": 0.6},
            annotation_clip=False,
            gid="min:label",
        )
    ax.set_ylabel("clearance − r (m)")
    ax.grid(True, linewidth=0.3, alpha=0.6)
    set_time_limits(ax, result)


def _columns(fig: Figure, rows: int, n: int) -> NDArray[np.object_]:
    """A rows x n grid of axes, x shared down each column and y shared along each row."""
    axes = fig.subplots(rows, n, squeeze=False, sharex="col", sharey="row")
    return np.asarray(axes, dtype=object)


def _bottom_labels(axes: Sequence[Axes]) -> None:
    for ax in axes:
        ax.set_xlabel("t (s)")


def path_figure(spec: MapSpec, results: Mapping[str, SimResult]) -> Figure:
    """The map with each run's path, its avoidance stretches and its final position.

    Parameters
    ----------
    spec : MapSpec
        The 2-D map the runs were made on.
    results : Mapping[str, SimResult]
        Runs by label, drawn in order: a single run in blue, several in distinct colours with
        a legend entry ``"<label>: <outcome>"`` each.

    Returns
    -------
    matplotlib.figure.Figure
        One equal-aspect axes; ζ = 1 stretches are overdrawn in orange.

    Raises
    ------
    ConfigError
        If ``results`` is empty or the map is not 2-D.
    """
    _check(results)
    _check_map(spec)
    fig = Figure(figsize=(8.6, 6.0), layout="constrained")
    ax = fig.add_subplot()
    draw_map(ax, spec)
    colors = _path_colors(len(results))
    for (label, result), color in zip(results.items(), colors, strict=True):
        draw_run_path(ax, label, result, color, f"{label}: {outcome_text(result)}")
    run_handles = [h for h in ax.get_lines() if (h.get_gid() or "").startswith("path:")]
    ax.legend(
        handles=[*run_handles, *map_legend_handles(spec, list(results.values()))],
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
        fontsize=8,
    )
    ax.set_title(spec.name)
    return fig


def _time_columns(
    results: Mapping[str, SimResult],
    rows: int,
    height: float,
    plot: Callable[[Sequence[Axes], SimResult], None],
    handles: list[Artist],
    map_name: str | None = None,
    title_pad: float = 6.0,
) -> Figure:
    """One column of ``rows`` time plots per run, titled by map, label and outcome, with a
    shared legend."""
    _check(results)
    n = len(results)
    fig = Figure(figsize=(_COLUMN_WIDTH * n, height), layout="constrained")
    axes = _columns(fig, rows, n)
    for j, (label, result) in enumerate(results.items()):
        plot(list(axes[:, j]), result)
        axes[0, j].set_title(_column_title(label, result, map_name), fontsize=10, pad=title_pad)
    _bottom_labels(list(axes[-1, :]))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=8)
    return fig


def velocity_figure(results: Mapping[str, SimResult], *, map_name: str | None = None) -> Figure:
    """Forward and angular speed over time, one column per run (thesis Fig 3.1).

    Parameters
    ----------
    results : Mapping[str, SimResult]
        Runs by label, one column each in order.
    map_name : str, optional
        The map's name, put at the head of each column's title.

    Returns
    -------
    matplotlib.figure.Figure
        Rows ν(t) (m/s) and ω(t) (rad/s); each run's ζ = 1 intervals shaded light red; each
        column titled with the label and the outcome (see :func:`outcome_text`).

    Raises
    ------
    ConfigError
        If ``results`` is empty.
    """
    return _time_columns(
        results,
        2,
        5.2,
        lambda ax, res: _plot_velocity(ax[0], ax[1], res),
        [unsafe_handle()],
        map_name,
    )


def lyapunov_figure(results: Mapping[str, SimResult], *, map_name: str | None = None) -> Figure:
    """The Lyapunov function V(ε) of (2.17) over time, one column per run.

    Parameters
    ----------
    results : Mapping[str, SimResult]
        Runs by label, one column each in order.
    map_name : str, optional
        The map's name, put at the head of each column's title.

    Returns
    -------
    matplotlib.figure.Figure
        V(t) in m², on a log axis when every value is positive; ζ = 1 intervals shaded.

    Raises
    ------
    ConfigError
        If ``results`` is empty.
    """
    _check(results)
    log = _log_lyapunov(results)
    return _time_columns(
        results,
        1,
        3.4,
        lambda ax, res: _plot_lyapunov(ax[0], res, log=log),
        [unsafe_handle()],
        map_name,
    )


def clearance_figure(results: Mapping[str, SimResult], *, spec: MapSpec | None = None) -> Figure:
    """Clearance minus the avoidance radius over time, one column per run.

    Parameters
    ----------
    results : Mapping[str, SimResult]
        Runs by label, one column each in order.
    spec : MapSpec, optional
        The map of the runs: its name heads each column's title, and the annotation of the
        minimum names the obstacle it was measured to.

    Returns
    -------
    matplotlib.figure.Figure
        ``clearance - r`` (m) with a dashed line at 0 (the avoidance-region boundary: below
        it the robot is inside the region), ζ = 1 intervals shaded and the minimum marked
        and annotated above the axes (value, time, obstacle).

    Raises
    ------
    ConfigError
        If ``results`` is empty.
    """
    boundary = Line2D(
        [], [], color="black", linestyle="--", linewidth=1.0, label="avoidance-region boundary"
    )
    return _time_columns(
        results,
        1,
        3.8,
        lambda ax, res: _plot_clearance(ax[0], res, spec),
        [boundary, unsafe_handle()],
        spec.name if spec is not None else None,
        title_pad=18.0,
    )


def comparison_figure(spec: MapSpec, results: Mapping[str, SimResult]) -> Figure:
    """The thesis's Fig 3.1 layout: one column per run (law), path and time series.

    Parameters
    ----------
    spec : MapSpec
        The 2-D map the runs were made on.
    results : Mapping[str, SimResult]
        Runs by label, one column each in order.

    Returns
    -------
    matplotlib.figure.Figure
        Rows: the path on the map, ν(t), ω(t) and V(t), ζ = 1 intervals shaded in the time
        rows; each column is titled with its label and has its time to goal (or how the run
        ended) printed under it.

    Raises
    ------
    ConfigError
        If ``results`` is empty or the map is not 2-D.
    """
    _check(results)
    _check_map(spec)
    n = len(results)
    fig = Figure(figsize=(_COLUMN_WIDTH * n, 12.5), layout="constrained")
    grid = fig.add_gridspec(4, n, height_ratios=(2.4, 1.0, 1.0, 1.0))
    colors = _path_colors(n)
    log = _log_lyapunov(results)
    first: list[Axes] = []
    for j, (label, result) in enumerate(results.items()):
        ax_map = fig.add_subplot(grid[0, j])
        draw_map(ax_map, spec)
        draw_run_path(ax_map, label, result, colors[j], label)
        ax_map.set_title(label, fontsize=11)
        rows: list[Axes] = []
        for i in range(1, 4):
            share_x = rows[0] if rows else None
            share_y = first[i - 1] if first else None
            rows.append(fig.add_subplot(grid[i, j], sharex=share_x, sharey=share_y))
        if not first:
            first = rows
        _plot_velocity(rows[0], rows[1], result)
        _plot_lyapunov(rows[2], result, log=log)
        for ax in rows[:2]:
            ax.tick_params(labelbottom=False)
        if j > 0:
            for ax in rows:
                ax.tick_params(labelleft=False)
                ax.set_ylabel("")
        rows[2].set_xlabel(f"t (s)\n\n{_time_to_goal_text(result)}")
    handles = [*map_legend_handles(spec, list(results.values())), unsafe_handle()]
    fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize=8)
    return fig


__all__ = [
    "clearance_figure",
    "comparison_figure",
    "lyapunov_figure",
    "outcome_text",
    "path_figure",
    "velocity_figure",
]
