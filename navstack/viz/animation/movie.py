"""What every animation shares: which recorded ticks become frames, what the noiseless sensor
returned at them, and the :class:`Movie` a robot's animation builder hands to the writer.

Nothing here runs the loop again or writes a file: frames are drawn from a finished result
(and the map), and :func:`navstack.outputs.write_animation` saves them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.world.fcl_world import Clearance, World
from navstack.world.spec import MapSpec

MAX_FRAMES = 200
"""Default cap on the frames of one animation (rendering time grows with it)."""
FPS = 10
"""Default playback rate, frames per second."""
MIN_FRAME_STEP = 0.1
"""Shortest simulated time between two frames, s: a short run plays in real time at 10 fps."""

TRACKING_COLOR = "tab:blue"
"""Colour of the robot and its avoidance region while ζ = 0 (tracking)."""
AVOIDANCE_COLOR = "tab:orange"
"""Colour while ζ = 1 (avoidance), as the ζ = 1 stretches of the path figures."""
BLOCKED_COLOR = "tab:red"
"""Colour of the unicycle's "blocked" mode (the guard stopped it)."""
DETECTION_COLOR = "crimson"
"""Colour of the current detections (nearest points within sensing range)."""


@dataclass(frozen=True)
class Movie:
    """An animation ready to be written: a figure and how to draw each frame on it.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        The figure every frame is drawn on (built without pyplot).
    update : callable
        ``update(i)`` redraws the figure for frame ``i`` (0 <= i < ``len(ticks)``) and returns
        the artists it changed.
    ticks : ndarray of int, shape (n_frames,)
        The recorded tick shown by each frame, increasing.
    times : ndarray, shape (n_frames,)
        The simulated time of each frame, s.
    animated : tuple of Artist
        The artists ``update`` changes (the writer redraws only these on a fixed background).
    fps : int
        Playback rate, frames per second.
    """

    figure: Figure
    update: Callable[[int], Sequence[Artist]]
    ticks: NDArray[np.int64]
    times: NDArray[np.float64]
    animated: tuple[Artist, ...]
    fps: int = FPS

    @property
    def frames(self) -> int:
        """Number of frames."""
        return int(self.ticks.shape[0])


def frame_ticks(
    t: NDArray[np.float64], *, max_frames: int = MAX_FRAMES, min_step: float = MIN_FRAME_STEP
) -> NDArray[np.int64]:
    """The recorded ticks to draw: evenly spaced in time, at most ``max_frames`` of them, at
    least ``min_step`` s apart, the first and the last tick always included.

    Parameters
    ----------
    t : ndarray, shape (n,)
        The run's tick times, s, increasing.
    max_frames : int
        Cap on the frame count (>= 2).
    min_step : float
        Shortest simulated time between frames, s (> 0).

    Returns
    -------
    ndarray of int, shape (m,)
        Indices into ``t``, strictly increasing, ``m <= min(n, max_frames)``.
    """
    if max_frames < 2:
        raise ConfigError(f"an animation needs at least 2 frames, got max_frames={max_frames}")
    n = int(t.shape[0])
    if n == 0:
        raise ConfigError("the run recorded no ticks: nothing to animate")
    span = float(t[-1] - t[0])
    want = min(max_frames, n, math.floor(span / min_step) + 1)
    if want <= 1:
        return np.array([n - 1], dtype=np.int64)
    targets = np.linspace(float(t[0]), float(t[-1]), want)
    hi = np.searchsorted(t, targets, side="left").clip(1, n - 1)
    idx = np.where(np.abs(t[hi - 1] - targets) <= np.abs(t[hi] - targets), hi - 1, hi)  # nearest
    idx[0], idx[-1] = 0, n - 1
    return np.unique(idx).astype(np.int64)


def sensed_at(
    world: World, position: Sequence[float], t: float, sensing_range: float
) -> list[Clearance]:
    """The obstacle pieces a noiseless range sensor returns at ``position`` and time ``t``.

    The loop does not record its detections; they are the world's range query at the
    recorded position with the moving obstacles where they stood (``World.set_time``). A
    run with sensor noise or an injected sensor fault saw perturbed or missing values; this
    is what an exact sensor saw.

    Parameters
    ----------
    world : World
        The world with the unplanned obstacles (``include_unplanned=True``).
    position : sequence of float, shape (dim,)
        The robot's position, m.
    t : float
        Time, s.
    sensing_range : float
        Range, m (inf: none drawn).

    Returns
    -------
    list of Clearance
        Nearest point per convex piece within range, nearest first.
    """
    if not math.isfinite(sensing_range):
        return []
    world.set_time(t)
    return world.broad_phase(position, sensing_range)


def sensing_world(spec: MapSpec) -> World:
    """The world the robot's sensor saw: static and unplanned obstacles."""
    return World.from_map(spec, include_unplanned=True)


def clock_text(t: float, zeta: int, mode: str = "") -> str:
    """The clock line of a frame, e.g. ``"t = 12.3 s   ζ = 1 (avoidance)"``."""
    what = mode or ("avoidance" if zeta else "tracking")
    return f"t = {t:6.1f} s   ζ = {zeta} ({what})"


def zeta_color(zeta: int, mode: str = "") -> str:
    """The robot's colour for its switch state (blocked: red)."""
    if mode == "blocked":
        return BLOCKED_COLOR
    return AVOIDANCE_COLOR if zeta else TRACKING_COLOR
