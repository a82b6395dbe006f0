"""What one Monte Carlo trial is: the :class:`TrialKind` contract, and what every kind shares.

Contract of a kind (a :class:`TrialKind`, registered in
:data:`navstack.experiments.kinds.TRIAL_KINDS` through its robot's kind):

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
  assumptions, else a short reason (e.g. ``"disturbance bound 0.05 > δ̄ = 0.03 (0.167 α)"``); reports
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
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from navstack.experiments import params as P
from navstack.experiments.params import Where
from navstack.experiments.seeding import TrialSeeds
from navstack.planning.config import PlannerConfig
from navstack.sequencing.follower import FOLLOW_MODES
from navstack.world.fcl_world import World
from navstack.world.generate import SHAPES, CircleField, circle_field
from navstack.world.motion import ConstantVelocity, Motion
from navstack.world.shapes import Box, Circle, Obstacle, Polygon
from navstack.world.spec import MapSpec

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


_UNPLANNED_KEYS = ("placement", "count", "radius", "margin", "gap", "attempts", "speed", "heading")


_FIELD_KEYS = ("count", "radius", "gap", "margin", "attempts", "shapes")


def check_field(value: object, where: Where) -> dict[str, Any]:
    """The ``field`` parameter: random obstacles added to a 2-D map's static obstacles,
    ``{count, radius, gap, margin, attempts, shapes}`` (count and radius fixed or drawn; gap m
    between their bounding circles, to the bounds and to the map's obstacles; margin m beyond
    r from the start and the goal; shapes a list of circle, box, polygon, default circle)."""
    data = P.mapping(value, where)
    P.check_keys(data, _FIELD_KEYS, where)
    out: dict[str, Any] = {"gap": 0.6, "margin": 1.0, "attempts": 1000}
    out.update(data)
    if "count" not in out:
        where.key("count").fail("a field needs a count")
    out["count"] = P.check_number_param(out["count"], where.key("count"), minimum=0)
    lo, hi = P.number_range(out["count"])
    if lo != math.floor(lo) or hi != math.floor(hi):
        where.key("count").fail("expected whole numbers")
    out["radius"] = P.check_number_param(out.get("radius", 0.5), where.key("radius"), minimum=0)
    if P.number_range(out["radius"])[0] <= 0:
        where.key("radius").fail("expected radii > 0")
    out["gap"] = P.number(out["gap"], where.key("gap"), minimum=0.0)
    out["margin"] = P.number(out["margin"], where.key("margin"), minimum=0.0)
    out["attempts"] = P.whole(out["attempts"], where.key("attempts"), minimum=1)
    shapes = P.names(out.get("shapes", ["circle"]), where.key("shapes"))
    for k in shapes:
        if k not in SHAPES:
            hint = P.did_you_mean(k, SHAPES)
            where.key("shapes").fail(f"expected some of {', '.join(SHAPES)}, got {k!r}{hint}")
    if shapes != ("circle",):
        out["shapes"] = list(shapes)
    return out


def place_field(
    cfg: Mapping[str, Any],
    spec: MapSpec,
    static: World,
    start: tuple[float, ...],
    goal: tuple[float, ...],
    rng: np.random.Generator,
) -> list[list[float]]:
    """A random circle field (:func:`navstack.world.generate.circle_field`) drawn from the
    trial's ``rng``: the count, then per circle its radius and centres; kept ``r + margin``
    from the start and the goal and ``gap`` from the bounds and the map's obstacles. Returned
    as ``[x, y, radius]`` per circle and a map-file mapping per box or polygon, JSON-ready."""
    count = round(P.draw_number(cfg["count"], rng))
    field = CircleField(
        count=count,
        radius_max=P.number_range(cfg["radius"])[1],
        gap=float(cfg["gap"]),
        keep_clear=spec.robot_radius + float(cfg["margin"]),
        attempts=int(cfg["attempts"]),
        shapes=tuple(cfg.get("shapes", ("circle",))),
    )
    circles = circle_field(
        field,
        lambda g: P.draw_number(cfg["radius"], g),
        spec.bounds_low,
        spec.bounds_high,
        rng,
        clear_of=(start, goal),
        static=static if spec.obstacles else None,
    )
    out: list[Any] = []
    for o in circles:
        if isinstance(o, Circle):
            out.append([o.center[0], o.center[1], o.radius])
        else:
            out.append(_obstacle_document(o))
    return out


def _obstacle_document(o: Obstacle) -> dict[str, Any]:
    if isinstance(o, Box):
        return {"type": "box", "center": list(o.center), "size": list(o.size), "yaw": o.yaw}
    if isinstance(o, Polygon):
        return {"type": "polygon", "vertices": [list(v) for v in o.vertices]}
    raise TypeError(f"no field form for {type(o).__name__}")


def field_circles(field: object) -> tuple[Obstacle, ...]:
    """The obstacles of a realised ``field`` (see :func:`place_field`; none for no field)."""
    if not isinstance(field, list):
        return ()
    out: list[Obstacle] = []
    for k, o in enumerate(field):
        oid = f"field-{k}"
        if isinstance(o, dict) and o["type"] == "box":
            c, sz = o["center"], o["size"]
            out.append(
                Box(
                    id=oid,
                    center=(float(c[0]), float(c[1])),
                    size=(float(sz[0]), float(sz[1])),
                    yaw=float(o["yaw"]),
                )
            )
        elif isinstance(o, dict):
            out.append(
                Polygon(id=oid, vertices=tuple((float(x), float(y)) for x, y in o["vertices"]))
            )
        else:
            x, y, rad = o
            out.append(Circle(id=oid, center=(float(x), float(y)), radius=float(rad)))
    return tuple(out)


def check_following(params: Mapping[str, Any], where: Where) -> None:
    """The ``follow`` and ``replan`` parameters of a planned mission (both robots' kinds)."""
    P.flag(params["replan"], where.key("replan"))
    if params["follow"] not in FOLLOW_MODES:
        modes = " or ".join(FOLLOW_MODES)
        where.key("follow").fail(f"expected {modes}, got {params['follow']!r}")


def check_unplanned(
    value: object, where: Where, *, count: float = 5, radius: float = 0.6
) -> object:
    """The ``unplanned`` parameter: ``map``, ``none`` or a random placement (``count`` and
    ``radius`` are the placement's defaults)."""
    if isinstance(value, str):
        if value not in ("map", "none"):
            where.fail(f"expected map, none or a random placement, got {value!r}")
        return value
    data = P.mapping(value, where)
    if data.get("placement") == "on_plan":
        return _check_on_plan(data, where, count=count, radius=radius)
    P.check_keys(data, _UNPLANNED_KEYS, where)
    if data.get("placement") != "random":
        where.key("placement").fail(f"expected random or on_plan, got {data.get('placement')!r}")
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


_ON_PLAN_KEYS = ("placement", "count", "radius", "offset", "margin", "gap", "attempts")


def _check_on_plan(
    data: Mapping[str, Any], where: Where, *, count: float, radius: float
) -> dict[str, Any]:
    """An ``on_plan`` placement: ``count`` circles on the trial's own plan (see
    :func:`place_on_plan`), ``offset`` (m, fixed or drawn, signed) off its line."""
    P.check_keys(data, _ON_PLAN_KEYS, where)
    out: dict[str, Any] = {
        "placement": "on_plan",
        "offset": 0.0,
        "margin": 0.5,
        "gap": 0.1,
        "attempts": 2000,
    }
    out.update(data)
    out["count"] = P.check_number_param(out.get("count", count), where.key("count"), minimum=0)
    lo, hi = P.number_range(out["count"])
    if lo != math.floor(lo) or hi != math.floor(hi):
        where.key("count").fail("expected whole numbers")
    out["radius"] = P.check_number_param(out.get("radius", radius), where.key("radius"), minimum=0)
    if P.number_range(out["radius"])[0] <= 0:
        where.key("radius").fail("expected radii > 0")
    out["offset"] = P.check_number_param(out["offset"], where.key("offset"))
    out["margin"] = P.number(out["margin"], where.key("margin"), minimum=0.0)
    out["gap"] = P.number(out["gap"], where.key("gap"), minimum=0.0)
    out["attempts"] = P.whole(out["attempts"], where.key("attempts"), minimum=1)
    return out


def _normal_3d(u: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A unit vector normal to the unit vector ``u`` (shape (3,)), at an angle drawn uniformly
    about it."""
    other = np.array([0.0, 0.0, 1.0]) if abs(u[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    a = np.cross(u, other)
    a /= np.linalg.norm(a)
    b = np.cross(u, a)
    phi = float(rng.uniform(0.0, 2.0 * math.pi))
    return np.asarray(math.cos(phi) * a + math.sin(phi) * b, dtype=np.float64)


def place_on_plan(
    cfg: Mapping[str, Any],
    spec: MapSpec,
    static: World,
    path: np.ndarray,
    rng: np.random.Generator,
) -> list[dict[str, Any]]:
    """Circles (2-D) or spheres (3-D) placed on a plan, so the robot following it must meet them.

    Each centre is drawn at a uniform arc length along ``path`` and moved ``offset`` m (a
    draw of ``cfg["offset"]``, signed) off the plan's line: in 2-D to the left of the
    direction of travel, along the segment's normal; in 3-D along a unit vector normal to the
    segment at an angle drawn uniformly about it (one extra draw, after the offset). It must
    stay ``gap`` m clear of the static obstacles and of the ones placed before it, and more
    than ``r + margin`` from the plan's two ends (start and goal). With
    ``|offset| < radius + r`` the plan's line crosses the obstacle's avoidance region.

    Parameters
    ----------
    cfg : mapping
        The checked ``on_plan`` placement (count, radius, offset, margin, gap, attempts).
    spec : MapSpec
        The trial's map (its robot radius r).
    static : World
        The static obstacles.
    path : ndarray, shape (m, 2) or (m, 3)
        The plan's waypoints, m (m >= 2), in the map's dimension.
    rng : numpy.random.Generator
        The trial's sample generator.

    Returns
    -------
    list of dict
        ``{"id": "on-plan-k", "center": [x, y(, z)], "radius": rad}`` per obstacle.

    Raises
    ------
    ValueError
        When a circle cannot be placed in ``attempts`` draws, or the plan is a point.
    """
    dim = 3 if spec.dim == 3 else 2
    pts = np.asarray(path, dtype=float)[:, :dim]
    seg = np.diff(pts, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    total = float(cum[-1])
    if total <= 0.0:
        raise ValueError("the plan has no length to place obstacles on")
    start, goal = tuple(pts[0]), tuple(pts[-1])
    count = round(P.draw_number(cfg["count"], rng))
    r, margin, gap = spec.robot_radius, float(cfg["margin"]), float(cfg["gap"])
    placed: list[dict[str, Any]] = []
    for k in range(count):
        rad = P.draw_number(cfg["radius"], rng)
        for _ in range(int(cfg["attempts"])):
            s = float(rng.uniform(0.0, total))
            offset = P.draw_number(cfg["offset"], rng)
            i = min(int(np.searchsorted(cum, s, side="right")) - 1, len(lengths) - 1)
            if lengths[i] <= 0.0:
                continue
            u = seg[i] / lengths[i]
            normal = np.array([-u[1], u[0]]) if dim == 2 else _normal_3d(u, rng)
            c = pts[i] + (s - cum[i]) * u + offset * normal
            cc = tuple(float(x) for x in c)
            if (
                math.dist(cc, start) > rad + r + margin
                and math.dist(cc, goal) > rad + r + margin
                and all(math.dist(cc, o["center"]) > rad + o["radius"] + gap for o in placed)
                and static.is_valid(cc, rad + gap)
            ):
                placed.append({"id": f"on-plan-{k}", "center": list(cc), "radius": rad})
                break
        else:
            raise ValueError(
                f"could not place obstacle {k} (radius {rad:g} m) on the plan "
                f"in {cfg['attempts']} attempts"
            )
    return placed


def moving_count(unplanned: object, spec: MapSpec) -> dict[str, int]:
    """``{"moving": n}`` when ``n > 0`` of a trial's obstacles move (the map's own motions
    with ``unplanned: map``, else the placed obstacles with a velocity), else ``{}`` (realised
    parameters without moving obstacles stay as they were)."""
    n = len(spec.motion) if unplanned == "map" else len(placed_motion(unplanned))
    return {"moving": n} if n else {}


def place_unplanned(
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
                    placed[-1]["velocity"] = random_velocity(cfg, start, goal, len(c), rng)
                break
        else:
            raise ValueError(
                f"could not place unplanned obstacle {k} (radius {rad:g} m) "
                f"in {cfg['attempts']} attempts"
            )
    return placed


def random_velocity(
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


def planner_fingerprint(config: PlannerConfig | None) -> dict[str, Any] | None:
    """A planner preset as JSON-ready data for a spec hash, without ``adapt_margin`` (lowering
    the margin only changes a trial whose plan fails at the preset's margin: the committed
    studies had none, and keep their hashes), without empty ``params`` (a preset that sets
    no OMPL parameter keeps the hash it had before parameters existed) and without the default
    state space (likewise)."""
    if config is None:
        return None
    d = asdict(config)
    d.pop("adapt_margin", None)
    if not d.get("params"):
        d.pop("params", None)
    if d.get("state_space") == "real" and d.get("turning_radius") is None:
        d.pop("state_space", None)  # straight segments: the hash it had before curves existed
        d.pop("turning_radius", None)
    return d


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
