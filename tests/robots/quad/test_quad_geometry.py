"""Chapter-5 geometry: U_k,max (Fig 5.1), the braking margin, and the p_n search vs brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.robots.quad.geometry import (
    BoxRegion,
    SphereRegion,
    braking_margin,
    closest_point,
    coarse_error_bound,
    make_region,
    max_accel_along,
    max_accel_norm,
)
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Sphere

U = np.array([3.0, 3.0, 5.0])


# -- U_k,max -----------------------------------------------------------------------------------


def test_u_max_along_the_axes_is_the_axis_limit() -> None:
    for i in range(3):
        e = np.zeros(3)
        e[i] = -1.0
        np.testing.assert_allclose(max_accel_along(e, U), -U[i] * np.eye(3)[i])


def test_u_max_hand_computed_cases() -> None:
    # diagonal in x-y: the ray meets both faces x = 3 and y = 3 at once
    np.testing.assert_allclose(max_accel_along(np.array([1.0, 1.0, 0.0]), U), [3.0, 3.0, 0.0])
    # (1, 1, 1): x and y limit first (3 < 5): the point (3, 3, 3)
    np.testing.assert_allclose(max_accel_along(np.array([1.0, 1.0, 1.0]), U), [3.0, 3.0, 3.0])
    # (1, 0, 2): x hits 3 at scale 3 (z = 6 > 5), z hits 5 at scale 2.5: z limits -> (2.5, 0, 5)
    np.testing.assert_allclose(max_accel_along(np.array([1.0, 0.0, 2.0]), U), [2.5, 0.0, 5.0])
    # magnitude of (3, 4, 0)/5 in the box (3, 3, 5): y limits at scale 3/0.8 = 3.75
    assert max_accel_norm(np.array([0.6, 0.8, 0.0]), U) == pytest.approx(3.75)
    # sign symmetry: the box is symmetric
    np.testing.assert_allclose(max_accel_along(np.array([-1.0, 0.0, -2.0]), U), [-2.5, 0.0, -5.0])


def test_u_max_lies_on_the_box_surface() -> None:
    rng = np.random.default_rng(0)
    for _ in range(200):
        d = rng.normal(size=3)
        a = max_accel_along(d, U)
        assert float(np.max(np.abs(a) / U)) == pytest.approx(1.0)
        assert float(a @ d) > 0  # same direction
        np.testing.assert_allclose(np.cross(a, d), 0.0, atol=1e-9)


def test_u_max_rejects_zero_direction() -> None:
    with pytest.raises(ValueError):
        max_accel_along(np.zeros(3), U)


# -- the braking margin (signs) ----------------------------------------------------------------


def test_margin_signs_approaching_is_worse_than_leaving() -> None:
    # obstacle point 5 m ahead on +x; U_k,max along -x is 3 m/s²
    p = np.zeros(3)
    q = np.array([[5.0, 0.0, 0.0]])
    g_toward, _ = braking_margin(p, np.array([2.0, 0.0, 0.0]), q, U)
    g_away, _ = braking_margin(p, np.array([-2.0, 0.0, 0.0]), q, U)
    g_rest, d = braking_margin(p, np.zeros(3), q, U)
    assert g_rest[0] == pytest.approx(5.0) and d[0] == pytest.approx(5.0)
    assert g_toward[0] == pytest.approx(5.0 - 4.0 / 6.0)  # d - ||v||² cos θ / (2 U)
    assert g_away[0] > 5.0
    # with α: d_m = ||v||² cos θ / (2 (U - α))
    g_alpha, _ = braking_margin(p, np.array([2.0, 0.0, 0.0]), q, U, alpha=1.0)
    assert g_alpha[0] == pytest.approx(5.0 - 4.0 / 4.0)


def test_margin_when_u_max_below_alpha_is_minus_infinity_toward() -> None:
    p = np.zeros(3)
    q = np.array([[5.0, 0.0, 0.0]])
    g, _ = braking_margin(p, np.array([1.0, 0.0, 0.0]), q, U, alpha=3.5)
    assert g[0] == -math.inf


# -- regions against FCL -----------------------------------------------------------------------


def test_region_signed_distance_matches_fcl_world() -> None:
    rng = np.random.default_rng(1)
    obs = [
        Sphere(id="s", center=(1.0, 2.0, 3.0), radius=1.5),
        Box(id="b", center=(-2.0, 0.5, 1.0), size=(1.0, 2.0, 0.5), yaw=0.4, pitch=0.3, roll=-0.2),
    ]
    r = 0.3
    for ob in obs:
        world = World([ob], dim=3)
        region = make_region(ob, r)
        for _ in range(50):
            p = np.asarray(ob.center) + rng.normal(size=3) * 2.5
            c = world.clearance(tuple(p))
            assert c is not None
            sd, near = region.signed_distance(p)
            assert sd == pytest.approx(c.distance - r, abs=2e-6)
            if c.distance > 1e-3:  # outside: the nearest region point is r beyond FCL's
                expect = np.asarray(c.point) + r * (p - np.asarray(c.point)) / c.distance
                np.testing.assert_allclose(near, expect, atol=2e-6)


def test_box_region_projection_lands_on_the_grown_surface() -> None:
    box = Box(id="b", center=(0.0, 0.0, 0.0), size=(1.0, 0.6, 0.4), yaw=0.7, roll=0.3)
    region = BoxRegion(box, 0.25)
    world = World([box], dim=3)
    rng = np.random.default_rng(2)
    x = rng.normal(size=(100, 3)) * 2.0
    q = region.project(x)
    for pt in q:
        c = world.clearance(tuple(pt))
        assert c is not None and c.distance == pytest.approx(0.25, abs=1e-6)


# -- p_n against brute force -------------------------------------------------------------------


def _sphere_points(center: np.ndarray, rho: float, n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * i / n)
    th = math.pi * (1 + 5**0.5) * i
    d = np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)], axis=1)
    return np.asarray(center + rho * d)


def _rounded_box_points(box: Box, r: float, m: int) -> np.ndarray:
    """Dense samples of faces, edge quarter-cylinders and corner octants (box frame -> world)."""
    half = np.asarray(box.size) / 2.0
    pts = []
    for ax in range(3):
        j, k = (i for i in range(3) if i != ax)
        a, b = np.meshgrid(np.linspace(-half[j], half[j], m), np.linspace(-half[k], half[k], m))
        for s in (-1.0, 1.0):
            f = np.zeros((a.size, 3))
            f[:, ax] = s * (half[ax] + r)
            f[:, j], f[:, k] = a.ravel(), b.ravel()
            pts.append(f)
    ang = np.linspace(0.0, math.pi / 2, m)
    for ax in range(3):
        j, k = (i for i in range(3) if i != ax)
        t, a = np.meshgrid(np.linspace(-half[ax], half[ax], m), ang)
        for sj in (-1.0, 1.0):
            for sk in (-1.0, 1.0):
                f = np.zeros((t.size, 3))
                f[:, ax] = t.ravel()
                f[:, j] = sj * (half[j] + r * np.cos(a.ravel()))
                f[:, k] = sk * (half[k] + r * np.sin(a.ravel()))
                pts.append(f)
    pa, pb = np.meshgrid(ang, ang)
    d = np.stack(
        [
            np.cos(pa.ravel()) * np.cos(pb.ravel()),
            np.sin(pa.ravel()) * np.cos(pb.ravel()),
            np.sin(pb.ravel()),
        ],
        axis=1,
    )
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            for sz in (-1.0, 1.0):
                pts.append(np.array([sx, sy, sz]) * (half + r * d))
    return np.asarray(np.vstack(pts) @ box.rotation().T + np.asarray(box.center))


TOL = 1e-6
"""The search may not come out above the brute-force minimum by more than this, m."""


def _cases(seed: int, n: int, kind: str) -> list[tuple[object, np.ndarray, np.ndarray, float]]:
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        if kind == "sphere":
            ob: Sphere | Box = Sphere(
                id="s", center=tuple(rng.uniform(-1, 1, 3)), radius=float(rng.uniform(0.1, 3.0))
            )
        else:
            ob = Box(
                id="b",
                center=tuple(rng.uniform(-1, 1, 3)),
                size=tuple(rng.uniform(0.2, 3.0, 3)),
                yaw=float(rng.uniform(-3, 3)),
                pitch=float(rng.uniform(-1, 1)),
                roll=float(rng.uniform(-1, 1)),
            )
        direction = rng.normal(size=3)
        p = np.asarray(ob.center) + direction / np.linalg.norm(direction) * rng.uniform(0.5, 6.0)
        v = rng.normal(size=3) * rng.uniform(0.0, 5.0)
        alpha = float(rng.choice([0.0, 0.15]))
        region = make_region(ob, 0.2)
        if region.signed_distance(p)[0] > 0.02:
            out.append((ob, p, v, alpha))
    return out


@pytest.mark.parametrize("kind", ["sphere", "box"])
def test_closest_point_never_misses_a_worse_point(kind: str) -> None:
    for ob, p, v, alpha in _cases(7 if kind == "sphere" else 8, 40, kind):
        region = make_region(ob, 0.2)  # type: ignore[arg-type]
        if isinstance(ob, Sphere):
            dense = _sphere_points(np.asarray(ob.center), ob.radius + 0.2, 80000)
        else:
            assert isinstance(ob, Box)
            dense = _rounded_box_points(ob, 0.2, 50)
        g, _ = braking_margin(p, v, dense, U, alpha)
        cp = closest_point(region, p, v, U, alpha)
        assert cp.margin <= float(np.min(g)) + TOL, (ob, p, v, alpha)
        # the reported point is on the surface and its margin is the reported one
        assert region.signed_distance(cp.point)[0] == pytest.approx(0.0, abs=1e-9)
        g_at, d_at = braking_margin(p, v, cp.point[None, :], U, alpha)
        assert g_at[0] == pytest.approx(cp.margin, abs=1e-12)
        assert d_at[0] == pytest.approx(cp.distance, abs=1e-12)


@pytest.mark.parametrize("kind", ["sphere", "box"])
def test_coarse_search_error_is_within_its_bound(kind: str) -> None:
    decel = 3.0 - 0.15
    for ob, p, v, alpha in _cases(11 if kind == "sphere" else 12, 150, kind):
        region = make_region(ob, 0.2)  # type: ignore[arg-type]
        coarse = closest_point(region, p, v, U, alpha, refine=False)
        fine = closest_point(region, p, v, U, alpha)
        assert fine.margin <= coarse.margin + 1e-12
        sd = region.signed_distance(p)[0]
        bound = coarse_error_bound(coarse.spacing, float(np.linalg.norm(v)), sd, decel)
        assert coarse.margin - fine.margin <= bound


def test_closest_point_at_rest_is_the_nearest_point_and_velocity_moves_it() -> None:
    region = SphereRegion(Sphere(id="s", center=(0.0, 0.0, 0.0), radius=1.0), 0.5)
    p = np.array([4.0, 0.0, 0.0])
    rest = closest_point(region, p, np.zeros(3), U)
    np.testing.assert_allclose(rest.point, [1.5, 0.0, 0.0], atol=1e-4)
    assert rest.margin == pytest.approx(2.5, abs=1e-8)
    # moving sideways past the sphere: p_n moves toward the direction of travel
    moving = closest_point(region, p, np.array([0.0, 3.0, 0.0]), U)
    assert moving.point[1] > 0.1 and moving.margin < rest.margin


def test_inside_the_region_reports_the_negative_depth() -> None:
    region = SphereRegion(Sphere(id="s", center=(0.0, 0.0, 0.0), radius=1.0), 0.5)
    cp = closest_point(region, np.array([1.2, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), U)
    assert cp.margin == pytest.approx(-0.3)
    np.testing.assert_allclose(cp.point, [1.5, 0.0, 0.0])


def test_make_region_rejects_2d_shapes() -> None:
    with pytest.raises(TypeError):
        make_region(Box(id="b", center=(0.0, 0.0), size=(1.0, 1.0)), 0.2)
