"""Thesis chapter 2 equations on hand-made cases: (2.2)-(2.11), (2.17), (2.19), (2.23), (2.25)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.control.saturation import sigma
from navstack.robots.unicycle.laws import (
    SaturationGains,
    SaturationLaw,
    SensorNoiseLaw,
    lyapunov,
    lyapunov_rate,
)
from navstack.robots.unicycle.vectors import (
    heading_unsafe,
    left_pseudo_inverse,
    null_space_projection,
    obstacle_vector,
    project,
    safe_vector,
    switch_literal,
    theta_o,
    tracking_error,
    unified_vector,
)


def test_obstacle_vector_points_away_from_obstacle() -> None:  # (2.2)
    g = obstacle_vector((3.0, 4.0), (1.0, 1.0))
    assert g == (2.0, 3.0)
    assert math.hypot(*g) == pytest.approx(math.sqrt(13))


def test_theta_o_is_heading_minus_bearing() -> None:
    # obstacle straight ahead -> 0; to the left -> -π/2 (heading minus bearing); behind -> π
    assert theta_o(0.0, (0.0, 0.0), (5.0, 0.0)) == pytest.approx(0.0)
    assert theta_o(0.0, (0.0, 0.0), (0.0, 5.0)) == pytest.approx(-math.pi / 2)
    assert abs(theta_o(0.0, (0.0, 0.0), (-5.0, 0.0))) == pytest.approx(math.pi)
    assert theta_o(3.0, (0.0, 0.0), (-1.0, -0.01)) == pytest.approx(
        math.remainder(3.0 - math.atan2(-0.01, -1.0), 2 * math.pi)
    )


@pytest.mark.parametrize(
    ("d_o", "th", "r", "zeta"),
    [
        (10.0, 0.0, 0.5, 1),  # dead ahead: unsafe however far (r / sin 0 = inf)
        (1.0, math.pi / 2, 0.5, 0),  # abeam: safe
        (1.0, 2.0, 0.5, 0),  # behind
        (1.0, math.asin(0.4), 0.5, 1),  # d_o sin θ_o = 0.4 <= r
        (1.0, math.asin(0.6), 0.5, 0),  # d_o sin θ_o = 0.6 > r
        (1.0, -math.asin(0.4), 0.5, 1),  # sign of θ_o does not matter
    ],
)
def test_switch_literal(d_o: float, th: float, r: float, zeta: int) -> None:  # (2.4)
    assert switch_literal(d_o, th, r) == zeta


def test_heading_unsafe_matches_literal_switch_for_an_unbounded_ray() -> None:
    rng = np.random.default_rng(1)
    for _ in range(2000):
        p = tuple(rng.uniform(-3, 3, 2))
        q = tuple(rng.uniform(-3, 3, 2))
        heading = rng.uniform(-math.pi, math.pi)
        r = rng.uniform(0.1, 1.0)
        d = math.dist(p, q)
        lit = switch_literal(d, theta_o(heading, p, q), r)
        assert heading_unsafe(p, heading, q, r, math.inf) == bool(lit)


def test_heading_unsafe_ignores_obstacles_beyond_the_goal() -> None:
    # wall point 5 m ahead; goal 2 m ahead: driving to the goal never comes within r = 0.5
    assert heading_unsafe((0.0, 0.0), 0.0, (5.0, 0.0), 0.5, math.inf)
    assert not heading_unsafe((0.0, 0.0), 0.0, (5.0, 0.0), 0.5, 2.0)
    # ...but an obstacle within r of the ray's end still counts
    assert heading_unsafe((0.0, 0.0), 0.0, (2.3, 0.0), 0.5, 2.0)


def test_pseudo_inverse_and_projection() -> None:  # (2.6)-(2.8)
    g = (3.0, 4.0)
    pinv = left_pseudo_inverse(g)
    assert pinv[0] * g[0] + pinv[1] * g[1] == pytest.approx(1.0)  # ∇φ⁺ ∇φ = 1
    n_l = np.array(null_space_projection(g))
    expected = np.array([[16.0, -12.0], [-12.0, 9.0]]) / 25.0  # (2.7) written out
    np.testing.assert_allclose(n_l, expected)
    np.testing.assert_allclose(n_l @ n_l, n_l, atol=1e-15)  # a projection
    np.testing.assert_allclose(n_l @ np.array(g), 0.0, atol=1e-15)  # kills the normal
    v = project(tuple(map(tuple, n_l)), (1.0, 2.0))  # type: ignore[arg-type]
    assert v[0] * g[0] + v[1] * g[1] == pytest.approx(0.0, abs=1e-12)  # tangent


def test_unified_vector_and_error() -> None:  # (2.5), (2.9)-(2.11)
    s = safe_vector((1.0, 1.0), (4.0, 5.0))
    assert s == (3.0, 4.0)
    u = (-1.0, 0.5)
    assert unified_vector(0, u, s) == s
    assert unified_vector(1, u, s) == u
    theta = 0.3
    ex, ey, et = tracking_error(theta, s)
    c, sn = math.cos(theta), math.sin(theta)
    assert ex == pytest.approx(c * 3 + sn * 4)
    assert ey == pytest.approx(-sn * 3 + c * 4)
    assert et == pytest.approx(math.atan2(4, 3) - theta)
    # with θ_d = atan2(Δp), ε_x = |Δp| cos ε_θ and ε_y = |Δp| sin ε_θ
    assert ex == pytest.approx(5 * math.cos(et))
    assert ey == pytest.approx(5 * math.sin(et))


def test_sigma_properties() -> None:  # (2.23)
    xs = np.linspace(-50, 50, 2001)
    sig = np.array([sigma(float(x)) for x in xs])
    assert sigma(0.0) == 0.0
    nz = xs != 0
    assert np.all(sig[nz] * xs[nz] > 0)
    np.testing.assert_allclose([sigma(-float(x)) for x in xs], -sig)
    assert np.all(np.abs(sig) <= 1)
    assert np.all(np.abs(sig[nz] / xs[nz]) <= 1)
    xx, yy = np.meshgrid(xs[::20], xs[::20])
    s_x = xx / np.sqrt(xx**2 + 1)
    s_y = yy / np.sqrt(yy**2 + 1)
    assert np.all((xx - yy) * (s_x - s_y) >= 0)  # monotone
    deriv = np.gradient(sig, xs)
    assert np.all(np.abs(deriv) <= 1 + 1e-9)


def test_lyapunov_function() -> None:  # (2.17)
    assert lyapunov((0.0, 0.0, 0.0), 0.4) == 0.0
    assert lyapunov((1.0, 2.0, math.pi), 0.4) == pytest.approx(0.5 * 5 + 2 / 0.4)
    rng = np.random.default_rng(0)
    for _ in range(200):
        e = tuple(rng.normal(size=3))
        if any(e):
            assert lyapunov(e, 0.4) > 0  # type: ignore[arg-type]


def test_saturation_law_matches_2_25() -> None:
    law = SaturationLaw()
    g = law.gains
    eps, nu_d, om_d = (0.7, -0.2, 0.4), 0.5, -0.3
    v, w = law.command(eps, nu_d, om_d)
    a = g.alpha
    v_exp = (
        g.kx * sigma(0.7) + g.v_max * sigma(nu_d) * math.cos(0.4) + a * a * 0.7 / (a * 0.7 + g.c1)
    )
    st = math.sin(0.4)
    w_exp = (
        g.omega_max * sigma(om_d)
        + g.v_max * sigma(nu_d) * g.ky * -0.2
        + g.ktheta * st
        + a * a * st / (a * st + g.c2)
    )
    assert (v, w) == (pytest.approx(v_exp), pytest.approx(w_exp))


def test_sensor_noise_law_matches_2_19_and_cuts_off() -> None:
    law = SensorNoiseLaw()
    g = law.gains
    eps = (0.001, 0.0005, 0.001)  # small enough to stay inside the cut-off
    v, w = law.command(eps, 0.0, 0.0)
    a2 = g.alpha**2
    v_exp = g.kx * 0.001 + a2 / g.lam * 0.001 + a2 * 0.0005**2 / g.lam**2
    w_exp = (g.ktheta + a2 / g.lam) * math.sin(0.001) + g.ky * a2 * 0.0005**2 / g.lam**2
    assert v == pytest.approx(v_exp)
    assert w == pytest.approx(w_exp)
    v, w = law.command((5.0, 3.0, 1.0), 0.0, 0.0)
    assert (v, w) == (g.v_max, g.omega_max)  # section 3.1 cut-off


def test_saturation_law_lyapunov_bound_2_28() -> None:
    """V̇ <= -k_x ε_x σ(ε_x) - (k_θ/k_y) sin²ε_θ + c1 + c2/k_y for every |δ_i| <= α, δ_2 = 0.

    This is the bound that needs the sign kept in the robust terms of (2.25).
    """
    law = SaturationLaw()
    g = law.gains
    rng = np.random.default_rng(7)
    for _ in range(20000):
        eps = (rng.normal(0, 3), rng.normal(0, 3), rng.uniform(-math.pi, math.pi))
        nu_d, om_d = rng.normal(0, 2), rng.normal(0, 2)
        delta = (rng.uniform(-g.alpha, g.alpha), 0.0, rng.uniform(-g.alpha, g.alpha))
        # V̇ along (2.15) with the saturated references of (2.24)
        cmd = law.command(eps, nu_d, om_d)
        vdot = lyapunov_rate(
            eps, cmd, g.v_max * sigma(nu_d), g.omega_max * sigma(om_d), g.ky, delta
        )
        bound = (
            -g.kx * eps[0] * sigma(eps[0])
            - g.ktheta / g.ky * math.sin(eps[2]) ** 2
            + g.c1
            + g.c2 / g.ky
        )
        assert vdot <= bound + 1e-9


def test_printed_absolute_values_in_2_25_break_the_bound() -> None:
    """With |ε_x| in the numerator (as printed) the bound fails for ε_x < 0.

    This is why the law keeps the sign."""
    g = SaturationGains()
    ex = -2.0
    printed = g.alpha**2 * abs(ex) / (g.alpha * abs(ex) + g.c1)
    # the ε_x part of V̇ with the worst δ_1 = -α: ε_x(-k_x σ(ε_x) - printed - α)
    term = ex * (-g.kx * sigma(ex) - printed - g.alpha)
    assert term > -g.kx * ex * sigma(ex) + g.c1  # exceeds the claimed bound


def test_sensor_noise_law_vdot_negative_outside_ball() -> None:  # (2.21)-(2.22)
    law = SensorNoiseLaw()
    g = law.gains
    rng = np.random.default_rng(3)
    worst = -math.inf
    for _ in range(5000):
        eps = (rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-1, 1))
        if abs(eps[0]) < g.lam / g.alpha or abs(math.sin(eps[2])) < g.lam / g.alpha:
            continue  # inside the ball of (2.21)
        delta = tuple(rng.uniform(-g.alpha, g.alpha, 3))
        # without the cut-off: the analysed law (2.19) itself
        ex, ey, et = eps
        a2 = g.alpha**2
        ey2 = ey**2 / g.lam**2
        v = g.kx * ex + a2 / g.lam * ex + a2 * math.copysign(1, ex) * ey2
        st = math.sin(et)
        w = (g.ktheta + a2 / g.lam) * st + g.ky * a2 * ey2 * math.copysign(1, st)
        worst = max(worst, lyapunov_rate(eps, (v, w), 0.0, 0.0, g.ky, delta))  # type: ignore[arg-type]
    assert worst < 0.0
