"""The quad-rotor shared controller (chapter 5) with a discrete-time switch.

Per tick: the tracking law (5.14)/(5.21) gives ``U_s``; the switch ζ (5.2) decides between
``U_s`` and the avoidance law ``U_n = U_n,max`` (5.9).

The braking margin ``m(p, v) = min_k (d_k - d_m,k)`` (see
:mod:`navstack.robots.quad.geometry`) is (5.2) evaluated at the worst surface point: (5.2)
says "unsafe" exactly when ``m <= 0``.

Switch designs (:class:`QuadSwitchConfig`):

- ``literal``: ζ = 1 iff ``m(p, v) <= 0`` at the current state, every tick (the thesis's rule
  sampled at the control rate). It keeps clear but chatters: about 70 switches per run on
  Figs 6.1/6.3 at 100 Hz, as the robot slides round the obstacle with tracking pushing it in.
- ``lookahead`` (default), a hysteresis on predicted states:

  * *enter* avoidance when the state ``dt + latency`` ahead under ``U_s`` (the model, no
    disturbance) has ``m <= entry_margin``: braking then starts a tick before (5.2) would
    fail, the discrete-time form of the continuous-time guarantee (``entry_margin``, 2 cm,
    covers the disturbance over one tick, ``α dt²``, and the search tolerance; ``latency``
    covers the response delay of a rigid body's inner loop);
  * *leave* avoidance only when the tracking law, simulated from the current state for
    ``exit_horizon`` s, keeps ``m > exit_margin`` at every checked state, so tracking does not
    bring the robot straight back: 2-4 switches per run on the thesis scenarios.

In avoidance the brake direction comes from the previous tick's p_n basin while that basin's
margin is within :data:`TIE` of the best coarse sample of every candidate (mirror-symmetric
set-ups have two minima, and alternating between them would make U_n,max alternate every
tick); the switch decisions never use it, they search on their own. With other obstacles
near their thresholds (``QuadAvoidanceConfig(kind="shared")``, the default) U_n,max is replaced
by the closest command that keeps each of their braking margins, p_n's own included, from
falling too fast (:func:`~navstack.robots.quad.laws.shared_avoidance_command`; unchanged when
U_n,max already does; p_n's own row is there because the box of limits makes ``||U_n,max||``
turn with ``p - p_n``, which (5.9) alone does not account for), and another obstacle whose
refined margin is below p_n's by more than :data:`TIE` takes over as p_n. With
``QuadAvoidanceConfig.slide`` (the default, beyond the thesis) that QP aims at U_n,max plus a
slide along the surface instead of U_n,max alone, under the same rows, so that a wide obstacle
met head-on is passed (:mod:`~navstack.robots.quad.laws`); the slide's side is kept in
:class:`QuadMemory`, the rows' points are refined near a surface (:func:`barrier_row_point`),
and the map's bounds (``QuadControllerConfig.bounds``) add rows of their own, in avoidance
and, as a per-axis clip of U_s, in tracking (the entry test predicts the clipped command).
The command finally goes through the velocity cut-off of section 6.1
(:meth:`QuadSharedController.velocity_cutoff`).

Only obstacles that can matter are searched: a surface point can have ``d_k - d_m,k <= c``
only inside a ball ahead of the robot (:meth:`QuadSharedController.sensing_ball`); FCL
(:mod:`quad_sensing`) returns the obstacles within reach of it, and each search skips the
obstacles whose clearance bound puts them outside the ball of the state it tests.

Moving obstacles (relative velocity). For an obstacle translating at constant velocity
``v_o`` the relative position ``p - p_o`` obeys the same double integrator as ``p``
(``(p - p_o)'' = u - δ``), so (5.2) with ``v`` replaced by ``v - v_o`` is exactly the braking
condition in the obstacle's frame; the margin search, the entry and exit tests and the sticky
basin all use it (each predicted state ``τ`` s ahead is tested against the obstacle moved by
``τ v_o``), and the avoidance law brakes away from that p_n. Static obstacles are unchanged.
Where the guarantee stops: braking to zero *relative* velocity means reaching ``v = v_o``,
which the velocity cut-off forbids when ``|v_o,i| > v_i,max`` on some axis (an obstacle faster
than the robot may fly cannot be escaped by braking); an obstacle that accelerates (timed
waypoints change velocity at each waypoint) breaks the constant-velocity premise, and the
margin is only as good as the next tick's re-evaluation: a velocity jump ``Δv_o`` costs up to
``|Δv_o|² / (2 (||U|| - α))`` of margin at once.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad.geometry import (
    ClosestPoint,
    Region,
    braking_margin,
    closest_point,
    coarse_error_bound,
    max_accel_along,
    refine_from,
)
from navstack.robots.quad.laws import (
    BoundRows,
    QuadAvoidanceConfig,
    Reference,
    ReferenceSource,
    avoidance_command,
    bound_rows,
    bounds_filter,
    lyapunov,
    shared_avoidance_command,
    slide_direction,
    slide_wish,
    tracking_command,
)
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.translational import (
    TranslationalConfig,
    TranslationalModel,
    TranslationalState,
)

Array = NDArray[np.float64]
SwitchKind = Literal["lookahead", "literal"]
SearchMode = Literal["coarse", "band", "full"]


@dataclass(frozen=True, kw_only=True)
class QuadSwitchConfig:
    """The discrete-time switch (module docstring).

    Attributes
    ----------
    kind : {"lookahead", "literal"}
        Switch design.
    entry_margin : float
        Enter avoidance when the predicted margin is at most this, m (>= 0).
    exit_margin : float
        Leave avoidance only if every look-ahead margin exceeds this, m (>= entry_margin).
    exit_horizon : float
        Look-ahead of the exit test, s (> 0).
    exit_steps : int
        Number of look-ahead states checked (>= 1).
    latency : float
        Extra prediction time of the entry test, s (>= 0): the response delay of whatever
        executes the command (0 for the translational model; the inner loop of the rigid body
        needs a tilt before it brakes).
    """

    kind: SwitchKind = "lookahead"
    entry_margin: float = 0.02
    exit_margin: float = 0.05
    exit_horizon: float = 1.0
    exit_steps: int = 5
    latency: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("lookahead", "literal"):
            raise ConfigError(f"switch kind must be lookahead or literal, got {self.kind!r}")
        if not (math.isfinite(self.entry_margin) and self.entry_margin >= 0):
            raise ConfigError(f"entry_margin must be >= 0, got {self.entry_margin}")
        if not (math.isfinite(self.exit_margin) and self.exit_margin >= self.entry_margin):
            raise ConfigError(f"exit_margin must be >= entry_margin, got {self.exit_margin}")
        if not (math.isfinite(self.exit_horizon) and self.exit_horizon > 0):
            raise ConfigError(f"exit_horizon must be > 0, got {self.exit_horizon}")
        if not (math.isfinite(self.latency) and self.latency >= 0):
            raise ConfigError(f"latency must be >= 0, got {self.latency}")
        if self.exit_steps < 1:
            raise ConfigError(f"exit_steps must be >= 1, got {self.exit_steps}")


@dataclass(frozen=True, kw_only=True)
class QuadControllerConfig:
    """Settings of :class:`QuadSharedController`.

    Attributes
    ----------
    radius : float
        Avoidance radius r, m (> 0).
    model : TranslationalConfig
        Limits u_max, v_max and disturbance bounds α.
    switch : QuadSwitchConfig
        Switch design.
    avoidance : QuadAvoidanceConfig
        Avoidance command with several obstacles near (:mod:`~navstack.robots.quad.laws`).
    bounds : tuple of two (x, y, z) or None
        The map's bounds (low, high), m: with the slide, surfaces the avoidance command may
        not cross (:func:`~navstack.robots.quad.laws.bound_rows`); None: no bounds.
    """

    radius: float
    model: TranslationalConfig
    switch: QuadSwitchConfig = field(default_factory=QuadSwitchConfig)
    avoidance: QuadAvoidanceConfig = field(default_factory=QuadAvoidanceConfig)
    bounds: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise ConfigError(f"radius must be > 0, got {self.radius}")


@dataclass(frozen=True, slots=True)
class QuadMemory:
    """Controller memory carried from tick to tick.

    Attributes
    ----------
    zeta : int
        The switch signal ζ.
    p_n : ndarray or None
        The worst point of the last avoidance tick, m: in avoidance the brake direction stays
        in its basin while that basin is within ``TIE`` of the best coarse sample (symmetric
        set-ups have two mirror minima; alternating between them would make U_n,max chatter).
    obstacle_id : str
        Obstacle of ``p_n``.
    slide : ndarray or None
        The slide direction of the last avoidance tick (unit, shape (3,); None: no slide):
        its side is kept for the rest of the episode and, for
        ``QuadAvoidanceConfig.slide_memory`` s after it, for the next one
        (:func:`~navstack.robots.quad.laws.slide_direction`).
    slide_time : float
        Time of that tick, s.
    """

    zeta: int = 0
    p_n: Array | None = None
    obstacle_id: str = ""
    slide: Array | None = None
    slide_time: float = -math.inf


@dataclass(frozen=True, slots=True)
class QuadControlInfo:
    """Per-tick diagnostics.

    Attributes
    ----------
    zeta : int
        0 tracking, 1 avoidance.
    margin : float
        Braking margin ``d_n - d_m`` the switch tested (inf: nothing in range), m: of the
        state one tick ahead under U_s in tracking (the entry test), of the current state for
        the literal switch.
    p_n : ndarray, shape (3,)
        Worst obstacle point, m (NaN if none was searched): of the current state in
        avoidance (the point U_n,max brakes away from), of the state the switch tested in
        tracking.
    d_n, d_m : float
        ``||p - p_n||`` and the braking distance of (5.2) for that point, m (NaN if none).
    obstacle_id : str
        Obstacle of p_n ("" if none).
    u_tracking : ndarray, shape (3,)
        U_s, m/s².
    error : ndarray, shape (6,)
        ε (5.4) of the active mode.
    lyapunov : float
        V(ε) (5.7), m².
    reference : Reference
        The safe-mode reference this tick.
    candidates : int
        Obstacles searched this tick.
    """

    zeta: int
    margin: float
    p_n: Array
    d_n: float
    d_m: float
    obstacle_id: str
    u_tracking: Array
    error: Array
    lyapunov: float
    reference: Reference
    candidates: int


_NAN3 = np.full(3, np.nan)
TIE = 0.05
"""Margins closer than this count as equal when keeping the previous p_n's basin, m."""


class QuadSharedController:
    """Shared controller of chapter 5 on the translational model.

    Parameters
    ----------
    config : QuadControllerConfig
        Radius, limits and switch design.
    """

    def __init__(self, config: QuadControllerConfig) -> None:
        self.config = config
        m = config.model
        self.u_max = np.asarray(m.u_max, dtype=float)
        self.alpha = np.asarray(m.alpha, dtype=float)
        self.alpha_max = m.alpha_max
        self.model = TranslationalModel(m)
        self._u_min = float(np.min(self.u_max))
        if self._u_min <= self.alpha_max:
            # ||U_n,max|| > α_max (section 5.4.1) fails along some direction: d_m is unbounded
            self._brake_decel = 1e-9
        else:
            self._brake_decel = self._u_min - self.alpha_max
        self._vcap = math.sqrt(sum(x * x for x in m.v_max)) if m.v_max is not None else math.inf
        av = config.avoidance
        if av.slide_speed is not None:
            self._slide_speed = av.slide_speed
        else:
            self._slide_speed = 0.5 * min(m.v_max) if m.v_max is not None else 1.0

    def initial_memory(self) -> QuadMemory:
        """Memory at the start of a run (tracking)."""
        return QuadMemory(0)

    def _relevant_ball(self, q: Array, w: Array, threshold: float) -> tuple[Array, float]:
        """Ball holding every point with margin <= ``threshold`` for the state ``(q, w)``.

        ``d_k - ||w||² cos θ_k / (2 (||U_k|| - α)) <= c`` implies, with ``D = min_i u_i,max -
        α_max``, ``x = p_k - q`` and ``κ = ||w|| / (2 D)``: ``||x||² <= c ||x|| + κ (w · x)⁺``,
        hence ``||x - κ w / 2|| <= κ ||w|| / 2 + c``: a ball ahead of the robot of radius
        ``||w||² / (4 D) + c``, centred ``||w|| w / (4 D)`` ahead of it.
        """
        speed = math.sqrt(float(w @ w))
        k = speed / (2.0 * self._brake_decel)
        return q + 0.5 * k * w, 0.5 * k * speed + threshold

    def sensing_ball(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        dt: float,
        memory: QuadMemory,
        obstacle_speed: float = 0.0,
    ) -> tuple[Array, float]:
        """Where to look for obstacles this tick: a centre (shape (3,), m) and a range (m) from
        it to an obstacle surface; obstacles farther cannot change the tick's decision.

        ``obstacle_speed`` (m/s) bounds the speed of every moving obstacle: the relative speed
        is then at most ``||v|| + s``, and an obstacle closes in by ``s`` per second of
        prediction, so both balls grow accordingly (0: the static balls, unchanged).

        Tracking (look-ahead switch): the ball of :meth:`_relevant_ball` for the one-tick
        prediction the entry test checks, grown by r. Avoidance (and the literal switch): a
        ball round the robot covering the braking distance at the highest speed reachable
        within the exit look-ahead plus the distance flown in it.
        """
        sw = self.config.switch
        r = self.config.radius
        s = obstacle_speed
        if sw.kind == "lookahead" and memory.zeta == 0:
            _, p1, v1 = self._entry_state(position, velocity, t, reference, dt)
            if s > 0.0:  # the relative ball lies within ||w||²/(2 D) + c of p1, ||w|| <= |v1|+s
                w = float(np.linalg.norm(v1)) + s
                rad = w * w / (2.0 * self._brake_decel) + sw.entry_margin
                return p1, rad + s * (dt + sw.latency) + r + 0.05
            centre, rad = self._relevant_ball(p1, v1, sw.entry_margin)
            return centre, rad + r + 0.05
        speed = float(np.linalg.norm(velocity))
        horizon = sw.exit_horizon if sw.kind == "lookahead" else dt
        reach = speed + float(np.linalg.norm(self.u_max + self.alpha)) * horizon
        vmax = max(speed, min(reach, self._vcap)) + s
        rng = r + sw.exit_margin + vmax * vmax / (2.0 * self._brake_decel) + vmax * horizon
        return np.asarray(position, dtype=float), rng + 0.05

    def _entry_state(
        self, p: Array, v: Array, t: float, reference: ReferenceSource, dt: float
    ) -> tuple[Array, Array, Array]:
        """(U_s, predicted position, predicted velocity) that the entry test checks."""
        u_s = self._bounded(tracking_command(p, v, reference(t), self.alpha, self.u_max), p, v)
        u_c = self.velocity_cutoff(u_s, v, dt)
        p1, v1 = self._predict(p, v, u_c, dt + self.config.switch.latency)
        return u_s, p1, v1

    def velocity_cutoff(self, u: Array, v: Array, dt: float) -> Array:
        """The velocity cut-off of section 6.1 applied to a command: on each axis ``u_i`` is
        limited so that ``v_i + u_i dt`` stays within ``±v_i,max`` (and pulls an axis that is
        beyond it back, within ``±u_i,max``). A no-op without a cut-off; for the translational
        plant it matches the model's own cut-off, for the rigid body it is the only one."""
        vm = self.config.model.v_max
        if vm is None:
            return u
        out = np.empty(3)
        for i in range(3):
            vi, cap, ui, um = float(v[i]), vm[i], float(u[i]), float(self.u_max[i])
            hi = (cap - vi) / dt  # negative when beyond the cut-off: pulls back
            lo = (-cap - vi) / dt
            if vi <= cap:
                hi = max(hi, 0.0)
            if vi >= -cap:
                lo = min(lo, 0.0)
            out[i] = min(max(min(max(ui, lo), hi), -um), um)
        return out

    # -- margins ------------------------------------------------------------------------------

    def _margin(
        self,
        p: Array,
        v: Array,
        cands: Sequence[Candidate],
        threshold: float,
        mode: SearchMode = "band",
        tau: float = 0.0,
    ) -> ClosestPoint | None:
        """Worst point over the candidates for the α_max margin (None: all clearly safe).

        ``(p, v)`` is the state ``tau`` s after the candidates were sensed. A moving candidate
        (velocity ``v_o``) is searched in its own frame: (5.2) with ``p - p_o`` and ``v - v_o``
        (the relative motion of a constant-velocity obstacle obeys the same double
        integrator), i.e. the robot at ``p - tau v_o`` and ``v - v_o`` against the region where
        it was sensed; the point returned is moved back by ``tau v_o``. Static candidates:
        unchanged.

        Obstacles that cannot have a margin below ``threshold`` (or below the best found so
        far) are skipped (:meth:`_relevant_ball`). Each remaining one gets a coarse search
        (an upper bound of its minimum, with the error bound
        :func:`~navstack.robots.quad.geometry.coarse_error_bound`); then ``mode``:
        ``"coarse"``: no refinement; ``"full"``: refine every candidate whose coarse value less
        its bound could still be the smallest (1 cm final step: the brake direction);
        ``"band"``: refine only where the coarse value lies within its bound above the
        threshold, the only case in which refining can change the decision.
        """
        if not cands:
            return None
        speed = math.sqrt(float(v @ v))
        centre, rad = self._relevant_ball(p, v, 0.0)
        r = self.config.radius
        # every candidate was sensed from the same origin: one offset bounds them all
        shift = float(np.linalg.norm(centre - cands[0].origin))
        moved = float(np.linalg.norm(p - cands[0].origin))
        coarse: list[tuple[ClosestPoint, Candidate, float, Array, Array]] = []
        best = math.inf
        for c in cands:  # nearest first (FCL order)
            q, w, c_shift, c_moved, c_speed, c_rad = p, v, shift, moved, speed, rad
            if c.moving:  # (5.2) in the obstacle's frame: p - p_o, v - v_o
                q, w = p - tau * c.velocity, v - c.velocity
                c_speed = math.sqrt(float(w @ w))
                c_centre, c_rad = self._relevant_ball(q, w, 0.0)
                c_shift = float(np.linalg.norm(c_centre - c.origin))
                c_moved = float(np.linalg.norm(q - c.origin))
            # a lower bound of the distance from the ball's centre to the obstacle surface
            # against the ball that holds every point with margin <= min(threshold, best)
            if c.clearance - c_shift > c_rad + min(threshold, best) + r:
                continue
            cp = closest_point(c.region, q, w, self.u_max, self.alpha_max, refine=False)
            bound = coarse_error_bound(
                cp.spacing, c_speed, max(c.clearance - c_moved - r, 0.0), self._brake_decel
            )
            coarse.append((cp, c, bound, q, w))
            best = min(best, cp.margin)
        if not coarse:
            return None
        out: ClosestPoint | None = None
        for cp, c, bound, q, w in coarse:
            if mode == "full" and cp.margin - bound <= best:  # 1 cm steps: the brake direction
                cp = closest_point(c.region, q, w, self.u_max, self.alpha_max, tol=1e-2, starts=1)
            elif mode == "band" and threshold < cp.margin <= threshold + bound:
                cp = closest_point(c.region, q, w, self.u_max, self.alpha_max)
            if c.moving and tau != 0.0:  # the point where the obstacle stands at that state
                cp = replace(cp, point=cp.point + tau * c.velocity)
            if out is None or cp.margin < out.margin:
                out = cp
        return out

    def _predict(self, p: Array, v: Array, u: Array, dt: float) -> tuple[Array, Array]:
        s = self.model.step(TranslationalState(p, v), u, dt)
        return s.position, s.velocity

    # -- the tick -----------------------------------------------------------------------------

    def step(
        self,
        position: Array,
        velocity: Array,
        t: float,
        reference: ReferenceSource,
        candidates: Sequence[Candidate],
        dt: float,
        memory: QuadMemory,
    ) -> tuple[Array, QuadMemory, QuadControlInfo]:
        """One control tick.

        Parameters
        ----------
        position, velocity : ndarray, shape (3,)
            State the controller sees (m, m/s).
        t : float
            Time, s.
        reference : ReferenceSource
            Goal or moving target.
        candidates : sequence of Candidate
            Obstacles within reach of :meth:`sensing_ball` (from the sensor).
        dt : float
            Control period, s.
        memory : QuadMemory
            Returned by the previous tick.

        Returns
        -------
        u : ndarray, shape (3,)
            Commanded acceleration, m/s².
        memory : QuadMemory
            For the next tick.
        info : QuadControlInfo
            Diagnostics.
        """
        sw = self.config.switch
        p, v = position, velocity
        ref = reference(t)
        u_s = self._bounded(tracking_command(p, v, ref, self.alpha, self.u_max), p, v)
        if sw.kind == "literal":
            worst = self._margin(p, v, candidates, 0.0)
            margin = worst.margin if worst is not None else math.inf
            zeta = 1 if margin <= 0.0 else 0
        elif memory.zeta == 0:
            _, p1, v1 = self._entry_state(p, v, t, reference, dt)
            worst = self._margin(p1, v1, candidates, sw.entry_margin, tau=dt + sw.latency)
            margin = worst.margin if worst is not None else math.inf
            zeta = 1 if margin <= sw.entry_margin else 0
        else:
            margin, zeta, worst = self._exit_test(p, v, t, reference, candidates, dt, u_s, memory)
        near: list[ClosestPoint] = []
        slide: Array | None = None
        if zeta == 1:  # the avoidance law needs p_n at the current state
            worst = self._sticky(p, v, candidates, memory) if memory.zeta == 1 else None
            if worst is None:
                worst = self._margin(p, v, candidates, math.inf, "full")
            if worst is not None and self.config.avoidance.kind == "shared":
                worst, near = self._near(p, v, candidates, worst)
        if worst is not None:
            p_n = worst.point
            w = p_n - p
            e = w / max(float(np.linalg.norm(w)), 1e-12)
            u_norm = float(np.linalg.norm(max_accel_along(e, self.u_max)))
            v_o = _velocity_of(candidates, worst.obstacle_id)
            v_rel = v - v_o  # (5.2) with v - v_o
            toward = float(v_rel @ e)
            d_n = worst.distance
            denom = max(u_norm - self.alpha_max, 1e-9)
            d_m = float(np.linalg.norm(v_rel)) * toward / (2.0 * denom)
            oid = worst.obstacle_id
        else:
            p_n, e, d_n, d_m, oid, v_o = _NAN3, _NAN3, math.nan, math.nan, "", _ZERO3
        if zeta == 1 and worst is not None:
            normal = worst_normal(candidates, worst)
            u = avoidance_command(p, p_n, normal, self.u_max)
            # p_n's own margin held too (quad_laws: the box makes ||U_n,max|| turn with p - p_n);
            # not for a moving p_n, whose margin rate would need v - v_o (outside the proof)
            hold = (
                self.config.avoidance.kind == "shared"
                and self.config.avoidance.hold_pn
                and not np.any(v_o)
            )
            if near or hold:  # obstacles near their thresholds (quad_laws)
                wish = None
                # the slide (beyond the thesis): U_n,max plus a tangential wish as the QP's
                # objective, the same barrier rows as its constraints; static obstacles and a
                # static goal only, and not once p_n's margin is negative ((5.2) has failed)
                if (
                    self.config.avoidance.slide
                    and not reference.moving
                    and min(c.margin for c in (worst, *near)) >= 0.0
                    and not np.any(v_o)
                    and not _any_moving(candidates, [c.obstacle_id for c in near])
                ):
                    slide = slide_direction(
                        normal,
                        p,
                        ref.position,
                        previous=self._previous_slide(memory, t),
                        interior=_region_of(candidates, oid).interior_point(),
                    )
                    wish = slide_wish(
                        u,
                        slide,
                        normal,
                        p,
                        p_n,
                        v,
                        self._slide_speed,
                        self.config.avoidance.slide_gain,
                    )
                u, _ = shared_avoidance_command(
                    p,
                    v,
                    u,
                    np.stack([self._row_point(candidates, c, p, v) for c in (worst, *near)])
                    if self.config.avoidance.slide
                    else np.stack([p_n, *(c.point for c in near)]),
                    np.array([worst.margin, *(c.margin for c in near)]),
                    self.u_max,
                    self.alpha,
                    self.alpha_max,
                    self.config.avoidance.rate,
                    hold_pn=hold,
                    wish=wish,
                    bounds=self._bound_rows(p, v),
                )
            # reference of the unsafe mode: p_n moving with the tangential velocity (section 5.2)
            error = np.concatenate([p_n - p, -(v @ e) * e])
        else:
            zeta = 0
            u = u_s
            error = np.concatenate([ref.position - p, ref.velocity - v])
        u = self.velocity_cutoff(u, v, dt)
        info = QuadControlInfo(
            zeta=zeta,
            margin=margin,
            p_n=p_n,
            d_n=d_n,
            d_m=d_m,
            obstacle_id=oid,
            u_tracking=u_s,
            error=error,
            lyapunov=lyapunov(error),
            reference=ref,
            candidates=len(candidates),
        )
        if zeta == 1:
            if slide is None:
                return u, QuadMemory(1, p_n.copy(), oid), info
            return u, QuadMemory(1, p_n.copy(), oid, slide, t), info
        return u, QuadMemory(0, slide=memory.slide, slide_time=memory.slide_time), info

    def _bounded(self, u: Array, p: Array, v: Array) -> Array:
        """The tracking command held to the bounds' rows (with the slide; unchanged
        without, or where no face can bind): :func:`~navstack.robots.quad.laws.
        bounds_filter`."""
        rows = self._bound_rows(p, v)
        if rows is None or not len(rows.c):
            return u
        return bounds_filter(u, rows, self.u_max, self.alpha, self.config.avoidance.rate)

    def _bound_rows(self, p: Array, v: Array) -> BoundRows | None:
        """The rows of the map's bounds that can bind (with the slide and the shared
        avoidance command; None otherwise: ``kind="thesis"`` is (5.9) alone, as before)."""
        b = self.config.bounds
        av = self.config.avoidance
        if b is None or not av.slide or av.kind != "shared":
            return None
        lo, hi = np.asarray(b[0], dtype=float), np.asarray(b[1], dtype=float)
        return bound_rows(p, v, lo, hi, self.u_max, self.alpha, self.config.avoidance.rate)

    def _row_point(self, cands: Sequence[Candidate], cp: ClosestPoint, p: Array, v: Array) -> Array:
        """The point a barrier row of :func:`shared_avoidance_command` is linearised at
        (:func:`barrier_row_point`); a moving obstacle's point unchanged."""
        for c in cands:
            if c.region.obstacle_id == cp.obstacle_id:
                if c.moving:
                    return cp.point
                return barrier_row_point(c.region, p, v, cp, self.u_max, self.alpha_max)
        return cp.point

    def _previous_slide(self, memory: QuadMemory, t: float) -> Array | None:
        """The slide direction to keep (None: choose afresh): the last one, within this
        avoidance episode or ``slide_memory`` s after the last one ended."""
        if memory.slide is None:
            return None
        if memory.zeta == 1 or t - memory.slide_time <= self.config.avoidance.slide_memory:
            return memory.slide
        return None

    def _sticky(
        self,
        p: Array,
        v: Array,
        cands: Sequence[Candidate],
        memory: QuadMemory,
    ) -> ClosestPoint | None:
        """The previous p_n's basin (refined from it) if its margin is within :data:`TIE` of
        the best coarse sample over all candidates; None: search afresh."""
        if memory.p_n is None:
            return None
        for c in cands:
            if c.region.obstacle_id != memory.obstacle_id:
                continue
            if c.region.signed_distance(p)[0] <= 0.0:
                return None  # inside the region: the exact nearest point is the one
            w = v - c.velocity if c.moving else v  # (5.2) relative to a moving obstacle
            prev = refine_from(c.region, p, w, self.u_max, self.alpha_max, memory.p_n, step=0.05)
            coarse = self._margin(p, v, cands, math.inf, "coarse")
            if coarse is None or prev.margin <= coarse.margin + TIE:
                return prev
            return None
        return None

    def _near(
        self, p: Array, v: Array, cands: Sequence[Candidate], worst: ClosestPoint
    ) -> tuple[ClosestPoint, list[ClosestPoint]]:
        """(p_n, the worst points of the other obstacles whose condition can bind).

        Another obstacle's barrier condition ``ġ_k >= -κ g_k`` can bind only when ``g_k <
        R / κ``, where ``R = ||v|| (1 + ||u_max + α|| / D)`` (``D = min_i u_i,max - α_max``)
        bounds ``|ġ_k| <= ||v|| + ||∇_v g_k|| ||u - δ||`` with ``||∇_v g_k|| <= ||v|| / D``.
        The obstacles kept are those whose margin (by its coarse lower bound, then refined to
        1 cm) is below p_n's margin plus ``band = 2 R / κ + 5 cm``: the factor 2 covers the
        direction dependence of ``||U_k,max||``, and the band covers ``R / κ`` whenever p_n's
        margin is above ``-(R / κ + 5 cm)``. If one of them is below p_n's margin by more than
        :data:`TIE`, it becomes p_n (the previous basin was kept on a coarse comparison).
        """
        speed = math.sqrt(float(v @ v))
        gain = float(np.linalg.norm(self.u_max + self.alpha)) / self._brake_decel
        band = 2.0 * speed * (1.0 + gain) / self.config.avoidance.rate + 0.05
        limit = worst.margin + band
        centre, rad = self._relevant_ball(p, v, 0.0)
        r = self.config.radius
        shift = float(np.linalg.norm(centre - cands[0].origin)) if cands else 0.0
        moved = float(np.linalg.norm(p - cands[0].origin)) if cands else 0.0
        out: list[ClosestPoint] = []
        for c in cands:
            if c.region.obstacle_id == worst.obstacle_id:
                continue
            if c.clearance - shift > rad + limit + r:
                continue
            cp = closest_point(c.region, p, v, self.u_max, self.alpha_max, refine=False)
            bound = coarse_error_bound(
                cp.spacing, speed, max(c.clearance - moved - r, 0.0), self._brake_decel
            )
            if cp.margin - bound > limit:
                continue
            if cp.spacing > 0.0:  # outside the region: refine (inside, it is exact)
                cp = closest_point(c.region, p, v, self.u_max, self.alpha_max, tol=1e-2, starts=1)
            if cp.margin <= limit:
                out.append(cp)
        if out:
            low = min(out, key=lambda c: c.margin)
            if low.margin < worst.margin - TIE:
                out = [c for c in out if c is not low]
                out.append(worst)
                worst = low
        return worst, out

    def _exit_test(
        self,
        p: Array,
        v: Array,
        t: float,
        reference: ReferenceSource,
        cands: Sequence[Candidate],
        dt: float,
        u_s: Array,
        memory: QuadMemory,
    ) -> tuple[float, int, ClosestPoint | None]:
        """(margin one tick ahead under tracking, ζ, worst point there): ζ = 0 only if the
        look-ahead under the tracking law stays above ``exit_margin``.

        Any surface point's margin bounds the minimum from above, so the last p_n is tried
        first at each look-ahead state: if it is already unsafe there, no search is needed.
        """
        sw = self.config.switch
        p1, v1 = self._predict(p, v, u_s, dt)
        first = self._margin(p1, v1, cands, sw.exit_margin, tau=dt)
        margin = first.margin if first is not None else math.inf
        if margin <= sw.exit_margin:
            return margin, 1, first
        tau = sw.exit_horizon / sw.exit_steps
        q, w = p1, v1
        states = []
        for j in range(sw.exit_steps):
            u = tracking_command(q, w, reference(t + dt + j * tau), self.alpha, self.u_max)
            q, w = self._predict(q, w, u, tau)
            states.append((q, w, dt + (j + 1) * tau))
        last = memory.p_n[None, :] if memory.p_n is not None else None
        if any(c.moving and c.region.obstacle_id == memory.obstacle_id for c in cands):
            last = None  # the last p_n moved with its obstacle: no shortcut
        for q, w, ahead in reversed(states):  # the farthest state fails first, usually
            if last is not None:
                g, _ = braking_margin(q, w, last, self.u_max, self.alpha_max)
                if float(g[0]) <= sw.exit_margin:
                    return margin, 1, first
            cp = self._margin(q, w, cands, sw.exit_margin, "coarse", tau=ahead)
            if cp is not None and cp.margin <= sw.exit_margin:
                return margin, 1, first
        return margin, 0, first


ROW_PRECISION = 0.1
"""Tolerance of a barrier row's point relative to the robot's distance from that surface:
the point is refined to ``min(1 cm, ROW_PRECISION d)``."""

ROW_DEPTH = 1.0
"""Distance of the virtual point behind the surface that linearises a row from inside its
region, m (:func:`barrier_row_point`)."""


def barrier_row_point(
    region: Region,
    p: Array,
    v: Array,
    cp: ClosestPoint,
    u_max: Array,
    alpha_max: float,
) -> Array:
    """The fixed point whose margin rate (:func:`~navstack.robots.quad.laws.margin_rate`) is
    the rate of ``g_k``, the minimum over the region's surface, shape (3,), m.

    The envelope theorem makes the rate at the minimising point the rate of the minimum, but
    only at that point: with the point off by ``δq`` the direction ``p - p_k`` is off by about
    ``δq / d`` (``d`` the robot's distance from the surface), and so is the rate's
    ``∇_p g_k · v``. The worst points are searched to 1 cm; a robot a few millimetres from a
    surface, sliding along it, then gets a row whose rate is wrong by tens of mm/s, in either
    direction (``tests/regressions/quad_field_406.yaml``: a row said +22 mm/s where the
    margin fell at 5 mm/s, and the slide's wish, which such a row let through, pushed the
    robot into the wall). So within 10 cm of the surface the point is refined from ``cp``
    to ``min(1 cm, ROW_PRECISION d)``.

    Inside the region (or on it) the margin is the signed distance and the nearest point
    lies *outside*, where the braking margin of a fixed point reverses sign: moving deeper
    would look like moving away. The row is then linearised at a point ``ROW_DEPTH`` behind
    the surface along the inward normal at the nearest point: ``∇_p`` of its distance is the
    outward normal (the signed distance's gradient) and its braking term brakes outward.

    Parameters
    ----------
    region : Region
        The obstacle's avoidance region.
    p, v : ndarray, shape (3,)
        Robot state, m and m/s.
    cp : ClosestPoint
        The searched worst point of that region.
    u_max : ndarray, shape (3,)
        Limits, m/s².
    alpha_max : float
        ``||α||``, m/s².
    """
    sd, near = region.signed_distance(p)
    if sd <= 0.0:
        n = np.asarray(region.normal(near[None, :])[0], dtype=np.float64)
        return np.asarray(p - ROW_DEPTH * n, dtype=np.float64)
    tol = ROW_PRECISION * sd
    if tol >= 1e-2:
        return cp.point
    fine = refine_from(region, p, v, u_max, alpha_max, cp.point, step=2e-2, tol=max(tol, 1e-8))
    return fine.point if fine.margin <= cp.margin else cp.point


def _velocity_of(cands: Sequence[Candidate], obstacle_id: str) -> Array:
    """Velocity of a candidate obstacle, m/s, shape (3,) (zeros if static or not found)."""
    for c in cands:
        if c.moving and c.region.obstacle_id == obstacle_id:
            return c.velocity
    return _ZERO3


_ZERO3 = np.zeros(3)


def _region_of(cands: Sequence[Candidate], obstacle_id: str) -> Region:
    """The region of a candidate obstacle by id."""
    for c in cands:
        if c.region.obstacle_id == obstacle_id:
            return c.region
    raise ValueError(f"p_n on unknown obstacle {obstacle_id!r}")


def _any_moving(cands: Sequence[Candidate], obstacle_ids: Sequence[str]) -> bool:
    """Whether any of the named candidate obstacles moves."""
    return any(c.moving and c.region.obstacle_id in obstacle_ids for c in cands)


def worst_normal(cands: Sequence[Candidate], worst: ClosestPoint) -> Array:
    """Outward normal of the region p_n lies on, shape (3,)."""
    region = _region_of(cands, worst.obstacle_id)
    return np.asarray(region.normal(worst.point[None, :])[0], dtype=np.float64)
