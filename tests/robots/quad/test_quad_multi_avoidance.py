"""The multi-obstacle avoidance command (quad_laws.shared_avoidance_command): the margin rate
against the model, (5.9) unchanged with one obstacle without the p_n hold, the hold where (5.9)
loses margin, the barrier conditions met when they can be, and the wall-and-sphere squeeze of
the quad-field study."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.quad.geometry import (
    Region,
    braking_margin,
    closest_point,
    make_region,
    max_accel_along,
)
from navstack.robots.quad.laws import (
    QuadAvoidanceConfig,
    bound_rows,
    margin_rate,
    shared_avoidance_command,
)
from navstack.robots.quad.shared import barrier_row_point
from navstack.robots.quad.translational import (
    TranslationalConfig,
    TranslationalModel,
    TranslationalState,
)
from navstack.world.shapes import Box, Sphere

U_MAX = np.array([1.0, 1.0, 1.5])
ALPHA = np.array([0.1, 0.1, 0.2])
A_MAX = float(np.linalg.norm(ALPHA))


def test_margin_rate_predicts_the_margin_one_short_step_ahead() -> None:
    """ġ_k = c_k + G_k · a against the margin after a short exact step of the model."""
    rng = np.random.default_rng(4)
    model = TranslationalModel(
        TranslationalConfig(u_max=(1.0, 1.0, 1.5), v_max=None, alpha=(0.1,) * 3)
    )
    h = 1e-4
    for _ in range(50):
        p = rng.uniform(-1, 1, 3)
        v = rng.uniform(-0.5, 0.5, 3)
        pts = p + rng.normal(size=(4, 3)) * 0.6
        a = rng.uniform(-1, 1, 3) * U_MAX
        c, grad = margin_rate(p, v, pts, U_MAX, A_MAX)
        s1 = model.step(TranslationalState(p, v), a, h)
        g0, _ = braking_margin(p, v, pts, U_MAX, A_MAX)
        g1, _ = braking_margin(s1.position, s1.velocity, pts, U_MAX, A_MAX)
        toward = (pts - p) @ v
        ok = np.abs(toward) > 1e-3  # away from the kink at θ = π/2
        np.testing.assert_allclose(((g1 - g0) / h)[ok], (c + grad @ a)[ok], rtol=1e-2, atol=1e-3)


def test_one_obstacle_without_the_hold_gives_the_thesis_command_unchanged() -> None:
    """Only p_n and ``hold_pn=False`` (or a margin (5.9) keeps from falling too fast): the
    answer is U_n,max (5.9) itself, bit for bit."""
    rng = np.random.default_rng(1)
    for _ in range(30):
        p = rng.uniform(-1, 1, 3)
        v = rng.uniform(-0.4, 0.4, 3)
        p_n = p + rng.normal(size=3) * 0.5
        u_n = max_accel_along(p - p_n, U_MAX)
        g, _ = braking_margin(p, v, p_n[None, :], U_MAX, A_MAX)
        u, how = shared_avoidance_command(
            p, v, u_n, p_n[None, :], g, U_MAX, ALPHA, A_MAX, rate=2.0, hold_pn=False
        )
        assert how == "thesis"
        assert u is u_n


def _turning(dist: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """thesis_sim limits: flying at 2.5 m/s at -27.6 deg toward a point p_n at -21 deg,
    ``dist`` m away (tests/regressions/quad_toward_single_sphere.yaml's braking manoeuvre):
    the direction to p_n turns as the robot moves, and ||U_n,max|| with it."""
    p = np.zeros(3)
    a_v, a_n = np.radians(-27.6), np.radians(-21.0)
    v = 2.5 * np.array([np.cos(a_v), np.sin(a_v), 0.0])
    p_n = dist * np.array([np.cos(a_n), np.sin(a_n), 0.0])
    return p, v, p_n


TS_U, TS_ALPHA = np.array([3.0, 3.0, 5.0]), np.array([0.1, 0.1, 0.05])
TS_A = float(np.linalg.norm(TS_ALPHA))


def test_the_hold_keeps_p_ns_margin_where_the_thesis_command_loses_it() -> None:
    """A small positive margin: (5.9) lets it fall faster than κ g under the worst δ (the box
    turns ||U_n,max||); the held command meets ġ_n >= -κ g_n, in the box."""
    p, v, p_n = _turning(1.02)
    g, _ = braking_margin(p, v, p_n[None, :], TS_U, TS_A)
    assert 0 < g[0] < 0.01
    u_n = max_accel_along(p - p_n, TS_U)
    c, grad = margin_rate(p, v, p_n[None, :], TS_U, TS_A)
    slack = float(np.abs(grad[0]) @ TS_ALPHA)
    assert c[0] + grad[0] @ u_n - slack < -2.0 * g[0]  # (5.9): falling too fast
    u, how = shared_avoidance_command(p, v, u_n, p_n[None, :], g, TS_U, TS_ALPHA, TS_A, 2.0)
    assert how == "closest"
    assert c[0] + grad[0] @ u - slack >= -2.0 * g[0] - 1e-9
    assert np.all(np.abs(u) <= TS_U + 1e-9)
    # below zero (5.2) has already failed: p_n's row reverts to (5.9)
    p, v, p_n = _turning(0.98)
    g, _ = braking_margin(p, v, p_n[None, :], TS_U, TS_A)
    assert g[0] < 0
    u_n = max_accel_along(p - p_n, TS_U)
    u, how = shared_avoidance_command(p, v, u_n, p_n[None, :], g, TS_U, TS_ALPHA, TS_A, 2.0)
    assert how == "thesis" and u is u_n


def _squeeze() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Robot between a wall point (below in y) and a sphere point (above), moving up at
    0.2 m/s: p_n is the wall, which it is leaving; the sphere's margin is falling."""
    p = np.array([0.0, 0.0, 0.5])
    v = np.array([0.05, 0.2, 0.0])
    wall = np.array([0.0, -0.06, 0.5])
    sphere = np.array([0.0, 0.08, 0.5])
    return p, v, wall, sphere


def test_squeeze_brakes_the_approach_to_the_second_surface() -> None:
    """(5.9) for the wall pushes into the sphere; the shared command keeps the sphere's
    barrier condition (worst δ) and stays in the box."""
    p, v, wall, sphere = _squeeze()
    pts = np.stack([wall, sphere])
    g, _ = braking_margin(p, v, pts, U_MAX, A_MAX)
    u_n = max_accel_along(p - wall, U_MAX)
    c, grad = margin_rate(p, v, pts, U_MAX, A_MAX)
    slack = np.abs(grad) @ ALPHA
    rate = 2.0
    assert c[1] + grad[1] @ u_n - slack[1] < -rate * g[1]  # (5.9) breaks the sphere's condition
    u, how = shared_avoidance_command(p, v, u_n, pts, g, U_MAX, ALPHA, A_MAX, rate)
    assert how == "closest"
    assert np.all(np.abs(u) <= U_MAX + 1e-9)
    worst_rate = c + grad @ u - slack
    if g[1] >= 0:
        assert worst_rate[1] >= -rate * g[1] - 1e-9
    assert u[1] < 0  # brakes the upward motion (away from the sphere)


def test_infeasible_conditions_maximise_the_smallest_slack() -> None:
    """Approaching two surfaces at once (ahead in x and in y, both margins negative) with a
    third behind: no command meets every condition, and the answer is the max-min of the
    slacks, checked against a grid over the box."""
    p = np.zeros(3)
    v = np.array([0.4, 0.3, 0.0])
    pts = np.array([[0.05, 0.0, 0.0], [0.0, 0.04, 0.0], [-0.03, -0.03, 0.0]])
    g, _ = braking_margin(p, v, pts, U_MAX, A_MAX)
    assert g[0] < 0 and g[1] < 0
    u_n = max_accel_along(p - pts[0], U_MAX)
    u, how = shared_avoidance_command(p, v, u_n, pts, g, U_MAX, ALPHA, A_MAX, 50.0)
    assert how == "maxmin"
    c, grad = margin_rate(p, v, pts, U_MAX, A_MAX)
    slack_d = np.abs(grad) @ ALPHA
    floor = -50.0 * g
    floor[0] = min(floor[0], float(c[0] + grad[0] @ u_n - slack_d[0]))

    def score(x: np.ndarray) -> float:
        return float(np.min(c + grad @ x - slack_d - floor))

    axes = [np.linspace(-m, m, 21) for m in U_MAX]
    best = max(score(np.array([a, b, z])) for a in axes[0] for b in axes[1] for z in axes[2])
    assert score(u) >= best - 1e-3


def test_avoidance_config_is_validated() -> None:
    with pytest.raises(ConfigError, match="kind"):
        QuadAvoidanceConfig(kind="both")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="rate"):
        QuadAvoidanceConfig(rate=0.0)


# -- the rows' points (quad_field_406) ---------------------------------------------------------


def _min_rate(region: Region, p: np.ndarray, v: np.ndarray, a: np.ndarray) -> float:
    """Rate of the margin's minimum over the surface along ``(v, a)``, m/s: a central
    difference of the minimum itself, searched to 1 nm."""
    h = 1e-3

    def g(q: np.ndarray, w: np.ndarray) -> float:
        return closest_point(region, q, w, U_MAX, A_MAX, tol=1e-9, starts=4).margin

    return (
        g(p + h * v + 0.5 * h * h * a, v + h * a) - g(p - h * v + 0.5 * h * h * a, v - h * a)
    ) / (2 * h)


def _row_rate(point: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray) -> float:
    c, grad = margin_rate(p, v, point[None, :], U_MAX, A_MAX)
    return float(c[0] + grad[0] @ a)


def test_a_row_millimetres_from_a_surface_has_the_rate_of_the_minimum() -> None:
    """quad_field_406 at t = 10.14 s: 1.9 mm from the end of wall_a, sliding along it at
    7 cm/s. The worst point searched to 1 cm (as every near obstacle's is) gives a row that
    says the margin grows at 5 cm/s; it falls at 4 cm/s. The row's point
    (:func:`barrier_row_point`) gives the minimum's rate."""
    wall = make_region(
        Box(id="wall_a", center=(-0.75, -0.35, 0.75), size=(0.3, 0.9, 1.5), yaw=np.radians(75)),
        0.25,
    )
    p = np.array([-0.112759, -0.683326, 0.407984])
    v = np.array([0.005611, 0.071783, -0.014897])
    a = np.array([-0.0741, 0.24, -0.0528])
    assert 0.0 < wall.signed_distance(p)[0] < 2e-3
    coarse = closest_point(wall, p, v, U_MAX, A_MAX, tol=1e-2, starts=1)
    true = _min_rate(wall, p, v, a)
    assert true < -0.03
    assert _row_rate(coarse.point, p, v, a) > 0.03  # the 1 cm point: the wrong sign
    row = barrier_row_point(wall, p, v, coarse, U_MAX, A_MAX)
    assert abs(_row_rate(row, p, v, a) - true) < 1e-3


def test_a_row_from_inside_the_region_falls_as_the_robot_goes_deeper() -> None:
    """Inside the region the margin is the signed distance; the nearest surface point lies
    outside, where a fixed point's margin *grows* as the robot goes deeper. The row's point
    behind the surface gives the signed distance's rate, and brakes outward."""
    sphere = make_region(Sphere(id="s", center=(1.0, 0.0, 0.0), radius=0.3), 0.25)
    p = np.array([0.452, 0.0, 0.0])  # 2 mm inside the region's surface at x = 0.45
    v = np.array([0.05, 0.02, 0.0])  # deeper at 5 cm/s, and along
    cp = closest_point(sphere, p, v, U_MAX, A_MAX)
    assert cp.margin < 0.0
    assert _row_rate(cp.point, p, v, np.zeros(3)) > 0.0  # the nearest point: wrong sign
    row = barrier_row_point(sphere, p, v, cp, U_MAX, A_MAX)
    assert _row_rate(row, p, v, np.zeros(3)) == pytest.approx(-0.05, abs=2e-3)
    _, grad = margin_rate(p, v, row[None, :], U_MAX, A_MAX)
    assert float(grad[0] @ np.array([-1.0, 0.0, 0.0])) > 0.0  # braking outward raises it


# -- the bounds' rows ----------------------------------------------------------------------------


def test_bound_rows_predict_the_margin_and_full_braking_meets_them() -> None:
    """Each returned face: ``h`` and ``ḣ = c + G · a`` against a short exact step of the
    model (away from ``w = 0``); braking with the axis's full limit against its worst δ keeps
    ``ḣ >= 0``; faces farther than ``R_i / κ + 5 cm`` are left out."""
    model = TranslationalModel(
        TranslationalConfig(u_max=(1.0, 1.0, 1.5), v_max=None, alpha=(0.1, 0.1, 0.2))
    )
    low, high = np.array([-1.0, -1.0, 0.0]), np.array([1.0, 1.0, 2.0])
    p = np.array([0.9, -0.95, 1.0])
    v = np.array([0.3, -0.2, 0.0])
    rows = bound_rows(p, v, low, high, U_MAX, ALPHA, 2.0)
    assert len(rows.c) == 2  # x high and y low; z (at rest, 1 m away) cannot bind
    np.testing.assert_allclose(rows.margins, [0.1 - 0.3**2 / 1.8, 0.05 - 0.2**2 / 1.8])
    h = 1e-5
    a = np.array([0.4, -0.7, 0.2])
    s1 = model.step(TranslationalState(p, v), a, h)
    after = bound_rows(s1.position, s1.velocity, low, high, U_MAX, ALPHA, 2.0)
    np.testing.assert_allclose(
        (after.margins - rows.margins) / h, rows.c + rows.grad @ a, atol=1e-4
    )
    brake = np.array([-1.0 + 0.1, 1.0 - 0.1, 0.0])  # u - δ with δ at its worst
    assert np.all(rows.c + rows.grad @ brake >= -1e-9)
    far = bound_rows(np.array([0.0, 0.0, 1.0]), v, low, high, U_MAX, ALPHA, 2.0)
    assert len(far.c) == 0


def test_the_avoidance_command_does_not_push_through_a_bound() -> None:
    """A wish straight at the floor 2 cm below, at rest: the floor's row holds the command
    to ``ḣ >= -κ h``; without the bounds the wish is flown."""
    p, v = np.array([0.0, 0.0, 0.02]), np.array([0.0, 0.0, -0.05])
    low, high = np.array([-5.0, -5.0, 0.0]), np.array([5.0, 5.0, 5.0])
    point = np.array([[2.0, 0.0, 0.02]])  # an obstacle far ahead: p_n's row slack
    u_n = max_accel_along(p - point[0], U_MAX)
    wish = np.array([0.0, 0.0, -1.5])
    rows = bound_rows(p, v, low, high, U_MAX, ALPHA, 2.0)
    free, _ = shared_avoidance_command(
        p, v, u_n, point, np.array([1.9]), U_MAX, ALPHA, A_MAX, 2.0, wish=wish
    )
    np.testing.assert_allclose(free, wish)
    held, _ = shared_avoidance_command(
        p, v, u_n, point, np.array([1.9]), U_MAX, ALPHA, A_MAX, 2.0, wish=wish, bounds=rows
    )
    rate = rows.c + rows.grad @ held - np.abs(rows.grad) @ ALPHA
    assert np.all(rate >= -2.0 * rows.margins - 1e-9)
    assert held[2] > -1.5 + 0.5
