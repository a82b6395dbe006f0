"""The switching shared controller for the unicycle (thesis chapter 2).

One tick: switch ζ from the detections (2.4), target Δp from the goal (2.5) or its projection
(2.6)-(2.9), error ε (2.10)-(2.11), law (2.19) or (2.25), then the discrete-time safety guard.

Decisions where the thesis is loose (each tested in
``tests/robots/unicycle/test_shared_controller.py``):

- **Switch in discrete time.** ζ turns 1 by (2.4) with the heading ray cut at the distance
  to the goal (a goal in front of a wall is not a reason to avoid the wall). It turns back to 0
  only when both the current heading *and* the goal heading clear every detection by
  ``r + hysteresis``: leaving as soon as the heading is tangent (the literal rule) hands the
  robot to the tracking law, which turns it straight back into the obstacle, and ζ chatters.
- **Guard hand-over** (beyond the thesis; issue 14). (2.4) tests the heading ray against the
  current closest point only: a convex piece that curves into the ray (a straight line to the
  goal grazing a circle by mm to cm) reads "safe", the guard brakes ν to 0 in tracking mode,
  and nothing there turns the robot: it parks. So in tracking mode the guarded tracking
  command is computed first; when the guard cuts |ν| by more than ``handover_cut``, the
  pieces whose barrier condition binds become active and the tick runs in avoidance
  (ζ = 1) round them. Avoidance entered that way is kept while the guard would still cut
  the tracking command, or driving along the goal heading (any cut: the exit mirrors the
  switch's two-heading test, so it does not hand straight back). The guarantee is
  untouched: the guard still clamps whatever command leaves the tick, in either mode.
- **Several obstacles unsafe at once.** The nearest piece that makes either heading unsafe
  gives N_L. If the projected direction, followed for ``r + hysteresis``, comes within
  ``r + hysteresis`` of another such piece (farther pieces take over as the nearest one when
  the robot gets there), a free heading on the same side is tried, then the other tangent.
  Turning back to the other tangent heads where the switch did not look, so that tangent is
  tested against every sensed piece, not only the active ones (in a corridor as wide as the
  band, ``2 (r + hysteresis)``, it otherwise led back down the corridor past the wall behind).
- **Recovery** (mode ``"blocked"``; beyond the thesis, issue 14). When no tangent is free the
  robot takes the free heading nearest the goal direction (``shared_kernel._free_direction``:
  room measured on the guard's own tangent-plane bound, every 10°): it turns in place toward
  the side with room, or backs out the way it came when only that is free. On the chosen
  side, a heading with ``STEP_ROOM`` of the full room is enough for a step when none has it
  all (at the corner of a passage about ``2 (r + hysteresis)`` wide none does, and the robot
  used to back out of the whole corridor). It used to
  retreat along the mean of the active normals, which in an L-shaped corridor backs the
  robot down the corridor, or into a wall. Only the target changes: the guard still clamps
  the command, so the guarantee is the guard's, as in every mode.
- **Going round.** The side (clockwise or not) taken round a piece is remembered and kept
  while it stays free, so the robot does not flip between the two tangents tick by tick. It
  is remembered for the last ``SIDE_MEMORY`` primary pieces of a spell of avoidance, so a
  piece that is the nearest active one for a tick (the heading swinging across it) does not
  make the robot forget its side round the piece it was going round (in a random field of
  circles the robot then turned back and forth before a circle 3 m ahead). When
  the projection is nearly head-on (goal within 30° of the normal) at a different piece (two
  pieces of a corner take turns as the nearest), the tangent nearer last tick's target
  direction is kept.
- **Side choice for movers** (beyond the thesis, issue 14). A primary piece that moves along
  its tangent faster than ``MOVER_SPEED`` is passed behind: the tangent against its motion,
  whatever the goal projection says (a crosser faster than the robot otherwise catches it
  from behind on the side it is heading).
- **Head-on.** When ∇φ_s is parallel to the obstacle normal, N_L ∇φ_s vanishes. The target
  length is floored at ``min(|∇φ_s|, min_lookahead)`` so the robot keeps moving, and for an
  exactly vanishing projection the tangent nearer the current heading is taken (ties: to the
  robot's left, counter-clockwise).
- **ν_d, ω_d of (2.13).** ``feedforward="goal"`` (default): ν_d is the goal's own velocity
  along θ_d (0 for a static goal or waypoint), ω_d the rate of θ_d between consecutive ticks
  with the same mode and goal (0 across a switch or a goal jump), clipped to ±omega_max.
  ``"target"`` differentiates the virtual target p_d = p + Δp instead (the literal reading;
  since p_d moves with the robot in avoidance this feeds the robot's own speed back);
  ``"none"`` sets both to 0.
- **At the boundary.** The guard may slow a robot to a crawl at ``d_o ≈ r``, where the
  disturbance bound makes even tangential motion inadmissible. Inside the band
  ``[r, r + hysteresis)`` the avoidance direction therefore tilts outward (up to
  ``escape_angle`` at ``d_o = r``), giving back the room the guard needs.
- **Between ticks.** :func:`~navstack.robots.unicycle.guard.guard_speed` bounds the forward speed so
  that no point of the arc driven during the tick enters the avoidance region.
- **Compiled.** :meth:`SharedController.step` packs the detections into arrays and runs
  :func:`navstack.robots.unicycle.shared_kernel.shared_step`, the one implementation of these
  rules (the laws, vectors, guard and closing-speed kernels it calls live in their modules).
- **Moving obstacles** (an extension; the thesis assumes static ones). The switch and the
  avoidance law see each approaching detection advanced along the line of sight by its
  closing speed times ``closing_horizon`` (:func:`navstack.robots.unicycle.closing.advance`); the
  guard sees the true detections and their closing speed over the tick. Static and receding
  detections are untouched, so static maps run bit for bit as before. The guarantee and its
  limits are in :mod:`navstack.robots.unicycle.closing`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle import shared_kernel as sk
from navstack.robots.unicycle.closing import check_horizon
from navstack.robots.unicycle.guard import GuardConfig, detection_arrays
from navstack.robots.unicycle.laws import SaturationLaw, SensorNoiseLaw, TrackingLaw
from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState
from navstack.robots.unicycle.shared_kernel import (
    AMBIGUOUS,
    ESCAPE_HEADINGS,
    HANDOVER_HOLD,
    MOVER_SPEED,
    SIDE_MEMORY,
    STEP_ROOM,
)
from navstack.robots.unicycle.target_speed import TargetSpeedLaw
from navstack.robots.unicycle.vectors import Vec2
from navstack.sensors.range_sensor import Detection

__all__ = [
    "AMBIGUOUS",
    "ESCAPE_HEADINGS",
    "HANDOVER_HOLD",
    "MOVER_SPEED",
    "SIDE_MEMORY",
    "STEP_ROOM",
    "ControlInfo",
    "ControllerMemory",
    "SharedController",
    "SharedControllerConfig",
    "controller_params",
]

FeedForward = Literal["goal", "target", "none"]
SwitchExit = Literal["goal_clear", "literal"]
Mode = Literal["tracking", "avoidance", "blocked"]


@dataclass(frozen=True, kw_only=True)
class SharedControllerConfig:
    """Settings of the shared controller.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m.
    hysteresis : float
        Extra clearance, m, both headings must have before avoidance hands back to tracking.
    min_lookahead : float
        Floor on the length of the avoidance target ``|Δp|``, m (head-on case).
    escape_angle : float
        Outward tilt of the avoidance direction at ``d_o = r``, rad (fading to 0 at
        ``d_o = r + hysteresis``).
    feedforward : {"goal", "target", "none"}
        Where ν_d and ω_d come from (see the module docstring).
    switch_exit : {"goal_clear", "literal"}
        When avoidance ends: ``"goal_clear"`` (default) once the current and the goal heading
        both clear every detection by ``r + hysteresis``; ``"literal"`` as soon as (2.4) says
        safe for the current heading (chatters; kept for comparison).
    v_limit, omega_limit : float
        Command limits, m/s and rad/s: the robot's own limits.
    goal_jump : float
        A goal that moves more than this in one tick (a new waypoint) resets the feedforward, m.
    guard : GuardConfig
        The discrete-time safety guard.
    closing_horizon : float
        ``T`` of the moving-obstacle extension, s (>= 0; 0 turns it off): approaching
        detections are advanced by closing speed × T for the switch and the avoidance law.
    handover : bool
        Guard hand-over (beyond the thesis): in tracking, a guard that cuts the forward speed
        by more than ``handover_cut`` switches to avoidance round the pieces that bind it.
        False gives the switch (2.4) alone.
    handover_cut : float
        Cut of |ν| by the guard, m/s, above which the guard hands over (> 0).
    """

    radius: float
    hysteresis: float = 0.1
    min_lookahead: float = 1.0
    escape_angle: float = math.pi / 4
    feedforward: FeedForward = "goal"
    switch_exit: SwitchExit = "goal_clear"
    v_limit: float = 1.5
    omega_limit: float = math.pi
    goal_jump: float = 0.5
    guard: GuardConfig = field(default_factory=GuardConfig)
    closing_horizon: float = 2.0
    handover: bool = True
    handover_cut: float = 0.05

    def __post_init__(self) -> None:
        if not check_horizon(self.closing_horizon):
            raise ConfigError(
                f"controller closing_horizon must be >= 0 s, got {self.closing_horizon}"
            )
        for n in ("radius", "min_lookahead", "v_limit", "omega_limit", "goal_jump", "handover_cut"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"controller {n} must be a positive number, got {v}")
        if not (math.isfinite(self.escape_angle) and 0 <= self.escape_angle < math.pi / 2):
            raise ConfigError(
                f"controller escape_angle must be in [0, π/2) rad, got {self.escape_angle}"
            )
        if not (math.isfinite(self.hysteresis) and self.hysteresis >= 0):
            raise ConfigError(f"controller hysteresis must be >= 0 m, got {self.hysteresis}")
        if self.switch_exit not in ("goal_clear", "literal"):
            raise ConfigError(
                "controller switch_exit must be 'goal_clear' or 'literal', "
                f"got {self.switch_exit!r}"
            )
        if self.feedforward not in ("goal", "target", "none"):
            raise ConfigError(
                "controller feedforward must be 'goal', 'target' or 'none', "
                f"got {self.feedforward!r}"
            )


_NO_SIDES = np.full((SIDE_MEMORY, 2), -1, dtype=np.int64)
_NO_KEYS = np.empty(0, dtype=np.int64)


class ControllerMemory(NamedTuple):
    """What the controller carries from one tick to the next (returned, never hidden).

    Pieces are named by the controller's integer key for ``(obstacle_id, piece)``
    (:meth:`SharedController.piece_of` turns one back).

    Attributes
    ----------
    zeta : int
        Mode of the previous tick: 0 tracking (safe), 1 avoidance (unsafe).
    theta_d : float
        Desired angle of the previous tick, rad (NaN before the first tick).
    goal : tuple of float
        Goal of the previous tick, m (NaN before the first tick).
    target : tuple of float
        Virtual target p_d of the previous tick, m (NaN before the first tick).
    primary : int
        Key of the piece that set N_L in the previous tick's avoidance (-1: none).
    side : int
        Which way round ``primary`` the robot went: +1 counter-clockwise, -1 clockwise.
    escape : float
        Direction of the previous tick's blocked-mode escape, rad (NaN when not blocked).
    sides : ndarray of int64, shape (SIDE_MEMORY, 2)
        ``(key, side)`` taken round each of the last ``SIDE_MEMORY`` primary pieces of this
        spell of avoidance, most recent first (key -1: empty; all empty in tracking).
    active : ndarray of int64, shape (k,)
        Keys of the pieces active in the previous tick's avoidance (empty in tracking).
    """

    zeta: int = 0
    theta_d: float = math.nan
    goal: Vec2 = (math.nan, math.nan)
    target: Vec2 = (math.nan, math.nan)
    primary: int = -1
    side: int = 0
    escape: float = math.nan
    sides: NDArray[np.int64] = _NO_SIDES
    active: NDArray[np.int64] = _NO_KEYS


class ControlInfo(NamedTuple):
    """Diagnostics of one tick.

    Attributes
    ----------
    zeta : int
        Switch signal (2.4): 0 tracking, 1 avoidance.
    mode : str
        ``"tracking"``, ``"avoidance"`` or ``"blocked"``.
    lyapunov : float
        V(ε) of (2.17), m².
    error : tuple of float
        ε = (ε_x m, ε_y m, ε_θ rad) of (2.11).
    target : tuple of float
        Virtual target p_d = p + Δp (2.10), m.
    nu_d, omega_d : float
        Feedforward velocities used, m/s and rad/s.
    v_nominal : float
        Forward speed from the law before the guard, m/s.
    obstacle_id : str or None
        Obstacle that set N_L in avoidance.
    """

    zeta: int
    mode: Mode
    lyapunov: float
    error: tuple[float, float, float]
    target: Vec2
    nu_d: float
    omega_d: float
    v_nominal: float
    obstacle_id: str | None


_MODES: tuple[Mode, Mode, Mode] = ("tracking", "avoidance", "blocked")
_FEEDFORWARD = {"goal": sk.FF_GOAL, "target": sk.FF_TARGET, "none": sk.FF_NONE}


def controller_params(law: TrackingLaw, config: SharedControllerConfig) -> NDArray[np.float64]:
    """The settings array the compiled tick reads (layout: ``shared_kernel.P_*``).

    Parameters
    ----------
    law : TrackingLaw
        :class:`~navstack.robots.unicycle.laws.SensorNoiseLaw` or
        :class:`~navstack.robots.unicycle.laws.SaturationLaw` (the compiled laws), either one
        possibly wrapped in :class:`~navstack.robots.unicycle.target_speed.TargetSpeedLaw`.
    config : SharedControllerConfig
        The controller's settings.

    Returns
    -------
    ndarray, shape (shared_kernel.N_PARAMS,)

    Raises
    ------
    ConfigError
        For a law the compiled tick does not have.
    """
    cp = np.zeros(sk.N_PARAMS)
    c, g = config, config.guard
    cp[sk.P_RADIUS], cp[sk.P_HYSTERESIS] = c.radius, c.hysteresis
    cp[sk.P_MIN_LOOKAHEAD], cp[sk.P_ESCAPE_ANGLE] = c.min_lookahead, c.escape_angle
    cp[sk.P_FEEDFORWARD] = _FEEDFORWARD[c.feedforward]
    cp[sk.P_LITERAL_EXIT] = 1.0 if c.switch_exit == "literal" else 0.0
    cp[sk.P_V_LIMIT], cp[sk.P_OMEGA_LIMIT] = c.v_limit, c.omega_limit
    cp[sk.P_GOAL_JUMP], cp[sk.P_HORIZON] = c.goal_jump, c.closing_horizon
    cp[sk.P_HANDOVER], cp[sk.P_HANDOVER_CUT] = float(c.handover), c.handover_cut
    cp[sk.P_GUARD_ENABLED], cp[sk.P_GUARD_RATE] = float(g.enabled), g.rate
    cp[sk.P_GUARD_FORWARD], cp[sk.P_GUARD_LATERAL] = g.forward_bound, g.lateral_bound
    cp[sk.P_GUARD_ANGULAR], cp[sk.P_GUARD_NOISE] = g.angular_bound, g.noise_bound
    if isinstance(law, TargetSpeedLaw):  # a what-if of the Fig 3.1 sweep: nu_d raised
        cp[sk.P_TARGET_SPEED], law = law.speed, law.inner
    if isinstance(law, SensorNoiseLaw):
        n = law.gains
        cp[sk.P_LAW], cp[sk.P_LAM_C1] = sk.LAW_SENSOR_NOISE, n.lam
        gains = (n.kx, n.ky, n.ktheta, n.alpha, n.v_max, n.omega_max)
    elif isinstance(law, SaturationLaw):
        s = law.gains
        cp[sk.P_LAW], cp[sk.P_LAM_C1], cp[sk.P_C2] = sk.LAW_SATURATION, s.c1, s.c2
        gains = (s.kx, s.ky, s.ktheta, s.alpha, s.v_max, s.omega_max)
    else:
        raise ConfigError(
            f"the shared controller's compiled tick has the laws sensor_noise and saturation, "
            f"not {type(law).__name__}"
        )
    cp[sk.P_KX], cp[sk.P_KY], cp[sk.P_KTHETA], cp[sk.P_ALPHA] = gains[:4]
    cp[sk.P_V_MAX], cp[sk.P_OMEGA_MAX] = gains[4:]
    return cp


class SharedController:
    """Switching shared controller: tracks the goal while safe, avoids when not.

    Each tick runs :func:`navstack.robots.unicycle.shared_kernel.shared_step` (compiled); the
    rules are in the module docstring.

    Parameters
    ----------
    law : TrackingLaw
        The control law: :class:`~navstack.robots.unicycle.laws.SensorNoiseLaw` or
        :class:`~navstack.robots.unicycle.laws.SaturationLaw`.
    config : SharedControllerConfig
        Radius, switch and guard settings.

    Raises
    ------
    ConfigError
        For another law (the compiled tick has these two).
    """

    def __init__(self, law: TrackingLaw, config: SharedControllerConfig) -> None:
        self.law = law
        self.config = config
        self.params = controller_params(law, config)
        self._keys: dict[tuple[str, int], int] = {}
        self._pieces: list[tuple[str, int]] = []
        self._out = np.empty(17)

    def initial_memory(self) -> ControllerMemory:
        """Memory for the first tick (tracking mode, no history)."""
        return ControllerMemory()

    def key_of(self, obstacle_id: str, piece: int) -> int:
        """The integer key the controller names ``(obstacle_id, piece)`` by (made on first use)."""
        k = self._keys.get((obstacle_id, piece))
        if k is None:
            k = self._keys[(obstacle_id, piece)] = len(self._pieces)
            self._pieces.append((obstacle_id, piece))
        return k

    def piece_of(self, key: int) -> tuple[str, int]:
        """``(obstacle_id, piece)`` of a key from :meth:`key_of` (or from the memory)."""
        return self._pieces[key]

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: ControllerMemory,
        goal_velocity: Sequence[float] | None = None,
    ) -> tuple[UnicycleCommand, ControllerMemory, ControlInfo]:
        """One control tick.

        Parameters
        ----------
        state : UnicycleState
            Current pose (m, m, rad).
        goal : sequence of float, shape (2,)
            Goal p_g of (2.5), m.
        detections : sequence of Detection
            The sensor's detections, nearest first.
        dt : float
            Control period, s.
        memory : ControllerMemory
            Returned by the previous tick (or :meth:`initial_memory`).
        goal_velocity : sequence of float, shape (2,), optional
            Velocity of the goal, m/s, when the caller knows it (a moving target); otherwise it
            is estimated from the goal's motion between ticks.

        Returns
        -------
        command : UnicycleCommand
            (ν m/s, ω rad/s).
        memory : ControllerMemory
            To pass to the next tick.
        info : ControlInfo
            ζ, V, ε and the rest, for recording.
        """
        pts, dist, vel = detection_arrays(detections)
        key_of = self.key_of
        keys = np.array([key_of(d.obstacle_id, d.piece) for d in detections], dtype=np.int64)
        has_gv = goal_velocity is not None
        gv = (
            (float(goal_velocity[0]), float(goal_velocity[1]))
            if goal_velocity is not None
            else (0.0, 0.0)
        )
        gx, gy = float(goal[0]), float(goal[1])
        out = self._out
        sides, active = sk.shared_step(
            self.params, float(state.x), float(state.y), float(state.theta), gx, gy,
            has_gv, gv[0], gv[1], float(dt), pts, dist, vel, keys,
            int(memory.zeta), float(memory.theta_d), float(memory.goal[0]),
            float(memory.goal[1]), float(memory.target[0]), float(memory.target[1]),
            float(memory.escape), memory.sides, memory.active, out,
        )  # fmt: skip
        v, w, zeta, mode = float(out[0]), float(out[1]), int(out[2]), int(out[3])
        primary = int(out[14])
        target = (float(out[8]), float(out[9]))
        eps = (float(out[5]), float(out[6]), float(out[7]))
        info = ControlInfo(
            zeta,
            _MODES[mode],
            float(out[4]),
            eps,
            target,
            float(out[10]),
            float(out[11]),
            float(out[12]),
            self._pieces[primary][0] if primary >= 0 else None,
        )
        new_memory = ControllerMemory(
            zeta,
            float(out[13]),
            (gx, gy),
            target,
            primary,
            int(out[15]),
            float(out[16]),
            sides,
            active,
        )
        return UnicycleCommand(v, w), new_memory, info
