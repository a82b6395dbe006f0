"""Metrics the thesis's figure texts talk about, from recorded ticks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.reproduce.derived import (
    fraction_at,
    lyapunov_rises,
    obstacles_met,
    omega_rate_ratio,
    omega_reversals_per_s,
    settled_rms,
)


def test_omega_reversals_count_only_visible_values() -> None:
    t = np.arange(10) * 0.1
    flicker = np.array([0.01, -0.01] * 5)  # below 0.1 rad/s: not counted
    assert omega_reversals_per_s(t, flicker, 0.1) == 0.0
    swing = np.array([0.5, 0.05, -0.5, -0.5, 0.02, 0.5, 0.5, -0.2, 0.0, 0.3])
    assert omega_reversals_per_s(t, swing, 0.1) == 4 / 1.0
    assert omega_reversals_per_s(np.zeros(0), np.zeros(0), 0.1) == 0.0


def test_fraction_at_the_cutoff() -> None:
    assert fraction_at(np.array([0.8, 0.7995, 0.5, 0.8]), 0.8) == 0.75
    assert math.isnan(fraction_at(np.zeros(0), 0.8))


def test_lyapunov_rises_only_count_within_one_mode_and_goal() -> None:
    v = np.array([5.0, 4.0, 4.5, 9.0, 8.0, 8.2, 1.0])
    zeta = np.array([0, 0, 0, 1, 1, 1, 0])
    goal = np.array([0, 0, 0, 0, 0, 0, 1])
    assert lyapunov_rises(v, zeta, goal, 0) == (0.5, 1)  # 4.0 -> 4.5; the switch's rise is not
    rise, n = lyapunov_rises(v, zeta, goal, 1)
    assert n == 1 and math.isclose(rise, 0.2)
    assert lyapunov_rises(v[:1], zeta[:1], goal[:1], 0) == (0.0, 0)


def test_settled_rms_starts_at_the_first_small_error() -> None:
    t = np.arange(6, dtype=float)
    err = np.array([2.0, 1.0, 0.2, 0.1, 0.3, 0.1])
    rms, worst, at = settled_rms(t, err)
    assert at == 2.0 and worst == 0.3
    assert math.isclose(rms, math.sqrt((0.04 + 0.01 + 0.09 + 0.01) / 4))
    assert all(math.isnan(x) for x in settled_rms(t, err + 5.0))


def test_obstacles_met_counts_circles_passed_within_the_band() -> None:
    path = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]])
    centers = np.array([[5.0, 1.4], [5.0, 3.0], [20.0, 0.0]])
    radii = np.array([0.6, 0.6, 1.0])
    # surface distances 0.8, 2.4, 9.0: with r = 0.35 and a 0.5 m band, only the first is met
    assert obstacles_met(path, centers, radii, 0.35) == 1
    assert obstacles_met(path, centers, radii, 0.35, band=2.1) == 2
    assert obstacles_met(path, np.zeros((0, 2)), np.zeros(0), 0.35) == 0


def test_omega_rate_ratio_compares_avoidance_with_tracking() -> None:
    omega = np.array([0.0, 0.1, 0.2, 0.3, 1.3, 0.3, 1.3, 1.4])
    zeta = np.array([0, 0, 0, 0, 1, 1, 1, 0])
    # tracking steps 0.1 rad/tick, avoidance steps 1.0: ten times faster
    assert omega_rate_ratio(omega, zeta, 0.1) == pytest.approx(10.0)
    assert math.isnan(omega_rate_ratio(omega[:4], zeta[:4], 0.1))  # no avoidance pair
