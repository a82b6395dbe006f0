"""FCL world queries against exact analytic values."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

from navstack.world import Box, Circle, Polygon, Sphere, World, signed_distance
from navstack.world.convex import convex_pieces, is_convex

L_SHAPE = ((0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 4.0), (0.0, 4.0))


def _shapely(ob: Circle | Box | Polygon) -> shapely.Geometry:
    if isinstance(ob, Circle):
        return Point(ob.center).buffer(ob.radius, quad_segs=2048)
    if isinstance(ob, Box):
        return shapely.Polygon(ob.corners_2d())
    return shapely.Polygon(ob.vertices)


def _exact_circle(c: Circle, p: np.ndarray) -> tuple[float, np.ndarray]:
    v = p - np.array(c.center)
    n = np.linalg.norm(v)
    return n - c.radius, np.array(c.center) + c.radius * v / n


def test_circle_distance_and_nearest_point_exact() -> None:
    c = Circle(id="c", center=(2.0, -1.0), radius=1.5)
    w = World([c], dim=2)
    rng = np.random.default_rng(0)
    for _ in range(500):
        p = rng.uniform(-6, 8, 2)
        d_exact, pt_exact = _exact_circle(c, p)
        res = w.clearance(tuple(p))
        assert res is not None and res.obstacle_id == "c"
        assert res.distance == pytest.approx(d_exact, abs=1e-9)
        if d_exact > 0:
            np.testing.assert_allclose(res.point, pt_exact, atol=1e-9)


@pytest.mark.parametrize("yaw", [0.0, 0.7])
def test_box_distance_and_nearest_point_exact(yaw: float) -> None:
    b = Box(id="b", center=(1.0, 2.0), size=(3.0, 1.0), yaw=yaw)
    w = World([b], dim=2)
    rng = np.random.default_rng(1)
    for _ in range(500):
        p = rng.uniform(-4, 6, 2)
        d_exact, pt_exact = signed_distance(b, p)
        res = w.clearance(tuple(p))
        assert res is not None
        assert res.distance == pytest.approx(d_exact, abs=1e-9)
        np.testing.assert_allclose(res.point, pt_exact, atol=1e-9)
        # the analytic reference agrees with shapely's exact polygon distance
        poly = _shapely(b)
        if not poly.contains(Point(p)):
            assert d_exact == pytest.approx(poly.exterior.distance(Point(p)), abs=1e-9)


def test_nonconvex_polygon_distance_and_nearest_point_exact() -> None:
    poly = Polygon(id="L", vertices=L_SHAPE)
    w = World([poly], dim=2)
    sp = shapely.Polygon(L_SHAPE)
    rng = np.random.default_rng(2)
    n_out = 0
    for _ in range(800):
        p = rng.uniform(-2, 6, 2)
        res = w.clearance(tuple(p))
        assert res is not None
        pt = Point(p)
        if sp.contains(pt):
            assert res.distance < 0
            assert -res.distance == pytest.approx(sp.exterior.distance(pt), abs=1e-9)
            continue
        n_out += 1
        assert res.distance == pytest.approx(sp.exterior.distance(pt), abs=1e-9)
        near = shapely.shortest_line(pt, sp.exterior).coords[1]
        np.testing.assert_allclose(res.point, near, atol=1e-9)
    assert n_out > 400


def test_convex_decomposition_covers_polygon() -> None:
    pieces = convex_pieces(list(L_SHAPE))
    assert len(pieces) == 2
    assert all(is_convex(p) for p in pieces)
    union = shapely.union_all([shapely.Polygon(p) for p in pieces])
    assert union.symmetric_difference(shapely.Polygon(L_SHAPE)).area < 1e-12


def test_nearest_obstacle_id_among_several() -> None:
    obs = [
        Circle(id="a", center=(0.0, 0.0), radius=1.0),
        Box(id="b", center=(6.0, 0.0), size=(2.0, 2.0)),
        Polygon(id="c", vertices=((0.0, 5.0), (2.0, 5.0), (1.0, 7.0))),
    ]
    w = World(obs, dim=2)
    res = w.clearance((4.0, 0.0))
    assert res is not None and res.obstacle_id == "b" and res.distance == pytest.approx(1.0)
    res = w.clearance((1.0, 4.0))
    assert res is not None and res.obstacle_id == "c" and res.distance == pytest.approx(1.0)


def test_within_returns_every_piece_in_range_sorted() -> None:
    obs = [Circle(id=f"c{i}", center=(3.0 * i, 0.0), radius=0.5) for i in range(6)]
    w = World(obs, dim=2)
    found = w.within((6.0, 1.0), 3.0)
    ids = [c.obstacle_id for c in found]
    exact = sorted(
        (math.hypot(6.0 - 3.0 * i, 1.0) - 0.5, f"c{i}")
        for i in range(6)
        if math.hypot(6.0 - 3.0 * i, 1.0) - 0.5 <= 3.0
    )
    assert ids == [e[1] for e in exact]
    assert [c.distance for c in found] == pytest.approx([e[0] for e in exact])


def test_point_and_segment_validity_match_shapely() -> None:
    obs = [
        Circle(id="a", center=(2.0, 2.0), radius=1.0),
        Box(id="b", center=(6.0, 3.0), size=(1.0, 3.0), yaw=0.4),
        Polygon(id="L", vertices=tuple((x + 1.0, y + 5.0) for x, y in L_SHAPE)),
    ]
    w = World(obs, dim=2, bounds_low=(-1.0, -1.0), bounds_high=(10.0, 10.0))
    union = shapely.union_all([_shapely(o) for o in obs])
    rng = np.random.default_rng(3)
    r = 0.3
    for _ in range(1000):
        a = rng.uniform(-0.5, 9.5, 2)
        b = np.clip(a + rng.normal(0, 2.0, 2), -0.5, 9.5)
        d_point = union.distance(Point(a))
        d_seg = union.distance(LineString([a, b]))
        if abs(d_point - r) > 1e-6:
            assert w.is_valid(tuple(a), r) == (d_point > r)
        if abs(d_seg - r) > 1e-6:
            assert w.segment_valid(tuple(a), tuple(b), r) == (d_seg > r)
    assert not w.is_valid((-2.0, 5.0), 0.1)  # out of bounds
    assert not w.segment_valid((0.0, 0.0), (11.0, 0.0), 0.1)


def test_3d_sphere_and_rotated_box() -> None:
    s = Sphere(id="s", center=(0.0, 0.0, 5.0), radius=2.0)
    b = Box(id="b", center=(5.0, 0.0, 0.0), size=(1.0, 2.0, 3.0), yaw=0.3, pitch=0.2, roll=0.1)
    w = World([s, b], dim=3)
    rng = np.random.default_rng(4)
    for _ in range(300):
        p = rng.uniform(-4, 8, 3)
        res = w.clearance(tuple(p))
        exact = min(((*signed_distance(o, p), o.id) for o in (s, b)), key=lambda e: e[0])
        assert res is not None
        assert res.distance == pytest.approx(exact[0], abs=1e-9)
        assert res.obstacle_id == exact[2]
        if exact[0] > 0:
            np.testing.assert_allclose(res.point, exact[1], atol=1e-9)


def test_world_from_map_keeps_unplanned_out_of_the_planner_world() -> None:
    from navstack.world import MapSpec

    spec = MapSpec(
        name="m",
        dim=2,
        bounds_low=(0.0, 0.0),
        bounds_high=(10.0, 10.0),
        robot_radius=0.3,
        start=(1.0, 1.0),
        start_heading=0.0,
        goal=(9.0, 9.0),
        obstacles=(Circle(id="static", center=(5.0, 5.0), radius=1.0),),
        unplanned=(Circle(id="hidden", center=(2.0, 8.0), radius=1.0),),
    )
    planner_world = World.from_map(spec)
    real_world = World.from_map(spec, include_unplanned=True)
    assert planner_world.obstacle_ids == ("static",)
    assert set(real_world.obstacle_ids) == {"static", "hidden"}
    assert planner_world.is_valid((2.0, 8.0), 0.3)
    assert not real_world.is_valid((2.0, 8.0), 0.3)


def _field_3d(seed: int, n: int = 40) -> World:
    rng = np.random.default_rng(seed)
    obs: list[Sphere | Box] = []
    for i in range(n):
        c = tuple(float(x) for x in rng.uniform(0.0, 10.0, 3))
        if i % 2:
            obs.append(Sphere(id=f"s{i}", center=c, radius=float(rng.uniform(0.2, 0.8))))
        else:
            size = tuple(float(x) for x in rng.uniform(0.2, 1.5, 3))
            yaw, pitch = float(rng.uniform(-3, 3)), float(rng.uniform(-0.5, 0.5))
            obs.append(Box(id=f"b{i}", center=c, size=size, yaw=yaw, pitch=pitch))
    return World(obs, 3)


def test_clearance_distance_is_the_compiled_nearest_distance_and_fcl_to_1e12() -> None:
    """The clearance the quad-rotor loop records: the smallest compiled piece distance bit for
    bit (drawn from the nearest list when it provably holds that piece), and FCL's value to
    1e-12 m, inside obstacles too; a walk reuses the list for most queries."""
    world = _field_3d(1)
    rng = np.random.default_rng(2)
    p = np.array([5.0, 5.0, 5.0])
    points = []
    for _ in range(1500):  # a walk of 1 cm steps (the list reused), then random jumps
        p = np.clip(p + rng.normal(0.0, 0.01, 3), 0.0, 10.0)
        points.append(p.copy())
    points += [rng.uniform(0.0, 10.0, 3) for _ in range(300)]
    inside = 0
    for q in points:
        d = world.clearance_distance(q)
        assert d == world.nearest_distance(q)  # bit for bit
        ref = world.clearance(tuple(float(x) for x in q))
        assert ref is not None and abs(d - ref.distance) <= 1e-12
        inside += d < 0.0
    assert inside > 0
    assert world.nearest_list.refreshes < 0.2 * len(points)
    assert World([], 3).clearance_distance(np.zeros(3)) == math.inf
