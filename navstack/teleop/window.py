"""The live tele-operation window: a matplotlib figure that steps a Simulation in real time.

The window shows the map (obstacles and their avoidance regions, start asterisk), the robot
(a dot with a heading line), the reference (the goal the controller is given: the robot
position plus 1 m in the direction of the last key: a cross, joined to the robot by a dotted
line, the safe vector) and the trail of the robot's path, with a status line (time, key,
clearance minus r). The arrow keys steer; 'q' or Escape, or closing
the window, ends the run (status ``ENDED``, or ``AVOIDANCE_VIOLATION`` / ``COLLISION`` if
that happened).

Real time: a canvas timer fires every ``interval_ms``; each firing steps the simulation up to
the wall-clock time elapsed since :meth:`TeleopWindow.start` (so the simulated time follows
the clock whatever the firing jitter), at most ``max_steps`` ticks per firing. When the
machine cannot keep up, the start of the clock is moved forward so that the run slows down
instead of jumping ahead in bursts.

:class:`TeleopWindow` works on any figure with a canvas (tests build one on an Agg canvas and
dispatch ``KeyEvent`` objects and timer calls by hand); only :func:`open_window` imports pyplot,
to open a real window.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

from matplotlib.backend_bases import Event, KeyEvent
from matplotlib.figure import Figure

from navstack.errors import ConfigError
from navstack.robots.unicycle.loop import UnicycleLoop
from navstack.robots.unicycle.model import UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sim.loop import Simulation
from navstack.sim.status import ExitStatus
from navstack.teleop.goal import KeyState
from navstack.teleop.keys import KeyPress, KeyScript
from navstack.teleop.session import teleop_simulation
from navstack.viz.teleop import draw_map_without_goal
from navstack.world.spec import MapSpec

QUIT_KEYS = frozenset({"q", "escape"})
"""Keys that end the run."""

HEADING_LENGTH = 0.6
"""Length of the heading line drawn from the robot, m."""

_KEYMAP_OVERRIDES: dict[Any, Any] = {
    # matplotlib binds the arrow keys to the toolbar's back/forward and 'q' to closing the
    # window; in the tele-operation window the arrows steer and 'q' ends the run
    "keymap.back": ["backspace"],
    "keymap.forward": [],
    "keymap.quit": ["ctrl+w", "cmd+w"],
}


_NON_INTERACTIVE = frozenset({"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"})
"""matplotlib's built-in backends that cannot open a window."""


class TeleopWindow:
    """The artists, key handler and timer of a tele-operation session on one figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with a canvas (any backend); the window draws into a new axes on it.
    spec : MapSpec
        The map (2-D) of the run.
    sim : Simulation
        The stepper, built with ``keys.direction_at`` as its key source (see
        :func:`~navstack.teleop.session.teleop_simulation`).
    keys : KeyState
        The key state that the key handler updates.
    clock : callable, optional
        Wall clock in seconds (``time.monotonic``); tests pass a fake one.
    interval_ms : int, optional
        Timer period, ms.
    max_steps : int, optional
        Most simulation ticks per timer firing (default: four timer periods' worth).

    Attributes
    ----------
    artists : dict of str to matplotlib.artist.Artist
        ``"robot"``, ``"heading"``, ``"reference"``, ``"safe_vector"`` (dotted, robot to
        reference), ``"trail"`` and ``"status"`` (each also carries that ``gid``).
    timer : matplotlib.backend_bases.TimerBase
        The canvas timer; its callback is :meth:`on_timer`.
    finished : bool
        Whether the run has ended (by its time limit, 'q' or closing the window).
    presses : list of KeyPress
        The arrow keys pressed, each stamped with the time of the tick it first applies to
        (see :meth:`key_script`).
    """

    def __init__(
        self,
        fig: Figure,
        spec: MapSpec,
        sim: Simulation[UnicycleState, SimResult],
        keys: KeyState,
        *,
        clock: Callable[[], float] = time.monotonic,
        interval_ms: int = 40,
        max_steps: int | None = None,
    ) -> None:
        if interval_ms <= 0:
            raise ConfigError(f"teleop window interval_ms must be > 0, got {interval_ms}")
        self.fig, self.spec, self.sim, self.keys = fig, spec, sim, keys
        self.clock = clock
        dt = sim.config.dt
        self.max_steps = max_steps or max(1, math.ceil(4 * interval_ms / 1000.0 / dt))
        self.finished = False
        self.presses: list[KeyPress] = []
        self._t0: float | None = None
        self._trail_x: list[float] = [sim.state.x]
        self._trail_y: list[float] = [sim.state.y]
        self.ax = ax = fig.add_subplot()
        draw_map_without_goal(ax, spec)
        (trail,) = ax.plot(
            self._trail_x, self._trail_y, color="tab:blue", linewidth=1.4, gid="trail", zorder=3
        )
        (safe_vector,) = ax.plot(
            [], [], color="black", linestyle=":", linewidth=1.2, gid="safe_vector", zorder=5
        )
        (reference,) = ax.plot(
            [], [], marker="x", color="black", markersize=9, linestyle="none", gid="reference"
        )
        (heading,) = ax.plot([], [], color="tab:blue", linewidth=2.0, gid="heading", zorder=6)
        (robot,) = ax.plot(
            [],
            [],
            marker="o",
            markersize=9,
            markerfacecolor="tab:blue",
            markeredgecolor="black",
            linestyle="none",
            gid="robot",
            zorder=7,
        )
        status = ax.text(
            0.01,
            0.99,
            "",
            transform=ax.transAxes,
            va="top",
            ha="left",
            fontsize=9,
            family="monospace",
            gid="status",
            bbox={"boxstyle": "round,pad=0.3", "facecolor": "white", "alpha": 0.8},
        )
        self.artists: dict[str, Any] = {
            "robot": robot,
            "heading": heading,
            "reference": reference,
            "safe_vector": safe_vector,
            "trail": trail,
            "status": status,
        }
        ax.set_title(f"{spec.name}: arrow keys steer, q ends the run")
        canvas = fig.canvas
        self._cids = [
            canvas.mpl_connect("key_press_event", self.on_key),
            canvas.mpl_connect("close_event", self.on_close),
        ]
        self.timer = canvas.new_timer(interval=interval_ms)
        self.timer.add_callback(self.on_timer)
        self._refresh()

    # --- events -------------------------------------------------------------------------

    def start(self) -> None:
        """Start the clock and the timer."""
        self._t0 = self.clock()
        self.timer.start()

    def on_key(self, event: KeyEvent) -> None:
        """Key handler: an arrow key sets the direction; 'q' or Escape ends the run."""
        key = (event.key or "").lower()
        if key in QUIT_KEYS:
            self.finish()
        elif not self.finished and self.keys.press(key):
            t = round(self.sim.t, 9)
            if self.presses and self.presses[-1].t >= t:  # two keys before one tick: last wins
                self.presses.pop()
            self.presses.append(KeyPress(t, key))
            self._refresh()

    def on_close(self, event: Event) -> None:
        """Closing the window ends the run."""
        self.finish()

    def on_timer(self) -> None:
        """Step the simulation up to the wall-clock time, then redraw."""
        if self.finished:
            return
        now = self.clock()
        if self._t0 is None:
            self._t0 = now
        dt = self.sim.config.dt
        due = math.floor((now - self._t0) / dt + 1e-9) + 1 - self.sim.k
        if due > self.max_steps:  # cannot keep up: slow down rather than jump
            self._t0 += (due - self.max_steps) * dt
            due = self.max_steps
        for _ in range(max(0, due)):
            going = self.sim.step()
            self._trail_x.append(self.sim.state.x)
            self._trail_y.append(self.sim.state.y)
            if not going:
                self.finish()
                return
        self._refresh()

    def finish(self) -> None:
        """End the run: stop the timer; a run still going ends with ``ENDED``."""
        if self.finished:
            return
        self.finished = True
        self.timer.stop()
        if not self.sim.done:
            self.sim.status = ExitStatus.ENDED  # the operator ended a run without destination
        self._refresh()

    def key_script(self) -> KeyScript:
        """The session so far as a key script: replayed with the same map, law and seed
        (:func:`~navstack.teleop.session.run_script`) it gives the same run."""
        dt = self.sim.config.dt
        end = round(max(self.sim.k - 1, 1) * dt, 9)
        if self.presses:
            end = max(end, round(self.presses[-1].t + dt, 9))
        return KeyScript(presses=tuple(self.presses), end=end)

    # --- drawing ------------------------------------------------------------------------

    def reference(self) -> tuple[float, float]:
        """The goal the controller gets at the next tick, m."""
        s = self.sim.state
        g = self.sim.goal_source(self.sim.t, (s.x, s.y))
        return (float(g[0]), float(g[1]))

    def _refresh(self) -> None:
        s = self.sim.state
        a = self.artists
        a["robot"].set_data([s.x], [s.y])
        hx, hy = s.x + HEADING_LENGTH * math.cos(s.theta), s.y + HEADING_LENGTH * math.sin(s.theta)
        a["heading"].set_data([s.x, hx], [s.y, hy])
        gx, gy = self.reference()
        a["reference"].set_data([gx], [gy])
        a["safe_vector"].set_data([s.x, gx], [s.y, gy])
        a["trail"].set_data(self._trail_x, self._trail_y)
        part = self.sim.robot
        assert isinstance(part, UnicycleLoop)
        c = part.world.clearance((s.x, s.y))
        margin = f"{c.distance - part.radius:+.3f} m" if c else "inf"
        state = "running"
        if self.finished:
            state = self.sim.result().status.value.replace("_", " ")
        a["status"].set_text(
            f"t = {self.sim.t:6.2f} s  key: {self.keys.key or '-':<5}  "
            f"clearance - r = {margin}  [{state}]"
        )
        self.fig.canvas.draw_idle()


def open_window(
    spec: MapSpec, run: RunSpec, *, interval_ms: int = 40
) -> tuple[SimResult, KeyScript]:
    """Open the live tele-operation window and block until the run ends.

    Parameters
    ----------
    spec : MapSpec
        A 2-D map.
    run : RunSpec
        Settings (see :func:`~navstack.teleop.session.teleop_run_spec`); ``run.sim.duration``
        is the longest the session may last.
    interval_ms : int, optional
        Timer period, ms.

    Returns
    -------
    result : SimResult
        The ticks simulated until the operator quit, closed the window or the time ran out.
    keys : KeyScript
        The keys pressed, as a script that replays the session headless.

    Raises
    ------
    ConfigError
        If matplotlib has no interactive backend (no display): replay a key script instead.
    """
    import matplotlib.pyplot as plt  # only here: the rest of navstack never touches pyplot

    backend = plt.get_backend()
    if backend.lower() in _NON_INTERACTIVE:
        raise ConfigError(
            f"no interactive matplotlib backend (got {backend!r}; no display?): "
            "replay a key script with --script FILE instead"
        )
    keys = KeyState()
    sim = teleop_simulation(spec, run, keys.direction_at)
    with plt.rc_context(_KEYMAP_OVERRIDES):
        fig = plt.figure(figsize=(9.0, 7.0))
        window = TeleopWindow(fig, spec, sim, keys, interval_ms=interval_ms)
        window.start()
        plt.show()
        window.finish()
    plt.close(fig)
    return sim.result(), window.key_script()
