"""Another obstacle's barrier row that ``_inert`` calls inert is met by every command in the box
of limits (property test of the bound on ``ġ_k`` the near obstacles' refinement is skipped by).

At surface points of random spheres and rotated boxes, for random states and barrier rates,
wherever ``shared_kernel._inert`` is given the point's own margin and distance and answers
inert, the row ``shared_avoidance`` would build there (``margin_rate``'s drift ``c`` and
gradient ``G``) satisfies ``c + G · (u - δ) >= -κ g`` for the worst ``u`` in the box and the
worst ``δ``: ``c - Σ_i |G_i| (u_i,max + α_i) >= -κ g``. The bound without its turning term
``T``, or with half of ``R``, fails this test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.robots.quad import shared_kernel as sk
from navstack.robots.quad.geometry import make_region
from navstack.robots.quad.laws_kernel import margin_rate
from navstack.robots.quad.search_kernel import closest_point, coarse, margins
from navstack.world.shapes import Box, Sphere

PRESETS = (
    (np.array([3.0, 3.0, 5.0]), np.array([0.1, 0.1, 0.05]), 6.0),  # thesis_sim
    (np.array([1.0, 1.0, 1.5]), np.array([0.1, 0.1, 0.2]), 0.6),  # Q-Drone
)


def _prm(u_max: np.ndarray, alpha: np.ndarray, rate: float) -> np.ndarray:
    """The settings ``_inert`` reads, as ``shared.controller_params`` fills them."""
    prm = np.zeros(sk.P_SIZE)
    a_max = float(np.linalg.norm(alpha))
    prm[sk.P_DECEL] = float(np.min(u_max)) - a_max
    prm[sk.P_ALPHA_MAX] = a_max
    prm[sk.P_REACH_GAIN] = float(np.linalg.norm(u_max + alpha))
    prm[sk.P_RATE] = rate
    prm[sk.P_UMAX : sk.P_UMAX + 3] = u_max
    prm[sk.P_ALPHA : sk.P_ALPHA + 3] = alpha
    return prm


def _region(rng: np.random.Generator, i: int) -> tuple[np.ndarray, np.ndarray]:
    """A random sphere (even ``i``) or rotated box grown by r = 0.2 m: (params, samples)."""
    if i % 2 == 0:
        ob: Sphere | Box = Sphere(id="s", center=(0.0, 0.0, 0.0), radius=rng.uniform(0.2, 1.5))
    else:
        ob = Box(
            id="b",
            center=(0.0, 0.0, 0.0),
            size=tuple(rng.uniform(0.2, 2.5, 3)),
            yaw=float(rng.uniform(-math.pi, math.pi)),
            pitch=float(rng.uniform(-0.6, 0.6)),
        )
    reg = make_region(ob, 0.2)
    return reg.params, np.asarray(reg.samples, dtype=np.float64).reshape(-1, 3)


@pytest.mark.parametrize("preset", range(len(PRESETS)))
def test_inert_rows_cannot_bind(preset: int) -> None:
    u_max, alpha, vmax = PRESETS[preset]
    a_max = float(np.linalg.norm(alpha))
    rng = np.random.default_rng(20261217 + preset)
    inert = checked = 0
    worst_slack = math.inf
    for trial in range(160):
        params, smp = _region(rng, trial)
        p = rng.normal(size=3)
        p *= rng.uniform(0.3, 6.0) / np.linalg.norm(p)
        v = rng.uniform(-1.0, 1.0, 3) * vmax
        if rng.uniform() < 0.7:  # often toward the obstacle, fast
            v = -p / np.linalg.norm(p) * rng.uniform(0.3, 1.0) * vmax + 0.3 * v
        prm = _prm(u_max, alpha, float(rng.uniform(0.3, 15.0)))
        pts, _ = coarse(params, smp, p)
        best, _, _, _ = closest_point(params, smp, p, v, u_max, a_max, True, 1, 1e-2)
        pts = np.vstack([pts, best[None, :]])
        g, d = margins(p, v, pts, u_max, a_max)
        c, grad = margin_rate(p, v, pts, u_max, a_max)
        speed = float(np.linalg.norm(v))
        for k in range(pts.shape[0]):
            checked += 1
            if not sk._inert(prm, speed, float(g[k]), float(d[k])):
                continue
            inert += 1
            worst_rate = c[k] - float(np.abs(grad[k]) @ (u_max + alpha))
            slack = worst_rate + prm[sk.P_RATE] * g[k]
            worst_slack = min(worst_slack, slack)
            assert slack >= 0.0, (trial, k, g[k], d[k], speed, worst_rate)
    # the test reaches the bound's edge: many rows inert, and some of them only just
    assert inert > 0.2 * checked
    assert worst_slack < 2.0  # m/s: thesis_sim ~1.2, Q-Drone ~0.3


def test_inert_needs_a_positive_rate_and_distance() -> None:
    u_max, alpha, _ = PRESETS[0]
    prm = _prm(u_max, alpha, 2.0)
    assert sk._inert(prm, 1.0, 50.0, 5.0)
    assert not sk._inert(prm, 1.0, 50.0, 0.0)  # no distance bound
    assert not sk._inert(prm, 1.0, math.nan, 5.0)
    assert not sk._inert(_prm(u_max, alpha, 0.0), 1.0, 50.0, 5.0)  # no barrier rate
    assert not sk._inert(prm, 1.0, 0.1, 5.0)  # a margin within reach of the rate
