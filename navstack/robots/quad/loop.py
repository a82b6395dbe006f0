"""The quad-rotor in the one closed loop (Fig 6.5): sense, shared controller, plant, record.

The shared controller always runs on the translational model (4.1). Each tick it emits an
acceleration ``u``; the loop hands the plant the translational model's desired state at the
start of the tick, ``(p_m, v_m, u)``, which the rigid body's inner loop tracks (the
translational plant simply integrates ``u`` with its disturbance).

Which state the sensor and the switch see (``QuadSimConfig.sense``):

- ``"flown"`` (default; thesis section 6.2: "given ... an estimation of the robot position p,
  the shared control sends a desired position p_d"): the flown body's measured position and
  velocity. The translational model is re-anchored on it every tick, so the desired state is
  the model's one-tick motion from where the body really is.
- ``"model"``: the translational model runs open loop on its own state (a reference governor);
  the body follows it and its clearance is the model's less the tracking gap.

With the translational model as the plant the two coincide.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.quad import shared_kernel, tick_kernel
from navstack.robots.quad.fast import FastLoop
from navstack.robots.quad.laws import Reference, ReferenceSource, StaticGoal
from navstack.robots.quad.layer import QuadAvoidanceLayer
from navstack.robots.quad.plant import DesiredTranslational, PlantState, RigidBodyPlant
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.shared import QuadSharedController
from navstack.robots.quad.translational import (
    InputDisturbance,
    TranslationalModel,
    TranslationalState,
)
from navstack.sequencing.follower import PathFollower
from navstack.sim.loop import GoalSource, MovingGoal, Outcome, SimConfig, Simulation, Tick
from navstack.sim.status import ExitStatus

Array = NDArray[np.float64]
S = TypeVar("S")
SenseMode = Literal["flown", "model"]


class QuadPlant(Protocol[S]):
    """What the loop flies: the translational model itself, or the rigid body."""

    name: str

    def initial(self, position: Array) -> S:
        """At rest at ``position``."""
        ...

    def measure(self, state: S) -> tuple[Array, Array]:
        """Position and velocity of the body centre, m and m/s."""
        ...

    def step(self, state: S, desired: DesiredTranslational, u: Array, dt: float, delta: Array) -> S:
        """Advance one tick; ``delta`` is the input disturbance δ of (4.1), m/s²."""
        ...


class TranslationalPlant:
    """The translational model (4.1) as the plant: integrates ``u - δ`` with the cut-off."""

    name = "translational"

    def __init__(self, model: TranslationalModel) -> None:
        self.model = model

    def initial(self, position: Array) -> TranslationalState:
        return self.model.initial(position)

    def measure(self, state: TranslationalState) -> tuple[Array, Array]:
        return state.position, state.velocity

    def step(
        self,
        state: TranslationalState,
        desired: DesiredTranslational,
        u: Array,
        dt: float,
        delta: Array,
    ) -> TranslationalState:
        return self.model.step(state, u, dt, delta)


class RigidPlant:
    """The rigid body (4.7)-(4.13) under its inner loop; δ enters as the force ``-m δ``."""

    name = "rigid"

    def __init__(self, plant: RigidBodyPlant) -> None:
        self.plant = plant
        self.mass = plant.params.mass

    def initial(self, position: Array) -> PlantState:
        return self.plant.initial(position)

    def measure(self, state: PlantState) -> tuple[Array, Array]:
        return np.asarray(state.position, dtype=float), np.asarray(state.velocity, dtype=float)

    def step(
        self, state: PlantState, desired: DesiredTranslational, u: Array, dt: float, delta: Array
    ) -> PlantState:
        return self.plant.step(state, desired, dt, force_disturbance=-self.mass * delta)


@dataclass(frozen=True, kw_only=True)
class QuadSimConfig:
    """Settings of :func:`simulate_quad`.

    Attributes
    ----------
    dt : float
        Control period, s (> 0).
    duration : float
        Time limit (static goal) or run length (moving target), s.
    goal_tolerance : float
        Static goal: reached within this distance, m. Moving target: the run counts as
        reaching it if it ends within this distance of the target.
    violation_tolerance : float
        Clearance below ``r - violation_tolerance`` is an avoidance-region violation, m.
    sense : {"flown", "model"}
        Which state the sensor and the switch see (module docstring).
    stall_window, stall_progress : float
        The stall rule of the one loop (:class:`~navstack.sim.loop.SimConfig`): ``STALLED``
        when the best distance to the goal being tracked has not improved by
        ``stall_progress`` m over ``stall_window`` s.
    """

    dt: float = 0.01
    duration: float = 40.0
    goal_tolerance: float = 0.15
    violation_tolerance: float = 1e-3
    sense: SenseMode = "flown"
    stall_window: float = 30.0
    stall_progress: float = 0.25

    def __post_init__(self) -> None:
        for n in ("dt", "duration", "goal_tolerance"):
            x = getattr(self, n)
            if not (math.isfinite(x) and x > 0):
                raise ConfigError(f"{n} must be > 0, got {x}")
        if not (math.isfinite(self.violation_tolerance) and self.violation_tolerance >= 0):
            raise ConfigError(f"violation_tolerance must be >= 0, got {self.violation_tolerance}")
        if self.sense not in ("flown", "model"):
            raise ConfigError(f"sense must be 'flown' or 'model', got {self.sense!r}")

    def loop_config(self) -> SimConfig:
        """The settings of the one closed loop (no tick at ``t = duration``, as before)."""
        return SimConfig(
            dt=self.dt,
            duration=self.duration,
            goal_tolerance=self.goal_tolerance,
            violation_tolerance=self.violation_tolerance,
            stall_window=self.stall_window,
            stall_progress=self.stall_progress,
            inclusive_end=False,
        )


class TargetGoal:
    """A moving reference (Fig 6.6's circling target) as the loop's goal source.

    It has no destination (``final_goal`` is ``None``): the run follows it to the time limit and
    counts as reaching it when it ends within the goal tolerance of it (:meth:`end_status`).

    Parameters
    ----------
    reference : ReferenceSource
        The target, e.g. :class:`~navstack.robots.quad.laws.CircleTarget`.
    """

    final_goal = None

    def __init__(self, reference: ReferenceSource) -> None:
        self.reference = reference

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        """The target's position at ``t`` (s), m."""
        return tuple(float(v) for v in self.reference(t).position)

    def end_status(self, t: float, position: tuple[float, ...], tolerance: float) -> ExitStatus:
        """``REACHED_GOAL`` if ``position`` is within ``tolerance`` (m) of the target at ``t``."""
        gap = float(np.linalg.norm(np.asarray(position) - self.reference(t).position))
        return ExitStatus.REACHED_GOAL if gap <= tolerance else ExitStatus.TIMEOUT


class _Point:
    """A static goal point seen by the chapter-5 controller: the goal at rest (section 5.2)."""

    moving = False
    constant = True  # the same reference at every time

    def __init__(self, goal: tuple[float, ...]) -> None:
        self.goal = goal
        self._ref = StaticGoal((goal[0], goal[1], goal[2]))

    def __call__(self, t: float) -> Reference:
        return self._ref(t)


class _Moving:
    """A goal moving at constant velocity over the tick (a path-following target, or a
    waypoint's point at rest); ``along_path``: a target along a plan's path, which has chosen
    the side round each obstacle (the slide's side rule)."""

    moving = False  # the run still ends at the final goal
    constant = True  # the same reference at every time of the tick

    def __init__(self, position: Array, velocity: Array, along_path: bool) -> None:
        self.position, self.velocity = position, velocity
        self.along_path = along_path

    def __call__(self, t: float) -> Reference:
        return Reference(self.position.copy(), self.velocity.copy(), np.zeros(3))


class QuadLoop:
    """The quad-rotor's part of a tick (Fig 6.5).

    The shared controller runs on the translational model (4.1): each tick it emits an
    acceleration ``u``; the plant gets the model's desired state at the start of the tick,
    ``(p_m, v_m, u)``, which the rigid body's inner loop tracks (the translational plant simply
    integrates ``u`` with its disturbance). Which state the sensor and the switch see
    (``sense``): ``"flown"`` (thesis section 6.2), the flown body's measured position and
    velocity, the model re-anchored on it every tick; ``"model"``, the model open loop on its
    own state (a reference governor). With the translational model as the plant they coincide.

    Parameters
    ----------
    sensor : QuadObstacleSensor
        FCL queries over every obstacle of the world (static and unplanned).
    controller : QuadAvoidanceLayer
        The chapter-5 shared controller or another layer.
    plant : QuadPlant
        :class:`TranslationalPlant` or :class:`RigidPlant`.
    disturbance : InputDisturbance
        δ of (4.1); the whole run's realisations are drawn from ``rng``.
    rng : numpy.random.Generator
        The run's only source of randomness.
    start : ndarray, shape (3,)
        Start position (at rest), m.
    n : int
        Ticks to preallocate.
    config : QuadSimConfig
        Tick and sensing mode.
    compiled : bool
        Run the ticks it can in compiled code (:mod:`navstack.robots.quad.fast`; the same
        result bit for bit); False runs every tick in the Python loop.
    """

    def __init__(
        self,
        *,
        sensor: QuadObstacleSensor,
        controller: QuadAvoidanceLayer,
        plant: QuadPlant[Any],
        disturbance: InputDisturbance,
        rng: np.random.Generator,
        start: Array,
        n: int,
        config: QuadSimConfig,
        compiled: bool = True,
    ) -> None:
        self.sensor, self.controller, self.plant = sensor, controller, plant
        self.config = config
        self.dt = config.dt
        self.radius = controller.config.radius
        lo, hi = sensor.world.bounds_low, sensor.world.bounds_high
        self.bounds = (tuple(lo), tuple(hi)) if lo is not None and hi is not None else None
        self._deltas = disturbance.sample(rng, n)
        self._model = controller.model
        self._m_state = self._model.initial(np.asarray(start, dtype=float))
        self._mem = controller.initial_memory()
        self._anchor = config.sense == "flown" or plant.name == "translational"
        self._point: _Point | None = None
        self._mover: MovingGoal | None = None
        self._looked = False  # whether the goal source was checked for a moving goal
        self._rec = {
            "t": np.zeros(n),
            "position": np.zeros((n, 3)),
            "velocity": np.zeros((n, 3)),
            "desired": np.zeros((n, 3)),
            "command": np.zeros((n, 3)),
            "margin": np.zeros(n),
            "p_n": np.zeros((n, 3)),
            "lyapunov": np.zeros(n),
            "error": np.zeros((n, 6)),
            "reference": np.zeros((n, 3)),
            "clearance": np.zeros(n),
        }
        self._zeta = np.zeros(n, dtype=np.int8)
        self._goal_index = np.full(n, -1, dtype=np.int32)
        # the compiled sense-and-control step (tick_kernel): the chapter-5 controller itself
        # and the sensor itself on a world of pieces without moving obstacles
        self._compiled = (
            type(controller) is QuadSharedController
            and type(sensor) is QuadObstacleSensor
            and not sensor.world.motions
            and sensor.world.num_pieces > 0
        )
        self._translational = type(plant) is TranslationalPlant
        if self._compiled:
            assert isinstance(controller, QuadSharedController)
            self._mem_row = shared_kernel.initial_memory()
            self._keys = controller.table_keys(sensor.table)
            self._nb = np.zeros(tick_kernel.N_SIZE)
            self._nb_seen = -1  # refresh count the neighbour state was read at
            n_pieces = sensor.world.num_pieces
            self._rows = np.zeros(n_pieces, dtype=np.int64)
            self._clear = np.zeros(n_pieces)
            self._centre = np.zeros(3)
        self._fast: FastLoop | None = None
        if compiled and self._compiled and self._translational:  # the run fast.py implements
            assert isinstance(plant, TranslationalPlant)
            self._fast = FastLoop(self, plant.model)

    @property
    def compiled_ticks(self) -> int:
        """Ticks of this run that ran compiled so far."""
        return self._fast.ticks if self._fast is not None else 0

    def fast_forward(self, sim: Simulation[Any, QuadResult]) -> int:
        """Compiled ticks from ``sim``'s next one (:class:`navstack.robots.quad.fast.FastLoop`;
        0 when the run is not one it implements)."""
        return self._fast(sim) if self._fast is not None else 0

    def position(self, state: Any) -> tuple[float, ...]:
        return tuple(self.plant.measure(state)[0].tolist())

    def is_finite(self, state: Any) -> bool:
        p, v = self.plant.measure(state)
        return all(map(math.isfinite, p.tolist() + v.tolist()))

    def _reference(self, source: GoalSource, goal: tuple[float, ...]) -> ReferenceSource:
        if isinstance(source, TargetGoal):
            return source.reference
        if self._mover is not None:  # a target along the path: its velocity is ṗ_g of (5.4)
            vel = np.array(self._mover.goal_velocity(), dtype=np.float64)
            inner = getattr(self._mover, "source", self._mover)  # a navigator's current source
            along = isinstance(inner, PathFollower)
            return _Moving(np.array(goal, dtype=np.float64), vel, along)
        if self._point is None or self._point.goal != goal:
            self._point = _Point(goal)
        return self._point

    def tick(
        self, k: int, t: float, state: Any, goal: tuple[float, ...], source: GoalSource
    ) -> Tick:
        p_b, v_b = self.plant.measure(state)
        if not self._looked:  # checked once: a runtime protocol costs microseconds
            self._mover = source if isinstance(source, MovingGoal) else None
            self._looked = True
        reference = self._reference(source, goal)
        desired_here = self._m_state.position  # where the translational model says the body is
        if self._anchor:
            self._m_state = TranslationalState(p_b.copy(), v_b.copy())
        p_s, v_s = self._m_state.position, self._m_state.velocity
        ctrl, dt = self.controller, self.dt
        self.sensor.set_time(t)  # moving obstacles to where they stand at this tick
        if self._compiled:
            return self._compiled_tick(t, reference, p_b, v_b, desired_here, p_s, v_s)
        centre, reach = ctrl.sensing_ball(
            p_s, v_s, t, reference, dt, self._mem, obstacle_speed=self.sensor.max_speed
        )
        cands = self.sensor.sense(centre, reach)
        if not all(math.isfinite(c.clearance) for c in cands):
            return Tick(None, None, math.nan, "detection")
        u, self._mem, info = ctrl.step(p_s, v_s, t, reference, cands, dt, self._mem)
        if not bool(np.all(np.isfinite(u))):
            return Tick(None, None, math.nan, "command")
        clearance = self.sensor.clearance(p_b)
        sensed = [c.obstacle_id for c in cands]
        return Tick(u, (info, p_b, v_b, desired_here, p_s, v_s), clearance, sensed=sensed)

    def _neighbour_state(self) -> Array:
        """The neighbour list's state as :func:`~navstack.robots.quad.tick_kernel.
        sense_and_control` reads it (re-read after every refresh, whoever ran it)."""
        nbl = self.sensor.world.neighbours
        if nbl.refreshes != self._nb_seen:
            tick_kernel.neighbour_state(nbl, self._nb)
            self._nb_seen = nbl.refreshes
        return self._nb

    def _compiled_tick(
        self,
        t: float,
        reference: ReferenceSource,
        p_b: Array,
        v_b: Array,
        desired_here: Array,
        p_s: Array,
        v_s: Array,
    ) -> Tick:
        """Sense and control in one kernel call (:mod:`~navstack.robots.quad.tick_kernel`),
        the neighbour list refreshed by FCL's broad phase when the kernel asks for it."""
        ctrl = self.controller
        assert isinstance(ctrl, QuadSharedController)
        world = self.sensor.world
        ref = reference(t)
        zeta = int(self._mem_row[shared_kernel.M_ZETA])
        refs = ctrl.reference_rows(reference, ref, t, self.dt, zeta)
        tb = world.piece_table
        table = self.sensor.table
        moving = bool(reference.moving)
        along = bool(getattr(reference, "along_path", False))
        out = np.empty(shared_kernel.O_SIZE)  # recorded from the tick's info: one per tick
        mem = self._mem_row.copy()  # written in place when the tick is done
        centre = self._centre
        for _ in range(2):  # at most one refresh
            status, h, k = tick_kernel.sense_and_control(
                ctrl.params, p_s, v_s, t, self.dt, refs, moving, along, mem,
                self.sensor.step, self._neighbour_state(), world.neighbours.indices,
                tb.kind, tb.param, tb.ring, tb.verts, tb.offset, world.found_distances,
                world.found_points, world.found_rows, self.sensor.piece_obstacle,
                table.params, table.samples, table.starts, table.counts, self._keys,
                self._rows, self._clear, centre, out,
            )  # fmt: skip
            if status != tick_kernel.NEEDS_REFRESH:
                break
            world.neighbours.refresh(
                (float(centre[0]), float(centre[1]), float(centre[2])), h, world.time
            )
        if status == tick_kernel.NONFINITE_DETECTION:
            return Tick(None, None, math.nan, "detection")
        u = out[shared_kernel.O_U : shared_kernel.O_U + 3].copy()
        if not (math.isfinite(u[0]) and math.isfinite(u[1]) and math.isfinite(u[2])):
            return Tick(None, None, math.nan, "command")
        self._mem_row = mem
        clearance = self.sensor.clearance(p_b)
        info = (out, p_b, v_b, desired_here, p_s, v_s, ref)
        return Tick(u, info, clearance, sensed=cast(Sequence[Any], self._rows[:k].copy()))

    def obstacle_ids(self, tick: Tick) -> Iterable[str]:
        if self._compiled:
            names = self.sensor.table.names
            return {names[i] for i in tick.sensed if names[i]}
        return {oid for oid in tick.sensed if oid}

    def record(
        self,
        k: int,
        t: float,
        state: Any,
        tick: Tick,
        goal: tuple[float, ...],
        goal_distance: float,
        goal_index: int,
    ) -> None:
        rec = self._rec
        if self._compiled:  # the kernel's outputs (shared_kernel.O_* layout)
            out, p_b, v_b, desired_here, _, _, ref = tick.info
            rec["margin"][k] = out[shared_kernel.O_MARGIN]
            rec["p_n"][k] = out[shared_kernel.O_PN : shared_kernel.O_PN + 3]
            rec["lyapunov"][k] = out[shared_kernel.O_V]
            rec["error"][k] = out[shared_kernel.O_ERROR : shared_kernel.O_ERROR + 6]
            rec["reference"][k] = ref.position
            self._zeta[k] = int(out[shared_kernel.O_ZETA])
        else:
            info, p_b, v_b, desired_here, _, _ = tick.info
            rec["margin"][k] = info.margin
            rec["p_n"][k] = info.p_n
            rec["lyapunov"][k] = info.lyapunov
            rec["error"][k] = info.error
            rec["reference"][k] = info.reference.position
            self._zeta[k] = info.zeta
        rec["t"][k] = t
        rec["position"][k] = p_b
        rec["velocity"][k] = v_b
        rec["desired"][k] = desired_here
        rec["command"][k] = tick.command
        rec["clearance"][k] = tick.clearance
        self._goal_index[k] = goal_index

    def advance(self, k: int, state: Any, tick: Tick) -> Any:
        p_s, v_s = tick.info[4], tick.info[5]
        u = tick.command
        if self._translational:  # it integrates u and δ only: no desired state to build
            assert isinstance(self.plant, TranslationalPlant)
            state = self.plant.model.step(state, u, self.dt, self._deltas[k])
        else:
            desired = DesiredTranslational(position=p_s, velocity=v_s, acceleration=u)
            state = self.plant.step(state, desired, u, self.dt, self._deltas[k])
        self._m_state = self._model.step(self._m_state, u, self.dt)
        return state

    def finish(self, outcome: Outcome) -> QuadResult:
        n = outcome.ticks
        cfg = self.controller.config.model
        return QuadResult(
            **{key: val[:n].copy() for key, val in self._rec.items()},
            zeta=self._zeta[:n].copy(),
            goal_index=self._goal_index[:n].copy(),
            status=outcome.status,
            reached_goal=outcome.reached_goal,
            time_to_goal=math.nan if outcome.moving_goal else outcome.time_to_goal,
            moving=outcome.moving_goal,
            r=self.radius,
            dt=self.dt,
            u_max=cfg.u_max,
            v_max=cfg.v_max,
            plant=self.plant.name,
            numeric_tick=outcome.numeric_tick,
            numeric_what=outcome.numeric_what,
        )


def simulate_quad(
    *,
    sensor: QuadObstacleSensor,
    controller: QuadAvoidanceLayer,
    goal: Sequence[float] | GoalSource,
    start: Array,
    plant: QuadPlant[S],
    disturbance: InputDisturbance,
    rng: np.random.Generator,
    config: QuadSimConfig,
    compiled: bool = True,
) -> QuadResult:
    """Run a quad-rotor avoidance layer in the one closed loop (:class:`QuadLoop`).

    Parameters
    ----------
    sensor : QuadObstacleSensor
        FCL queries over every obstacle of the world (static and unplanned).
    controller : QuadAvoidanceLayer
        The chapter-5 shared controller or another layer.
    goal : GoalSource
        A static goal (:class:`~navstack.sim.loop.StaticGoal`), the waypoint sequencer, or a
        moving target (:class:`TargetGoal`).
    start : ndarray, shape (3,)
        Start position (at rest), m.
    plant : QuadPlant
        :class:`TranslationalPlant` or :class:`RigidPlant`.
    disturbance : InputDisturbance
        δ of (4.1), drawn from ``rng``.
    rng : numpy.random.Generator
        The run's only source of randomness.
    config : QuadSimConfig
        Tick, duration, tolerances, sensing mode.
    compiled : bool
        Run the ticks it can in compiled code (:mod:`navstack.robots.quad.fast`); False runs
        every tick in the Python loop (the same result bit for bit).

    Returns
    -------
    QuadResult
    """
    loop = config.loop_config()
    part = QuadLoop(
        sensor=sensor,
        controller=controller,
        plant=plant,
        disturbance=disturbance,
        rng=rng,
        start=start,
        n=loop.max_ticks,
        config=config,
        compiled=compiled,
    )
    return Simulation(part, plant.initial(np.asarray(start, dtype=float)), goal, loop).run()
