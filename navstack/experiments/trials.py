"""Trial kinds: what one Monte Carlo trial is, by name.

Contract of a kind (a :class:`TrialKind` registered in :data:`TRIAL_KINDS`):

- ``params`` names the keys the spec's ``params:`` mapping may hold (with a one-line
  description each); ``check(params, where)`` validates them and returns them with the
  defaults filled in (JSON-ready: numbers, strings, bools, lists, mappings), raising
  :class:`~navstack.errors.ConfigError` through ``where.fail`` (``file: field: message``).
- ``prepare(scenario, law, planner, params, where)`` runs once per combination in the parent
  process when the spec is loaded: it loads the map, checks the law and planner names
  (did-you-mean through the registries) and returns a picklable *context* (e.g. the
  :class:`~navstack.world.MapSpec` and the :class:`~navstack.planning.PlannerConfig`) that
  is shipped to the workers, so remote workers need no files. ``fingerprint(context)``
  returns JSON-ready data that identifies it (it goes into the spec hash).
- ``sample(params, context, rng)`` draws the trial's realised parameters from ``rng`` (a
  ``numpy.random.Generator`` seeded from the trial's seed) and returns them as a JSON-ready
  dict: everything needed to re-run the trial (placements, start, goal, bounds...).
- ``run(realised, context, seeds)`` runs the trial and returns a flat metrics dict of
  scalars that includes ``"status"`` (the exit status); ``seeds`` (a
  :class:`~navstack.experiments.seeding.TrialSeeds`) seeds the simulation and the planner.
  It may raise: the runner records the error text and goes on.
- ``assumptions(realised)`` returns ``""`` when the trial is within the thesis's
  assumptions, else a short reason (e.g. ``"disturbance bound 0.05 > α = 0.03"``); reports
  keep such trials in their own rows.

The runner measures the compute time around ``run`` and divides by ``metrics["ticks"]``
when there is one. Functions must be top-level (picklable) and must not depend on state
outside their arguments. To add a kind, write a factory returning a :class:`TrialKind`
and register it with ``@TRIAL_KINDS.register("name")`` in a module imported at the end of
this one (workers resolve kinds by name after importing this module).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from navstack.control.assumptions import UnicycleAssumptions
from navstack.control.laws import LAWS
from navstack.errors import NavstackError
from navstack.experiments import params as P
from navstack.experiments.fault_params import check_faults, realised_faults
from navstack.experiments.params import Where
from navstack.experiments.seeding import TrialSeeds
from navstack.mission import run_mission
from navstack.planning import PlannerConfig, load_preset
from navstack.registry import Registry, unknown_name_message
from navstack.scenario import LAYERS, RunSpec, thesis_disturbance
from navstack.sequencing import SequencerConfig
from navstack.sim.faults import faults_from_mapping
from navstack.sim.simulate import SimConfig
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.motion import ConstantVelocity, Motion
from navstack.world.shapes import Circle
from navstack.world.spec import MapSpec

ALPHA = 0.03
"""The disturbance bound α of the thesis's unicycle experiments (section 3.1), m/s and rad/s."""

NO_PLANNER = "none"
"""Planner name that runs the controller alone, fed the final goal (``use_planner: false``)."""


@dataclass(frozen=True, kw_only=True)
class TrialKind:
    """One kind of trial (see the module docstring for the contract)."""

    name: str
    params: Mapping[str, str]
    check: Callable[[Mapping[str, Any], Where], dict[str, Any]]
    prepare: Callable[[str, str, str, Mapping[str, Any], Where], Any]
    fingerprint: Callable[[Any], object]
    sample: Callable[[Mapping[str, Any], Any, np.random.Generator], dict[str, Any]]
    run: Callable[[Mapping[str, Any], Any, TrialSeeds], dict[str, Any]]
    assumptions: Callable[[Mapping[str, Any]], str]


TRIAL_KINDS: Registry[TrialKind] = Registry("trial kind")


def get_kind(name: str) -> TrialKind:
    """The kind registered as ``name`` (an :class:`~navstack.errors.UnknownNameError` if none)."""
    return TRIAL_KINDS.get(name)()


# -- unicycle_mission ------------------------------------------------------------------------

_UNICYCLE_PARAMS: dict[str, str] = {
    "use_planner": "false: the controller alone, fed the final goal (planner 'none')",
    "duration": "time limit, s (default 120)",
    "extend_duration": "lengthen the limit to the plan's length / 0.3 m/s (default true)",
    "dt": "control period, s (default 0.01)",
    "disturbance_bound": "bound of each disturbance component, m/s, rad/s (default α = 0.03)",
    "sensor_noise": "closest-point noise bound, m (default 0)",
    "sensor_range": "sensing range, m (default 3)",
    "feedforward": "goal, target or none (default goal)",
    "guard": "discrete-time safety guard on (default true)",
    "hysteresis": "switch hysteresis, m (default 0.1)",
    "acceptance_radius": "waypoint acceptance radius, m (default 1)",
    "start": "map, or random (uniform, valid, random heading)",
    "goal": "map, or random (uniform, valid)",
    "endpoint_clearance": "m beyond r a random start or goal keeps from obstacles (default 1)",
    "min_start_goal_distance": "random start and goal at least this far apart, m (default 10)",
    "unplanned": "map, none, or {placement: random, count, radius, margin, gap, speed, heading}",
    "faults": "injected faults: {name: value} or {choice: [{...}, ...]} (default none)",
}

_UNPLANNED_KEYS = ("placement", "count", "radius", "margin", "gap", "attempts", "speed", "heading")

_DEFAULTS: dict[str, Any] = {
    "use_planner": True,
    "duration": 120.0,
    "extend_duration": True,
    "dt": 0.01,
    "disturbance_bound": ALPHA,
    "sensor_noise": 0.0,
    "sensor_range": 3.0,
    "feedforward": "goal",
    "guard": True,
    "hysteresis": 0.1,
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
    out["unplanned"] = _check_unplanned(out["unplanned"], where.key("unplanned"))
    if "faults" in out:
        check_faults(out["faults"], where.key("faults"))
    return out


def _check_unplanned(
    value: object, where: Where, *, count: float = 5, radius: float = 0.6
) -> object:
    """The ``unplanned`` parameter: ``map``, ``none`` or a random placement (``count`` and
    ``radius`` are the placement's defaults)."""
    if isinstance(value, str):
        if value not in ("map", "none"):
            where.fail(f"expected map, none or a random placement, got {value!r}")
        return value
    data = P.mapping(value, where)
    P.check_keys(data, _UNPLANNED_KEYS, where)
    if data.get("placement") != "random":
        where.key("placement").fail(f"expected random, got {data.get('placement')!r}")
    out: dict[str, Any] = {"placement": "random", "margin": 0.5, "gap": 0.1, "attempts": 2000}
    out.update(data)
    out["count"] = P.check_number_param(out.get("count", count), where.key("count"), minimum=0)
    lo, hi = P.number_range(out["count"])
    if lo != math.floor(lo) or hi != math.floor(hi):
        where.key("count").fail("expected whole numbers")
    out["radius"] = P.check_number_param(out.get("radius", radius), where.key("radius"), minimum=0)
    if P.number_range(out["radius"])[0] <= 0:
        where.key("radius").fail("expected radii > 0")
    out["margin"] = P.number(out["margin"], where.key("margin"), minimum=0.0)
    out["gap"] = P.number(out["gap"], where.key("gap"), minimum=0.0)
    out["attempts"] = P.whole(out["attempts"], where.key("attempts"), minimum=1)
    if "speed" in out:  # moving obstacles: constant velocity, m/s
        out["speed"] = P.check_number_param(out["speed"], where.key("speed"), minimum=0)
        out.setdefault("heading", "random")
        if out["heading"] not in ("random", "crossing"):
            where.key("heading").fail(f"expected random or crossing, got {out['heading']!r}")
    elif "heading" in out:
        where.key("heading").fail("a heading needs a speed")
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
    if spec.dim != 2:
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
        "planner": None if context.planner is None else asdict(context.planner),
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
        "acceptance_radius",
    ):
        out[key] = params[key]
    unplanned = params["unplanned"]
    if unplanned == "map":
        out["unplanned"] = "map"
    elif unplanned == "none":
        out["unplanned"] = []
    else:
        out["unplanned"] = _place_unplanned(unplanned, spec, static, start, goal, rng)
    out.update(moving_count(out["unplanned"], spec))
    out.update(realised_faults(params, rng))  # drawn last: the other draws stay the same
    return out


def moving_count(unplanned: object, spec: MapSpec) -> dict[str, int]:
    """``{"moving": n}`` when ``n > 0`` of a trial's obstacles move (the map's own motions
    with ``unplanned: map``, else the placed obstacles with a velocity), else ``{}`` (realised
    parameters without moving obstacles stay as they were)."""
    n = len(spec.motion) if unplanned == "map" else len(placed_motion(unplanned))
    return {"moving": n} if n else {}


def _place_unplanned(
    cfg: Mapping[str, Any],
    spec: MapSpec,
    static: World,
    start: tuple[float, ...],
    goal: tuple[float, ...],
    rng: np.random.Generator,
) -> list[dict[str, Any]]:
    """Circles placed uniformly at random: inside the bounds, ``gap`` m clear of the static
    obstacles and of each other, and more than ``r + margin`` from the start and the goal
    (at ``t = 0``). With a ``speed`` each also gets a constant ``velocity`` (horizontal in
    3-D), heading uniformly at random or, with ``heading: crossing``, perpendicular to the
    start-goal line either way (the draws follow each placement; without a speed none are
    made, so existing studies draw the same obstacles)."""
    count = round(P.draw_number(cfg["count"], rng))
    r, margin, gap = spec.robot_radius, float(cfg["margin"]), float(cfg["gap"])
    low, high = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    placed: list[dict[str, Any]] = []
    for k in range(count):
        rad = P.draw_number(cfg["radius"], rng)
        for _ in range(int(cfg["attempts"])):
            c = tuple(float(v) for v in rng.uniform(low + rad, high - rad))
            if (
                math.dist(c, start) > rad + r + margin
                and math.dist(c, goal) > rad + r + margin
                and all(math.dist(c, o["center"]) > rad + o["radius"] + gap for o in placed)
                and static.is_valid(c, rad + gap)
            ):
                placed.append({"id": f"random-{k}", "center": list(c), "radius": rad})
                if "speed" in cfg:
                    placed[-1]["velocity"] = _random_velocity(cfg, start, goal, len(c), rng)
                break
        else:
            raise ValueError(
                f"could not place unplanned obstacle {k} (radius {rad:g} m) "
                f"in {cfg['attempts']} attempts"
            )
    return placed


def _random_velocity(
    cfg: Mapping[str, Any],
    start: tuple[float, ...],
    goal: tuple[float, ...],
    dim: int,
    rng: np.random.Generator,
) -> list[float]:
    """A velocity of drawn speed: random horizontal heading, or across the start-goal line."""
    speed = P.draw_number(cfg["speed"], rng)
    if cfg["heading"] == "crossing":
        dx, dy = goal[0] - start[0], goal[1] - start[1]
        n = math.hypot(dx, dy) or 1.0
        sign = 1.0 if rng.uniform() < 0.5 else -1.0
        ux, uy = -sign * dy / n, sign * dx / n
    else:
        a = float(rng.uniform(-math.pi, math.pi))
        ux, uy = math.cos(a), math.sin(a)
    return [speed * ux, speed * uy] + [0.0] * (dim - 2)


def placed_motion(placed: object) -> dict[str, Motion]:
    """Constant-velocity motions of randomly placed obstacles that have a non-zero one."""
    if not isinstance(placed, list):
        return {}
    return {
        str(o["id"]): ConstantVelocity(velocity=tuple(float(x) for x in o["velocity"]))
        for o in placed
        if any(float(x) != 0.0 for x in o.get("velocity", ()))
    }


def _run_unicycle(
    realised: Mapping[str, Any], context: UnicycleContext, seeds: TrialSeeds
) -> dict[str, Any]:
    spec = context.map
    unplanned = realised["unplanned"]
    obstacles = (
        spec.unplanned
        if unplanned == "map"
        else tuple(
            Circle(id=o["id"], center=tuple(o["center"]), radius=float(o["radius"]))
            for o in unplanned
        )
    )
    spec = replace(
        spec,
        start=tuple(realised["start"]),
        start_heading=float(realised["start_heading"]),
        goal=tuple(realised["goal"]),
        unplanned=obstacles,
        motion=spec.motion if unplanned == "map" else placed_motion(unplanned),
    )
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
        planner_seed=seeds.planner,
        sequencer=SequencerConfig(acceptance_radius=float(realised["acceptance_radius"])),
        extend_duration=bool(realised["extend_duration"]),
    )
    return {**mission.metrics(), "layer": run.layer}


def _unicycle_assumptions(realised: Mapping[str, Any]) -> str:
    d = float(realised["disturbance_bound"])
    out = [f"disturbance bound {d:g} > α = {ALPHA:g}"] if d > ALPHA + 1e-12 else []
    slip = thesis_disturbance(str(realised.get("law", "")), d).lateral
    if slip > UnicycleAssumptions().max_lateral_slip:  # the sensor-noise law's δ_2 (item 1)
        out.append(f"lateral slip {slip:g} m/s (the claim assumes none)")
    out += faults_from_mapping(realised.get("faults", {})).reasons(float(realised["dt"]))
    out += moving_reason(realised)
    return "; ".join(out)


def map_fingerprint(spec: MapSpec) -> dict[str, Any]:
    """A map as JSON-ready data for a spec hash: without its source path, and without an empty
    ``motion`` (a map without moving obstacles keeps the hash it had before motions existed)."""
    m = asdict(spec)
    m.pop("source", None)
    if not m.get("motion"):
        m.pop("motion", None)
    return m


def moving_reason(realised: Mapping[str, Any]) -> list[str]:
    """The static-obstacle assumption (both robots' item 5 / 8), broken by moving obstacles."""
    n = realised.get("moving", 0) or len(placed_motion(realised.get("unplanned")))
    return [f"moving obstacles: {n} (the proof covers static obstacles)"] if n else []


@TRIAL_KINDS.register("unicycle_mission")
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


from navstack.experiments import quad_trials as _quad_trials  # noqa: E402,F401  (registers quad_mission)
