"""The animation of a quad-rotor run: a top-down panel (x, y) and a side panel (x or y
against z, whichever the flight spans more), each with the obstacles where they stand at the
frame's time, the plan and its replans, the flown trail, the robot with its avoidance region
coloured by ζ, the sensing range, the current detections (the nearest point of each piece in
range, and the worst point p_n the switch tested), the reference, and a clock.

Gids per panel ``<p>`` (``"top"`` or ``"side"``): ``"robot:<p>"``, ``"sensing:<p>"``,
``"detections:<p>"``, ``"p_n:<p>"``, ``"trail:<p>"``, ``"reference:<p>"``, ``"plan:<p>"``,
``"replan:<i>:<p>"``; the clock is ``"clock"``.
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
from navstack.robots.quad.result import QuadResult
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
from navstack.viz.projection import (
    PLANES,
    STATIC_3D_COLOR,
    UNPLANNED_3D_COLOR,
    draw_projected,
)
from navstack.world.spec import MapSpec

PLAN_COLOR = "black"
REPLAN_COLOR = "tab:purple"


def side_plane(position: np.ndarray) -> str:
    """``"xz"`` or ``"yz"``: the vertical plane along the horizontal axis the flight spans
    more (``position`` shape (n, 3), m)."""
    if position.shape[0] == 0:
        return "xz"
    span = np.ptp(position[:, :2], axis=0)
    return "yz" if span[1] > span[0] else "xz"


def quad_movie(
    spec: MapSpec,
    sim: QuadResult,
    *,
    sensing_range: float,
    plan: PlanResult | None = None,
    replans: Sequence[Replan] = (),
    max_frames: int = MAX_FRAMES,
    fps: int = FPS,
) -> Movie:
    """Build the animation of a quad-rotor run (top-down and side panels).

    Parameters
    ----------
    spec : MapSpec
        The 3-D map of the run.
    sim : QuadResult
        The finished run.
    sensing_range : float
        Range within which detections are drawn, m (inf: none drawn).
    plan : PlanResult, optional
        The first plan.
    replans : sequence of Replan
        Replanning attempts; each new path appears from its time on.
    max_frames : int
        Cap on the frame count.
    fps : int
        Playback rate, frames per second.

    Returns
    -------
    Movie
        The figure and its per-frame update.
    """
    ticks = frame_ticks(sim.t, max_frames=max_frames)
    side = side_plane(sim.position)
    fig = Figure(figsize=(12.0, 5.6))  # a fixed layout: the writer draws the background once
    fig.subplots_adjust(left=0.06, right=0.98, bottom=0.22, top=0.93, wspace=0.18)
    ax_top, ax_side = fig.subplots(1, 2)
    lo, hi = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    panels: list[tuple[str, str, Axes]] = [("top", "xy", ax_top), ("side", side, ax_side)]
    world = sensing_world(spec)
    r = sim.r
    animated: list[Artist] = []
    per_panel = []
    paths: list[tuple[float, Line2D, str]] = []
    for name, plane, ax in panels:
        i, j = PLANES[plane]
        draw_projected(ax, spec.obstacles, plane, r, STATIC_3D_COLOR, kind="obstacle")
        draw_projected(ax, spec.unplanned, plane, r, UNPLANNED_3D_COLOR, kind="unplanned")
        moving = {
            oid: [p for p in ax.patches if p.get_gid() in (f"unplanned:{oid}", f"region:{oid}")]
            for oid in spec.motion
        }
        for mark, point, color in (("*", spec.start, "green"), ("*", spec.goal, "magenta")):
            ax.plot(
                [point[i]], [point[j]], marker=mark, markersize=11, color=color, linestyle="none"
            )
        if plan is not None and plan.path.shape[0]:
            (line,) = ax.plot(
                plan.path[:, i], plan.path[:, j], color=PLAN_COLOR, linestyle=":", marker="o",
                markersize=3, linewidth=1.0, gid=f"plan:{name}", zorder=2.2,
            )  # fmt: skip
            paths.append((-math.inf, line, name))
        for k, rp in enumerate(x for x in replans if x.path.shape[0]):
            (line,) = ax.plot(
                rp.path[:, i], rp.path[:, j], color=REPLAN_COLOR, linestyle="--", marker="s",
                markersize=2.5, linewidth=1.0, gid=f"replan:{k}:{name}", zorder=2.3,
                visible=False,
            )  # fmt: skip
            paths.append((rp.t, line, name))
        (trail,) = ax.plot([], [], color="tab:blue", linewidth=1.3, gid=f"trail:{name}", zorder=3)
        (ref,) = ax.plot(
            [], [], marker="x", color="tab:green", markersize=7, linestyle="none",
            gid=f"reference:{name}", zorder=5,
        )  # fmt: skip
        disc = Circle((0.0, 0.0), r, alpha=0.4, gid=f"robot:{name}", zorder=4)
        ax.add_patch(disc)
        (dot,) = ax.plot([], [], "o", color="black", markersize=3, zorder=4.5)
        sense = Circle(
            (0.0, 0.0), sensing_range if math.isfinite(sensing_range) else 0.0, fill=False,
            linestyle=":", linewidth=0.9, edgecolor="0.35", gid=f"sensing:{name}", zorder=3.5,
            visible=math.isfinite(sensing_range),
        )  # fmt: skip
        ax.add_patch(sense)
        dets = LineCollection(
            [], colors=DETECTION_COLOR, linewidths=0.9, gid=f"detections:{name}", zorder=4.2
        )
        ax.add_collection(dets)
        (pn,) = ax.plot(
            [], [], marker="D", color=DETECTION_COLOR, markersize=5, linestyle="none",
            gid=f"p_n:{name}", zorder=4.4,
        )  # fmt: skip
        ax.set_xlim(lo[i], hi[i])
        ax.set_ylim(lo[j], hi[j])
        ax.set_aspect("equal")
        ax.set_xlabel(f"{'xyz'[i]} (m)")
        ax.set_ylabel(f"{'xyz'[j]} (m)")
        ax.set_title(f"{spec.name}: {'top-down' if name == 'top' else 'side'} ({plane})")
        moved = [a for arts in moving.values() for a in arts]
        animated += [*moved, trail, ref, sense, dets, pn, disc, dot]
        per_panel.append((i, j, ax, moving, trail, ref, disc, dot, sense, dets, pn))
    animated += [line for _, line, _ in paths]
    clock = ax_top.text(
        0.01, 0.99, "", transform=ax_top.transAxes, ha="left", va="top", fontsize=9,
        family="monospace", bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none"},
        gid="clock", zorder=7,
    )  # fmt: skip
    animated.append(clock)
    handles: list[Artist] = [
        Patch(facecolor=zeta_color(0), alpha=0.4, label="robot, avoidance region (ζ = 0)"),
        Patch(facecolor=zeta_color(1), alpha=0.4, label="ζ = 1 (avoidance)"),
        Patch(facecolor=STATIC_3D_COLOR, label="static obstacle"),
    ]
    if spec.unplanned:
        handles.append(Patch(facecolor=UNPLANNED_3D_COLOR, label="unplanned obstacle"))
    if math.isfinite(sensing_range):
        handles.append(Line2D([], [], color="0.35", linestyle=":", label="sensing range"))
    handles.append(
        Line2D([], [], color=DETECTION_COLOR, marker="o", markersize=3, label="detections")
    )
    handles.append(
        Line2D(
            [], [], color=DETECTION_COLOR, marker="D", linestyle="none", label="p_n (worst point)"
        )
    )
    if plan is not None:
        handles.append(
            Line2D([], [], color=PLAN_COLOR, linestyle=":", marker="o", markersize=3, label="plan")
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
                label="replanned",
            )
        )
    handles.append(
        Line2D([], [], color="tab:green", marker="x", linestyle="none", label="reference")
    )
    fig.legend(handles=handles, loc="lower center", ncols=5, fontsize=7)

    def update(f: int) -> Sequence[Artist]:
        k = int(ticks[f])
        t = float(sim.t[k])
        p = sim.position[k]
        zeta = int(sim.zeta[k])
        color = zeta_color(zeta)
        found = sensed_at(world, tuple(float(v) for v in p), t, sensing_range)
        worst = sim.p_n[k]
        for i, j, _ax, moving, trail, ref, disc, dot, sense, dets, pn in per_panel:
            trail.set_data(sim.position[: k + 1, i], sim.position[: k + 1, j])
            ref.set_data([sim.reference[k, i]], [sim.reference[k, j]])
            disc.set_center((float(p[i]), float(p[j])))
            disc.set_facecolor(color)
            disc.set_edgecolor(color)
            dot.set_data([p[i]], [p[j]])
            sense.set_center((float(p[i]), float(p[j])))
            dets.set_segments([[(p[i], p[j]), (c.point[i], c.point[j])] for c in found])
            if bool(np.all(np.isfinite(worst))):
                pn.set_data([worst[i]], [worst[j]])
            else:
                pn.set_data([], [])
            for oid, arts in moving.items():
                off = spec.motion[oid].offset(t)
                for a in arts:
                    a.set_transform(Affine2D().translate(off[i], off[j]) + _ax.transData)
        latest = {name: line for when, line, name in paths if when <= t}  # newest per panel
        for when, line, name in paths:
            line.set_visible(when <= t)
            line.set_alpha(1.0 if latest.get(name) is line else 0.3)
        clock.set_text(clock_text(t, zeta))
        return animated

    return Movie(
        figure=fig, update=update, ticks=ticks, times=np.asarray(sim.t[ticks]),
        animated=tuple(animated), fps=fps,
    )  # fmt: skip
