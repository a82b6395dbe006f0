"""Translational model (4.1), tracking law (5.14)/(5.21), avoidance law (5.9), V (5.7), and the
proof conditions u_i,max > 2(r̈_max + α_i) and ||U_n,max|| > α_max on both sides."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.quad.geometry import make_region
from navstack.robots.quad.laws import (
    CircleTarget,
    Reference,
    StaticGoal,
    avoidance_command,
    lyapunov,
    lyapunov_rate,
    tracking_command,
)
from navstack.robots.quad.sensing import Candidate
from navstack.robots.quad.shared import (
    QuadControllerConfig,
    QuadSharedController,
    QuadSwitchConfig,
)
from navstack.robots.quad.translational import (
    InputDisturbance,
    TranslationalConfig,
    TranslationalModel,
    TranslationalState,
)
from navstack.world.shapes import Box

CFG = TranslationalConfig(u_max=(3.0, 3.0, 5.0), v_max=(4.0, 4.0, 6.0), alpha=(0.1, 0.1, 0.05))


# -- the model ---------------------------------------------------------------------------------


def test_model_is_exact_for_a_held_command_and_subtracts_the_disturbance() -> None:
    m = TranslationalModel(TranslationalConfig(u_max=(3.0, 3.0, 5.0), v_max=None, alpha=(0, 0, 0)))
    s = TranslationalState(np.array([1.0, 2.0, 3.0]), np.array([0.5, -1.0, 0.0]))
    u = np.array([1.0, 2.0, -4.0])
    d = np.array([0.1, -0.2, 0.3])
    out = m.step(s, u, 0.5, d)
    a = u - d  # (4.1): p̈ = u - δ
    np.testing.assert_allclose(out.velocity, s.velocity + a * 0.5)
    np.testing.assert_allclose(out.position, s.position + s.velocity * 0.5 + 0.5 * a * 0.25)
    # ten small steps = one big step
    t = s
    for _ in range(10):
        t = m.step(t, u, 0.05, d)
    np.testing.assert_allclose(t.position, out.position, atol=1e-12)


def test_model_saturates_the_command_and_cuts_the_velocity_off() -> None:
    m = TranslationalModel(CFG)
    s = m.initial(np.zeros(3))
    out = m.step(s, np.array([10.0, -10.0, 0.0]), 0.1)
    np.testing.assert_allclose(out.velocity, [0.3, -0.3, 0.0])  # |u| <= u_max
    # from 3.9 m/s, +3 m/s² for 0.1 s: reaches 4 after 1/30 s, then coasts
    s = TranslationalState(np.zeros(3), np.array([3.9, 0.0, 0.0]))
    out = m.step(s, np.array([3.0, 0.0, 0.0]), 0.1)
    assert out.velocity[0] == pytest.approx(4.0)
    ts = 0.1 / 3.0
    assert out.position[0] == pytest.approx(3.9 * ts + 1.5 * ts * ts + 4.0 * (0.1 - ts))


def test_disturbance_stays_within_alpha_and_is_seeded() -> None:
    for kind in ("uniform", "constant"):
        d = InputDisturbance(alpha=(0.1, 0.1, 0.05), kind=kind)  # type: ignore[arg-type]
        a = d.sample(np.random.default_rng(3), 2000)
        assert np.all(np.abs(a) <= np.array([0.1, 0.1, 0.05]) + 1e-15)
        np.testing.assert_array_equal(a, d.sample(np.random.default_rng(3), 2000))
    assert not np.any(
        InputDisturbance(alpha=(0.1, 0.1, 0.1), kind="none").sample(np.random.default_rng(0), 5)
    )


@pytest.mark.parametrize(
    "kwargs",
    [
        {"u_max": (3.0, 0.0, 5.0), "v_max": None, "alpha": (0.1, 0.1, 0.1)},
        {"u_max": (3.0, 3.0, 5.0), "v_max": (4.0, -1.0, 6.0), "alpha": (0.1, 0.1, 0.1)},
        {"u_max": (3.0, 3.0, 5.0), "v_max": None, "alpha": (0.1, math.nan, 0.1)},
    ],
)
def test_model_config_errors_name_the_field(kwargs: dict[str, object]) -> None:
    with pytest.raises(ConfigError):
        TranslationalConfig(**kwargs)  # type: ignore[arg-type]


# -- tracking law and V ------------------------------------------------------------------------


def test_tracking_law_is_the_velocity_form_saturated() -> None:
    ref = Reference(np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.2, 0.0]), np.array([0.0, 0.0, 0.1]))
    alpha, u_max = np.array([0.1, 0.1, 0.05]), np.array([3.0, 3.0, 5.0])
    u = tracking_command(np.zeros(3), np.array([0.0, 0.0, 0.1]), ref, alpha, u_max)
    # u_i = ε_i + r̈_i + (1 + α_i) ε̇_i
    np.testing.assert_allclose(u, [1.0, 1.1 * 0.2, 0.1 + 1.05 * (-0.1)])
    far = tracking_command(np.array([-50.0, 0.0, 0.0]), np.zeros(3), ref, alpha, u_max)
    assert far[0] == pytest.approx(3.0)


def test_lyapunov_derivative_bound_holds_for_the_velocity_form_not_for_5_21_as_printed() -> None:
    """With u = ε + r̈ + (1 + α) ε̇ (unsaturated), (5.8) gives V̇ = Σ -(1+α_i) ε̇_i² + ε̇_i δ_i
    <= Σ α_i² / (4 (1 + α_i)); the printed (5.21) term ε_i α_i leaves -α_i ε_i ε̇_i in V̇,
    which is positive and unbounded for large ε_i against ε̇_i."""
    rng = np.random.default_rng(0)
    alpha = np.array([0.1, 0.1, 0.05])
    bound = float(np.sum(alpha**2 / (4 * (1 + alpha))))
    worst_ours, worst_printed = -math.inf, -math.inf
    for _ in range(5000):
        err = np.concatenate(
            [
                rng.normal(size=3) * rng.uniform(0.01, 100.0),
                rng.normal(size=3) * rng.uniform(0.01, 5.0),
            ]
        )
        r_dd = rng.normal(size=3)
        delta = rng.uniform(-alpha, alpha)
        e, de = err[:3], err[3:]
        ours = e + r_dd + (1 + alpha) * de
        printed = e + r_dd + de + e * alpha
        worst_ours = max(worst_ours, lyapunov_rate(err, ours, r_dd, delta))
        worst_printed = max(worst_printed, lyapunov_rate(err, printed, r_dd, delta))
    assert worst_ours <= bound + 1e-12
    assert worst_printed > 1.0
    assert lyapunov(np.arange(6.0)) == pytest.approx(0.5 * 55.0)


def _follow_circle(rdd: float, seconds: float = 60.0) -> np.ndarray:
    """Track a circle of radius 1 (from its centre, at rest) with u_max = 1, α = (0.1, 0.1, 0.2)
    and a bang disturbance at the bound; returns the error over time."""
    cfg = TranslationalConfig(u_max=(1.0, 1.0, 1.5), v_max=None, alpha=(0.1, 0.1, 0.2))
    model = TranslationalModel(cfg)
    target = CircleTarget(center=(0.0, 0.0, 0.5), radius=1.0, omega=math.sqrt(rdd))
    assert target.max_acceleration == pytest.approx(rdd)
    a, u_max = np.asarray(cfg.alpha), np.asarray(cfg.u_max)
    s = model.initial(np.array([0.0, 0.0, 0.5]))
    errs = []
    for k in range(int(seconds / 0.01)):
        t = k * 0.01
        u = tracking_command(s.position, s.velocity, target(t), a, u_max)
        s = model.step(s, u, 0.01, a * np.sign(np.sin(0.7 * t + np.arange(3))))
        errs.append(float(np.linalg.norm(s.position - target(t + 0.01).position)))
    return np.array(errs)


def test_saturation_condition_on_both_sides() -> None:
    """u_max > 2 (r̈_max + α) (section 5.4.2.4) is sufficient, not necessary: with it the error
    settles in the UUB region (|ε_i| <= α_i at rest: ||α|| = 0.245 m); r̈_max = 0.64 breaks it
    (2 (0.64 + 0.1) > 1) and the error still settles there; only once r̈_max + α_i >= u_max,i
    can the robot no longer follow and the error stays large."""
    tail = slice(-2000, None)
    assert float(np.max(_follow_circle(0.16)[tail])) < 0.3
    assert float(np.max(_follow_circle(0.64)[tail])) < 0.3
    assert float(np.median(_follow_circle(1.2)[tail])) > 0.4


# -- avoidance law, ||U_n,max|| > α_max --------------------------------------------------------


def test_avoidance_command_brakes_away_from_p_n() -> None:
    u_max = np.array([3.0, 3.0, 5.0])
    u = avoidance_command(np.zeros(3), np.array([2.0, 0.0, 0.0]), np.array([-1.0, 0, 0]), u_max)
    np.testing.assert_allclose(u, [-3.0, 0.0, 0.0])
    # on / inside the surface: along the outward normal
    u = avoidance_command(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, 1.0]), u_max)
    np.testing.assert_allclose(u, [0.0, 0.0, 5.0])


def _brake_run(u_max: float, alpha: float) -> float:
    """Head at 1 m/s for a wall, the disturbance pushing toward it at its bound; returns the
    smallest clearance minus r."""
    cfg = TranslationalConfig(u_max=(u_max,) * 3, v_max=None, alpha=(alpha, 0.0, 0.0))
    ctl = QuadSharedController(QuadControllerConfig(radius=0.2, model=cfg))
    model = TranslationalModel(cfg)
    wall = Box(id="w", center=(10.5, 0.0, 0.0), size=(1.0, 12.0, 12.0))
    region = make_region(wall, 0.2)
    s = TranslationalState(np.array([6.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    goal = StaticGoal((20.0, 0.0, 0.0))  # straight through the wall
    mem = ctl.initial_memory()
    worst = math.inf
    delta = np.array([-alpha, 0.0, 0.0])  # p̈ = u - δ: pushes toward +x
    for k in range(600):
        gap = 10.0 - float(s.position[0])
        worst = min(worst, gap - 0.2)
        if gap <= 0:
            break
        cand = [Candidate(region, gap, s.position.copy())]
        u, mem, _ = ctl.step(s.position, s.velocity, k * 0.01, goal, cand, 0.01, mem)
        s = model.step(s, u, 0.01, delta)
    return worst


def test_u_n_max_must_exceed_alpha_max() -> None:
    """||U_n,max|| > α_max (section 5.4.1): with u_max 0.5 against a 0.3 push the robot stops
    outside the region; with u_max 0.5 against a 0.6 push it cannot, and enters it."""
    assert _brake_run(0.5, 0.3) >= -1e-3
    assert _brake_run(0.5, 0.6) < -0.1


def test_switch_config_errors() -> None:
    with pytest.raises(ConfigError):
        QuadSwitchConfig(kind="sometimes")  # type: ignore[arg-type]
    with pytest.raises(ConfigError):
        QuadSwitchConfig(entry_margin=0.1, exit_margin=0.05)
    with pytest.raises(ConfigError):
        QuadSwitchConfig(latency=-1.0)
    with pytest.raises(ConfigError):
        QuadControllerConfig(radius=0.0, model=CFG)


def test_velocity_cutoff_on_the_command() -> None:
    ctl = QuadSharedController(QuadControllerConfig(radius=0.2, model=CFG))
    v = np.array([3.99, -4.5, 0.0])
    u = ctl.velocity_cutoff(np.array([3.0, -3.0, 2.0]), v, 0.01)
    assert u[0] == pytest.approx(1.0)  # only up to the cut-off
    assert u[1] == pytest.approx(3.0)  # beyond it: pulled back (within u_max)
    assert u[2] == pytest.approx(2.0)
