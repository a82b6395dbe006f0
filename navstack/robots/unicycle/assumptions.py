"""What the unicycle's shared controller assumes, in one place, and a check of a run against it.

The safety claim (the robot centre never comes closer than ``r`` to an obstacle surface, less a 1 mm
numerical tolerance) is made by :mod:`navstack.robots.unicycle.guard` for every *detected convex
piece* under *bounded* disturbance and noise. The thesis states its own assumptions loosely (chapter
2: ``|δ_i| <= α`` in (2.15), exact or bounded-error closest points in section 2.2, a constant radius
r); the rest below come from what the guard's proof and the switch need. Each is a field of
:class:`UnicycleAssumptions` and a check in :func:`check_unicycle`, and the property tests
(``tests/robots/unicycle/test_safety_properties.py``) draw their maps and runs inside them.

1. **Disturbance within α** (thesis (2.15), ``|δ_i| <= α``): ``run.disturbance_bound <= α`` of
   the law (0.3, the controller's α of section 3.1, ten times the realised bound δ̄ = 0.03
   of the thesis's experiments, :data:`~navstack.sim.faults.THESIS_DISTURBANCE_BOUND`). The
   guard's bounds are built from the same number
   (:func:`~navstack.robots.unicycle.scenario.
   build_controller`), so the guard assumes exactly what the simulation draws. Measured
   against it (the Monte Carlo studies state their claim within δ̄ instead): drawn afresh
   each tick at 0.3 the robot stayed out (``liveness_disturbance*``), and *held* at ±0.3
   with the guard told 0.3 it stays out too (``held_alpha_*`` studies) since the guard
   relaxes its rate instead of giving up between two pieces (:mod:`~navstack.robots.
   unicycle.guard`; before that, 1 of 40 held trials with circles on the Bug Trap plan
   entered by 1.9 cm between a wall ahead and a circle behind). The entries of
   ``faults_held_unicycle`` (−8.5 mm) and ``bug_trap_stress`` (−6.2 cm) at "10 x" are a
   different case, outside this check: the guard is told δ̄ = 0.03 while 0.3 is realised.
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
   closing-speed extension (:mod:`navstack.robots.unicycle.closing`) is measured, not proven, and
   states its own limits (an obstacle closing faster than the robot can back away).
9. **Positive limits**: ``v_limit`` and ``omega_limit`` are positive (checked by the configs).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import shapely
from shapely.geometry import Point
from shapely.geometry import Polygon as ShapelyPolygon

from navstack.errors import ConfigError
from navstack.robots.checks import TOUCH, moving_obstacles
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import LAWS
from navstack.robots.unicycle.model import Disturbance
from navstack.robots.unicycle.scenario import RunSpec, thesis_disturbance
from navstack.world.convex import is_convex
from navstack.world.shapes import Box, Circle, Obstacle, Polygon
from navstack.world.spec import MapSpec

__all__ = [
    "UnicycleAssumptions",
    "check_unicycle",
    "surface_distance",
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


def _min_spacing(obstacles: Sequence[Obstacle], limit: float) -> tuple[float, str, str] | None:
    """The closest pair of surfaces apart by more than ``TOUCH`` but less than ``limit`` (m).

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
        if TOUCH < d < limit and (worst is None or d < worst[0]):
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
        :func:`~navstack.robots.unicycle.scenario.run_unicycle` draws
        (:func:`~navstack.robots.unicycle.scenario.thesis_disturbance` of the run's law and bound).
        The guard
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
    # relative slack: 0.1 * 0.35 is 0.034999999999999996, and 0.035 m is the stated 0.1 r
    if run.sensor_noise > a.noise_fraction * r * (1.0 + 1e-12):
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
    out += moving_obstacles(spec)  # the closing-speed extension is measured only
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
