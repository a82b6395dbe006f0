"""What the unicycle's shared controller assumes, in one place, and a check of a run against it.

The safety claim (the robot centre never comes closer than ``r`` to an obstacle surface, less a
1 mm numerical tolerance) is made by :mod:`navstack.control.guard` for every *detected convex
piece* under *bounded* disturbance and noise. The thesis states its own assumptions loosely
(chapter 2: ``|δ_i| <= α`` in (2.15), exact or bounded-error closest points in section 2.2, a
constant radius r); the rest below come from what the guard's proof and the switch need. Each
is a field of :class:`UnicycleAssumptions` and a check in :func:`check_unicycle`, and the
property tests (``tests/test_safety_properties.py``) draw their maps and runs inside them.

1. **Disturbance within α** (thesis (2.15), ``|δ_i| <= α``): ``run.disturbance_bound <= α`` of
   the law. The guard's bounds are built from the same number (:func:`~navstack.scenario.
   build_controller`), so the guard assumes exactly what the simulation draws.
   **No lateral slip** (thesis section 2.1, the non-holonomic constraint ``ν_l = 0``; its
   sensor-noise runs of Fig 3.1 draw ``|δ_2| <= 0.03``, which this package realises as a real
   sideways velocity): the physical lateral disturbance δ̄_2 must not exceed
   ``max_lateral_slip``, 0 by default. The guard limits only the forward speed ν; abeam of an
   obstacle ν has no component along the normal, so a sideways slip can only be countered by
   turning first, and the robot drifts in meanwhile. Measured: with δ̄_2 = min(bound, 0.03)
   (the guard told ``bound``), 3,000 random examples (slip drawn per tick, ±bound per tick,
   or held in the body frame) found no entry, and 2,000 with δ̄_2 <= 0.06 none; with δ̄_2
   up to 0.3 m/s, 5,000 found 6, all under a constant push with δ̄_2 >= 0.105 m/s
   (``tests/regressions/lateral_slip.yaml``: 0.25 m/s entered by 66 mm). But a slip of
   0.03 m/s that keeps pushing toward the nearest surface (the adversarial ``toward``
   realisation, or a robot on a slope beside a wall) entered by 2.3 cm: the guard stopped the
   robot beside the wall in tracking mode and it slid in
   (``tests/regressions/lateral_slip_toward.yaml``). So the worst-case claim assumes no slip;
   the random-slip results are robustness, not part of it. (The default was 0.03 m/s before
   this counterexample; reports made earlier count the sensor-noise law's trials within.)
2. **Sensor noise within the guard's bound, and small against r** (section 2.2 assumes exact
   closest points; the guard allows an error η): ``sensor_noise <= noise_fraction * r``.
3. **Sensor range covers one tick of motion and the hysteresis band** ("stopping distance"):
   a kinematic unicycle stops within one tick, so every piece the robot can reach before the
   next reading must already be detected, and the switch must see every piece within
   ``r + hysteresis`` to hand back to tracking safely:
   ``range >= r + hysteresis + η + (v_limit + δ̄_1 + δ̄_2) dt``.
4. **Control period** (the guard's rate γ = min(1, κ dt) and the arc bound are per tick):
   ``dt <= max_dt`` and ``dt <= 1/κ``.
5. **Convex obstacles** (the guard's tangent-plane bound holds for convex pieces): circles,
   boxes, and polygons that are convex. The world splits non-convex polygons into convex
   pieces, but the pockets between those pieces behave like closely spaced obstacles, which
   item 6 excludes; a non-convex polygon is therefore reported.
6. **Spacing between obstacle surfaces**: two obstacles either touch or overlap (they form
   one wall, like the Bug Trap's boxes) or their surfaces are at least ``spacing_factor * r``
   apart. This is a sufficient condition, not a proven necessary one: the guard has no
   admissible speed only when pieces on opposite sides of the robot (one ahead, one behind,
   or a sideways push between two abeam) are both within a few ``δ̄/κ`` of the region,
   which a gap of 2 r rules out for every pose the switch can reach. Relaxed to any gap,
   1500 random examples found no entry.
7. **Start and goal clearance**: the start at least ``r + start_margin`` from every surface
   (at exactly ``r`` the barrier leaves no room for the disturbance on the first tick), the
   goal at least ``r + hysteresis`` (a goal in the band keeps the robot pressed against it).
8. **Static obstacles** (the thesis's setting): a map whose obstacles move is reported. The
   closing-speed extension (:mod:`navstack.control.closing`) is measured, not proven, and
   states its own limits (an obstacle closing faster than the robot can back away).
9. **Positive limits**: ``v_limit`` and ``omega_limit`` are positive (checked by the configs).

The quad-rotor (chapter 5, translational model (4.1); :class:`QuadAssumptions`,
:func:`check_quad`, property tests in ``tests/test_quad_safety_properties.py``). The claim is
the same (the robot centre keeps ``r`` from every surface, less 1 mm), made by the switch
(5.2) with its discrete-time look-ahead and the avoidance law
(:mod:`navstack.control.quad_shared`, :mod:`navstack.control.quad_laws`):

1. **Disturbance within α** (4.1): ``|δ_i| <= α_i`` on every axis, whatever its realisation
   (uniform, held constant at a corner, adversarial); the controller is built from the same α.
2. **Acceleration conditions of chapter 5**: ``||U_k,max|| > α_max`` in every direction, i.e.
   ``min_i u_i,max > α_max`` (section 5.4.1: braking beats the disturbance); and for tracking
   ``u_i,max > 2 (r̈_i,max + α_i)`` on every axis (section 5.4.2.4; ``r̈_max`` is the moving
   target's acceleration, 0 for a static goal or waypoints).
3. **Bounded speed and a sensor that sees the stopping distance**: a velocity cut-off
   ``v_max`` (section 6.1) bounds the speed by ``V = ||v_max||``; a sensor must see every
   surface within ``r + exit_margin + V²/(2 (min_i u_i,max - α_max)) + V · exit_horizon``
   (the braking distance at the top speed plus the look-ahead of the exit test, what
   :meth:`~navstack.control.quad_shared.QuadSharedController.sensing_ball` asks for). The
   simulation's FCL query has no range limit; a ``sensor_range`` passed to
   :func:`check_quad` is checked against this.
4. **Control period**: ``dt <= max_dt``, and the entry margin of the look-ahead switch covers
   one tick of disturbance: ``entry_margin >= α_max dt²/2 + V α_max dt / (min_i u_i,max -
   α_max)`` (the position error and the change of the braking distance the disturbance can
   cause within one tick). The ``literal`` switch (the thesis's rule sampled) has no such
   margin and is outside the claim.
5. **Obstacles**: static spheres and boxes (convex), sensed exactly.
6. **Spacing between obstacle surfaces**: at least ``spacing_factor * r`` apart. Obstacles that
   touch or overlap form one non-convex wall with a crease, and are outside the claim (unlike
   the unicycle's, whose guard bounds every piece at once): the proof is for convex obstacles,
   and in a crease the braking directions of the two surfaces conflict. The property tests
   found one entry there (below). With the thesis's law (5.9) alone (``avoidance.kind =
   "thesis"``) even 2 r was not enough (the quad-field study: 7 violations in 1,000 trials
   between a wall and a sphere 0.53-0.59 m apart, r = 0.25 m): (5.9) is proven for one
   obstacle. The multi-obstacle law (``"shared"``, the default) had none in the same 1,000
   trials.
7. **Start and goal**: the start at rest at least ``r + start_margin`` from every surface; a
   static goal at least ``r + exit_margin`` (a goal inside the band keeps the robot pressed
   against the region).
8. **Plant**: the translational model. The rigid body in the loop relies on the measured
   entry latency (``QuadPreset.rigid_latency``), not on a proof: a smaller latency is outside.
9. **Avoidance law**: ``"shared"`` with ``hold_pn`` (the default). The thesis's law (5.9)
   alone is outside the claim even with one obstacle: its argument holds ``||U_n,max||``
   constant while braking, but with a box of limits it depends on the direction to p_n, which
   turns as the robot moves, and the margin of (5.2) can then fall at a rate first order in
   that turn (:mod:`~navstack.control.quad_laws`; regression
   ``tests/regressions/quad_toward_single_sphere_thesis.yaml``, which still enters).

Measured inside these assumptions: 4,555 random examples (2,961 thesis_sim, 1,594 qdrone;
2,157 with two or more obstacles) found one entry, a Q-Drone under the adversarial
``toward`` disturbance (every component of ``-δ`` at its bound toward the nearest surface),
1.8 cm deep; shrunk, a sphere and a box that overlap (one wall with a concave crease) at
dt = 10 ms, 1.3 cm (``tests/regressions/quad_toward_squeeze.yaml``, a strict expected
failure at first). Each obstacle alone is safe; it was made outside item 6. (With the fix
below it no longer enters, +8.6 mm; the rule is kept until a campaign with touching obstacles
says otherwise.) A second campaign inside
the assumptions as they now stand, 7,555 examples (4,921 thesis_sim, 2,634 qdrone; 2,325
with two or more obstacles; the shrinking of its one failure included), found one entry that
no stated assumption covered: thesis_sim, a single sphere beside the start-goal line, found
under the ``along`` push (2.3 cm) and shrunk to the ``toward`` push, dt = 10 ms, 1.2 cm deep
(5 ms: 1.0 cm; 20 ms and a uniform δ: none); ``tests/regressions/
quad_toward_single_sphere.yaml``. Traced: the switch entered avoidance with the margin at
+2 cm, and (5.9) then lost it at 4 cm/s, all of it through the change of ``||U_n,max||``
with the turning direction to p_n. Fixed in the controller (item 9): with p_n's own margin
held it keeps +4 mm (dt 5 ms: +4.7 mm; 20 ms: +5.0 cm).
A third campaign with that fix (the final law), 12,000 examples (7,575 thesis_sim, 4,425
qdrone; 3,602 with two or more obstacles; 1,483 under the ``toward`` push and 1,451 under
``along``; dt 5, 10 and 20 ms), found no entry: worst min clearance - r = +4.6 mm
(``toward``), 28 examples within 2 cm of the region and 5,205 within 10 cm.
Gaps below 2r: 211 ``quad_field_tight`` trials (gaps from 0.10 m) with the multi-obstacle
command had no entry, too few to relax item 6.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import fcl
import numpy as np
import shapely
from shapely.geometry import Point
from shapely.geometry import Polygon as ShapelyPolygon

from navstack.control.guard import GuardConfig
from navstack.control.laws import LAWS
from navstack.control.quad_laws import CircleTarget
from navstack.errors import ConfigError
from navstack.quad_scenario import QUAD_PRESETS, QuadRunSpec
from navstack.robots.unicycle import Disturbance
from navstack.scenario import RunSpec, thesis_disturbance
from navstack.world.convex import is_convex
from navstack.world.fcl_world import signed_distance
from navstack.world.shapes import Box, Circle, Obstacle, Polygon, Sphere
from navstack.world.spec import MapSpec

__all__ = [
    "QuadAssumptions",
    "UnicycleAssumptions",
    "check_quad",
    "check_unicycle",
    "quad_sensing_range",
    "surface_distance",
    "surface_distance_3d",
]


@dataclass(frozen=True, kw_only=True)
class UnicycleAssumptions:
    """The numbers behind the unicycle controller's safety claim (see the module docstring).

    Attributes
    ----------
    alpha : float or None
        Disturbance bound α of (2.15), m/s and rad/s; ``None`` takes the law's own α.
    noise_fraction : float
        Largest sensor-noise bound as a fraction of r.
    max_dt : float
        Longest control period, s.
    spacing_factor : float
        Smallest gap between two obstacle surfaces that do not touch, in units of r.
    start_margin : float
        Clearance beyond r the start needs, m.
    max_lateral_slip : float
        Largest physical lateral disturbance δ̄_2, m/s (0: the proof's no-slip constraint; a
        slip toward a surface enters, item 1 of the module docstring).
    """

    alpha: float | None = None
    noise_fraction: float = 0.1
    max_dt: float = 0.05
    spacing_factor: float = 2.0
    start_margin: float = 0.02
    max_lateral_slip: float = 0.0

    def __post_init__(self) -> None:
        for n in ("noise_fraction", "max_dt", "spacing_factor", "start_margin", "max_lateral_slip"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"assumption {n} must be a finite number >= 0, got {v}")
        if self.alpha is not None and not (math.isfinite(self.alpha) and self.alpha >= 0):
            raise ConfigError(f"assumption alpha must be a finite number >= 0, got {self.alpha}")


def _geometry(ob: Obstacle) -> tuple[shapely.Geometry, float]:
    """A shapely geometry and an extra radius whose buffer is the obstacle (2-D)."""
    if isinstance(ob, Circle):
        return Point(ob.center[0], ob.center[1]), ob.radius
    if isinstance(ob, Box):
        return ShapelyPolygon([tuple(c) for c in ob.corners_2d().tolist()]), 0.0
    if isinstance(ob, Polygon):
        return ShapelyPolygon(ob.vertices), 0.0
    raise ConfigError(f"obstacle {ob.id!r}: the unicycle needs 2-D obstacles")


def surface_distance(a: Obstacle, b: Obstacle) -> float:
    """Distance between the surfaces of two 2-D obstacles, m (``<= 0`` when they overlap)."""
    ga, ra = _geometry(a)
    gb, rb = _geometry(b)
    if ra > 0 and rb == 0 and gb.covers(ga):  # a circle whose centre is inside b
        return -ra
    if rb > 0 and ra == 0 and ga.covers(gb):
        return -rb
    return float(ga.distance(gb)) - ra - rb


def _moving(spec: MapSpec) -> list[str]:
    """The static-obstacle assumption of both robots, as a line naming the movers (or none)."""
    if not spec.motion:
        return []
    movers = ", ".join(sorted(spec.motion))
    return [
        f"static obstacles: {len(spec.motion)} obstacle(s) move ({movers});"
        " the proof covers static obstacles"
    ]


_TOUCH = 1e-9
"""Surfaces closer than this, m, touch (or overlap): they form one wall."""


def _min_spacing(obstacles: Sequence[Obstacle], limit: float) -> tuple[float, str, str] | None:
    """The closest pair of surfaces apart by more than ``_TOUCH`` but less than ``limit`` (m).

    An STR-tree of the obstacles' envelopes grown by ``limit`` keeps this near-linear for
    10,000 obstacles.
    """
    if len(obstacles) < 2:
        return None
    geoms = []
    for ob in obstacles:
        g, rad = _geometry(ob)
        geoms.append(g.buffer(rad + limit / 2.0, quad_segs=2).envelope)
    tree = shapely.STRtree(geoms)
    worst: tuple[float, str, str] | None = None
    pairs = tree.query(geoms, predicate="intersects")
    for i, j in zip(pairs[0].tolist(), pairs[1].tolist(), strict=True):
        if j <= i:
            continue
        d = surface_distance(obstacles[i], obstacles[j])
        if _TOUCH < d < limit and (worst is None or d < worst[0]):
            worst = (d, obstacles[i].id, obstacles[j].id)
    return worst


def _clearance(p: Sequence[float], obstacles: Sequence[Obstacle]) -> tuple[float, str]:
    """Distance from point ``p`` to the nearest surface and its obstacle id."""
    best = (math.inf, "")
    pt = Point(p[0], p[1])
    for ob in obstacles:
        g, rad = _geometry(ob)
        d = float(g.distance(pt)) - rad if rad > 0 else float(g.exterior.distance(pt))
        if rad == 0 and g.covers(pt):
            d = -d
        if d < best[0]:
            best = (d, ob.id)
    return best


def check_unicycle(
    spec: MapSpec,
    run: RunSpec,
    assumptions: UnicycleAssumptions | None = None,
    disturbance: Disturbance | None = None,
) -> list[str]:
    """The assumptions of the module docstring that ``spec`` and ``run`` violate.

    Parameters
    ----------
    spec : MapSpec
        A 2-D map (static and unplanned obstacles both count).
    run : RunSpec
        The run settings (law, disturbance, sensor, dt).
    assumptions : UnicycleAssumptions, optional
        The thresholds; the defaults above if omitted.
    disturbance : Disturbance, optional
        The disturbance the robot really gets; by default the one
        :func:`~navstack.scenario.run_unicycle` draws
        (:func:`~navstack.scenario.thesis_disturbance` of the run's law and bound). The guard
        assumes the thesis bounds either way.

    Returns
    -------
    list of str
        One line per violated assumption, naming it and the numbers; empty when the run is
        inside what the controller's safety claim covers.
    """
    a = assumptions or UnicycleAssumptions()
    out: list[str] = []
    if spec.dim != 2:
        return [f"dimension: the unicycle needs a 2-D map, got {spec.dim}-D"]
    r = spec.robot_radius
    law = LAWS.get(run.law)()
    alpha = a.alpha if a.alpha is not None else float(getattr(law, "gains").alpha)  # noqa: B009
    dt = run.sim.dt
    if run.disturbance_bound > alpha:
        out.append(f"disturbance: |δ| <= α needs {run.disturbance_bound:g} <= {alpha:g}")
    if run.sensor_noise > a.noise_fraction * r:
        out.append(
            f"sensor noise: {run.sensor_noise:g} m exceeds {a.noise_fraction:g} r ="
            f" {a.noise_fraction * r:g} m"
        )
    dist = disturbance or thesis_disturbance(run.law, run.disturbance_bound)
    guard_bounds = thesis_disturbance(run.law, run.disturbance_bound)
    if any(x > g for x, g in zip(dist.bounds, guard_bounds.bounds, strict=True)):
        out.append("disturbance: the realised bounds exceed those the guard assumes")
    if dist.lateral > a.max_lateral_slip:
        out.append(
            f"lateral slip: δ̄_2 = {dist.lateral:g} m/s exceeds {a.max_lateral_slip:g} m/s"
            " (the guard sets only ν and cannot counter a sideways push abeam)"
        )
    lateral = guard_bounds.lateral
    need = r + run.hysteresis + run.sensor_noise
    need += (run.robot.v_limit + run.disturbance_bound + lateral) * dt
    if run.sensor_range < need:
        out.append(
            f"sensor range: {run.sensor_range:g} m is below r + hysteresis + η + one tick"
            f" of motion = {need:.4g} m"
        )
    kappa = GuardConfig().rate
    if dt > a.max_dt or dt > 1.0 / kappa:
        out.append(f"control period: dt = {dt:g} s exceeds {min(a.max_dt, 1.0 / kappa):g} s")
    if not run.guard:
        out.append("guard: the safety guard is switched off")
    out += _moving(spec)  # the closing-speed extension is measured only
    out += run.faults.reasons(dt)  # an injected fault breaks an assumption by design
    obstacles = spec.all_obstacles
    for ob in obstacles:
        if isinstance(ob, Polygon):
            ring = [(float(x), float(y)) for x, y in ob.vertices]
            area = sum(
                x0 * y1 - x1 * y0
                for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1], strict=True)
            )
            if not is_convex(ring if area > 0 else ring[::-1], tol=1e-9):
                out.append(f"convexity: polygon {ob.id!r} is not convex")
    close = _min_spacing(obstacles, a.spacing_factor * r)
    if close is not None:
        d, i, j = close
        out.append(
            f"spacing: obstacles {i!r} and {j!r} are {d:.4g} m apart, neither touching nor"
            f" {a.spacing_factor:g} r = {a.spacing_factor * r:g} m apart"
        )
    if obstacles:
        d0, id0 = _clearance(spec.start, obstacles)
        if d0 < r + a.start_margin:
            out.append(f"start clearance: {d0:.4g} m from {id0!r}, below r + {a.start_margin:g} m")
        dg, idg = _clearance(spec.goal, obstacles)
        if dg < r + run.hysteresis:
            out.append(f"goal clearance: {dg:.4g} m from {idg!r}, below r + hysteresis")
    return out


# ---------------------------------------------------------------------------------------------
# The quad-rotor
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class QuadAssumptions:
    """The numbers behind the quad-rotor controller's safety claim (module docstring, second
    list).

    Attributes
    ----------
    max_dt : float
        Longest control period, s.
    spacing_factor : float
        Smallest gap between two obstacle surfaces that do not touch, in units of r.
    start_margin : float
        Clearance beyond r the start (at rest) needs, m.
    allow_touching : bool
        Let obstacles that touch or overlap pass item 6 (False, the claim: they form a wall
        with a crease). True measures whether that rule is still needed: the property tests'
        campaign switch ``NAVSTACK_QUAD_TOUCHING=1``.
    """

    max_dt: float = 0.02
    spacing_factor: float = 2.0
    start_margin: float = 0.02
    allow_touching: bool = False

    def __post_init__(self) -> None:
        for n in ("max_dt", "spacing_factor", "start_margin"):
            v = getattr(self, n)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"assumption {n} must be a finite number >= 0, got {v}")


def _fcl_object(ob: Obstacle) -> fcl.CollisionObject:
    if isinstance(ob, Sphere):
        return fcl.CollisionObject(
            fcl.Sphere(ob.radius), fcl.Transform(np.asarray(ob.center, dtype=float))
        )
    if isinstance(ob, Box) and ob.dim == 3:
        return fcl.CollisionObject(
            fcl.Box(*ob.size), fcl.Transform(ob.rotation(), np.asarray(ob.center, dtype=float))
        )
    raise ConfigError(f"obstacle {ob.id!r}: the quad-rotor needs 3-D spheres or boxes")


def surface_distance_3d(a: Obstacle, b: Obstacle) -> float:
    """Distance between the surfaces of two 3-D obstacles (spheres, boxes), m; 0 when they
    touch or overlap (FCL)."""
    if isinstance(a, Sphere) and isinstance(b, Sphere):
        return max(math.dist(a.center, b.center) - a.radius - b.radius, 0.0)
    oa, ob_ = _fcl_object(a), _fcl_object(b)
    if fcl.collide(oa, ob_, fcl.CollisionRequest(), fcl.CollisionResult()) > 0:
        return 0.0
    return max(float(fcl.distance(oa, ob_, fcl.DistanceRequest(), fcl.DistanceResult())), 0.0)


def quad_sensing_range(spec: MapSpec, run: QuadRunSpec) -> float:
    """Range a quad-rotor's sensor needs (assumption 3), m (inf without a velocity cut-off)."""
    m = run.model
    if m.v_max is None:
        return math.inf
    speed = math.sqrt(sum(x * x for x in m.v_max))
    decel = min(m.u_max) - m.alpha_max
    if decel <= 0:
        return math.inf
    sw = run.switch_config
    brake = speed * speed / (2 * decel)
    return spec.robot_radius + sw.exit_margin + brake + speed * sw.exit_horizon


def check_quad(
    spec: MapSpec,
    run: QuadRunSpec,
    assumptions: QuadAssumptions | None = None,
    *,
    disturbance: tuple[float, float, float] | None = None,
    sensor_range: float | None = None,
) -> list[str]:
    """The quad-rotor assumptions (module docstring, second list) that ``spec`` and ``run``
    violate.

    Parameters
    ----------
    spec : MapSpec
        A 3-D map (static and unplanned obstacles both count).
    run : QuadRunSpec
        Preset (limits and α), plant, dt, switch, avoidance law, target.
    assumptions : QuadAssumptions, optional
        The thresholds; the defaults if omitted.
    disturbance : tuple of 3 float, optional
        Per-axis bound of the δ the robot really gets, m/s²; by default the preset's α (what
        :func:`~navstack.quad_scenario.run_quad` draws), zero for ``disturbance="none"``.
    sensor_range : float, optional
        Range of a real sensor, m; None: the simulation's FCL query (no limit).

    Returns
    -------
    list of str
        One line per violated assumption; empty when the run is inside the claim.
    """
    a = assumptions or QuadAssumptions()
    if spec.dim != 3:
        return [f"dimension: the quad-rotor needs a 3-D map, got {spec.dim}-D"]
    out: list[str] = []
    m = run.model
    r = spec.robot_radius
    alpha = np.asarray(m.alpha, dtype=float)
    u_max = np.asarray(m.u_max, dtype=float)
    if disturbance is None:
        disturbance = (0.0, 0.0, 0.0) if run.disturbance == "none" else m.alpha
    if any(d > al + 1e-12 for d, al in zip(disturbance, m.alpha, strict=True)):
        out.append(f"disturbance: |δ_i| <= α_i needs {tuple(disturbance)} <= {m.alpha}")
    decel = float(np.min(u_max)) - m.alpha_max
    if decel <= 0:
        out.append(
            f"avoidance acceleration: ||U_n,max|| > α_max needs min u_max = {np.min(u_max):g}"
            f" > {m.alpha_max:.4g} m/s² (section 5.4.1)"
        )
    acc = np.zeros(3)
    if isinstance(run.target, CircleTarget):
        acc[:2] = run.target.max_acceleration
    for i, axis in enumerate("xyz"):
        if u_max[i] <= 2 * (acc[i] + alpha[i]):
            out.append(
                f"tracking acceleration: u_{axis},max = {u_max[i]:g} must exceed 2(r̈_max +"
                f" α_{axis}) = {2 * (acc[i] + alpha[i]):.4g} m/s² (section 5.4.2.4)"
            )
    need = quad_sensing_range(spec, run)
    if sensor_range is not None and sensor_range < need:
        out.append(
            f"sensor range: {sensor_range:g} m is below the stopping distance at top speed plus"
            f" the exit look-ahead, {need:.4g} m"
        )
    if m.v_max is None and sensor_range is not None:
        out.append("speed: no velocity cut-off, so no range covers the stopping distance")
    sw = run.switch_config
    dt = run.dt
    if dt > a.max_dt:
        out.append(f"control period: dt = {dt:g} s exceeds {a.max_dt:g} s")
    if sw.kind != "lookahead":
        out.append(f"switch: {sw.kind!r} has no discrete-time margin (use 'lookahead')")
    if m.v_max is not None and decel > 0:
        speed = math.sqrt(sum(x * x for x in m.v_max))
        tick = m.alpha_max * dt * dt / 2 + speed * m.alpha_max * dt / decel
        if sw.entry_margin < tick:
            out.append(
                f"entry margin: {sw.entry_margin:g} m is below one tick of disturbance,"
                f" {tick:.4g} m"
            )
    if run.plant == "rigid":
        need_lat = QUAD_PRESETS.get(run.preset)().rigid_latency
        if sw.latency < need_lat:
            out.append(f"latency: {sw.latency:g} s is below the rigid body's {need_lat:g} s")
    out += run.faults.reasons(run.dt)  # an injected fault breaks an assumption by design
    obstacles = spec.all_obstacles
    for ob in obstacles:
        if not (isinstance(ob, Sphere) or (isinstance(ob, Box) and ob.dim == 3)):
            out.append(f"obstacles: {ob.id!r} is not a 3-D sphere or box")
            return out
    out += _moving(spec)  # item 5; the relative-velocity switch is measured, not proven
    if run.avoidance.kind == "thesis":
        out.append(
            "avoidance: the thesis law (5.9) alone is outside the claim (its proof holds"
            " ||U_n,max|| constant, but the box of limits turns it with the direction to p_n,"
            " and it is for one obstacle)"
        )
    elif not run.avoidance.hold_pn:
        out.append(
            "avoidance: hold_pn is off: without p_n's own barrier row the margin of (5.2)"
            " can fall while braking"
        )
    limit = a.spacing_factor * r
    worst: tuple[float, str, str] | None = None
    for i, ob in enumerate(obstacles):
        for ob2 in obstacles[i + 1 :]:
            d = surface_distance_3d(ob, ob2)
            if a.allow_touching and d <= _TOUCH:
                continue
            if d < limit and (worst is None or d < worst[0]):
                worst = (d, ob.id, ob2.id)
    if worst is not None:
        d, i_, j_ = worst
        if d <= _TOUCH:
            out.append(
                f"spacing: obstacles {i_!r} and {j_!r} touch or overlap (a non-convex wall"
                " with a crease; the quad-rotor's claim covers convex obstacles apart)"
            )
        else:
            out.append(
                f"spacing: obstacles {i_!r} and {j_!r} are {d:.4g} m apart, below"
                f" {a.spacing_factor:g} r = {limit:g} m"
            )
    if obstacles:
        d0, id0 = min((signed_distance(ob, spec.start)[0], ob.id) for ob in obstacles)
        if d0 < r + a.start_margin:
            out.append(f"start clearance: {d0:.4g} m from {id0!r}, below r + {a.start_margin:g} m")
        if run.target is None:
            dg, idg = min((signed_distance(ob, spec.goal)[0], ob.id) for ob in obstacles)
            if dg < r + sw.exit_margin:
                out.append(f"goal clearance: {dg:.4g} m from {idg!r}, below r + exit margin")
    return out
