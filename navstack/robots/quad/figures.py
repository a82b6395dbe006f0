"""Quad-rotor figures of the thesis's kinds (Figs 6.1-6.3, 6.6, 6.7), from results only.

- :func:`quad_path_figure`: isometric 3-D path among the obstacles (and, when it differs, the
  translational model's desired path beside the flown one);
- :func:`quad_position_figure`: position components over time with the reference;
- :func:`quad_motion_figure`: accelerations and velocities with their limits;
- :func:`quad_lyapunov_figure`: V(ε) over time with the unsafe intervals (ζ = 1) shaded, and
  the clearance minus r.

Every function returns a new :class:`matplotlib.figure.Figure` (no pyplot, no file output).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D  # type: ignore[import-untyped]
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

from navstack.robots.quad.result import QuadResult
from navstack.viz.map_artist import motion_track
from navstack.world.shapes import Box, Sphere
from navstack.world.spec import MapSpec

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
    for ob in spec.obstacles:
        if isinstance(ob, Sphere):
            _draw_sphere(ax, ob, 0.0, "0.45", 0.35)
            _draw_sphere(ax, ob, spec.robot_radius, "tab:red", 0.35)
        elif isinstance(ob, Box):
            _draw_box(ax, ob, "0.55", 0.35)
    for ob in spec.unplanned:
        if isinstance(ob, Sphere):
            _draw_sphere(ax, ob, 0.0, "tab:purple", 0.35)
        elif isinstance(ob, Box):
            _draw_box(ax, ob, "tab:purple", 0.35)
        motion = spec.motion.get(ob.id)
        if motion is not None and isinstance(ob, Sphere | Box):  # at t = 0, track dashed
            xyz = motion_track(motion, ob.center, spec.bounds_low, spec.bounds_high)
            ax.plot(
                xyz[:, 0],
                xyz[:, 1],
                xyz[:, 2],
                color="tab:purple",
                linestyle="--",
                linewidth=0.8,
                alpha=0.45,
                gid=f"track:{ob.id}",
            )


def quad_path_figure(spec: MapSpec, results: Mapping[str, QuadResult]) -> Figure:
    """Isometric 3-D path(s) among the obstacles (grey) and avoidance regions (red wire).

    Start: blue asterisk; end: magenta asterisk (as in the thesis). For the rigid body (and
    any run where they differ) the translational model's desired path is dash-dotted beside
    the flown one (with ``sense="flown"`` it is the one-tick prediction, within millimetres of
    the flown path); a moving target's path is black dashed.
    """
    _check(results)
    fig = Figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    assert isinstance(ax, Axes3D)
    _draw_obstacles(ax, spec)
    for i, (label, res) in enumerate(results.items()):
        c = f"C{i}"
        p = res.position
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=c, linewidth=1.4, label=f"{label}: flown")
        gap = np.linalg.norm(res.desired - p, axis=1)
        if res.ticks and (res.plant == "rigid" or float(np.max(gap)) > 1e-3):
            d = res.desired
            ax.plot(
                d[:, 0], d[:, 1], d[:, 2], "-.", color=c, linewidth=0.9, label=f"{label}: desired"
            )
        if res.moving:
            rf = res.reference
            ax.plot(rf[:, 0], rf[:, 1], rf[:, 2], "k--", linewidth=0.8, label=f"{label}: target")
        if res.ticks:
            ax.scatter(*p[0], marker="*", s=80, color="blue")
            ax.scatter(*p[-1], marker="*", s=80, color="magenta")
    if not any(r.moving for r in results.values()):
        ax.scatter(*spec.goal, marker="x", s=60, color="k", label="goal")
    lo, hi = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(float(x) for x in hi - lo))
    ax.view_init(elev=25, azim=-60)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"{spec.name}: path")
    ax.legend(loc="upper left", fontsize=7)
    return fig


def _shade(ax: Axes, res: QuadResult) -> None:
    for a, b in res.unsafe_intervals():
        ax.axvspan(a, b, color="tab:red", alpha=0.15, linewidth=0)


def quad_position_figure(results: Mapping[str, QuadResult]) -> Figure:
    """Position components over time (solid) with the reference (dashed), unsafe shaded."""
    _check(results)
    fig = Figure(figsize=(9, 2.6 * len(results)))
    axes = fig.subplots(len(results), 1, squeeze=False)[:, 0]
    for ax, (label, res) in zip(axes, results.items(), strict=True):
        _shade(ax, res)
        for k in range(3):
            ax.plot(res.t, res.position[:, k], color=_COLORS[k], label=_AXES[k])
            ax.plot(res.t, res.reference[:, k], "--", color=_COLORS[k], linewidth=0.8)
        ax.set_ylabel("position (m)")
        ax.set_title(f"{label}: position (dashed: reference; shaded: ζ = 1)", fontsize=9)
        ax.legend(loc="best", fontsize=7)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    return fig


def quad_motion_figure(results: Mapping[str, QuadResult]) -> Figure:
    """Commanded accelerations (left) and velocities (right) with their limits (dotted)."""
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
        ax_a.set_title(f"{label}: commanded acceleration", fontsize=9)
        ax_v.set_title(f"{label}: velocity", fontsize=9)
        ax_a.legend(loc="best", fontsize=7)
        ax_v.legend(loc="best", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.tight_layout()
    return fig


def quad_lyapunov_figure(results: Mapping[str, QuadResult]) -> Figure:
    """V(ε) (5.7) over time (log scale), unsafe intervals shaded; below, clearance minus r."""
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
    ax_v.set_title("Lyapunov function (shaded: ζ = 1, first run)", fontsize=9)
    ax_v.legend(loc="best", fontsize=7)
    fig.tight_layout()
    return fig
