"""What the quad-rotor's shared controller assumes, in one place, and a check of a run against it.

The quad-rotor (chapter 5, translational model (4.1); :class:`QuadAssumptions`, :func:`check_quad`,
property tests in ``tests/robots/quad/test_quad_safety_properties.py``). The claim is the same (the
robot centre keeps ``r`` from every surface, less 1 mm), made by the switch (5.2) with its
discrete-time look-ahead and the avoidance law (:mod:`navstack.robots.quad.shared`,
:mod:`navstack.robots.quad.laws`):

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
   :meth:`~navstack.robots.quad.shared.QuadSharedController.sensing_ball` asks for). The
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
   that turn (:mod:`~navstack.robots.quad.laws`; regression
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
from dataclasses import dataclass

import fcl
import numpy as np

from navstack.errors import ConfigError
from navstack.robots.checks import TOUCH, moving_obstacles
from navstack.robots.quad.laws import CircleTarget
from navstack.robots.quad.scenario import QUAD_PRESETS, QuadRunSpec
from navstack.robots.quad.targets import TakeoffCircle
from navstack.world.fcl_world import signed_distance
from navstack.world.shapes import Box, Obstacle, Sphere
from navstack.world.spec import MapSpec

__all__ = ["QuadAssumptions", "check_quad", "quad_sensing_range", "surface_distance_3d"]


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
        campaign switch ``NAVSTACK_QUADTOUCHING=1``.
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
        :func:`~navstack.robots.quad.scenario.run_quad` draws), zero for ``disturbance="none"``.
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
    if isinstance(run.target, CircleTarget | TakeoffCircle):
        acc[:2] = run.target.max_acceleration
    if isinstance(run.target, TakeoffCircle):
        acc[2] = run.target.climb_peak_acceleration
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
    out += moving_obstacles(spec)  # item 5; the relative-velocity switch is measured, not proven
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
            if a.allow_touching and d <= TOUCH:
                continue
            if d < limit and (worst is None or d < worst[0]):
                worst = (d, ob.id, ob2.id)
    if worst is not None:
        d, i_, j_ = worst
        if d <= TOUCH:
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
