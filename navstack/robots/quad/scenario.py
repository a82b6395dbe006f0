"""Quad-rotor runs: robot presets, the four thesis scenarios, and :func:`run_quad`.

- :data:`QUAD_PRESETS`: name -> :class:`QuadPreset` (limits of the translational model):
  ``"thesis_sim"`` (section 6.1, Figs 6.1-6.3) and ``"qdrone"`` (section 6.2, Figs 6.6-6.7).
- :data:`QUAD_SCENARIOS`: name -> :class:`QuadScenario` (map file and the run the thesis
  made on it): ``fig6_1``, ``fig6_3``, ``fig6_6``, ``fig6_7``.
- :class:`QuadRunSpec`: what a run varies (preset, plant, seed, duration, dt, layer, ...).
- :data:`QUAD_LAYERS`: avoidance layers by name: ``"shared"`` (chapter 5), ``"apf"``
  (potential field), ``"cbf"`` (second-order CBF-QP filter).
- :func:`run_quad`: one run on a 3-D map, translational model alone or rigid body in the loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from numbers import Integral
from pathlib import Path
from typing import Literal

import numpy as np

from navstack.errors import ConfigError, UnknownNameError
from navstack.registry import Registry, unknown_name_message
from navstack.robots.quad.faults import FaultyQuadSensor, HeldQuadController
from navstack.robots.quad.laws import (
    CircleTarget,
    QuadAvoidanceConfig,
)
from navstack.robots.quad.layer import QuadAvoidanceLayer
from navstack.robots.quad.layers.apf import QuadAPFConfig, QuadPotentialFieldLayer
from navstack.robots.quad.layers.cbf import QuadCBFConfig, QuadCBFLayer
from navstack.robots.quad.loop import (
    QuadSimConfig,
    RigidPlant,
    SenseMode,
    TargetGoal,
    TranslationalPlant,
    simulate_quad,
)
from navstack.robots.quad.plant import RigidBodyPlant
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.shared import (
    QuadControllerConfig,
    QuadSharedController,
    QuadSwitchConfig,
)
from navstack.robots.quad.targets import TakeoffCircle
from navstack.robots.quad.translational import (
    DisturbanceKind,
    InputDisturbance,
    TranslationalConfig,
    TranslationalModel,
)
from navstack.sim.faults import FaultConfig, fault_rng
from navstack.sim.loop import GoalSource
from navstack.sim.loop import StaticGoal as PointGoal
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

MAPS_DIR = Path(__file__).resolve().parents[3] / "maps"
PlantKind = Literal["translational", "rigid"]


@dataclass(frozen=True, kw_only=True)
class QuadPreset:
    """A quad-rotor's limits for the shared controller.

    Attributes
    ----------
    name : str
        Registry name.
    model : TranslationalConfig
        u_max, v_max and α.
    description : str
        One line for listings.
    rigid_latency : float
        Entry-test latency (``QuadSwitchConfig.latency``) used when the rigid body flies, s:
        the inner loop needs time to tilt before the body brakes. Measured on Fig 6.7 (flown
        body, 10 seeds): latency 0 lets it 2-5 cm into the avoidance region, 0.1 s keeps
        it out by 0.01-8 cm, 0.15 s by 3.5-10 cm, 0.2 s by 4.8-13 cm.
    """

    name: str
    model: TranslationalConfig
    description: str
    rigid_latency: float = 0.2


QUAD_PRESETS: Registry[QuadPreset] = Registry("quad robot preset")


@QUAD_PRESETS.register("thesis_sim")
def _thesis_sim() -> QuadPreset:
    return QuadPreset(
        name="thesis_sim",
        model=TranslationalConfig(
            u_max=(3.0, 3.0, 5.0), v_max=(4.0, 4.0, 6.0), alpha=(0.1, 0.1, 0.05)
        ),
        description="section 6.1 simulations: u_max (3, 3, 5) m/s², v_max (4, 4, 6) m/s",
    )


@QUAD_PRESETS.register("qdrone")
def _qdrone() -> QuadPreset:
    return QuadPreset(
        name="qdrone",
        model=TranslationalConfig(
            u_max=(1.0, 1.0, 1.5), v_max=(0.4, 0.4, 0.5), alpha=(0.1, 0.1, 0.2)
        ),
        description="section 6.2 Q-Drone: u_max (1, 1, 1.5) m/s², v_max (0.4, 0.4, 0.5) m/s",
    )


@dataclass(frozen=True, kw_only=True)
class QuadRunSpec:
    """What a quad-rotor run varies.

    Attributes
    ----------
    preset : str
        Name in :data:`QUAD_PRESETS`.
    plant : {"translational", "rigid"}
        Fly the translational model (4.1) itself, or the rigid body (4.7)-(4.13) with its inner
        loop tracking the shared controller's desired state (Fig 6.5).
    seed : int
        Seed of the run's ``numpy.random.Generator`` (disturbance draws).
    duration : float
        Time limit (static goal) or run length (moving target), s.
    dt : float
        Control period, s.
    disturbance : {"uniform", "constant", "none"}
        How δ is drawn within α (:class:`~navstack.robots.quad.translational.InputDisturbance`).
    sense : {"flown", "model"}
        Which state the sensor and the switch see (:mod:`navstack.robots.quad.loop`).
    switch : QuadSwitchConfig
        Switch design.
    goal_tolerance : float
        m. With the unit-gain law a disturbance *held* at its bound leaves a steady-state
        error ``|ε_i| = α_i`` (the UUB bound): runs with ``disturbance="constant"`` need a
        tolerance above ``||α||`` (0.15 m for thesis_sim, 0.245 m for the Q-Drone).
    target : CircleTarget or TakeoffCircle or None
        A moving target to follow instead of the map's static goal (a take-off climb first:
        :class:`~navstack.robots.quad.targets.TakeoffCircle`).
    latency : float or None
        Entry-test latency, s; None: 0 for the translational plant, the preset's
        ``rigid_latency`` for the rigid body (replaces ``switch.latency``).
    faults : FaultConfig
        Injected faults (:mod:`navstack.sim.faults`, :mod:`navstack.robots.quad.faults`): none
        by default. ``noise`` displaces the sensed obstacles (the quad's assumptions have
        exact sensing) and ``accel`` needs the translational plant (it scales the plant's
        u_max).
    layer : str
        Avoidance layer by :data:`QUAD_LAYERS` name (default ``"shared"``, chapter 5);
        ``switch`` and ``latency`` set the shared controller only.
    avoidance : QuadAvoidanceConfig
        Avoidance command (:class:`~navstack.robots.quad.laws.QuadAvoidanceConfig`; the
        default holds every near obstacle's margin, p_n's included; ``kind="thesis"``: (5.9)
        alone).
    """

    preset: str = "thesis_sim"
    plant: PlantKind = "translational"
    seed: int = 0
    duration: float = 40.0
    dt: float = 0.01
    disturbance: DisturbanceKind = "uniform"
    sense: SenseMode = "flown"
    switch: QuadSwitchConfig = field(default_factory=QuadSwitchConfig)
    goal_tolerance: float = 0.15
    target: CircleTarget | TakeoffCircle | None = None
    latency: float | None = None
    faults: FaultConfig = field(default_factory=FaultConfig)
    layer: str = "shared"
    avoidance: QuadAvoidanceConfig = field(default_factory=QuadAvoidanceConfig)

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, Integral) or self.seed < 0:
            raise ConfigError(f"seed must be a whole number >= 0, got {self.seed!r}")
        if self.layer not in QUAD_LAYERS:
            raise UnknownNameError(
                unknown_name_message("quad avoidance layer", str(self.layer), QUAD_LAYERS.names())
            )
        if self.preset not in QUAD_PRESETS:
            QUAD_PRESETS.get(self.preset)  # raises with a did-you-mean
        if self.plant not in ("translational", "rigid"):
            raise ConfigError(f"plant must be 'translational' or 'rigid', got {self.plant!r}")
        for n in ("duration", "dt"):
            x = getattr(self, n)
            if not (math.isfinite(x) and x > 0):
                raise ConfigError(f"{n} must be > 0, got {x}")
        if self.faults.accel is not None and self.plant != "translational":
            raise ConfigError("fault accel: scaling u_max needs the translational plant")

    @property
    def model(self) -> TranslationalConfig:
        """The preset's limits."""
        return QUAD_PRESETS.get(self.preset)().model

    @property
    def switch_config(self) -> QuadSwitchConfig:
        """``switch`` with the latency this run uses."""
        lat = self.latency
        if lat is None:
            lat = QUAD_PRESETS.get(self.preset)().rigid_latency if self.plant == "rigid" else 0.0
        return replace(self.switch, latency=lat)


@dataclass(frozen=True, kw_only=True)
class QuadScenario:
    """A thesis scenario: its map file and the run made on it.

    Attributes
    ----------
    name : str
        Registry name.
    map_file : str
        File name in the repository's ``maps/`` folder.
    run : QuadRunSpec
        The run (preset, plant, duration, target).
    description : str
        One line.
    """

    name: str
    map_file: str
    run: QuadRunSpec
    description: str

    def load(self) -> MapSpec:
        """The scenario's map."""
        return load_map(MAPS_DIR / self.map_file)


QUAD_SCENARIOS: Registry[QuadScenario] = Registry("quad scenario")

FIG6_6_GROUND = 0.0695
"""Fig 6.6's take-off height: the Q-Drone's body centre on the ground, half its 0.139 m, m."""
FIG6_6_CLIMB = 2.5
"""Fig 6.6's take-off climb, s (the thesis gives none; see ``fig6_6_takeoff``)."""


@QUAD_SCENARIOS.register("fig6_1")
def _fig6_1() -> QuadScenario:
    return QuadScenario(
        name="fig6_1",
        map_file="fig6_1.yaml",
        run=QuadRunSpec(preset="thesis_sim", duration=30.0),
        description="Figs 6.1/6.2: static goal past one sphere, translational model",
    )


@QUAD_SCENARIOS.register("fig6_3")
def _fig6_3() -> QuadScenario:
    return QuadScenario(
        name="fig6_3",
        map_file="fig6_3.yaml",
        run=QuadRunSpec(preset="thesis_sim", duration=40.0),
        description="Fig 6.3: static goal through two spheres, translational model",
    )


@QUAD_SCENARIOS.register("fig6_6")
def _fig6_6() -> QuadScenario:
    return QuadScenario(
        name="fig6_6",
        map_file="fig6_6.yaml",
        run=QuadRunSpec(
            preset="qdrone",
            plant="rigid",
            duration=32.0,
            target=CircleTarget(center=(0.0, 0.0, 0.5), radius=1.0, omega=0.4),
        ),
        description="Fig 6.6: follow a target on a circle past a small sphere, rigid body",
    )


@QUAD_SCENARIOS.register("fig6_6_takeoff")
def _fig6_6_takeoff() -> QuadScenario:
    # section 6.2 flies the circle "after take-off": start on the ground (the body centre at
    # half the Q-Drone's height, 0.139 m / 2), a 2.5 s minimum-jerk climb to 0.5 m (peak
    # 0.32 m/s <= v_z,max 0.5, peak 0.40 m/s^2: u_z,max 1.5 > 2 (0.40 + alpha_z 0.2)), then
    # the same circle and sphere as fig6_6 for the same 32 s
    return QuadScenario(
        name="fig6_6_takeoff",
        map_file="fig6_6_takeoff.yaml",
        run=QuadRunSpec(
            preset="qdrone",
            plant="rigid",
            duration=FIG6_6_CLIMB + 32.0,
            target=TakeoffCircle(
                circle=CircleTarget(center=(0.0, 0.0, 0.5), radius=1.0, omega=0.4),
                ground=FIG6_6_GROUND,
                climb=FIG6_6_CLIMB,
            ),
        ),
        description="Fig 6.6 from a take-off: climb from the ground, then follow the circle",
    )


@QUAD_SCENARIOS.register("fig6_7")
def _fig6_7() -> QuadScenario:
    return QuadScenario(
        name="fig6_7",
        map_file="fig6_7.yaml",
        run=QuadRunSpec(preset="qdrone", plant="rigid", duration=40.0),
        description="Fig 6.7: static goal past two rectangular structures, rigid body",
    )


def scenario(name: str, **overrides: object) -> tuple[MapSpec, QuadRunSpec]:
    """A named scenario's map and run spec, with fields of the run replaced by ``overrides``.

    Raises
    ------
    UnknownNameError
        For an unknown name (with close matches).
    """
    sc = QUAD_SCENARIOS.get(name)()
    run = replace(sc.run, **overrides) if overrides else sc.run  # type: ignore[arg-type]
    return sc.load(), run


QUAD_LAYERS: Registry[QuadAvoidanceLayer] = Registry("quad avoidance layer")
"""Quad-rotor avoidance layers by name; each factory takes ``(spec: MapSpec, run: QuadRunSpec)``."""


@QUAD_LAYERS.register("shared")
def build_quad_shared(spec: MapSpec, run: QuadRunSpec) -> QuadSharedController:
    """The chapter-5 controller for a map (its r) and a run spec (preset, switch)."""
    return QuadSharedController(
        QuadControllerConfig(
            radius=spec.robot_radius,
            model=run.model,
            switch=run.switch_config,
            avoidance=run.avoidance,
            bounds=_bounds(spec),
        )
    )


def _bounds(
    spec: MapSpec,
) -> tuple[tuple[float, float, float], tuple[float, float, float]] | None:
    """The map's bounds as the controller takes them (None if the map has none)."""
    lo, hi = spec.bounds_low, spec.bounds_high
    if lo is None or hi is None:
        return None
    return (float(lo[0]), float(lo[1]), float(lo[2])), (float(hi[0]), float(hi[1]), float(hi[2]))


@QUAD_LAYERS.register("apf")
def build_quad_potential_field(spec: MapSpec, run: QuadRunSpec) -> QuadPotentialFieldLayer:
    """The potential field with its default gains and the preset's limits."""
    return QuadPotentialFieldLayer(QuadAPFConfig(radius=spec.robot_radius, model=run.model))


@QUAD_LAYERS.register("cbf")
def build_quad_cbf(spec: MapSpec, run: QuadRunSpec) -> QuadCBFLayer:
    """The tracking law behind the second-order CBF-QP filter, with the preset's limits."""
    return QuadCBFLayer(QuadCBFConfig(radius=spec.robot_radius, model=run.model))


def build_quad_controller(spec: MapSpec, run: QuadRunSpec) -> QuadAvoidanceLayer:
    """The avoidance layer ``run.layer`` for a map and a run spec (chapter 5 by default)."""
    return QUAD_LAYERS.get(run.layer)(spec, run)


def run_quad(
    spec: MapSpec,
    run: QuadRunSpec | None = None,
    goal: Sequence[float] | GoalSource | None = None,
    compiled: bool = True,
) -> QuadResult:
    """Simulate the quad-rotor shared controller on a 3-D map.

    Parameters
    ----------
    spec : MapSpec
        A 3-D map (spheres, boxes); the simulated world holds static and unplanned obstacles
        and the controller senses them all at run time.
    run : QuadRunSpec, optional
        Preset, plant, seed, ...; defaults if omitted.
    goal : tuple of 3 float or GoalSource, optional
        A static goal replacing the map's, or any goal source (e.g. a
        :class:`~navstack.sequencing.WaypointSequencer` handing out a plan's waypoints); the
        default is the run's moving target if it has one, else the map's goal.
    compiled : bool
        Run the ticks it can in compiled code (:mod:`navstack.robots.quad.fast`); False runs
        every tick in the Python loop (the same result bit for bit).

    Returns
    -------
    QuadResult
    """
    run = run or QuadRunSpec()
    if spec.dim != 3:
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; the quad-rotor needs a 3-D map")
    source: GoalSource
    if goal is not None and callable(goal):
        source = goal
    elif run.target is not None and goal is None:
        source = TargetGoal(run.target)
    else:
        g = tuple(float(x) for x in (goal if goal is not None else spec.goal))
        if len(g) != 3:
            raise ConfigError(f"goal must have 3 coordinates, got {g}")
        source = PointGoal(g)
    world = World.from_map(spec, include_unplanned=True)
    layer = build_quad_controller(spec, run)
    controller: QuadAvoidanceLayer | HeldQuadController = layer
    cfg = QuadSimConfig(
        dt=run.dt, duration=run.duration, goal_tolerance=run.goal_tolerance, sense=run.sense
    )
    f = run.faults
    model = run.model
    alpha = model.alpha
    if f.disturbance is not None:  # the realised δ; the controller keeps assuming α
        alpha = (alpha[0] * f.disturbance, alpha[1] * f.disturbance, alpha[2] * f.disturbance)
    if f.accel is not None:  # the plant delivers less than the controller brakes with
        u = model.u_max
        model = replace(model, u_max=(u[0] * f.accel, u[1] * f.accel, u[2] * f.accel))
    kind = "constant" if f.disturbance_hold else run.disturbance  # held at ±α_i
    disturbance = InputDisturbance(alpha=alpha, kind=kind)
    rng = np.random.default_rng(run.seed)
    start = np.asarray(spec.start, dtype=float)
    sensor = QuadObstacleSensor(world, spec.robot_radius)
    if f.dropout or f.latency or f.noise:
        sensor = FaultyQuadSensor(sensor, f, fault_rng(run.seed))
    if f.period > 1:
        controller = HeldQuadController(layer, f.period)
    common = {
        "sensor": sensor,
        "controller": controller,
        "goal": source,
        "start": start,
        "disturbance": disturbance,
        "rng": rng,
        "config": cfg,
        "compiled": compiled,
    }
    if run.plant == "rigid":
        return simulate_quad(plant=RigidPlant(RigidBodyPlant()), **common)  # type: ignore[arg-type]
    return simulate_quad(plant=TranslationalPlant(TranslationalModel(model)), **common)  # type: ignore[arg-type]


def summary_line(label: str, result: QuadResult) -> str:
    """One line per run: status, time to goal or tracking error, clearance, switches."""
    m = result.metrics()
    if result.moving:
        goal = f"tracking error rms {m.tracking_error_rms:.3f} m, max {m.tracking_error_max:.3f} m"
    elif m.reached_goal:
        goal = f"goal in {m.time_to_goal:.2f} s"
    else:
        goal = "goal not reached"
    gap = (
        f", desired-flown gap max {m.desired_gap_max * 100:.1f} cm"
        if result.plant == "rigid"
        else ""
    )
    return (
        f"{label}: {m.status}, {goal}, min clearance - r {m.min_clearance_minus_r:+.3f} m, "
        f"{m.switches} switches, unsafe {m.time_unsafe:.2f} s, path {m.path_length:.2f} m{gap}"
    )
