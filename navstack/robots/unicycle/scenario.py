"""A unicycle run on a map: the thesis's parameters as defaults, built into one call.

:class:`RunSpec` gathers what the CLI and the experiments vary (law, seed, disturbance,
sensor, time step); :func:`run_unicycle` builds the world, robot, sensor and controller
from a :class:`~navstack.world.MapSpec` and runs it in the one closed loop
(:func:`~navstack.robots.unicycle.loop.simulate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from numbers import Integral

import numpy as np

from navstack.errors import ConfigError, UnknownNameError
from navstack.registry import Registry, unknown_name_message
from navstack.robots.unicycle.closing import check_horizon
from navstack.robots.unicycle.faults import FaultySensor, held, wrap_unicycle_layer
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import LAWS, make_law, ultimate_radius
from navstack.robots.unicycle.layer import AvoidanceLayer
from navstack.robots.unicycle.layers import (
    APFConfig,
    CBFConfig,
    CBFLayer,
    DWAConfig,
    DynamicWindowLayer,
    PotentialFieldLayer,
)
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Disturbance, Unicycle, UnicycleConfig, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.shared import FeedForward, SharedController, SharedControllerConfig
from navstack.robots.unicycle.target_speed import TargetSpeedLaw
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.sim.faults import (
    STATED_NOISE_FRACTION,
    THESIS_DISTURBANCE_BOUND,
    FaultConfig,
    fault_rng,
)
from navstack.sim.loop import GoalSource, SimConfig
from navstack.world.fcl_world import World
from navstack.world.spec import MapSpec


def thesis_disturbance(law: str, bound: float = 0.03) -> Disturbance:
    """Disturbance of thesis section 3.1 for a law.

    The sensor-noise law is run with ``|δ_1|, |δ_2|, |δ_3| <= bound``; the input-disturbance
    law with ``|δ_1|, |δ_3| <= bound`` and ``δ_2 = 0`` (inputs have no lateral part).
    """
    lateral = bound if law == "sensor_noise" else 0.0
    return Disturbance(forward=bound, lateral=lateral, angular=bound)


@dataclass(frozen=True, kw_only=True)
class RunSpec:
    """What a unicycle run varies; defaults are the thesis's Fig 3.1/3.2 settings.

    Attributes
    ----------
    law : str
        ``"saturation"`` (2.25) or ``"sensor_noise"`` (2.19).
    seed : int
        Seed of the run's ``numpy.random.Generator``.
    disturbance_bound : float
        Bound of each disturbance component, m/s or rad/s (thesis: 0.03).
    sensor_range : float
        Sensing range, m.
    sensor_noise : float
        Bound on the sensor's closest-point error, m.
    feedforward : {"goal", "target", "none"}
        Source of ν_d, ω_d.
    guard : bool
        Whether the discrete-time safety guard is on.
    hysteresis : float
        Switch hysteresis, m.
    sim : SimConfig
        Time step, duration and tolerances.
    robot : UnicycleConfig
        Physical velocity limits.
    layer : str
        Avoidance layer by :data:`LAYERS` name: ``"shared"`` (the thesis's shared controller),
        ``"apf"``, ``"dwa"`` or ``"cbf"``. ``feedforward``, ``guard`` and ``hysteresis`` set
        the shared controller only.
    closing_horizon : float
        Look-ahead T of the shared controller's moving-obstacle extension, s
        (:mod:`navstack.robots.unicycle.closing`; 0 turns it off; no effect on static obstacles).
    faults : FaultConfig
        Injected faults (:mod:`navstack.sim.faults`); none by default. The controller is
        still built from the fields above: a fault changes what it gets, not what it assumes.
    target_speed : float
        Constant forward speed added to the virtual target's ν_d of (2.13), m/s
        (:mod:`navstack.robots.unicycle.target_speed`); 0, the default, is the static goal's
        ν_d = 0 and builds the law unwrapped. The shared controller only.
    """

    law: str = "saturation"
    seed: int = 0
    disturbance_bound: float = 0.03
    sensor_range: float = 3.0
    sensor_noise: float = 0.0
    feedforward: FeedForward = "goal"
    guard: bool = True
    hysteresis: float = 0.1
    sim: SimConfig = field(default_factory=SimConfig)
    robot: UnicycleConfig = field(default_factory=UnicycleConfig)
    layer: str = "shared"
    closing_horizon: float = 2.0
    faults: FaultConfig = field(default_factory=FaultConfig)
    target_speed: float = 0.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.target_speed):
            raise ConfigError(
                f"target_speed must be a finite number of m/s, got {self.target_speed}"
            )
        if not (math.isfinite(self.disturbance_bound) and self.disturbance_bound >= 0):
            raise ConfigError(f"disturbance bound must be >= 0, got {self.disturbance_bound}")
        if self.law not in LAWS:
            LAWS.get(self.law)  # raises the did-you-mean error
        if isinstance(self.seed, bool) or not isinstance(self.seed, Integral) or self.seed < 0:
            raise ConfigError(f"seed must be a whole number >= 0, got {self.seed!r}")
        if not (math.isfinite(self.sensor_range) and self.sensor_range > 0):
            raise ConfigError(
                f"sensor range must be a positive number of m, got {self.sensor_range}"
            )
        for name in ("sensor_noise", "hysteresis"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"{name} must be a finite number >= 0 m, got {v}")
        if not check_horizon(self.closing_horizon):
            raise ConfigError(f"closing_horizon must be >= 0 s, got {self.closing_horizon}")
        if self.feedforward not in ("goal", "target", "none"):
            raise ConfigError(
                f"feedforward must be 'goal', 'target' or 'none', got {self.feedforward!r}"
            )
        if self.layer not in LAYERS:
            raise UnknownNameError(
                unknown_name_message("avoidance layer", str(self.layer), LAYERS.names())
            )


LAYERS: Registry[AvoidanceLayer] = Registry("avoidance layer")
"""Avoidance layers by name; each factory takes ``(spec: MapSpec, run: RunSpec)``."""


@LAYERS.register("shared")
def build_shared_controller(spec: MapSpec, run: RunSpec) -> SharedController:
    """The shared controller for a map and a run spec."""
    dist = thesis_disturbance(run.law, run.disturbance_bound)
    guard = GuardConfig(
        enabled=run.guard,
        forward_bound=dist.forward,
        lateral_bound=dist.lateral,
        angular_bound=dist.angular,
        noise_bound=run.sensor_noise,
    )
    cfg = SharedControllerConfig(
        radius=spec.robot_radius,
        hysteresis=run.hysteresis,
        feedforward=run.feedforward,
        v_limit=run.robot.v_limit,
        omega_limit=run.robot.omega_limit,
        guard=guard,
        closing_horizon=run.closing_horizon,
    )
    law = make_law(run.law)
    if run.target_speed != 0.0:
        law = TargetSpeedLaw(law, run.target_speed)
    return SharedController(law, cfg)


@LAYERS.register("apf")
def build_potential_field(spec: MapSpec, run: RunSpec) -> PotentialFieldLayer:
    """The potential-field layer with its default gains and the robot's limits."""
    return PotentialFieldLayer(
        APFConfig(
            radius=spec.robot_radius,
            v_limit=run.robot.v_limit,
            omega_limit=run.robot.omega_limit,
        )
    )


@LAYERS.register("dwa")
def build_dynamic_window(spec: MapSpec, run: RunSpec) -> DynamicWindowLayer:
    """The dynamic window layer with its default window, searched within the robot's limits."""
    defaults = DWAConfig(radius=spec.robot_radius)
    return DynamicWindowLayer(
        DWAConfig(
            radius=spec.robot_radius,
            v_max=min(defaults.v_max, run.robot.v_limit),
            omega_max=min(defaults.omega_max, run.robot.omega_limit),
        )
    )


@LAYERS.register("cbf")
def build_cbf_filter(spec: MapSpec, run: RunSpec) -> CBFLayer:
    """The run's tracking law behind the CBF-QP filter; its margin covers the run's disturbance
    bounds (``δ̄_1 + δ̄_2 + ℓ δ̄_3``) and the sensor's noise bound η (``γ η``: h is off by at
    most η)."""
    dist = thesis_disturbance(run.law, run.disturbance_bound)
    defaults = CBFConfig(radius=spec.robot_radius)
    ell = defaults.lookahead
    return CBFLayer(
        make_law(run.law),
        CBFConfig(
            radius=spec.robot_radius,
            lookahead=ell,
            margin=dist.forward
            + dist.lateral
            + ell * dist.angular
            + defaults.rate * run.sensor_noise,
            v_limit=run.robot.v_limit,
            omega_limit=run.robot.omega_limit,
        ),
    )


def build_controller(spec: MapSpec, run: RunSpec) -> AvoidanceLayer:
    """The avoidance layer ``run.layer`` for a map and a run spec (the shared controller by
    default)."""
    return LAYERS.get(run.layer)(spec, run)


GOAL_SLACK = 1.25
"""Factor on the law's ultimate radius in :func:`goal_tolerance`: it covers a lateral offset
ε_y of up to 0.75 ε_x at the balance point (√(1 + 0.75²) = 1.25), which the laws do not
remove with a static goal (ν_d = 0 leaves ε_y out of the turn rate)."""


def goal_tolerance(run: RunSpec) -> float:
    """The goal tolerance a run ends on, m: the configured ``run.sim.goal_tolerance``, or
    :data:`GOAL_SLACK` times the law's ultimate radius at the stated forward disturbance
    bound when that is larger (:func:`~navstack.robots.unicycle.laws.ultimate_radius`: a
    push held at the bound stops the robot that far short of the goal, so a smaller
    tolerance can never be met). Only large bounds widen the default 0.1 m: for the thesis's
    gains from δ̄ ≈ 0.236 m/s for (2.25) and 0.264 m/s for (2.19); at δ̄ = 0.3 the tolerance
    is 1.25 × 0.168 = 0.21 m and 1.25 × 0.091 = 0.114 m. A bound the law cannot balance
    leaves the tolerance as it is."""
    forward = thesis_disturbance(run.law, run.disturbance_bound).forward
    radius = GOAL_SLACK * ultimate_radius(make_law(run.law), forward)
    tol = run.sim.goal_tolerance
    return radius if math.isfinite(radius) and radius > tol else tol


def run_unicycle(
    spec: MapSpec, run: RunSpec | None = None, goal: GoalSource | None = None
) -> SimResult:
    """Simulate the run's avoidance layer (the shared controller by default) on a 2-D map.

    Parameters
    ----------
    spec : MapSpec
        A 2-D map; the simulated world holds its static and unplanned obstacles.
    run : RunSpec, optional
        Law, seed and the rest; thesis defaults if omitted.
    goal : GoalSource, optional
        Where the goals come from (a waypoint sequencer, a tele-operator); default: the map's
        goal fed straight to the controller.

    Returns
    -------
    SimResult
        The run.
    """
    run = run or RunSpec()
    if spec.dim != 2:
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; the unicycle needs a 2-D map")
    world = World.from_map(spec, include_unplanned=True)
    rng = np.random.default_rng(run.seed)
    controller, sensor, disturbance = _faulted_parts(spec, run)
    return simulate(
        world=world,
        robot=Unicycle(run.robot),
        controller=controller,
        sensor=sensor,
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=goal if goal is not None else spec.goal,
        disturbance=disturbance,
        rng=rng,
        config=_sim_config(run),
    )


def _sim_config(run: RunSpec) -> SimConfig:
    """``run.sim`` with the goal tolerance of :func:`goal_tolerance` (the same object when
    that is the configured one)."""
    tol = goal_tolerance(run)
    return run.sim if tol == run.sim.goal_tolerance else replace(run.sim, goal_tolerance=tol)


def _faulted_parts(spec: MapSpec, run: RunSpec) -> tuple[AvoidanceLayer, RangeSensor, Disturbance]:
    """The run's layer, sensor and realised disturbance with ``run.faults`` applied
    (:mod:`navstack.sim.faults`); without faults exactly the unfaulted parts."""
    f = run.faults
    noise = run.sensor_noise
    if f.noise is not None:
        noise = f.noise * STATED_NOISE_FRACTION * spec.robot_radius
    bound = run.disturbance_bound
    if f.disturbance is not None:
        bound = f.disturbance * THESIS_DISTURBANCE_BOUND
    sensor = RangeSensor(RangeSensorConfig(range=run.sensor_range, noise_bound=noise))
    controller = build_controller(spec, run)
    if f.dropout or f.latency:
        sensor = FaultySensor(sensor, f, fault_rng(run.seed))
    controller = wrap_unicycle_layer(
        controller,
        f,
        dt=run.sim.dt,
        v_limit=run.robot.v_limit,
        omega_limit=run.robot.omega_limit,
    )
    return controller, sensor, held(thesis_disturbance(run.law, bound), f)
