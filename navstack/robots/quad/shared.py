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
obstacles whose clearance bound puts them outside the ball of the state it tests. Another
static obstacle whose row is proved unable to bind for any command in the box of limits
(``shared_kernel._inert``: its margins bounded below, by the braking ball or its coarse
search, with ``κ g > R + T``) keeps its row unrefined, which leaves the command unchanged.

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
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad import shared_kernel as K
from navstack.robots.quad.geometry import ClosestPoint, Region
from navstack.robots.quad.laws import QuadAvoidanceConfig, Reference, ReferenceSource
from navstack.robots.quad.laws_kernel import cutoff
from navstack.robots.quad.search_kernel import R_SIZE
from navstack.robots.quad.sensing import Candidate, RegionTable
from navstack.robots.quad.shared_kernel import ROW_DEPTH, ROW_PRECISION, TIE
from navstack.robots.quad.translational import TranslationalConfig, TranslationalModel

__all__ = [
    "ROW_DEPTH",
    "ROW_PRECISION",
    "TIE",
    "QuadControlInfo",
    "QuadControllerConfig",
    "QuadMemory",
    "QuadSharedController",
    "QuadSwitchConfig",
    "barrier_row_point",
    "controller_params",
    "reference_row",
    "worst_normal",
]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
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


def controller_params(config: QuadControllerConfig) -> Array:
    """The settings array of :func:`~navstack.robots.quad.shared_kernel.shared_step` (its
    ``P_*`` layout) for a configuration."""
    m = config.model
    sw = config.switch
    av = config.avoidance
    u_max = np.asarray(m.u_max, dtype=float)
    alpha = np.asarray(m.alpha, dtype=float)
    prm = np.zeros(K.P_SIZE)
    prm[K.P_RADIUS] = config.radius
    u_min = float(np.min(u_max))
    # ||U_n,max|| > α_max (section 5.4.1) fails along some direction: d_m is unbounded
    prm[K.P_DECEL] = 1e-9 if u_min <= m.alpha_max else u_min - m.alpha_max
    prm[K.P_ALPHA_MAX] = m.alpha_max
    prm[K.P_VCAP] = math.sqrt(sum(x * x for x in m.v_max)) if m.v_max is not None else math.inf
    prm[K.P_REACH_GAIN] = float(np.linalg.norm(u_max + alpha))
    prm[K.P_LITERAL] = 1.0 if sw.kind == "literal" else 0.0
    prm[K.P_ENTRY] = sw.entry_margin
    prm[K.P_EXIT] = sw.exit_margin
    prm[K.P_EXIT_HORIZON] = sw.exit_horizon
    prm[K.P_EXIT_STEPS] = sw.exit_steps
    prm[K.P_LATENCY] = sw.latency
    prm[K.P_SHARED] = 1.0 if av.kind == "shared" else 0.0
    prm[K.P_HOLD_PN] = 1.0 if av.hold_pn else 0.0
    prm[K.P_SLIDE] = 1.0 if av.slide else 0.0
    prm[K.P_RATE] = av.rate
    if av.slide_speed is not None:
        prm[K.P_SLIDE_SPEED] = av.slide_speed
    else:
        prm[K.P_SLIDE_SPEED] = 0.5 * min(m.v_max) if m.v_max is not None else 1.0
    prm[K.P_SLIDE_GAIN] = av.slide_gain
    prm[K.P_SLIDE_MEMORY] = av.slide_memory
    if config.bounds is not None:
        prm[K.P_HAS_BOUNDS] = 1.0
        prm[K.P_LOW : K.P_LOW + 3] = config.bounds[0]
        prm[K.P_HIGH : K.P_HIGH + 3] = config.bounds[1]
    prm[K.P_UMAX : K.P_UMAX + 3] = u_max
    prm[K.P_ALPHA : K.P_ALPHA + 3] = alpha
    prm[K.P_VMAX : K.P_VMAX + 3] = m.v_max if m.v_max is not None else (math.inf,) * 3
    return prm


def reference_row(ref: Reference) -> Array:
    """A reference as the kernels take it: position, velocity, acceleration, shape (9,)."""
    return np.concatenate([ref.position, ref.velocity, ref.acceleration]).astype(np.float64)


_NO_PARAMS = np.zeros((0, R_SIZE))
_NO_POINTS = np.zeros((0, 3))
_NO_INT = np.zeros(0, dtype=np.int64)


class QuadSharedController:
    """Shared controller of chapter 5 on the translational model.

    The tick runs in one kernel (:func:`~navstack.robots.quad.shared_kernel.shared_step`);
    this class packs the candidates, the reference and the memory into arrays for it and
    unpacks its outputs.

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
        self.params = controller_params(config)
        self._ids: dict[str, int] = {}
        self._names: list[str] = []
        sw = config.switch
        self._exit_tau = sw.exit_horizon / sw.exit_steps
        self._packed_key: tuple[int, ...] = ()
        self._packed: tuple[Array, Array, IntArray, IntArray, IntArray] | None = None
        self._packed_regions: list[Region] = []
        self._keyed: RegionTable | None = None
        self._keys: IntArray = _NO_INT

    def initial_memory(self) -> QuadMemory:
        """Memory at the start of a run (tracking)."""
        return QuadMemory(0)

    def _key(self, obstacle_id: str) -> int:
        """The integer key of an obstacle id (interned for the kernels)."""
        k = self._ids.get(obstacle_id)
        if k is None:
            k = self._ids[obstacle_id] = len(self._names)
            self._names.append(obstacle_id)
        return k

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

        Tracking (look-ahead switch): the ball holding every point with margin <= c for the
        one-tick prediction the entry test checks, grown by r. ``d_k - ||w||² cos θ_k / (2
        (||U_k|| - α)) <= c`` implies, with ``D = min_i u_i,max - α_max``, ``x = p_k - q`` and
        ``κ = ||w|| / (2 D)``: ``||x||² <= c ||x|| + κ (w · x)⁺``, hence ``||x - κ w / 2|| <=
        κ ||w|| / 2 + c``: a ball ahead of the robot of radius ``||w||² / (4 D) + c``, centred
        ``||w|| w / (4 D)`` ahead of it. Avoidance (and the literal switch): a ball round the
        robot covering the braking distance at the highest speed reachable within the exit
        look-ahead plus the distance flown in it.
        """
        needs_ref = self.config.switch.kind == "lookahead" and memory.zeta == 0
        ref = reference_row(reference(t)) if needs_ref else _NO_REF
        centre, rng = K.sensing_ball(
            self.params,
            np.asarray(position, dtype=np.float64),
            np.asarray(velocity, dtype=np.float64),
            ref,
            float(dt),
            int(memory.zeta),
            float(obstacle_speed),
        )
        return centre, float(rng)

    def velocity_cutoff(self, u: Array, v: Array, dt: float) -> Array:
        """The velocity cut-off of section 6.1 applied to a command: on each axis ``u_i`` is
        limited so that ``v_i + u_i dt`` stays within ``±v_i,max`` (and pulls an axis that is
        beyond it back, within ``±u_i,max``). A no-op without a cut-off; for the translational
        plant it matches the model's own cut-off, for the rigid body it is the only one
        (:func:`~navstack.robots.quad.laws_kernel.cutoff`)."""
        if self.config.model.v_max is None:
            return u
        p = self.params
        return cutoff(
            np.asarray(u, dtype=np.float64),
            np.asarray(v, dtype=np.float64),
            float(dt),
            p[K.P_VMAX : K.P_VMAX + 3],
            p[K.P_UMAX : K.P_UMAX + 3],
        )

    def _regions(
        self, candidates: Sequence[Candidate]
    ) -> tuple[Array, Array, IntArray, IntArray, IntArray]:
        """The candidates' region arrays for the kernel (parameters, coarse samples one after
        another with their starts and counts, obstacle keys), kept while the same region
        objects come back in the same order (the sensor returns the same candidates for many
        ticks in a row; a moving obstacle's region is a new object every tick)."""
        key = tuple(id(c.region) for c in candidates)
        if key == self._packed_key and self._packed is not None:
            return self._packed
        params = np.stack([c.region.params for c in candidates])
        counts = np.array([len(c.region.samples) for c in candidates], dtype=np.int64)
        starts = np.zeros(len(candidates), dtype=np.int64)
        np.cumsum(counts[:-1], out=starts[1:])
        samples = (
            np.concatenate([c.region.samples for c in candidates]) if counts.sum() else _NO_POINTS
        )
        ids = np.array([self._key(c.region.obstacle_id) for c in candidates], dtype=np.int64)
        self._packed_key = key
        self._packed = (params, samples, starts, counts, ids)
        self._packed_regions = [c.region for c in candidates]  # keeps the ids in the key alive
        return self._packed

    def _memory_array(self, memory: QuadMemory) -> Array:
        mem = K.initial_memory()
        mem[K.M_ZETA] = memory.zeta
        if memory.p_n is not None:
            mem[K.M_HAS_PN] = 1.0
            mem[K.M_PN : K.M_PN + 3] = memory.p_n
            mem[K.M_ID] = self._key(memory.obstacle_id)
        if memory.slide is not None:
            mem[K.M_HAS_SLIDE] = 1.0
            mem[K.M_SLIDE : K.M_SLIDE + 3] = memory.slide
        mem[K.M_SLIDE_TIME] = memory.slide_time
        return mem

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
        ref = reference(t)
        refs = self.reference_rows(reference, ref, t, dt, memory.zeta)
        k = len(candidates)
        if k:
            params, samples, starts, counts, ids = self._regions(candidates)
            clear = np.array([c.clearance for c in candidates], dtype=np.float64)
            origin = np.asarray(candidates[0].origin, dtype=np.float64)
            vel = np.stack([c.velocity for c in candidates]).astype(np.float64)
            moving = np.array([c.moving for c in candidates], dtype=np.bool_)
        else:
            params, samples, starts, counts = _NO_PARAMS, _NO_POINTS, _NO_INT, _NO_INT
            clear, origin, vel = np.zeros(0), np.zeros(3), _NO_POINTS
            moving, ids = np.zeros(0, dtype=np.bool_), _NO_INT
        out, new = K.shared_step(
            self.params,
            np.asarray(position, dtype=np.float64),
            np.asarray(velocity, dtype=np.float64),
            float(t),
            float(dt),
            refs,
            bool(reference.moving),
            bool(getattr(reference, "along_path", False)),
            params,
            samples,
            starts,
            counts,
            clear,
            origin,
            vel,
            moving,
            ids,
            self._memory_array(memory),
        )
        cand = int(out[K.O_CAND])
        oid = candidates[cand].region.obstacle_id if cand >= 0 else ""
        return self._unpack(out, new, oid, ref, k, t, memory)

    def table_keys(self, table: RegionTable) -> IntArray:
        """The obstacle keys of a region table's rows (interned once per table): the
        ``ids`` the kernel compares, consistent with the keys of :class:`QuadMemory`'s ids."""
        if self._keyed is not table:
            self._keys = np.array([self._key(n) for n in table.names], dtype=np.int64)
            self._keyed = table
        return self._keys

    def reference_rows(
        self, reference: ReferenceSource, ref: Reference, t: float, dt: float, zeta: int
    ) -> Array:
        """The reference rows of :func:`~navstack.robots.quad.shared_kernel.shared_step`: at
        ``t`` and, for the exit test, at its look-ahead times (one row repeated for a
        reference that is the same at every time, ``constant``); ``ref`` is ``reference(t)``
        and ``zeta`` the memory's switch."""
        sw = self.config.switch
        if sw.kind == "lookahead" and zeta == 1:  # the exit test's look-ahead
            row = reference_row(ref)
            if getattr(reference, "constant", False):
                rows = np.empty((sw.exit_steps + 1, row.shape[0]))
                rows[:] = row
                return rows
            tau = self._exit_tau
            return np.stack(
                [row] + [reference_row(reference(t + dt + j * tau)) for j in range(sw.exit_steps)]
            )
        return reference_row(ref)[None, :]

    def _unpack(
        self,
        out: Array,
        new: Array,
        oid: str,
        ref: Reference,
        k: int,
        t: float,
        memory: QuadMemory,
    ) -> tuple[Array, QuadMemory, QuadControlInfo]:
        """The kernel's outputs and memory as ``(u, memory, info)``."""
        zeta = int(out[K.O_ZETA])
        p_n = out[K.O_PN : K.O_PN + 3].copy()
        info = QuadControlInfo(
            zeta=zeta,
            margin=float(out[K.O_MARGIN]),
            p_n=p_n,
            d_n=float(out[K.O_DN]),
            d_m=float(out[K.O_DM]),
            obstacle_id=oid,
            u_tracking=out[K.O_US : K.O_US + 3].copy(),
            error=out[K.O_ERROR : K.O_ERROR + 6].copy(),
            lyapunov=float(out[K.O_V]),
            reference=ref,
            candidates=k,
        )
        u = out[K.O_U : K.O_U + 3].copy()
        if zeta == 1:
            if new[K.M_HAS_SLIDE] == 0.0:
                return u, QuadMemory(1, p_n.copy(), oid), info
            slide = new[K.M_SLIDE : K.M_SLIDE + 3].copy()
            return u, QuadMemory(1, p_n.copy(), oid, slide, t), info
        return u, QuadMemory(0, slide=memory.slide, slide_time=memory.slide_time), info


_NO_REF = np.zeros(9)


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
    return K.barrier_row_point(
        region.params,
        np.asarray(p, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        np.asarray(cp.point, dtype=np.float64),
        float(cp.margin),
        np.asarray(u_max, dtype=np.float64),
        float(alpha_max),
    )


def _region_of(cands: Sequence[Candidate], obstacle_id: str) -> Region:
    """The region of a candidate obstacle by id."""
    for c in cands:
        if c.region.obstacle_id == obstacle_id:
            return c.region
    raise ValueError(f"p_n on unknown obstacle {obstacle_id!r}")


def worst_normal(cands: Sequence[Candidate], worst: ClosestPoint) -> Array:
    """Outward normal of the region p_n lies on, shape (3,)."""
    region = _region_of(cands, worst.obstacle_id)
    return np.asarray(region.normal(worst.point[None, :])[0], dtype=np.float64)
