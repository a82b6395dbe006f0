"""The ``quad_mission`` trial kind: the quad-rotor's shared controller on a 3-D map.

Registered in :data:`navstack.experiments.kinds.TRIAL_KINDS` through the quad-rotor's robot kind
(the contract is :mod:`navstack.experiments.kinds.base`). A scenario is a 3-D map file; when the
map's name is one of :data:`navstack.robots.quad.scenario.QUAD_SCENARIOS` (``fig6_1``, ``fig6_3``,
``fig6_6``, ``fig6_7``), the thesis's run for it (limits preset, plant, moving target, duration) is
the starting point. The only law is ``chapter5`` (the tracking law (5.14)/(5.21) with the avoidance
law (5.9)); planners are presets or ``none`` (fly at the goal or follow the target).

A trial is outside the assumptions when a random sphere lies closer than 2r to another
obstacle surface, touching and overlapping included (see :func:`_assumptions`); reports keep
those trials in their own rows.

The avoidance layer is the combination's (the spec's ``layers:``, names in
:data:`navstack.robots.quad.scenario.QUAD_LAYERS`; default the chapter-5 shared controller).

Varies per trial: the disturbance realisation within α (simulation seed), OMPL's seed, and the
unplanned spheres (the map's, none, placed at random: inside the bounds, clear of the static
obstacles and of each other, and more than ``r + margin`` from the start and the goal, or
``placement: on_plan``: on the trial's own plan, made with a seed drawn for the trial and then
flown, at most ``offset`` off its line, so the robot meets them). Trials with static unplanned
spheres record ``unplanned_met`` (the spheres the robot came within r + 0.5 m of) and
``unplanned_count``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from navstack.errors import NavstackError
from navstack.experiments import params as P
from navstack.experiments.fault_params import check_faults, realised_faults
from navstack.experiments.kinds.base import (
    NO_PLANNER,
    TrialKind,
    check_following,
    check_unplanned,
    map_fingerprint,
    moving_count,
    moving_reason,
    place_on_plan,
    place_unplanned,
    placed_motion,
    planner_fingerprint,
)
from navstack.experiments.params import Where
from navstack.experiments.seeding import TrialSeeds
from navstack.mission import plan_map
from navstack.planning import PlannerConfig, PlanStatus, load_preset
from navstack.registry import unknown_name_message
from navstack.robots.quad.assumptions import QuadAssumptions
from navstack.robots.quad.laws import QuadAvoidanceConfig
from navstack.robots.quad.scenario import QUAD_LAYERS, QUAD_PRESETS, QUAD_SCENARIOS, QuadRunSpec
from navstack.robots.registry import get_robot
from navstack.sim.faults import FaultConfig, faults_from_mapping
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.shapes import Sphere
from navstack.world.spec import MapSpec

QUAD_LAW = "chapter5"
SLIDE_DEFAULT = QuadAvoidanceConfig().slide
"""The ``slide`` parameter's default: the avoidance configuration's."""

_PARAMS: dict[str, str] = {
    "plant": "translational or rigid (default: the thesis scenario's, else translational)",
    "preset": "limits preset, thesis_sim or qdrone (default: the scenario's)",
    "disturbance": "uniform, constant or none: how δ is drawn within α (default uniform)",
    "duration": "time limit, s (default: the scenario's)",
    "goal_tolerance": "goal tolerance, m (default the run's, 0.15; a disturbance held at alpha "
    "leaves a steady-state error |eps_i| = alpha_i, so such runs need more than ||alpha||)",
    "follow": "path (a target moving along the plan, default) or waypoints (the thesis's)",
    "replan": "replan over the static map and sensed obstacles when blocked (default true)",
    "acceptance_radius": "waypoint acceptance radius, m (default 1; follow: waypoints)",
    "unplanned": "map, none, {placement: random, count, radius, margin, gap, speed, heading} "
    "or {placement: on_plan, count, radius, offset, margin, gap}",
    "faults": "injected faults: {name: value} or {choice: [{...}, ...]} (default none)",
    "slide": "slide along a wide obstacle and keep inside the bounds, beyond the thesis "
    "(default true; false: the thesis's avoidance)",
    "avoidance": "the avoidance command: shared (default, every near obstacle's margin held) "
    "or thesis ((5.9) alone: braking away from the worst point p_n)",
}


def _check(params: Mapping[str, Any], where: Where) -> dict[str, Any]:
    P.check_keys(params, _PARAMS, where)
    out: dict[str, Any] = {
        "disturbance": "uniform",
        "follow": "path",
        "replan": True,
        "acceptance_radius": 1.0,
        "unplanned": "map",
        "slide": SLIDE_DEFAULT,
    }
    out.update(params)
    if "plant" in out and out["plant"] not in ("translational", "rigid"):
        where.key("plant").fail(f"expected translational or rigid, got {out['plant']!r}")
    if "preset" in out and out["preset"] not in QUAD_PRESETS:
        names = QUAD_PRESETS.names()
        where.key("preset").fail(
            f"unknown preset {out['preset']!r}{P.did_you_mean(str(out['preset']), names)}"
        )
    if out["disturbance"] not in ("uniform", "constant", "none"):
        where.key("disturbance").fail(
            f"expected uniform, constant or none, got {out['disturbance']!r}"
        )
    check_following(out, where)
    P.flag(out["slide"], where.key("slide"))
    if "avoidance" in out and out["avoidance"] not in ("shared", "thesis"):
        where.key("avoidance").fail(f"expected shared or thesis, got {out['avoidance']!r}")
    for key in ("duration", "acceptance_radius", "goal_tolerance"):
        if key in out:
            v = P.number(out[key], where.key(key))
            if v <= 0:
                where.key(key).fail(f"expected a positive number, got {v:g}")
            out[key] = v
    out["unplanned"] = check_unplanned(
        out["unplanned"], where.key("unplanned"), count=3, radius=0.2
    )
    if "faults" in out:
        plant = out.get("plant", "translational")
        check_faults(out["faults"], where.key("faults"), lambda f: _check_quad_faults(f, plant))
    return out


def _check_quad_faults(faults: FaultConfig, plant: str) -> None:
    """What a quad run spec rejects (``accel`` with the rigid body)."""
    replace(QuadRunSpec(), plant="rigid" if plant == "rigid" else "translational", faults=faults)


@dataclass(frozen=True, kw_only=True)
class QuadContext:
    """What a quad trial needs besides its parameters: the map, the run, the planner."""

    map: MapSpec
    run: QuadRunSpec
    planner: PlannerConfig | None


def _prepare(
    scenario: str, law: str, planner: str, params: Mapping[str, Any], where: Where
) -> QuadContext:
    try:
        spec = load_map(scenario)
    except NavstackError as err:
        where.key("scenarios").fail(str(err))
    if spec.dim not in get_robot("quad").dims:
        where.key("scenarios").fail(f"{scenario} is {spec.dim}-D; quad_mission needs 3-D")
    if law != QUAD_LAW:
        where.key("laws").fail(f"the quad-rotor has one law, {QUAD_LAW!r}; got {law!r}")
    run = QUAD_SCENARIOS.get(spec.name)().run if spec.name in QUAD_SCENARIOS else QuadRunSpec()
    keys = ("plant", "preset", "duration", "goal_tolerance")
    changes = {k: params[k] for k in keys if k in params}
    layer = str(params.get("layer", "shared"))
    if layer not in QUAD_LAYERS:
        where.key("layers").fail(
            unknown_name_message("quad avoidance layer", layer, QUAD_LAYERS.names())
        )
    run = replace(run, disturbance=params["disturbance"], layer=layer, **changes)
    avoidance = replace(run.avoidance, slide=bool(params["slide"]))
    if "avoidance" in params:
        avoidance = replace(avoidance, kind=params["avoidance"])
    run = replace(run, avoidance=avoidance)
    config: PlannerConfig | None = None
    if planner != NO_PLANNER:
        if run.target is not None:
            where.key("planners").fail(f"{spec.name} follows a moving target: use planner none")
        try:
            config = load_preset(planner)
        except NavstackError as err:
            where.key("planners").fail(str(err))
    return QuadContext(map=spec, run=run, planner=config)


def _fingerprint(context: QuadContext) -> object:
    run = asdict(context.run)
    if run.get("layer") == "shared":  # specs from before the layer field keep their hashes
        run.pop("layer")
    if not context.run.faults.as_dict():  # likewise specs from before the faults field
        run.pop("faults", None)
    avoidance = run.get("avoidance")
    if isinstance(avoidance, dict) and not avoidance.get("slide"):  # the slide off (default):
        for key in ("slide", "slide_speed", "slide_gain", "slide_memory"):  # as before it
            avoidance.pop(key, None)
    return {
        "map": map_fingerprint(context.map),
        "run": {k: (list(v) if isinstance(v, tuple) else v) for k, v in run.items()},
        "planner": planner_fingerprint(context.planner),
    }


def _sample(
    params: Mapping[str, Any], context: QuadContext, rng: np.random.Generator
) -> dict[str, Any]:
    out: dict[str, Any] = {
        "follow": params["follow"],
        "replan": params["replan"],
        "acceptance_radius": params["acceptance_radius"],
        "layer": context.run.layer,
    }
    if "faults" in params:
        out["dt"] = context.run.dt  # names the period fault in assumptions()
    u = params["unplanned"]
    if u == "map" or u == "none":
        out["unplanned"] = u
        out.update(moving_count(u, context.map))
        out.update(realised_faults(params, rng))
        return out
    spec = context.map
    static = World.from_map(spec, include_unplanned=False)
    if u.get("placement") == "on_plan":
        placed, out["plan_seed"] = _on_plan(u, context, static, rng)
    else:
        # the unicycle kind's placement works in any dimension (spheres here, circles there)
        placed = place_unplanned(u, spec, static, spec.start, spec.goal, rng)
    out["unplanned"] = placed
    out["min_gap"] = _min_gap(static, placed)
    out["robot_radius"] = spec.robot_radius
    out.update(moving_count(placed, spec))
    out.update(realised_faults(params, rng))  # drawn last: the other draws stay the same
    return out


def _on_plan(
    cfg: Mapping[str, Any], context: QuadContext, static: World, rng: np.random.Generator
) -> tuple[list[dict[str, Any]], int]:
    """Spheres on the trial's own plan: planned here over the static map with a seed drawn
    from the sample generator (the run plans with it, so it flies the same plan), placed by
    :func:`~navstack.experiments.kinds.base.place_on_plan`; returns them and the seed."""
    if context.planner is None:
        raise ValueError("unplanned placement on_plan needs a planner (not 'none')")
    plan_seed = int(rng.integers(0, 2**31 - 1))
    plan = plan_map(context.map, context.planner, seed=plan_seed)
    if plan.status is not PlanStatus.EXACT or plan.path is None:
        raise ValueError(f"no exact plan to place obstacles on (plan status {plan.status.value})")
    return place_on_plan(cfg, context.map, static, np.asarray(plan.path), rng), plan_seed


def _min_gap(static: World, placed: list[dict[str, Any]]) -> float:
    """Smallest surface-to-surface distance from a placed sphere to any other obstacle, m."""
    gap = math.inf
    for i, o in enumerate(placed):
        c = static.clearance(tuple(o["center"]))
        if c is not None:
            gap = min(gap, c.distance - o["radius"])
        for o2 in placed[i + 1 :]:
            gap = min(gap, math.dist(o["center"], o2["center"]) - o["radius"] - o2["radius"])
    return gap


def _run(realised: Mapping[str, Any], context: QuadContext, seeds: TrialSeeds) -> dict[str, Any]:
    from navstack.mission import run_mission
    from navstack.sequencing import SequencerConfig
    from navstack.sequencing.navigator import ReplanConfig

    spec = context.map
    u = realised["unplanned"]
    if u != "map":
        spheres = (
            ()
            if u == "none"
            else tuple(
                Sphere(id=o["id"], center=tuple(o["center"]), radius=float(o["radius"])) for o in u
            )
        )
        spec = replace(spec, unplanned=spheres, motion=placed_motion(u))
    faults = faults_from_mapping(realised.get("faults", {}))
    mission = run_mission(
        spec,
        replace(context.run, seed=seeds.sim, faults=faults),
        context.planner,
        use_planner=context.planner is not None,
        # an on_plan placement planned with its own seed: fly that plan
        planner_seed=int(realised.get("plan_seed", seeds.planner)),
        sequencer=SequencerConfig(
            follow=realised.get("follow", "waypoints"),
            acceptance_radius=float(realised["acceptance_radius"]),
        ),
        replan=ReplanConfig(enabled=bool(realised.get("replan", False))),
    )
    metrics = {**mission.metrics(), "layer": context.run.layer, **_met(spec, mission)}
    return {
        k: v for k, v in metrics.items() if isinstance(v, int | float | str | bool) or v is None
    }


def _met(spec: MapSpec, mission: Any) -> dict[str, int]:
    """``unplanned_met`` and ``unplanned_count`` for static unplanned spheres (see
    :func:`~navstack.reproduce.derived.obstacles_met`); empty without them or a run."""
    from navstack.reproduce.derived import obstacles_met

    spheres = [o for o in spec.unplanned if isinstance(o, Sphere)]
    if not spheres or mission.sim is None or spec.motion:
        return {}
    centers = np.array([o.center for o in spheres], dtype=float)
    radii = np.array([o.radius for o in spheres], dtype=float)
    met = obstacles_met(mission.sim.position, centers, radii, spec.robot_radius)
    return {"unplanned_met": met, "unplanned_count": len(spheres)}


def _assumptions(realised: Mapping[str, Any]) -> str:
    """Outside the assumptions when a random sphere is closer than ``spacing_factor * r`` (2r)
    to another obstacle, touching or overlapping it included
    (:class:`~navstack.robots.quad.assumptions.QuadAssumptions`, item 6).

    δ is always drawn within the preset's α and the limits are the thesis's, so the one
    assumption a trial can break is spacing. With the thesis's law (5.9) alone, which brakes
    away from the single worst point p_n, 2r was not enough: ``quad_field_1000`` had 7
    violations in 1,000 trials (worst -3.5 cm), each between a wall and a sphere 0.53-0.59 m
    apart. The multi-obstacle avoidance command (:func:`~navstack.robots.quad.laws.
    shared_avoidance_command`, the default) had none in the same trials (see the project's
    Monte Carlo README). The claim is measured, not assumed, so every trial is reported.
    """
    gap, r = realised.get("min_gap"), realised.get("robot_radius")
    out = []
    if (
        isinstance(gap, float)
        and isinstance(r, float)
        and math.isfinite(gap)
        and gap < QuadAssumptions().spacing_factor * r - 1e-9
    ):
        k = QuadAssumptions().spacing_factor
        out.append(f"obstacles {gap:.3f} m apart < {k:g}r = {k * r:g} m")
    faults = faults_from_mapping(realised.get("faults", {}))
    out += faults.reasons(float(realised.get("dt", 0.01)))
    out += moving_reason(realised)
    return "; ".join(out)


def quad_mission() -> TrialKind:
    """The quad-rotor on a 3-D map (see the module docstring)."""
    return TrialKind(
        name="quad_mission",
        params=_PARAMS,
        check=_check,
        prepare=_prepare,
        fingerprint=_fingerprint,
        sample=_sample,
        run=_run,
        assumptions=_assumptions,
    )
