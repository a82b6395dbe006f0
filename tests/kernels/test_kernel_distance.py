"""The compiled distance kernels against FCL (the world of record) and the analytic
``signed_distance``, on seeded random cases of every piece kind."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from navstack.kernels.batch import piece_distance
from navstack.kernels.pieces import BOX_2D, BOX_3D, CIRCLE_2D, RING_2D, SPHERE_3D
from navstack.world import Box, Circle, Obstacle, Polygon, Sphere, World, signed_distance

TOL = 1e-9
"""Agreement asked of the kernel, m (distance and nearest point)."""

FCL_MARGIN = 2e-3
"""Points this close to a surface are left to the inside tests: FCL's point query is a 1 mm
sphere, which overlaps the surface there, and the world then takes the analytic value."""


def _kernel(w: World, row: int, p: np.ndarray) -> tuple[float, np.ndarray]:
    q = np.zeros(3)
    q[: len(p)] = p
    tb = w._table
    d, x, y, z = piece_distance(q, row, tb.kind, tb.param, tb.ring, tb.verts, tb.offset)
    return d, np.array((x, y, z))[: w.dim]


def _random_obstacle(rng: np.random.Generator, kind: int, k: int) -> Obstacle:
    c2 = tuple(float(x) for x in rng.uniform(-5.0, 5.0, 2))
    c3 = tuple(float(x) for x in rng.uniform(-5.0, 5.0, 3))
    if kind == CIRCLE_2D:
        return Circle(id=f"c{k}", center=c2, radius=float(rng.uniform(0.05, 3.0)))
    if kind == BOX_2D:
        size = tuple(float(x) for x in rng.uniform(0.05, 4.0, 2))
        return Box(id=f"b{k}", center=c2, size=size, yaw=float(rng.uniform(-math.pi, math.pi)))
    if kind == SPHERE_3D:
        return Sphere(id=f"s{k}", center=c3, radius=float(rng.uniform(0.05, 3.0)))
    if kind == BOX_3D:
        size = tuple(float(x) for x in rng.uniform(0.05, 4.0, 3))
        yaw, pitch, roll = (float(x) for x in rng.uniform(-math.pi, math.pi, 3))
        return Box(id=f"B{k}", center=c3, size=size, yaw=yaw, pitch=pitch, roll=roll)
    return _random_polygon(rng, k)


def _random_polygon(rng: np.random.Generator, k: int) -> Polygon:
    """A simple star-shaped polygon (mostly non-convex) of 3-12 vertices about a random centre."""
    while True:
        n = int(rng.integers(3, 13))
        ang = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
        rad = rng.uniform(0.3, 3.0, n)
        c = rng.uniform(-3.0, 3.0, 2)
        verts = tuple(
            (float(c[0] + r * math.cos(a)), float(c[1] + r * math.sin(a)))
            for a, r in zip(ang, rad, strict=True)
        )
        poly = shapely.Polygon(verts)
        if (
            poly.is_valid
            and poly.area > 0.05
            and min(np.diff(np.append(ang, ang[0] + 2 * math.pi))) > 0.05
        ):
            return Polygon(id=f"p{k}", vertices=verts)


DIM = {CIRCLE_2D: 2, BOX_2D: 2, RING_2D: 2, SPHERE_3D: 3, BOX_3D: 3}
CASES = {CIRCLE_2D: 3000, BOX_2D: 3000, RING_2D: 3000, SPHERE_3D: 3000, BOX_3D: 3000}
SHAPES_PER_KIND = 150


@pytest.mark.parametrize("kind", sorted(DIM), ids=lambda k: str(k))
def test_kernel_agrees_with_fcl_outside(kind: int) -> None:
    """Outside every piece, distance and nearest point agree with ``fcl.distance`` to 1e-9 m."""
    rng = np.random.default_rng(100 + kind)
    dim = DIM[kind]
    per_shape = CASES[kind] // SHAPES_PER_KIND
    worst = 0.0
    n_checked = 0
    for k in range(SHAPES_PER_KIND):
        ob = _random_obstacle(rng, kind, k)
        w = World([ob], dim=dim)
        assert all(int(x) == kind for x in w._table.kind)
        for _ in range(per_shape):
            p = rng.uniform(-9.0, 9.0, dim)
            ref = {c.piece: c for c in w.broad_phase(tuple(p), 1e3)}  # FCL narrow phase
            assert len(ref) == w.num_pieces
            for row, pc in enumerate(w._pieces):
                d, pt = _kernel(w, row, p)
                if d < FCL_MARGIN:
                    continue  # inside or at the surface: the analytic tests below
                c = ref[pc.piece]
                err = max(abs(d - c.distance), float(np.max(np.abs(pt - np.array(c.point)))))
                worst = max(worst, err)
                n_checked += 1
                assert err <= TOL, (ob, p, d, pt, c)
    assert n_checked >= 0.5 * CASES[kind]  # most random points lie outside
    assert worst <= TOL


@pytest.mark.parametrize("kind", [CIRCLE_2D, BOX_2D, SPHERE_3D, BOX_3D], ids=str)
def test_kernel_agrees_with_signed_distance(kind: int) -> None:
    """Inside and out, the kernel gives the analytic ``signed_distance`` to 1e-9 m."""
    rng = np.random.default_rng(200 + kind)
    dim = DIM[kind]
    n_inside = 0
    for k in range(SHAPES_PER_KIND):
        ob = _random_obstacle(rng, kind, k)
        w = World([ob], dim=dim)
        centre = np.asarray(ob.center)
        extent = np.asarray(ob.size) / 2.0 if isinstance(ob, Box) else ob.radius
        for _ in range(CASES[kind] // SHAPES_PER_KIND):
            local = rng.uniform(-1.5, 1.5, dim) * extent  # about half inside
            p = centre + (ob.rotation()[:dim, :dim] @ local if isinstance(ob, Box) else local)
            d, pt = _kernel(w, 0, p)
            d_ref, pt_ref = signed_distance(ob, p)
            assert d == pytest.approx(d_ref, abs=TOL)
            np.testing.assert_allclose(pt, pt_ref, atol=TOL)
            n_inside += d_ref < 0
    assert n_inside >= 0.15 * CASES[kind]


def test_polygon_pieces_inside_give_the_polygon_exterior() -> None:
    """Inside a piece of a split polygon, the kernel reports minus the distance to the whole
    polygon's exterior and the nearest exterior point (as ``signed_distance``, shapely);
    outside, its own piece's distance, which is never below the polygon's."""
    rng = np.random.default_rng(300)
    n_inside = n_split = 0
    for k in range(SHAPES_PER_KIND):
        ob = _random_polygon(rng, k)
        w = World([ob], dim=2)
        n_split += w.num_pieces > 1
        poly = shapely.Polygon(ob.vertices)
        x0, y0, x1, y1 = poly.bounds
        for _ in range(CASES[RING_2D] // SHAPES_PER_KIND):
            p = rng.uniform((x0 - 0.5, y0 - 0.5), (x1 + 0.5, y1 + 0.5))
            d_ref, pt_ref = signed_distance(ob, p)
            inside = poly.contains(shapely.Point(p))
            hits = 0
            for row in range(w.num_pieces):
                d, pt = _kernel(w, row, p)
                if d <= 0.0:
                    hits += 1
                    assert d == pytest.approx(d_ref, abs=TOL)
                    np.testing.assert_allclose(pt, pt_ref, atol=TOL)
                else:
                    assert d >= d_ref - TOL
            if inside and abs(d_ref) > 1e-9:
                assert hits >= 1
                n_inside += 1
            elif not inside:
                assert hits == 0
    assert n_inside >= 600
    assert n_split >= SHAPES_PER_KIND // 2
