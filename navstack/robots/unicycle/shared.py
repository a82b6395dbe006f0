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
  robot takes the free heading nearest the goal direction (:meth:`SharedController._free_direction`:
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

from navstack.errors import ConfigError
from navstack.robots.unicycle.closing import advance, check_horizon
from navstack.robots.unicycle.guard import GuardConfig, guard_check
from navstack.robots.unicycle.laws import TrackingLaw, lyapunov
from navstack.robots.unicycle.model import UnicycleCommand, UnicycleState, wrap_angle
from navstack.robots.unicycle.vectors import (
    Vec2,
    heading_unsafe,
    null_space_projection,
    obstacle_vector,
    project,
    safe_vector,
    tracking_error,
    unified_vector,
)
from navstack.sensors.range_sensor import Detection

MOVER_SPEED = 0.05
"""Speed of a detected piece along its tangent, m/s, above which the avoidance side is chosen
to pass behind it."""

AMBIGUOUS = 0.5
"""|N_L ∇φ_s| / |∇φ_s| below which (the goal within 30° of the obstacle normal) the side of
(2.8) is taken as ambiguous and last tick's direction is kept."""

ESCAPE_HEADINGS = 36
"""Headings tried by the blocked mode's free-direction search (every 10°)."""

STEP_ROOM = 0.5
"""Fraction of ``r + hysteresis`` of room that is enough for a step on the chosen side in the
blocked mode's search when no heading there has the full room (a passage about
``2 (r + hysteresis)`` wide has none at its corners)."""

SIDE_MEMORY = 4
"""Primary pieces whose avoidance side is remembered during a spell of avoidance."""

HANDOVER_HOLD = 1e-6
"""Guard cut, m/s, above which avoidance entered by the guard hand-over is kept."""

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


class ControllerMemory(NamedTuple):
    """What the controller carries from one tick to the next (returned, never hidden).

    Attributes
    ----------
    zeta : int
        Mode of the previous tick: 0 tracking (safe), 1 avoidance (unsafe).
    theta_d : float or None
        Desired angle of the previous tick, rad.
    goal : tuple of float or None
        Goal of the previous tick, m.
    target : tuple of float or None
        Virtual target p_d of the previous tick, m.
    primary : tuple of (str, int) or None
        Obstacle piece that set N_L in the previous tick's avoidance.
    side : int
        Which way round ``primary`` the robot went: +1 counter-clockwise, -1 clockwise.
    escape : float or None
        Direction of the previous tick's blocked-mode escape, rad (None when not blocked).
    sides : tuple of ((str, int), int)
        The side taken round each of the last ``SIDE_MEMORY`` primary pieces of this spell of
        avoidance, most recent first (empty in tracking).
    active : tuple of (str, int)
        The pieces active in the previous tick's avoidance (empty in tracking).
    """

    zeta: int = 0
    theta_d: float | None = None
    goal: Vec2 | None = None
    target: Vec2 | None = None
    primary: tuple[str, int] | None = None
    side: int = 0
    escape: float | None = None
    sides: tuple[tuple[tuple[str, int], int], ...] = ()
    active: tuple[tuple[str, int], ...] = ()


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


class _Command(NamedTuple):
    """One candidate command of a tick: the guarded (ν, ω) and what led to it."""

    v: float
    w: float
    v_nominal: float
    eps: tuple[float, float, float]
    target: Vec2
    theta_d: float
    nu_d: float
    omega_d: float
    cut: float  # |ν_nominal - ν_guarded|, m/s
    binding: tuple[int, ...]  # indices of the sensed pieces that bind the guard


class SharedController:
    """Switching shared controller: tracks the goal while safe, avoids when not.

    Parameters
    ----------
    law : TrackingLaw
        The control law, e.g. :class:`~navstack.robots.unicycle.laws.SaturationLaw`.
    config : SharedControllerConfig
        Radius, switch and guard settings.
    """

    def __init__(self, law: TrackingLaw, config: SharedControllerConfig) -> None:
        self.law = law
        self.config = config

    def initial_memory(self) -> ControllerMemory:
        """Memory for the first tick (tracking mode, no history)."""
        return ControllerMemory()

    def _avoidance_target(
        self,
        p: Vec2,
        theta: float,
        grad_s: Vec2,
        active: list[Detection],
        reach: float,
        memory: ControllerMemory,
        pieces: Sequence[Detection],
    ) -> tuple[Vec2, Mode, str, int]:
        """Δp in avoidance, from the nearest active piece (2.6)-(2.8) and the rules above."""
        cfg = self.config
        rr = cfg.radius + cfg.hysteresis
        primary = active[0]
        g = obstacle_vector(p, (primary.point[0], primary.point[1]))
        proj = project(null_space_projection(g), grad_s)  # (2.8)
        norm = math.hypot(*proj)
        floor = min(math.hypot(*grad_s), cfg.min_lookahead)
        d = math.hypot(*g)
        tangent = (-g[1] / d, g[0] / d)  # counter-clockwise about the obstacle point
        if norm > 1e-9 * max(1.0, floor):
            u = (proj[0] / norm, proj[1] / norm)
        else:  # head-on: the tangent nearer the heading, ties to the left
            ch, sh = math.cos(theta), math.sin(theta)
            side = tangent[0] * ch + tangent[1] * sh
            if abs(side) < 1e-12:  # exactly head-on: the tangent to the left of the heading
                side = ch * tangent[1] - sh * tangent[0]
            u = tangent if side > 0.0 else (-tangent[0], -tangent[1])
        length = max(norm, floor)
        n_hat = (g[0] / d, g[1] / d)
        # only pieces within r + hysteresis of the tangent's next r + hysteresis metres block
        # it: a farther piece becomes the primary one itself when the robot gets there
        horizon = min(reach, rr)
        ccw = 1 if u[0] * tangent[0] + u[1] * tangent[1] > 0 else -1
        order = [(u, ccw), ((-u[0], -u[1]), -ccw)]
        prev = memory.target if memory.zeta == 1 else None
        kept = dict(memory.sides).get((primary.obstacle_id, primary.piece), 0)
        vo = primary.velocity
        v_tan = vo[0] * u[0] + vo[1] * u[1]  # the piece's own speed along the chosen tangent
        if abs(v_tan) > MOVER_SPEED:
            # a moving piece (beyond the thesis): pass behind it, the tangent against its motion
            if v_tan > 0.0:
                order.reverse()
        elif kept:
            # keep going round the way we went round this piece: no flip-flopping, also when
            # another piece was the nearest active one for a tick or two in between
            if kept == -ccw:
                order.reverse()
        elif (
            prev is not None
            and norm < AMBIGUOUS * math.hypot(*grad_s)
            and (prev[0] - p[0]) * u[0] + (prev[1] - p[1]) * u[1] < 0.0
        ):
            # nearly head-on at a new primary piece (two pieces meeting at a corner take turns
            # as the nearest): keep the direction of last tick's avoidance target
            order.reverse()
        key0 = (primary.obstacle_id, primary.piece)
        behind = [o for o in pieces if (o.obstacle_id, o.piece) != key0]
        for k, (tan, side) in enumerate(order):
            cand = self._tilt(tan, n_hat, d - cfg.radius)
            heading = math.atan2(cand[1], cand[0])
            # the chosen side looks where the switch looked (the active pieces); turning back
            # the other way heads where it did not, so that tangent is tested against every
            # sensed piece (in a corridor: the wall behind)
            if not any(
                heading_unsafe(p, heading, (o.point[0], o.point[1]), rr, horizon)
                for o in (active[1:] if k == 0 else behind)
            ):
                return (length * cand[0], length * cand[1]), "avoidance", primary.obstacle_id, side
            if k == 0:
                # the chosen side's tangent is blocked: before turning back the other way, a
                # free heading on the chosen side (a corner: step on into the opening first)
                e = self._free_direction(p, grad_s, pieces, memory.escape, around=heading)
                if e is not None:
                    u_e = (math.cos(e), math.sin(e))
                    return (floor * u_e[0], floor * u_e[1]), "blocked", primary.obstacle_id, side
        e = self._free_direction(p, grad_s, pieces, memory.escape)
        e = e if e is not None else math.atan2(grad_s[1], grad_s[0])
        return (floor * math.cos(e), floor * math.sin(e)), "blocked", primary.obstacle_id, 0

    def _free_direction(
        self,
        p: Vec2,
        grad_s: Vec2,
        pieces: Sequence[Detection],
        previous: float | None,
        around: float | None = None,
    ) -> float | None:
        """Heading of the blocked-mode escape, rad (beyond the thesis; issue 14).

        ``room(u)`` is how far the robot can drive along the unit vector ``u`` before its
        tangent-plane bound on any sensed convex piece reaches r: with ``n_i`` the piece's
        outward normal, ``d_i + s n_i·u >= r`` for ``s <= (d_i - r) / max(-n_i·u, 0)`` (the
        guard's own bound, so the true clearance is at least that). Of ``ESCAPE_HEADINGS``
        evenly spaced headings, those with ``room >= r + hysteresis`` are free; the free one
        nearest the goal direction is taken (turning in place toward the side with room, or
        backing out the way the robot came when only that is free); with none free, the one
        with the most room. The previous escape is kept while it is still free, so the robot
        does not dither between two openings. With ``around`` (a heading, rad) only headings
        within 90° of it count; when none of them is free, the one nearest the goal direction
        with ``room >= STEP_ROOM (r + hysteresis)`` is taken (a step on that side), and None is
        returned when there is none.
        """
        cfg = self.config
        need = cfg.radius + cfg.hysteresis
        rows = [
            ((p[0] - o.point[0]) / o.distance, (p[1] - o.point[1]) / o.distance, o.distance)
            for o in pieces
            if o.distance > 0.0
        ]

        def room(h: float) -> float:
            c, s = math.cos(h), math.sin(h)
            out = math.inf
            for nx, ny, d in rows:
                k = -(nx * c + ny * s)
                if k > 0.0:
                    out = min(out, max(d - cfg.radius, 0.0) / k)
            return out

        def allowed(h: float) -> bool:
            return around is None or math.cos(h - around) > 0.0

        if previous is not None and allowed(previous) and room(previous) >= need:
            return previous
        goal_h = math.atan2(grad_s[1], grad_s[0]) if (grad_s[0] or grad_s[1]) else 0.0
        best: float | None = None
        best_key = (-math.inf, -math.inf)
        for j in range(ESCAPE_HEADINGS):
            h = wrap_angle(goal_h + 2.0 * math.pi * j / ESCAPE_HEADINGS)
            if not allowed(h):
                continue
            free = room(h)
            if free >= need:
                key = (2.0, math.cos(h - goal_h))
            elif around is not None and free >= STEP_ROOM * need:
                key = (1.0, math.cos(h - goal_h))  # a step on the chosen side (see above)
            else:
                key = (0.0, free)
            if key > best_key:
                best, best_key = h, key
        if around is not None and best_key[0] < 1.0:
            return None
        return best

    def _tilt(self, u: Vec2, n: Vec2, h: float) -> Vec2:
        """Tangent ``u`` turned toward the outward normal ``n`` when clearance ``h`` is small.

        Inside the band ``r <= d_o < r + hysteresis`` the direction turns outward by up to
        ``escape_angle`` (at ``d_o = r``); outside it the pure tangent of (2.8) is kept. A
        robot the guard has slowed at the boundary thereby regains room to move.
        """
        band = self.config.hysteresis
        if band <= 0.0 or h >= band:
            return u
        beta = self.config.escape_angle * min(1.0, (band - h) / band)
        cb, sb = math.cos(beta), math.sin(beta)
        return (cb * u[0] + sb * n[0], cb * u[1] + sb * n[1])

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
        cfg = self.config
        p: Vec2 = (state.x, state.y)
        theta = state.theta
        sensed = detections  # the guard's: true pieces (it accounts for their motion itself)
        detections = advance(p, detections, cfg.closing_horizon)  # moving obstacles only
        pg: Vec2 = (float(goal[0]), float(goal[1]))
        grad_s = safe_vector(p, pg)  # (2.5)
        reach = math.hypot(*grad_s)
        theta_g = math.atan2(grad_s[1], grad_s[0]) if reach > 0 else theta
        r, rr = cfg.radius, cfg.radius + cfg.hysteresis
        pts = [(det.point[0], det.point[1]) for det in detections]

        # switch (2.4), with hysteresis on the way back; a piece is "active" in avoidance when
        # either heading comes within r + hysteresis of it
        def active_flags() -> list[bool]:
            return [
                heading_unsafe(p, theta, q, rr, reach) or heading_unsafe(p, theta_g, q, rr, reach)
                for q in pts
            ]

        if memory.zeta == 0 or cfg.switch_exit == "literal":
            zeta = int(any(heading_unsafe(p, theta, q, r, reach) for q in pts))
            flags = active_flags() if zeta else []
        else:
            flags = active_flags()
            zeta = int(any(flags))

        mode: Mode = "tracking"
        obstacle_id = None
        primary_key: tuple[str, int] | None = None
        side = 0
        active_keys: tuple[tuple[str, int], ...] = ()
        out: _Command | None = None
        if not zeta:
            out = self._command(state, grad_s, 0, pg, memory, dt, goal_velocity, sensed)
            binding = self._handover(out, memory.zeta, p, theta_g, reach, sensed, dt)
            if binding:
                # guard hand-over (beyond the thesis): the tracking command would be braked, so
                # the pieces that brake it become active and the avoidance law steers round them
                keys = {(sensed[i].obstacle_id, sensed[i].piece) for i in binding}
                flags = [(det.obstacle_id, det.piece) in keys for det in detections]
                zeta = int(any(flags))
        if zeta or out is None:
            if memory.active:
                # a piece active last tick stays active while either heading comes within
                # r + 2 hysteresis of it: a heading swinging across the r + hysteresis line
                # otherwise toggles it tick by tick (and with it the primary piece)
                wide = rr + cfg.hysteresis
                was = set(memory.active)
                flags = [
                    f
                    or (
                        (det.obstacle_id, det.piece) in was
                        and (
                            heading_unsafe(p, theta, q, wide, reach)
                            or heading_unsafe(p, theta_g, q, wide, reach)
                        )
                    )
                    for det, q, f in zip(detections, pts, flags, strict=True)
                ]
            active = [det for det, f in zip(detections, flags, strict=True) if f]
            grad_u, mode, obstacle_id, side = self._avoidance_target(
                p, theta, grad_s, active, reach, memory, detections
            )
            primary_key = (active[0].obstacle_id, active[0].piece)
            active_keys = tuple((det.obstacle_id, det.piece) for det in active)
            dp = unified_vector(1, grad_u, grad_s)  # (2.9)
            out = self._command(state, dp, 1, pg, memory, dt, goal_velocity, sensed)
        eps, target, theta_d = out.eps, out.target, out.theta_d
        nu_d, omega_d, v_nominal = out.nu_d, out.omega_d, out.v_nominal
        v, w = out.v, out.w

        info = ControlInfo(
            zeta,
            mode,
            lyapunov(eps, self.law.ky),
            eps,
            target,
            nu_d,
            omega_d,
            v_nominal,
            obstacle_id,
        )
        escape = math.atan2(dp[1], dp[0]) if mode == "blocked" and (dp[0] or dp[1]) else None
        sides: tuple[tuple[tuple[str, int], int], ...] = ()
        if primary_key is not None:
            older = tuple(e for e in memory.sides if e[0] != primary_key)
            sides = ((primary_key, side), *older[: SIDE_MEMORY - 1])
        new_memory = ControllerMemory(
            zeta, theta_d, pg, target, primary_key, side, escape, sides, active_keys
        )
        return UnicycleCommand(v, w), new_memory, info

    def _handover(
        self,
        tracked: _Command,
        zeta_prev: int,
        p: Vec2,
        theta_g: float,
        reach: float,
        sensed: Sequence[Detection],
        dt: float,
    ) -> tuple[int, ...]:
        """Indices of the sensed pieces that hand the tick over to avoidance (none: track).

        Entering (previous tick tracking) needs the guard to cut the tracking command by more
        than ``handover_cut``. Staying (previous tick avoidance) needs any cut of the tracking
        command, or of driving straight along the goal heading at the law's speed for the
        goal's distance: that is where the tracking law would turn the robot next, so leaving
        while it is braked would only hand straight back (the same two headings as the
        switch's exit test).
        """
        cfg = self.config
        if not cfg.handover:
            return ()
        if zeta_prev == 0:
            return tracked.binding if tracked.cut > cfg.handover_cut else ()
        if tracked.cut > HANDOVER_HOLD:
            return tracked.binding
        v = min(max(self.law.command((reach, 0.0, 0.0), 0.0, 0.0)[0], -cfg.v_limit), cfg.v_limit)
        g = guard_check(v, 0.0, theta_g, p, sensed, cfg.radius, dt, cfg.v_limit, cfg.guard)
        return g.binding if abs(v - g.speed) > HANDOVER_HOLD else ()

    def _command(
        self,
        state: UnicycleState,
        dp: Vec2,
        zeta: int,
        goal: Vec2,
        memory: ControllerMemory,
        dt: float,
        goal_velocity: Sequence[float] | None,
        sensed: Sequence[Detection],
    ) -> _Command:
        """Error (2.10)-(2.11), feedforward, law and guard for target ``dp`` in mode ``zeta``."""
        cfg = self.config
        p: Vec2 = (state.x, state.y)
        target: Vec2 = (p[0] + dp[0], p[1] + dp[1])  # (2.10)
        eps = tracking_error(state.theta, dp)  # (2.11)
        theta_d = wrap_angle(state.theta + eps[2])
        nu_d, omega_d = self._feedforward(memory, zeta, goal, target, theta_d, dt, goal_velocity)
        v, w = self.law.command(eps, nu_d, omega_d)
        v = min(max(v, -cfg.v_limit), cfg.v_limit)
        w = min(max(w, -cfg.omega_limit), cfg.omega_limit)
        g = guard_check(v, w, state.theta, p, sensed, cfg.radius, dt, cfg.v_limit, cfg.guard)
        return _Command(
            g.speed, w, v, eps, target, theta_d, nu_d, omega_d, abs(v - g.speed), g.binding
        )

    def _feedforward(
        self,
        memory: ControllerMemory,
        zeta: int,
        goal: Vec2,
        target: Vec2,
        theta_d: float,
        dt: float,
        goal_velocity: Sequence[float] | None,
    ) -> tuple[float, float]:
        """(ν_d, ω_d) of (2.13) by the configured rule."""
        cfg = self.config
        if cfg.feedforward == "none":
            return 0.0, 0.0
        ct, st = math.cos(theta_d), math.sin(theta_d)
        if memory.goal is None or memory.theta_d is None or memory.zeta != zeta:
            return 0.0, 0.0
        jumped = math.dist(goal, memory.goal) > cfg.goal_jump
        if jumped:
            return 0.0, 0.0
        if cfg.feedforward == "target":
            prev = memory.target if memory.target is not None else target
            vel = ((target[0] - prev[0]) / dt, (target[1] - prev[1]) / dt)
        elif goal_velocity is not None:
            vel = (float(goal_velocity[0]), float(goal_velocity[1]))
        else:
            vel = ((goal[0] - memory.goal[0]) / dt, (goal[1] - memory.goal[1]) / dt)
        nu_d = vel[0] * ct + vel[1] * st
        omega_d = wrap_angle(theta_d - memory.theta_d) / dt
        lim = cfg.omega_limit
        return nu_d, min(max(omega_d, -lim), lim)
