"""The animation of a unicycle run: the map, the plan and its replans, the robot with its
avoidance region coloured by ζ, its sensing range and current detections, the unplanned and
moving obstacles where they stand at each frame's time, the driven trail and a clock.

Artists carry gids (tests find them): ``"robot"`` (the avoidance-region disc), ``"heading"``,
``"sensing"`` (the range circle), ``"detections"`` (lines to the nearest points),
``"trail"``, ``"trail:avoidance"``, ``"goal:given"`` (the goal handed to the controller),
``"plan"``, ``"replan:<i>"``, ``"clock"``; the map's own gids as in
:mod:`navstack.viz.map_artist`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from matplotlib.transforms import Affine2D

from navstack.planning.types import PlanResult
from navstack.robots.unicycle.result import SimResult
from navstack.sequencing.navigator import Replan
from navstack.viz.animation.movie import (
    DETECTION_COLOR,
    FPS,
    MAX_FRAMES,
    Movie,
    clock_text,
    frame_ticks,
    sensed_at,
    sensing_world,
    zeta_color,
)
from navstack.viz.map_artist import draw_map
from navstack.viz.planning import waypoint_marker
from navstack.world.spec import MapSpec

_MODES = ("tracking", "avoidance", "blocked")
PLAN_COLOR = "black"
REPLAN_COLOR = "tab:purple"


def unicycle_movie(
    spec: MapSpec,
    sim: SimResult,
    *,
    sensing_range: float,
    plan: PlanResult | None = None,
    replans: Sequence[Replan] = (),
    max_frames: int = MAX_FRAMES,
    fps: int = FPS,
    title: str | None = None,
) -> Movie:
    """Build the animation of a unicycle run.

    Parameters
    ----------
    spec : MapSpec
        The 2-D map of the run (unplanned and moving obstacles included).
    sim : SimResult
        The finished run.
    sensing_range : float
        The range sensor's range, m.
    plan : PlanResult, optional
        The first plan (dotted black).
    replans : sequence of Replan
        Replanning attempts; each new path appears (purple, dashed) from its time on, and the
        path it replaced fades.
    max_frames : int
        Cap on the frame count (frames are evenly spaced in time, :func:`frame_ticks`).
    fps : int
        Playback rate, frames per second.
    title : str, optional
        Axes title (default: the map's name).

    Returns
    -------
    Movie
        The figure and its per-frame update.
    """
    ticks = frame_ticks(sim.t, max_frames=max_frames)
    fig = Figure(figsize=(8.4, 6.0))  # a fixed layout: the writer draws the background once
    ax = fig.add_axes((0.09, 0.08, 0.61, 0.86))
    draw_map(ax, spec)
    ax.set_title(title if title is not None else spec.name)
    moving = {
        oid: [p for p in ax.patches if p.get_gid() in (f"obstacle:{oid}", f"region:{oid}")]
        for oid in spec.motion
    }
    paths: list[tuple[float, Artist]] = []
    if plan is not None and plan.path.shape[0]:
        (line,) = ax.plot(
            plan.path[:, 0], plan.path[:, 1], color=PLAN_COLOR, linestyle=":",
            marker=waypoint_marker(plan.path),
            markersize=3, linewidth=1.0, gid="plan", zorder=2.2,
        )  # fmt: skip
        paths.append((-math.inf, line))
    for i, rp in enumerate(r for r in replans if r.path.shape[0]):
        (line,) = ax.plot(
            rp.path[:, 0], rp.path[:, 1], color=REPLAN_COLOR, linestyle="--", marker="s",
            markersize=2.5, linewidth=1.0, gid=f"replan:{i}", zorder=2.3, visible=False,
        )  # fmt: skip
        paths.append((rp.t, line))
    (trail,) = ax.plot([], [], color="tab:blue", linewidth=1.4, gid="trail", zorder=3)
    (trail_av,) = ax.plot(
        [], [], color=zeta_color(1), linewidth=2.4, gid="trail:avoidance", zorder=3.1
    )
    (given,) = ax.plot(
        [], [], marker="x", color="tab:green", markersize=7, linestyle="none", gid="goal:given",
        zorder=5,
    )  # fmt: skip
    x0, y0 = float(sim.state[0, 0]), float(sim.state[0, 1])
    disc = Circle((x0, y0), sim.r, alpha=0.35, gid="robot", zorder=4)
    ax.add_patch(disc)
    sensing = Circle(
        (x0, y0), sensing_range, fill=False, linestyle=":", linewidth=0.9, edgecolor="0.35",
        gid="sensing", zorder=3.5,
    )  # fmt: skip
    ax.add_patch(sensing)
    (heading,) = ax.plot(
        [], [], color="black", linewidth=1.5, marker="o", markersize=3, markevery=[0],
        gid="heading", zorder=4.5,
    )  # fmt: skip
    detections = LineCollection(
        [], colors=DETECTION_COLOR, linewidths=0.9, gid="detections", zorder=4.2
    )
    ax.add_collection(detections)
    (hits,) = ax.plot(
        [], [], "o", color=DETECTION_COLOR, markersize=3, gid="detections:points", zorder=4.3
    )
    clock = ax.text(
        0.01, 0.99, "", transform=ax.transAxes, ha="left", va="top", fontsize=9, family="monospace",
        bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none"}, gid="clock", zorder=7,
    )  # fmt: skip
    fig.legend(
        handles=[
            Patch(facecolor=zeta_color(0), alpha=0.35, label="robot, avoidance region (ζ = 0)"),
            Patch(facecolor=zeta_color(1), alpha=0.35, label="ζ = 1 (avoidance)"),
            Circle((0, 0), 1, fill=False, linestyle=":", edgecolor="0.35", label="sensing range"),
            *[h for h in (_line_handle(ax, "plan", "plan"),) if h is not None],
            *([_line_handle(ax, "replan:0", "replanned")] if replans else []),
            _proxy_line(DETECTION_COLOR, "detections"),
        ],
        loc="upper left", bbox_to_anchor=(0.72, 0.94), fontsize=7,
    )  # fmt: skip
    world = sensing_world(spec)
    on = sim.zeta.astype(bool)
    keep = on.copy()
    keep[1:] |= on[:-1]
    av_x = np.where(keep, sim.state[:, 0], np.nan)
    av_y = np.where(keep, sim.state[:, 1], np.nan)
    times = sim.t[ticks]
    extent = max(b - a for a, b in zip(spec.bounds_low, spec.bounds_high, strict=True))
    heading_len = max(2.0 * sim.r, 0.03 * extent)

    def update(i: int) -> Sequence[Artist]:
        k = int(ticks[i])
        t = float(sim.t[k])
        x, y, th = (float(v) for v in sim.state[k])
        zeta, mode = int(sim.zeta[k]), _MODES[int(sim.mode[k])]
        color = zeta_color(zeta, mode)
        disc.set_center((x, y))
        disc.set_facecolor(color)
        disc.set_edgecolor(color)
        sensing.set_center((x, y))
        heading.set_data([x, x + heading_len * math.cos(th)], [y, y + heading_len * math.sin(th)])
        trail.set_data(sim.state[: k + 1, 0], sim.state[: k + 1, 1])
        trail_av.set_data(av_x[: k + 1], av_y[: k + 1])
        given.set_data([sim.goal[k, 0]], [sim.goal[k, 1]])
        found = sensed_at(world, (x, y), t, sensing_range)
        detections.set_segments([[(x, y), c.point[:2]] for c in found])
        hits.set_data([c.point[0] for c in found], [c.point[1] for c in found])
        for oid, artists in moving.items():
            dx, dy = spec.motion[oid].offset(t)[:2]
            for a in artists:
                a.set_transform(Affine2D().translate(dx, dy) + ax.transData)
        latest = [line for when, line in paths if when <= t]
        for when, line in paths:
            line.set_visible(when <= t)
            line.set_alpha(1.0 if latest and line is latest[-1] else 0.3)
        clock.set_text(clock_text(t, zeta, mode))
        return animated

    moved = [a for artists in moving.values() for a in artists]
    animated = (
        *moved, *(line for _, line in paths), trail, trail_av, detections, hits, sensing, disc,
        heading, given, clock,
    )  # fmt: skip
    return Movie(
        figure=fig, update=update, ticks=ticks, times=np.asarray(times), animated=animated, fps=fps
    )


def _line_handle(ax: Axes, gid: str, label: str) -> Artist | None:
    """A legend proxy styled as the line of ``gid`` (``None`` if not drawn)."""
    line = next((ln for ln in ax.get_lines() if ln.get_gid() == gid), None)
    if line is None:
        return None
    return Line2D(
        [], [], color=line.get_color(), linestyle=line.get_linestyle(), marker=line.get_marker(),
        markersize=line.get_markersize(), label=label,
    )  # fmt: skip


def _proxy_line(color: str, label: str) -> Artist:
    return Line2D([], [], color=color, linewidth=0.9, marker="o", markersize=3, label=label)
