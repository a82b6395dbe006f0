"""The ``unicycle_mission`` trial kind: the unicycle on a 2-D map (contract:
:mod:`navstack.experiments.kinds.base`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from navstack.errors import NavstackError
from navstack.experiments import params as P
from navstack.experiments.fault_params import check_faults, realised_faults
from navstack.experiments.kinds.base import (
    NO_PLANNER,
    TrialKind,
    check_field,
    check_following,
    check_unplanned,
    field_circles,
    map_fingerprint,
    moving_count,
    moving_reason,
    place_field,
    place_on_plan,
    place_unplanned,
    placed_motion,
    planner_fingerprint,
)
from navstack.experiments.params import Where
from navstack.experiments.seeding import TrialSeeds
from navstack.mission import plan_map, run_mission
from navstack.planning import PlannerConfig, PlanStatus, load_preset
from navstack.registry import unknown_name_message
from navstack.robots.registry import get_robot
from navstack.robots.unicycle.assumptions import UnicycleAssumptions
from navstack.robots.unicycle.laws import LAWS
from navstack.robots.unicycle.scenario import LAYERS, RunSpec, thesis_disturbance
from navstack.sequencing import SequencerConfig
from navstack.sequencing.navigator import ReplanConfig
from navstack.sim.faults import (
    CONTROLLER_ALPHA,
    THESIS_DISTURBANCE_BOUND,
    faults_from_mapping,
)
from navstack.sim.loop import SimConfig
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.shapes import Circle
from navstack.world.spec import MapSpec

DISTURBANCE_BOUND = THESIS_DISTURBANCE_BOUND
"""δ̄ = 0.03 m/s, rad/s: the realised disturbance bound of the thesis's unicycle experiments
(section 3.1), the studies' default and the bound their safety claim is stated within. The
controller's own α is 0.3 (:data:`~navstack.sim.faults.CONTROLLER_ALPHA`): a trial above δ̄
may still be within what the controller is designed for, but it is reported apart."""

# -- unicycle_mission ------------------------------------------------------------------------

_UNICYCLE_PARAMS: dict[str, str] = {
    "use_planner": "false: the controller alone, fed the final goal (planner 'none')",
    "duration": "time limit, s (default 120)",
    "extend_duration": "limit: plan length / 0.3 m/s, twice that with replanning (default true)",
    "dt": "control period, s (default 0.01)",
    "disturbance_bound": "bound of each disturbance component, m/s, rad/s "
    "(default δ̄ = 0.03; the controller's α is 0.3)",
    "sensor_noise": "closest-point noise bound, m (default 0)",
    "sensor_range": "sensing range, m (default 3)",
    "feedforward": "goal, target or none (default goal)",
    "guard": "discrete-time safety guard on (default true)",
    "hysteresis": "switch hysteresis, m (default 0.1)",
    "follow": "path (a target moving along the plan, default) or waypoints (the thesis's)",
    "replan": "replan over the static map and sensed obstacles when blocked (default true)",
    "acceptance_radius": "waypoint acceptance radius, m (default 1; follow: waypoints)",
    "start": "map, or random (uniform, valid, random heading)",
    "goal": "map, or random (uniform, valid)",
    "endpoint_clearance": "m beyond r a random start or goal keeps from obstacles (default 1)",
    "min_start_goal_distance": "random start and goal at least this far apart, m (default 10)",
    "unplanned": "map, none, or {placement: random, count, radius, margin, gap, speed, heading}",
    "faults": "injected faults: {name: value} or {choice: [{...}, ...]} (default none)",
    "field": "random static (planned) circles: {count, radius, gap, margin, attempts}",
}

_DEFAULTS: dict[str, Any] = {
    "use_planner": True,
    "duration": 120.0,
    "extend_duration": True,
    "dt": 0.01,
    "disturbance_bound": DISTURBANCE_BOUND,
    "sensor_noise": 0.0,
    "sensor_range": 3.0,
    "feedforward": "goal",
    "guard": True,
    "hysteresis": 0.1,
    "follow": "path",
    "replan": True,
    "acceptance_radius": 1.0,
    "start": "map",
    "goal": "map",
    "endpoint_clearance": 1.0,
    "min_start_goal_distance": 10.0,
    "unplanned": "map",
}


def _check_unicycle(params: Mapping[str, Any], where: Where) -> dict[str, Any]:
    P.check_keys(params, _UNICYCLE_PARAMS, where)
    out = {**_DEFAULTS, **params}
    P.flag(out["use_planner"], where.key("use_planner"))
    P.flag(out["extend_duration"], where.key("extend_duration"))
    P.flag(out["guard"], where.key("guard"))
    check_following(out, where)
    for key in ("duration", "dt", "sensor_range", "acceptance_radius"):
        v = P.number(out[key], where.key(key))
        if v <= 0:
            where.key(key).fail(f"expected a positive number, got {v:g}")
        out[key] = v
    for key in ("hysteresis", "endpoint_clearance", "min_start_goal_distance"):
        out[key] = P.number(out[key], where.key(key), minimum=0.0)
    if out["dt"] > out["duration"]:
        where.key("dt").fail(f"longer than the duration ({out['duration']:g} s)")
    P.check_number_param(out["disturbance_bound"], where.key("disturbance_bound"), minimum=0.0)
    P.check_number_param(out["sensor_noise"], where.key("sensor_noise"), minimum=0.0)
    if out["feedforward"] not in ("goal", "target", "none"):
        where.key("feedforward").fail(f"expected goal, target or none, got {out['feedforward']!r}")
    for key in ("start", "goal"):
        if out[key] not in ("map", "random"):
            hint = P.did_you_mean(str(out[key]), ["map", "random"])
            where.key(key).fail(f"expected map or random, got {out[key]!r}{hint}")
    out["unplanned"] = check_unplanned(out["unplanned"], where.key("unplanned"))
    if "faults" in out:
        check_faults(out["faults"], where.key("faults"))
    if "field" in out:
        out["field"] = check_field(out["field"], where.key("field"))
    return out


@dataclass(frozen=True, kw_only=True)
class UnicycleContext:
    """What a unicycle-mission trial needs besides its parameters.

    Attributes
    ----------
    map : MapSpec
        The scenario's map.
    law : str
        Control law name.
    planner : PlannerConfig or None
        The planner preset (``None``: the controller alone).
    """

    map: MapSpec
    law: str
    planner: PlannerConfig | None


def _prepare_unicycle(
    scenario: str, law: str, planner: str, params: Mapping[str, Any], where: Where
) -> UnicycleContext:
    try:
        spec = load_map(scenario)
    except NavstackError as err:
        where.key("scenarios").fail(str(err))
    if spec.dim not in get_robot("unicycle").dims:
        where.key("scenarios").fail(f"{scenario} is {spec.dim}-D; unicycle_mission needs 2-D")
    if law not in LAWS:
        where.key("laws").fail(unknown_name_message("law", law, LAWS.names()))
    layer = str(params.get("layer", "shared"))
    if layer not in LAYERS:
        where.key("layers").fail(unknown_name_message("avoidance layer", layer, LAYERS.names()))
    config: PlannerConfig | None = None
    if planner != NO_PLANNER and params["use_planner"]:
        try:
            config = load_preset(planner)
        except NavstackError as err:
            where.key("planners").fail(str(err))
    return UnicycleContext(map=spec, law=law, planner=config)


def _fingerprint_unicycle(context: UnicycleContext) -> object:
    return {
        "map": map_fingerprint(context.map),
        "law": context.law,
        "planner": planner_fingerprint(context.planner),
    }


def _random_point(
    world: World, low: np.ndarray, high: np.ndarray, clearance: float, rng: np.random.Generator
) -> tuple[float, ...]:
    for _ in range(10_000):
        p = tuple(float(v) for v in rng.uniform(low, high))
        if world.is_valid(p, clearance):
            return p
    raise ValueError(f"no free point with clearance {clearance:g} m found in 10000 draws")


def _sample_unicycle(
    params: Mapping[str, Any], context: UnicycleContext, rng: np.random.Generator
) -> dict[str, Any]:
    spec = context.map
    r = spec.robot_radius
    static = World.from_map(spec, include_unplanned=False)
    low, high = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    keep = r + float(params["endpoint_clearance"])
    start, heading, goal = spec.start, spec.start_heading, spec.goal
    if params["start"] == "random":
        start = _random_point(static, low + keep, high - keep, keep, rng)
        heading = float(rng.uniform(-math.pi, math.pi))
    if params["goal"] == "random":
        for _ in range(10_000):
            goal = _random_point(static, low + keep, high - keep, keep, rng)
            if math.dist(goal, start) >= float(params["min_start_goal_distance"]):
                break
        else:
            raise ValueError("no random goal far enough from the start")
    field: list[list[float]] | None = None
    if "field" in params:  # drawn only when asked for: other studies draw what they drew
        field = place_field(params["field"], spec, static, start, goal, rng)
        spec = replace(spec, obstacles=spec.obstacles + field_circles(field))
        static = World.from_map(spec, include_unplanned=False)
    out: dict[str, Any] = {
        "law": context.law,
        "layer": str(params.get("layer", "shared")),
        "use_planner": context.planner is not None,
        "start": list(start),
        "start_heading": heading,
        "goal": list(goal),
        "disturbance_bound": P.draw_number(params["disturbance_bound"], rng),
        "sensor_noise": P.draw_number(params["sensor_noise"], rng),
    }
    for key in (
        "duration",
        "extend_duration",
        "dt",
        "sensor_range",
        "feedforward",
        "guard",
        "hysteresis",
        "follow",
        "replan",
        "acceptance_radius",
    ):
        out[key] = params[key]
    unplanned = params["unplanned"]
    if unplanned == "map":
        out["unplanned"] = "map"
    elif unplanned == "none":
        out["unplanned"] = []
    elif isinstance(unplanned, Mapping) and unplanned.get("placement") == "on_plan":
        out.update(_on_plan(unplanned, context, spec, static, start, heading, goal, rng))
    else:
        out["unplanned"] = place_unplanned(unplanned, spec, static, start, goal, rng)
    out.update(moving_count(out["unplanned"], spec))
    if field is not None:
        out["field"] = field
    out.update(realised_faults(params, rng))  # drawn last: the other draws stay the same
    return out


def _on_plan(
    cfg: Mapping[str, Any],
    context: UnicycleContext,
    spec: MapSpec,
    static: World,
    start: tuple[float, ...],
    heading: float,
    goal: tuple[float, ...],
    rng: np.random.Generator,
) -> dict[str, Any]:
    """Unplanned circles on the trial's own plan: the plan is made here over the static map
    with a seed drawn from the sample generator (``plan_seed``, which the run then plans
    with, so it flies the same plan) and the circles placed on it (:func:`place_on_plan`)."""
    if context.planner is None:
        raise ValueError("unplanned placement on_plan needs a planner (not 'none')")
    plan_seed = int(rng.integers(0, 2**31 - 1))
    trial = replace(spec, start=tuple(start), start_heading=heading, goal=tuple(goal))
    plan = plan_map(trial, context.planner, seed=plan_seed)
    if plan.status is not PlanStatus.EXACT or plan.path is None:
        raise ValueError(f"no exact plan to place obstacles on (plan status {plan.status.value})")
    placed = place_on_plan(cfg, spec, static, np.asarray(plan.path), rng)
    return {"unplanned": placed, "plan_seed": plan_seed}


def unplanned_met(realised: Mapping[str, Any], spec: MapSpec, mission: Any) -> dict[str, int]:
    """``unplanned_met`` (static unplanned circles the robot came within ``r + 0.5`` m of,
    :func:`~navstack.reproduce.derived.obstacles_met`) and ``unplanned_count``; empty when the
    trial has moving obstacles, none, or no run."""
    from navstack.reproduce.derived import obstacles_met

    circles = [o for o in spec.unplanned if isinstance(o, Circle)]
    if not circles or mission.sim is None or spec.motion or realised.get("moving"):
        return {}
    centers = np.array([c.center for c in circles], dtype=float)
    radii = np.array([c.radius for c in circles], dtype=float)
    met = obstacles_met(mission.sim.state[:, :2], centers, radii, spec.robot_radius)
    return {"unplanned_met": met, "unplanned_count": len(circles)}


def trial_map(realised: Mapping[str, Any], spec: MapSpec) -> MapSpec:
    """The map a unicycle-mission trial runs on: the scenario ``spec`` with the trial's
    field (static), start, heading, goal and unplanned obstacles (with their motions)."""
    unplanned = realised["unplanned"]
    obstacles = (
        spec.unplanned
        if unplanned == "map"
        else tuple(
            Circle(id=o["id"], center=tuple(o["center"]), radius=float(o["radius"]))
            for o in unplanned
        )
    )
    return replace(
        spec,
        obstacles=spec.obstacles + field_circles(realised.get("field")),
        start=tuple(realised["start"]),
        start_heading=float(realised["start_heading"]),
        goal=tuple(realised["goal"]),
        unplanned=obstacles,
        motion=spec.motion if unplanned == "map" else placed_motion(unplanned),
    )


def _run_unicycle(
    realised: Mapping[str, Any], context: UnicycleContext, seeds: TrialSeeds
) -> dict[str, Any]:
    spec = trial_map(realised, context.map)
    run = RunSpec(
        law=str(realised["law"]),
        seed=seeds.sim,
        disturbance_bound=float(realised["disturbance_bound"]),
        sensor_range=float(realised["sensor_range"]),
        sensor_noise=float(realised["sensor_noise"]),
        feedforward=realised["feedforward"],
        guard=bool(realised["guard"]),
        hysteresis=float(realised["hysteresis"]),
        sim=SimConfig(dt=float(realised["dt"]), duration=float(realised["duration"])),
        faults=faults_from_mapping(realised.get("faults", {})),
        layer=str(realised.get("layer", "shared")),
    )
    mission = run_mission(
        spec,
        run,
        context.planner,
        use_planner=context.planner is not None,
        # an on_plan placement planned with its own seed: fly that plan
        planner_seed=int(realised.get("plan_seed", seeds.planner)),
        sequencer=SequencerConfig(
            follow=realised.get("follow", "waypoints"),
            acceptance_radius=float(realised["acceptance_radius"]),
        ),
        replan=ReplanConfig(enabled=bool(realised.get("replan", False))),
        extend_duration=bool(realised["extend_duration"]),
    )
    return {**mission.metrics(), "layer": run.layer, **unplanned_met(realised, spec, mission)}


def _unicycle_assumptions(realised: Mapping[str, Any]) -> str:
    d = float(realised["disturbance_bound"])
    out = []
    if d > DISTURBANCE_BOUND + 1e-12:
        ratio = d / CONTROLLER_ALPHA
        out.append(f"disturbance bound {d:g} > δ̄ = {DISTURBANCE_BOUND:g} ({ratio:.3g} α)")
    slip = thesis_disturbance(str(realised.get("law", "")), d).lateral
    if slip > UnicycleAssumptions().max_lateral_slip:  # the sensor-noise law's δ_2 (item 1)
        out.append(f"lateral slip {slip:g} m/s (the claim assumes none)")
    out += faults_from_mapping(realised.get("faults", {})).reasons(float(realised["dt"]))
    out += moving_reason(realised)
    return "; ".join(out)


def unicycle_mission() -> TrialKind:
    """The unicycle on a 2-D map: OMPL plan over the static obstacles, the waypoint sequencer
    and the shared controller (or the controller alone with planner ``none``), via
    :func:`navstack.mission.run_mission`.

    Varies per trial: the disturbance and sensor-noise realisations (simulation seed), the
    disturbance bound and the noise bound (fixed or drawn), OMPL's seed, the unplanned
    obstacles (the map's, none, or placed at random), the start and the goal (the map's or
    drawn at random). The avoidance layer is the combination's (the spec's ``layers:``, default
    the shared controller). Metrics: every key of :meth:`MissionResult.metrics` and ``layer``.
    """
    return TrialKind(
        name="unicycle_mission",
        params=_UNICYCLE_PARAMS,
        check=_check_unicycle,
        prepare=_prepare_unicycle,
        fingerprint=_fingerprint_unicycle,
        sample=_sample_unicycle,
        run=_run_unicycle,
        assumptions=_unicycle_assumptions,
    )
