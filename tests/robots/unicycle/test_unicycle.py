"""Unicycle (2.1): exact integration, limits, disturbance bounds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.unicycle.model import (
    Disturbance,
    Unicycle,
    UnicycleCommand,
    UnicycleConfig,
    UnicycleState,
    se2_step,
)


def _rk4(state: UnicycleState, vf: float, vl: float, w: float, dt: float, n: int) -> np.ndarray:
    def f(q: np.ndarray) -> np.ndarray:
        c, s = math.cos(q[2]), math.sin(q[2])
        return np.array([vf * c - vl * s, vf * s + vl * c, w])  # (2.1) plus lateral slip

    q = np.array(state, dtype=float)
    h = dt / n
    for _ in range(n):
        k1 = f(q)
        k2 = f(q + h / 2 * k1)
        k3 = f(q + h / 2 * k2)
        k4 = f(q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return q


@pytest.mark.parametrize(
    ("vf", "vl", "w"), [(0.8, 0.0, 0.0), (0.8, 0.0, 1.2), (-0.5, 0.03, -2.0), (0.3, 0.0, 1e-9)]
)
def test_exact_step_matches_fine_rk4(vf: float, vl: float, w: float) -> None:
    s0 = UnicycleState(1.0, -2.0, 0.7)
    exact = se2_step(s0, vf, vl, w, 0.5)
    ref = _rk4(s0, vf, vl, w, 0.5, 2000)
    np.testing.assert_allclose(exact[:2], ref[:2], atol=1e-10)
    assert math.remainder(exact.theta - ref[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-10)


def test_nonholonomic_constraint_without_slip() -> None:
    rob = Unicycle()
    s = UnicycleState(0.0, 0.0, 0.3)
    s1 = rob.step(s, UnicycleCommand(0.5, 0.0), 1.0)
    # ẋ sin θ - ẏ cos θ = 0 for a straight move
    assert (s1.x - s.x) * math.sin(0.3) - (s1.y - s.y) * math.cos(0.3) == pytest.approx(0.0)


def test_velocity_limits_clamp_commands() -> None:
    rob = Unicycle(UnicycleConfig(v_limit=1.0, omega_limit=2.0))
    assert rob.clamp(UnicycleCommand(5.0, -7.0)) == (1.0, -2.0)
    s1 = rob.step(UnicycleState(0.0, 0.0, 0.0), UnicycleCommand(5.0, 0.0), 1.0)
    assert s1.x == pytest.approx(1.0)


def test_disturbance_samples_stay_in_bounds_and_are_seeded() -> None:
    d = Disturbance(forward=0.03, lateral=0.0, angular=0.05)
    a = d.sample(np.random.default_rng(5), 10000)
    b = d.sample(np.random.default_rng(5), 10000)
    np.testing.assert_array_equal(a, b)
    assert np.all(np.abs(a[:, 0]) <= 0.03)
    assert np.all(a[:, 1] == 0.0)
    assert np.all(np.abs(a[:, 2]) <= 0.05)
    assert np.max(np.abs(a[:, 0])) > 0.029  # it uses the whole range


def test_bad_limits_are_rejected() -> None:
    with pytest.raises(ConfigError, match="v_limit"):
        UnicycleConfig(v_limit=-1.0)
    with pytest.raises(ConfigError, match="forward"):
        Disturbance(forward=math.nan)
