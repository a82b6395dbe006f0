"""Drawing a 2-D :class:`~navstack.world.MapSpec` onto a matplotlib ``Axes``.

Thesis Fig 3.5 style: static obstacles filled black, unplanned obstacles filled red, each
obstacle's avoidance region (the obstacle dilated by the robot radius ``r``) as a light dashed
outline in the obstacle's colour, the start as a green asterisk and the goal as a magenta one.

Moving unplanned obstacles are drawn where they stand at ``t = 0`` with their track (the path
of their centre, or a polygon's first vertex) as a light dashed line, gid ``"track:<id>"``, an
arrow along it in the direction of travel (``"track-arrow:<id>"``) and a dot every
:data:`TRACK_MARK_STEP` seconds (``"track-marks:<id>"``).

Every artist added here carries a ``gid`` so that callers and tests can find it:
``"obstacle:<id>"`` and ``"region:<id>"`` for the patches, ``"start"`` and ``"goal"`` for the
markers.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely
from matplotlib import patches
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.world.motion import ConstantVelocity, Motion
from navstack.world.shapes import Box, Circle, Obstacle, Polygon
from navstack.world.spec import MapSpec

STATIC_COLOR = "black"
"""Face colour of static (planned) obstacles."""
UNPLANNED_COLOR = "red"
"""Face colour of unplanned obstacles (only the sensor sees them)."""
START_COLOR = "green"
"""Colour of the start marker."""
GOAL_COLOR = "magenta"
"""Colour of the goal marker."""
REGION_ALPHA = 0.55
"""Opacity of the dashed avoidance-region outlines."""
ASTERISK = (6, 2, 0)
"""Matplotlib marker spec of a six-armed asterisk (MATLAB's ``'*'``)."""


TRACK_ALPHA = 0.45
"""Opacity of a moving obstacle's dashed track."""
TRACK_MARK_STEP = 10.0
"""Time between the dots on a moving obstacle's track, s."""
TRACK_MARK_LIMIT = 60
"""Most dots drawn on one track (a slow obstacle's track is not buried in them)."""


def track_marks(
    motion: Motion, anchor: Sequence[float], track: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Where the anchor stands every :data:`TRACK_MARK_STEP` s along its drawn ``track``,
    shape (m, dim), m (t = 0 first; at most :data:`TRACK_MARK_LIMIT` dots)."""
    a = np.asarray(anchor, dtype=np.float64)
    if isinstance(motion, ConstantVelocity):
        speed = float(np.linalg.norm(motion.velocity))
        length = float(np.linalg.norm(track[-1] - track[0]))
        t_end = length / speed if speed > 0 else 0.0
    else:
        t_end = float(motion.times[-1])
    times = np.arange(0.0, t_end + 1e-9, TRACK_MARK_STEP)[:TRACK_MARK_LIMIT]
    return np.array([a + np.asarray(motion.offset(float(t))) for t in times])


def track_arrow(track: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Tail and head of the direction arrow drawn on a track (shape (n, dim)): on its first
    segment of non-zero length, from a quarter to the middle of its length capped at 15 % of
    the track's extent, m."""
    steps = np.diff(track, axis=0)
    lengths = np.linalg.norm(steps, axis=1)
    k = int(np.argmax(lengths > 0)) if bool(np.any(lengths > 0)) else 0
    a, b = track[k], track[k + 1] if track.shape[0] > 1 else track[k]
    extent = float(np.max(np.ptp(track, axis=0))) if track.shape[0] > 1 else 0.0
    seg = float(lengths[k]) if lengths.size else 0.0
    if seg == 0.0:
        return a, a
    u = (b - a) / seg
    size = min(0.25 * seg, 0.15 * extent)
    tail = a + 0.25 * seg * u
    return tail, tail + size * u


def motion_track(
    motion: Motion, anchor: Sequence[float], low: Sequence[float], high: Sequence[float]
) -> NDArray[np.float64]:
    """The path of a moving obstacle's anchor, shape (n, dim), m.

    Timed waypoints: the waypoints themselves. Constant velocity: from the map position to
    where the anchor leaves the bounds box ``[low, high]`` (or 1000 s, whichever is first).
    """
    if not isinstance(motion, ConstantVelocity):
        return np.asarray(motion.points, dtype=np.float64)
    a = np.asarray(anchor, dtype=np.float64)
    v = np.asarray(motion.velocity, dtype=np.float64)
    t_end = 1000.0
    for i in range(len(a)):
        if v[i] > 0:
            t_end = min(t_end, max((high[i] - a[i]) / v[i], 0.0))
        elif v[i] < 0:
            t_end = min(t_end, max((low[i] - a[i]) / v[i], 0.0))
    return np.stack([a, a + t_end * v])


def _anchor(obstacle: Obstacle) -> tuple[float, ...]:
    return tuple(obstacle.vertices[0]) if isinstance(obstacle, Polygon) else obstacle.center


def _outline(obstacle: Polygon | Box) -> NDArray[np.float64]:
    """Vertices of a 2-D polygon or box, shape (n, 2), m."""
    if isinstance(obstacle, Box):
        return obstacle.corners_2d()
    return np.asarray(obstacle.vertices, dtype=np.float64)[:, :2]


def _region_outline(vertices: NDArray[np.float64], r: float) -> NDArray[np.float64]:
    """Exterior of the polygon dilated by ``r`` (shapely ``buffer``), shape (m, 2), m."""
    grown = shapely.Polygon(vertices).buffer(r)
    return np.asarray(grown.exterior.coords, dtype=np.float64)


def _obstacle_artists(
    obstacle: Obstacle, r: float, color: str
) -> tuple[patches.Patch, patches.Patch]:
    """The filled obstacle patch and its dashed avoidance-region outline."""
    fill: dict[str, Any] = {"facecolor": color, "edgecolor": color, "linewidth": 0.8, "zorder": 2}
    region: dict[str, Any] = {
        "fill": False,
        "edgecolor": color,
        "linestyle": "--",
        "linewidth": 1.0,
        "alpha": REGION_ALPHA,
        "zorder": 1.5,
    }
    body: patches.Patch
    ring: patches.Patch
    if isinstance(obstacle, Circle):
        xy = (float(obstacle.center[0]), float(obstacle.center[1]))
        body = patches.Circle(xy, obstacle.radius, **fill)
        ring = patches.Circle(xy, obstacle.radius + r, **region)
    elif isinstance(obstacle, Polygon | Box) and obstacle.dim == 2:
        vertices = _outline(obstacle)
        body = patches.Polygon(vertices, closed=True, **fill)
        ring = patches.Polygon(_region_outline(vertices, r), closed=True, **region)
    else:
        raise ConfigError(
            f"cannot draw obstacle {obstacle.id!r} ({type(obstacle).__name__}, "
            f"{obstacle.dim}-D) on a 2-D map"
        )
    body.set_gid(f"obstacle:{obstacle.id}")
    ring.set_gid(f"region:{obstacle.id}")
    return body, ring


def _draw_obstacles(
    ax: Axes, obstacles: Sequence[Obstacle], r: float, color: str, show_regions: bool
) -> None:
    for obstacle in obstacles:
        body, ring = _obstacle_artists(obstacle, r, color)
        ax.add_patch(body)
        if show_regions:
            ax.add_patch(ring)


def draw_map(ax: Axes, spec: MapSpec, *, show_regions: bool = True) -> None:
    """Draw a 2-D map: obstacles, avoidance regions, start and goal.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw into; its aspect is set equal, its limits to the map bounds and its
        axes labelled ``x (m)`` / ``y (m)``.
    spec : MapSpec
        A 2-D map.
    show_regions : bool, optional
        Whether to outline each obstacle's avoidance region (the obstacle dilated by
        ``spec.robot_radius``) as a light dashed line in the obstacle's colour.

    Raises
    ------
    ConfigError
        If the map is not 2-D.

    Notes
    -----
    Static obstacles are filled black, unplanned ones red. The start marker is labelled
    ``"start"`` and the goal marker ``"goal"``, so they appear in a legend if the caller
    adds one.
    """
    if spec.dim != 2:
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; draw_map draws 2-D maps only")
    r = float(spec.robot_radius)
    _draw_obstacles(ax, spec.obstacles, r, STATIC_COLOR, show_regions)
    _draw_obstacles(ax, spec.unplanned, r, UNPLANNED_COLOR, show_regions)
    for obstacle in spec.unplanned:
        motion = spec.motion.get(obstacle.id)
        if motion is not None:
            xy = motion_track(motion, _anchor(obstacle), spec.bounds_low, spec.bounds_high)
            ax.plot(
                xy[:, 0],
                xy[:, 1],
                color=UNPLANNED_COLOR,
                linestyle="--",
                linewidth=0.8,
                alpha=TRACK_ALPHA,
                gid=f"track:{obstacle.id}",
                zorder=1.4,
            )
            marks = track_marks(motion, _anchor(obstacle), xy)
            ax.plot(
                marks[:, 0],
                marks[:, 1],
                linestyle="none",
                marker="o",
                markersize=2.5,
                color=UNPLANNED_COLOR,
                alpha=0.7,
                gid=f"track-marks:{obstacle.id}",
                zorder=1.45,
            )
            tail, head = track_arrow(xy)
            arrow = patches.FancyArrowPatch(
                (float(tail[0]), float(tail[1])),
                (float(head[0]), float(head[1])),
                arrowstyle="-|>",
                mutation_scale=12,
                color=UNPLANNED_COLOR,
                linewidth=1.0,
                gid=f"track-arrow:{obstacle.id}",
                zorder=1.46,
            )
            ax.add_patch(arrow)
    marker: dict[str, Any] = {
        "marker": ASTERISK,
        "markersize": 12,
        "markeredgewidth": 1.8,
        "linestyle": "none",
    }
    for name, point, color in (("start", spec.start, START_COLOR), ("goal", spec.goal, GOAL_COLOR)):
        ax.plot([point[0]], [point[1]], color=color, label=name, gid=name, zorder=5, **marker)
    ax.set_xlim(spec.bounds_low[0], spec.bounds_high[0])
    ax.set_ylim(spec.bounds_low[1], spec.bounds_high[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def track_handle() -> Line2D:
    """Legend entry of a moving obstacle's track (dashed, a dot every 10 s, arrow)."""
    return Line2D(
        [],
        [],
        color=UNPLANNED_COLOR,
        linestyle="--",
        linewidth=0.8,
        marker=">",
        markersize=4,
        label=f"moving obstacle's track (→ direction, dot every {TRACK_MARK_STEP:g} s)",
    )
