"""Quad-rotor figures of the thesis's kinds (Figs 6.1-6.3, 6.6, 6.7), from results only.

- :func:`quad_path_figure`: isometric 3-D path among the obstacles and a top-down panel, with
  the plan and its waypoints (and, when it differs, the translational model's desired path
  above the flown one);
- :func:`quad_plan_figure`: a 3-D plan alone (tree, raw and simplified path), 3-D and top-down;
- :func:`quad_position_figure`: position components over time with the reference and the
  obstacles' slices at the robot's position (Fig 6.1's component view);
- :func:`quad_motion_figure`: accelerations and velocities with their limits;
- :func:`quad_lyapunov_figure`: V(ε) over time with the unsafe intervals (ζ = 1) shaded, and
  the clearance minus r.

Every function returns a new :class:`matplotlib.figure.Figure` (no pyplot, no file output).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Patch
from mpl_toolkits.mplot3d import Axes3D  # type: ignore[import-untyped]
from mpl_toolkits.mplot3d.art3d import (  # type: ignore[import-untyped]
    Line3DCollection,
    Poly3DCollection,
)
from numpy.typing import NDArray

from navstack.planning.types import PlanResult, path_length
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.slices import box_slice, sphere_slice
from navstack.viz.map_artist import motion_track, track_arrow
from navstack.viz.projection import STATIC_3D_COLOR, UNPLANNED_3D_COLOR, draw_projected
from navstack.world.shapes import Box, Sphere
from navstack.world.spec import MapSpec

TREE_COLOR = "0.8"
"""Light grey of the planner's tree."""
PLAN_COLOR = "black"
"""Colour of the plan (dotted, waypoints as dots)."""
RAW_COLOR = "0.45"
"""Colour of the raw planner path before simplification."""
REPLAN_COLOR = "tab:purple"
"""Colour of the paths found by replanning."""

_AXES = "xyz"
_COLORS = ("tab:blue", "tab:orange", "tab:green")


def _check(results: Mapping[str, QuadResult]) -> None:
    if not results:
        raise ValueError("no results to plot")


def _draw_sphere(ax: Axes3D, s: Sphere, grow: float, color: str, alpha: float) -> None:
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    rad = s.radius + grow
    x = s.center[0] + rad * np.cos(u) * np.sin(v)
    y = s.center[1] + rad * np.sin(u) * np.sin(v)
    z = s.center[2] + rad * np.cos(v)
    if grow > 0:
        ax.plot_wireframe(x, y, z, color=color, linewidth=0.3, alpha=alpha)
    else:
        ax.plot_surface(x, y, z, color=color, alpha=alpha, linewidth=0)


def _draw_box(ax: Axes3D, b: Box, color: str, alpha: float) -> None:
    half = np.asarray(b.size) / 2.0
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = (signs * half) @ b.rotation().T + np.asarray(b.center)
    faces = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 3, 7, 5],
    ]
    poly = Poly3DCollection([corners[f] for f in faces], alpha=alpha, linewidths=0.4)
    poly.set_facecolor(color)
    poly.set_edgecolor("k")
    ax.add_collection3d(poly)


def _draw_obstacles(ax: Axes3D, spec: MapSpec) -> None:
    """Static obstacles dark grey, unplanned ones red (each with its avoidance region as a
    wire sphere in its own colour), moving ones at t = 0 with their dashed track and an arrow
    in the direction of travel."""
    for obstacles, color in (
        (spec.obstacles, STATIC_3D_COLOR),
        (spec.unplanned, UNPLANNED_3D_COLOR),
    ):
        for ob in obstacles:
            if isinstance(ob, Sphere):
                _draw_sphere(ax, ob, 0.0, color, 0.35)
                _draw_sphere(ax, ob, spec.robot_radius, color, 0.3)
            elif isinstance(ob, Box):
                _draw_box(ax, ob, color, 0.35)
    for ob in spec.unplanned:
        motion = spec.motion.get(ob.id)
        if motion is not None and isinstance(ob, Sphere | Box):  # at t = 0, track dashed
            xyz = motion_track(motion, ob.center, spec.bounds_low, spec.bounds_high)
            ax.plot(
                xyz[:, 0],
                xyz[:, 1],
                xyz[:, 2],
                color=UNPLANNED_3D_COLOR,
                linestyle="--",
                linewidth=0.8,
                alpha=0.45,
                gid=f"track:{ob.id}",
            )
            tail, head = track_arrow(xyz)
            d = head - tail
            ax.quiver(
                *tail, *d, color=UNPLANNED_3D_COLOR, arrow_length_ratio=0.5, linewidth=1.2,
                gid=f"track-arrow:{ob.id}",
            )  # fmt: skip


def _draw_top(ax: Axes, spec: MapSpec) -> None:
    """The top-down (x, y) panel's map: obstacles projected, avoidance regions dashed, the
    moving obstacles' tracks with their arrows, start and goal."""
    r = spec.robot_radius
    draw_projected(ax, spec.obstacles, "xy", r, STATIC_3D_COLOR, kind="obstacle")
    draw_projected(ax, spec.unplanned, "xy", r, UNPLANNED_3D_COLOR, kind="unplanned")
    for ob in spec.unplanned:
        motion = spec.motion.get(ob.id)
        if motion is not None and isinstance(ob, Sphere | Box):
            xyz = motion_track(motion, ob.center, spec.bounds_low, spec.bounds_high)
            ax.plot(
                xyz[:, 0], xyz[:, 1], color=UNPLANNED_3D_COLOR, linestyle="--", linewidth=0.8,
                alpha=0.45, gid=f"track:{ob.id}:top",
            )  # fmt: skip
            tail, head = track_arrow(xyz[:, :2])
            ax.add_patch(
                FancyArrowPatch(
                    (float(tail[0]), float(tail[1])), (float(head[0]), float(head[1])),
                    arrowstyle="-|>", mutation_scale=12, color=UNPLANNED_3D_COLOR,
                    gid=f"track-arrow:{ob.id}:top",
                )
            )  # fmt: skip
    lo, hi = spec.bounds_low, spec.bounds_high
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("top-down (x, y)", fontsize=10)
    ax.grid(True, linewidth=0.3, alpha=0.6)


def _setup_3d(ax: Axes3D, spec: MapSpec) -> None:
    lo, hi = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(float(x) for x in hi - lo))
    ax.view_init(elev=25, azim=-60)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")


def _draw_plan(
    ax3: Axes3D, top: Axes, plan: PlanResult, replans: Sequence[NDArray[np.float64]]
) -> list[Artist]:
    """The plan with its waypoints (and the raw planner path, the replans) in both panels;
    returns their legend entries."""
    handles: list[Artist] = []
    if plan.simplified and plan.raw_path.shape[0]:
        raw = plan.raw_path
        style: dict[str, Any] = {"color": RAW_COLOR, "linewidth": 0.7, "linestyle": (0, (1, 2))}
        ax3.plot(raw[:, 0], raw[:, 1], raw[:, 2], gid="plan:raw", **style)
        top.plot(raw[:, 0], raw[:, 1], gid="plan:raw:top", **style)
        handles.append(
            Line2D(
                [],
                [],
                label=f"raw {plan.planner} path, before simplifying ({path_length(raw):.1f} m)",
                **style,
            )
        )
    if plan.path.shape[0]:
        w = plan.path
        style = {"color": PLAN_COLOR, "linestyle": ":", "marker": "o", "markersize": 3.5,
                 "linewidth": 1.2}  # fmt: skip
        ax3.plot(w[:, 0], w[:, 1], w[:, 2], gid="plan", zorder=6, **style)
        top.plot(w[:, 0], w[:, 1], gid="plan:top", zorder=6, **style)
        handles.append(
            Line2D(
                [],
                [],
                label=f"plan ({plan.status.value}, {plan.length:.1f} m, {w.shape[0]} waypoints)",
                **style,
            )
        )
    for i, path in enumerate(replans):
        style = {"color": REPLAN_COLOR, "linestyle": "--", "marker": "s", "markersize": 2.5,
                 "linewidth": 1.0}  # fmt: skip
        ax3.plot(path[:, 0], path[:, 1], path[:, 2], gid=f"replan:{i}", **style)
        top.plot(path[:, 0], path[:, 1], gid=f"replan:{i}:top", **style)
        if i == 0:
            handles.append(Line2D([], [], label=f"replanned ({len(replans)})", **style))
    return handles


def _map_handles(spec: MapSpec) -> list[Artist]:
    """Legend entries of the map, only for what it holds."""
    handles: list[Artist] = []
    if spec.obstacles:
        handles.append(Patch(facecolor=STATIC_3D_COLOR, alpha=0.6, label="static obstacle"))
    if spec.unplanned:
        handles.append(Patch(facecolor=UNPLANNED_3D_COLOR, alpha=0.6, label="unplanned obstacle"))
    if spec.motion:
        handles.append(
            Line2D([], [], color=UNPLANNED_3D_COLOR, linestyle="--", marker=">", markersize=4,
                   label="moving obstacle's track (→ direction)")
        )  # fmt: skip
    if spec.obstacles or spec.unplanned:
        handles.append(
            Line2D([], [], color="0.5", linestyle="--", linewidth=0.8, label="avoidance region")
        )
    return handles


def quad_path_figure(
    spec: MapSpec,
    results: Mapping[str, QuadResult],
    *,
    plan: PlanResult | None = None,
    replans: Sequence[NDArray[np.float64]] = (),
) -> Figure:
    """The flight among the obstacles: an isometric 3-D view and a top-down panel.

    Static obstacles dark grey, unplanned ones red, each avoidance region (grown by r) as a
    wire (3-D) or dashed outline (top-down) in the obstacle's colour. The plan (dotted, its
    waypoints as dots), the raw planner path and the replans when given; each run's flown
    path solid (gid ``"path:<label>"``, ``"path:<label>:top"``); where it differs (the rigid
    body) the translational model's desired path dashed black on top of it (``"desired:
    <label>"``); a moving target's path dash-dotted. Start: blue star; final position:
    magenta star; goal: black cross. The legend lists only what is drawn.

    Parameters
    ----------
    spec : MapSpec
        The 3-D map.
    results : Mapping[str, QuadResult]
        Runs by label.
    plan : PlanResult, optional
        The plan the runs followed.
    replans : sequence of ndarray, shape (n, 3)
        The paths found by replanning.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the 3-D view and the top-down panel.
    """
    _check(results)
    fig = Figure(figsize=(13.0, 6.4))
    fig.set_layout_engine("constrained", wspace=0.1)  # room for the 3-D view's z label
    grid = fig.add_gridspec(1, 2, width_ratios=(1.15, 1.0))
    ax = fig.add_subplot(grid[0, 0], projection="3d")
    assert isinstance(ax, Axes3D)
    ax.computed_zorder = False  # draw in zorder: the desired path stays above the flown one
    top = fig.add_subplot(grid[0, 1])
    _draw_obstacles(ax, spec)
    _draw_top(ax=top, spec=spec)
    handles: list[Artist] = []
    if plan is not None:
        handles += _draw_plan(ax, top, plan, replans)
    moving = any(r.moving for r in results.values())
    for i, (label, res) in enumerate(results.items()):
        c = f"C{i}"
        p = res.position
        (line,) = ax.plot(
            p[:, 0], p[:, 1], p[:, 2], color=c, linewidth=1.6, label=f"{label}: flown",
            gid=f"path:{label}", zorder=4,
        )  # fmt: skip
        top.plot(p[:, 0], p[:, 1], color=c, linewidth=1.6, gid=f"path:{label}:top", zorder=4)
        handles.append(line)
        gap = np.linalg.norm(res.desired - p, axis=1)
        if res.ticks and (res.plant == "rigid" or float(np.max(gap)) > 1e-3):
            d = res.desired
            (dl,) = ax.plot(
                d[:, 0], d[:, 1], d[:, 2], color="black", linestyle=(0, (4, 2)), linewidth=0.9,
                label=f"{label}: desired (translational model)", gid=f"desired:{label}", zorder=5,
            )  # fmt: skip
            top.plot(
                d[:, 0], d[:, 1], color="black", linestyle=(0, (4, 2)), linewidth=0.9,
                gid=f"desired:{label}:top", zorder=5,
            )  # fmt: skip
            handles.append(dl)
        if res.moving:
            rf = res.reference
            (tl,) = ax.plot(
                rf[:, 0], rf[:, 1], rf[:, 2], color="k", linestyle="-.", linewidth=0.8,
                label=f"{label}: target", gid=f"target:{label}", zorder=3,
            )  # fmt: skip
            top.plot(rf[:, 0], rf[:, 1], "k-.", linewidth=0.8, gid=f"target:{label}:top")
            handles.append(tl)
    starts = [r.position[0] for r in results.values() if r.ticks]
    ends = [r.position[-1] for r in results.values() if r.ticks]
    if starts:
        s0 = np.array(starts)
        ax.scatter(
            s0[:, 0], s0[:, 1], s0[:, 2], marker="*", s=90, color="blue", gid="start", zorder=7
        )
        top.plot(s0[:, 0], s0[:, 1], "*", markersize=10, color="blue", gid="start:top", zorder=7)
        handles.append(
            Line2D([], [], marker="*", markersize=10, color="blue", linestyle="none", label="start")
        )
    if ends:
        e0 = np.array(ends)
        ax.scatter(
            e0[:, 0], e0[:, 1], e0[:, 2], marker="*", s=90, color="magenta", gid="final", zorder=7
        )
        top.plot(e0[:, 0], e0[:, 1], "*", markersize=10, color="magenta", gid="final:top", zorder=7)
        handles.append(
            Line2D(
                [],
                [],
                marker="*",
                markersize=10,
                color="magenta",
                linestyle="none",
                label="final position",
            )
        )
    if not moving:
        ax.scatter(*spec.goal, marker="x", s=60, color="k", gid="goal", zorder=7)
        top.plot([spec.goal[0]], [spec.goal[1]], "kx", markersize=8, gid="goal:top", zorder=7)
        handles.append(Line2D([], [], marker="x", color="k", linestyle="none", label="goal"))
    handles += _map_handles(spec)
    _setup_3d(ax, spec)
    ax.set_title(f"{spec.name}: path", fontsize=11)
    fig.legend(handles=handles, loc="outside right upper", fontsize=7)
    return fig


def quad_plan_figure(spec: MapSpec, plan: PlanResult) -> Figure:
    """A 3-D plan alone (``navstack plan`` on a 3-D map): the planner's tree (light grey), the
    raw and the simplified path with its waypoints, the obstacles, start and goal; in 3-D and
    from above.

    Parameters
    ----------
    spec : MapSpec
        The 3-D map (its unplanned obstacles drawn red though the planner never saw them).
    plan : PlanResult
        The plan with its tree.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the 3-D view (tree gid ``"tree"``) and the top-down panel (``"tree:top"``).
    """
    fig = Figure(figsize=(13.0, 6.4))
    fig.set_layout_engine("constrained", wspace=0.1)  # room for the 3-D view's z label
    grid = fig.add_gridspec(1, 2, width_ratios=(1.15, 1.0))
    ax = fig.add_subplot(grid[0, 0], projection="3d")
    assert isinstance(ax, Axes3D)
    ax.computed_zorder = False
    top = fig.add_subplot(grid[0, 1])
    segs = plan.tree.segments
    if segs.shape[0]:
        ax.add_collection3d(
            Line3DCollection(list(segs), colors=TREE_COLOR, linewidths=0.5, gid="tree")
        )
        top.add_collection(
            LineCollection(list(segs[:, :, :2]), colors=TREE_COLOR, linewidths=0.5, gid="tree:top")
        )
    _draw_obstacles(ax, spec)
    _draw_top(top, spec)
    handles: list[Artist] = [
        Line2D(
            [],
            [],
            color=TREE_COLOR,
            linewidth=1.0,
            label=f"{plan.planner} tree ({plan.vertex_count} vertices)",
        )
    ]
    handles += _draw_plan(ax, top, plan, ())
    for name, point, color, mark in (
        ("start", spec.start, "blue", "*"),
        ("goal", spec.goal, "k", "x"),
    ):
        ax.scatter(*point, marker=mark, s=80, color=color, gid=name, zorder=7)
        top.plot(
            [point[0]], [point[1]], mark, markersize=9, color=color, gid=f"{name}:top", zorder=7
        )
        handles.append(
            Line2D([], [], marker=mark, markersize=9, color=color, linestyle="none", label=name)
        )
    handles += _map_handles(spec)
    _setup_3d(ax, spec)
    ax.set_title(f"{spec.name}: {plan.planner} plan", fontsize=11)
    fig.legend(handles=handles, loc="outside right upper", fontsize=7)
    return fig


def _shade(ax: Axes, res: QuadResult) -> None:
    for a, b in res.unsafe_intervals():
        ax.axvspan(a, b, color="tab:red", alpha=0.15, linewidth=0)


def _head(label: str, map_name: str | None) -> str:
    return f"{map_name}, {label}" if map_name else label


def _draw_slices(ax: Axes, res: QuadResult, spec: MapSpec) -> None:
    """The obstacles' slices through the robot's position along each axis (Fig 6.1's component
    view, :mod:`~navstack.robots.quad.slices`): the obstacle's interval filled in the
    component's colour (gid ``"slice:<id>:<axis>"``), a sphere's avoidance region (radius grown
    by r) as dotted ends (``"slice-region:<id>:<axis>:lo"`` / ``":hi"``). Moving obstacles are
    left out (their slice would need their position at each tick)."""
    for ob in spec.all_obstacles:
        if ob.id in spec.motion or not isinstance(ob, Sphere | Box) or ob.dim != 3:
            continue
        for k in range(3):
            if isinstance(ob, Sphere):
                lo, hi = sphere_slice(ob, res.position, k)
            else:
                lo, hi = box_slice(ob, res.position, k)
            cut = np.isfinite(lo)
            if not cut.any():
                continue
            ax.fill_between(
                res.t, np.where(cut, lo, 0.0), np.where(cut, hi, 0.0), where=cut,
                color=_COLORS[k], alpha=0.3, linewidth=0, gid=f"slice:{ob.id}:{_AXES[k]}",
            )  # fmt: skip
            if isinstance(ob, Sphere):
                rlo, rhi = sphere_slice(ob, res.position, k, grow=res.r)
                for end, vals in (("lo", rlo), ("hi", rhi)):
                    ax.plot(
                        res.t, vals, ":", color=_COLORS[k], linewidth=0.9,
                        gid=f"slice-region:{ob.id}:{_AXES[k]}:{end}",
                    )  # fmt: skip


def quad_position_figure(
    results: Mapping[str, QuadResult],
    *,
    map_name: str | None = None,
    spec: MapSpec | None = None,
) -> Figure:
    """Position components over time (solid) with the reference (dashed), unsafe shaded;
    each panel titled with the map's name (if given) and the run's label. With ``spec``, each
    static obstacle's slice through the robot's position along each axis is drawn in the
    component's colour (the thesis's Fig 6.1 component view: the robot's component stays out
    of the filled band, and out of a sphere's dotted avoidance-region ends)."""
    _check(results)
    fig = Figure(figsize=(9, 2.6 * len(results)))
    axes = fig.subplots(len(results), 1, squeeze=False)[:, 0]
    for ax, (label, res) in zip(axes, results.items(), strict=True):
        _shade(ax, res)
        if spec is not None:
            _draw_slices(ax, res, spec)
        for k in range(3):
            ax.plot(
                res.t,
                res.position[:, k],
                color=_COLORS[k],
                label=_AXES[k],
                gid=f"position:{_AXES[k]}",
            )
            ax.plot(res.t, res.reference[:, k], "--", color=_COLORS[k], linewidth=0.8)
        ax.set_ylabel("position (m)")
        what = "; band: obstacle slice at the robot's position, dotted: a sphere's avoidance region"
        ax.set_title(
            f"{_head(label, map_name)}: position (dashed: reference; shaded: ζ = 1"
            f"{what if spec is not None else ''})",
            fontsize=9,
        )
        ax.legend(loc="best", fontsize=7)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    return fig


def quad_motion_figure(results: Mapping[str, QuadResult], *, map_name: str | None = None) -> Figure:
    """Commanded accelerations (left) and velocities (right) with their limits (dotted),
    titled with the map's name (if given) and the run's label."""
    _check(results)
    fig = Figure(figsize=(11, 2.8 * len(results)))
    axes = fig.subplots(len(results), 2, squeeze=False)
    for row, (label, res) in zip(axes, results.items(), strict=True):
        ax_a, ax_v = row
        for ax in row:
            _shade(ax, res)
        for k in range(3):
            ax_a.plot(res.t, res.command[:, k], color=_COLORS[k], label=f"u_{_AXES[k]}")
            ax_a.axhline(res.u_max[k], color=_COLORS[k], linestyle=":", linewidth=0.8)
            ax_a.axhline(-res.u_max[k], color=_COLORS[k], linestyle=":", linewidth=0.8)
            ax_v.plot(res.t, res.velocity[:, k], color=_COLORS[k], label=f"v_{_AXES[k]}")
            if res.v_max is not None:
                ax_v.axhline(res.v_max[k], color=_COLORS[k], linestyle=":", linewidth=0.8)
                ax_v.axhline(-res.v_max[k], color=_COLORS[k], linestyle=":", linewidth=0.8)
        ax_a.set_ylabel("acceleration (m/s²)")
        ax_v.set_ylabel("velocity (m/s)")
        ax_a.set_title(f"{_head(label, map_name)}: commanded acceleration", fontsize=9)
        ax_v.set_title(f"{_head(label, map_name)}: velocity", fontsize=9)
        ax_a.legend(loc="best", fontsize=7)
        ax_v.legend(loc="best", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.tight_layout()
    return fig


def quad_lyapunov_figure(
    results: Mapping[str, QuadResult], *, map_name: str | None = None
) -> Figure:
    """V(ε) (5.7) over time (log scale), unsafe intervals shaded; below, clearance minus r;
    titled with the map's name (if given)."""
    _check(results)
    fig = Figure(figsize=(9, 5))
    ax_v, ax_c = fig.subplots(2, 1, sharex=True)
    for i, (label, res) in enumerate(results.items()):
        if i == 0:
            _shade(ax_v, res)
            _shade(ax_c, res)
        ax_v.semilogy(res.t, np.maximum(res.lyapunov, 1e-12), color=f"C{i}", label=label)
        ax_c.plot(res.t, res.clearance - res.r, color=f"C{i}", label=label)
    ax_c.axhline(0.0, color="tab:red", linewidth=0.8)
    ax_v.set_ylabel("V (m²)")
    ax_c.set_ylabel("clearance - r (m)")
    ax_c.set_xlabel("t (s)")
    head = f"{map_name}: " if map_name else ""
    ax_v.set_title(f"{head}Lyapunov function (shaded: ζ = 1, first run)", fontsize=9)
    ax_v.legend(loc="best", fontsize=7)
    fig.tight_layout()
    return fig
