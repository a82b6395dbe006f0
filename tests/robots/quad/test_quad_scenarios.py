"""The thesis's quad-rotor scenarios (Figs 6.1, 6.3, 6.6, 6.7) in closed loop.

Translational model: every scenario, 20 seeds of uniform disturbance within α, keeps the
minimum clearance >= r - VIOLATION_TOL and reaches the goal (Fig 6.6: stays within the stated
bounds of the moving target). Rigid body in the loop (Fig 6.5): the flown body centre keeps
clearance >= r - RIGID_TOL.
"""

from __future__ import annotations

import numpy as np
import pytest

from navstack.errors import ConfigError, UnknownNameError
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import (
    QUAD_PRESETS,
    QUAD_SCENARIOS,
    QuadRunSpec,
    run_quad,
    scenario,
    summary_line,
)
from navstack.robots.quad.shared import QuadSwitchConfig
from navstack.sim.status import ExitStatus
from navstack.world.shapes import Box, Sphere

SEEDS = range(20)
VIOLATION_TOL = 1e-3
"""Clearance may fall below r by at most this, m (1 mm)."""
RIGID_TOL = 0.0
"""The flown rigid body must stay out of the avoidance region altogether (measured >= 4.8 cm
over 10 seeds on Fig 6.7 with the 0.2 s entry latency of the qdrone preset)."""


def _clear(res: QuadResult, tol: float = VIOLATION_TOL) -> bool:
    return float(np.min(res.clearance)) >= res.r - tol


# -- registries and maps -----------------------------------------------------------------------


def test_presets_hold_the_thesis_parameters() -> None:
    sim = QUAD_PRESETS.get("thesis_sim")().model
    assert sim.u_max == (3.0, 3.0, 5.0) and sim.v_max == (4.0, 4.0, 6.0)
    assert sim.alpha == (0.1, 0.1, 0.05)
    q = QUAD_PRESETS.get("qdrone")().model
    assert q.u_max == (1.0, 1.0, 1.5) and q.v_max == (0.4, 0.4, 0.5) and q.alpha == (0.1, 0.1, 0.2)
    with pytest.raises(UnknownNameError, match="did you mean 'qdrone'"):
        QUAD_PRESETS.get("qdrom")
    with pytest.raises(UnknownNameError):
        QuadRunSpec(preset="nope")
    with pytest.raises(ConfigError):
        QuadRunSpec(plant="wheels")  # type: ignore[arg-type]


def test_scenario_maps_match_the_thesis() -> None:
    assert QUAD_SCENARIOS.names() == ["fig6_1", "fig6_3", "fig6_6", "fig6_6_takeoff", "fig6_7"]
    spec, run = scenario("fig6_1")
    assert spec.start == (0.0, 0.0, 0.0) and spec.goal == (17.0, 20.0, 10.0)
    assert spec.robot_radius == 0.2 and run.preset == "thesis_sim"
    assert spec.obstacles == (Sphere(id="sphere", center=(10.0, 10.0, 9.0), radius=3.0),)
    spec, _ = scenario("fig6_3")
    assert spec.start == (-15.0, -15.0, 5.0) and spec.goal == (15.0, 15.0, 5.0)
    assert {(o.center, o.radius) for o in spec.obstacles if isinstance(o, Sphere)} == {
        ((-7.0, -4.0, 5.0), 2.0),
        ((5.0, -1.0, 3.0), 4.0),
    }
    spec, run = scenario("fig6_6")
    assert spec.robot_radius == 0.25 and run.plant == "rigid" and run.target is not None
    assert run.target.radius == 1.0 and run.target.omega == 0.4 and run.target.center[2] == 0.5
    spec, run = scenario("fig6_7")
    assert spec.start == (-1.5, -1.5, 0.5) and spec.goal == (1.5, 1.5, 0.5)
    assert len([o for o in spec.obstacles if isinstance(o, Box)]) == 2
    assert np.allclose(np.subtract(spec.bounds_high, spec.bounds_low), (3.5, 3.5, 2.0))


def test_fig6_7_structures_block_the_straight_path() -> None:
    from navstack.world.fcl_world import World

    spec, _ = scenario("fig6_7")
    world = World.from_map(spec)
    assert not world.segment_valid(spec.start, spec.goal, spec.robot_radius)


def test_run_quad_rejects_2d_maps() -> None:
    from navstack.robots.quad.scenario import MAPS_DIR
    from navstack.world.mapfile import load_map

    with pytest.raises(ConfigError, match="3-D"):
        run_quad(load_map(MAPS_DIR / "fig3_1.yaml"))


# -- translational model, 20 seeds -------------------------------------------------------------


@pytest.mark.parametrize("name", ["fig6_1", "fig6_3", "fig6_7"])
def test_static_goal_scenarios_reach_the_goal_outside_the_region(name: str) -> None:
    for seed in SEEDS:
        spec, run = scenario(name, seed=seed, plant="translational")
        res = run_quad(spec, run)
        m = res.metrics()
        assert res.status is ExitStatus.REACHED_GOAL, (seed, summary_line(name, res))
        assert _clear(res), (seed, m.min_clearance_minus_r)
        assert m.switches <= 6, (seed, m.switches)
        assert m.peak_acceleration <= 1.0 + 1e-12
        assert m.peak_velocity_ratio <= 1.0 + 1e-6


def test_moving_target_stays_outside_the_region_and_near_the_target() -> None:
    """Fig 6.6 with the translational model over the first encounter (12 s): the target runs
    through the sphere's avoidance region, so the robot falls behind it there (bounded by
    1.2 m) and catches up after it (within 0.3 m by t = 10 s)."""
    for seed in SEEDS:
        spec, run = scenario("fig6_6", seed=seed, plant="translational", duration=12.0)
        res = run_quad(spec, run)
        assert _clear(res), (seed, res.metrics().min_clearance_minus_r)
        err = np.linalg.norm(res.position - res.reference, axis=1)
        assert float(np.max(err)) <= 1.2
        assert float(np.max(err[res.t >= 10.0])) <= 0.3


# -- the switch --------------------------------------------------------------------------------


def test_literal_switch_chatters_and_the_lookahead_switch_does_not() -> None:
    spec, run = scenario("fig6_1", switch=QuadSwitchConfig(kind="literal"), plant="translational")
    literal = run_quad(spec, run)
    spec, run = scenario("fig6_1", plant="translational")
    lookahead = run_quad(spec, run)
    assert literal.reached_goal and lookahead.reached_goal
    assert _clear(literal) and _clear(lookahead)
    assert literal.switches >= 30
    assert lookahead.switches <= 3


# -- rigid body in the loop --------------------------------------------------------------------


def test_rigid_body_in_the_loop_fig6_7() -> None:
    spec, run = scenario("fig6_7")
    assert run.plant == "rigid"
    res = run_quad(spec, run)
    m = res.metrics()
    assert res.status is ExitStatus.REACHED_GOAL, summary_line("fig6_7", res)
    assert m.min_clearance_minus_r >= -RIGID_TOL
    assert m.desired_gap_max < 0.01  # one-tick prediction of the re-anchored model
    assert res.plant == "rigid"


def test_rigid_body_in_the_loop_fig6_6() -> None:
    spec, run = scenario("fig6_6", duration=12.0)
    res = run_quad(spec, run)
    assert res.metrics().min_clearance_minus_r >= -RIGID_TOL
    err = np.linalg.norm(res.position - res.reference, axis=1)
    assert float(np.max(err)) <= 1.3
    assert float(np.max(err[res.t >= 10.0])) <= 0.35


def test_rigid_body_without_latency_can_enter_the_region() -> None:
    """Why the rigid body's switch predicts 0.2 s further: with no latency the flown body's
    braking lags the command and it enters the avoidance region on Fig 6.7."""
    spec, run = scenario("fig6_7", latency=0.0, duration=10.0)
    res = run_quad(spec, run)
    assert res.metrics().min_clearance_minus_r < 0.0


def test_model_sensing_reports_the_gap_between_desired_and_flown() -> None:
    """``sense="model"``: the switch sees the open-loop translational model, which keeps its
    own clearance; the flown body's clearance is worse by at most the desired-flown gap."""
    from navstack.world.fcl_world import World

    spec, run = scenario("fig6_7", sense="model", latency=0.0, duration=8.0)
    res = run_quad(spec, run)
    m = res.metrics()
    assert m.desired_gap_max > 0.005  # the body lags the open-loop model
    world = World.from_map(spec, include_unplanned=True)
    model_clear = []
    for p in res.desired[::5]:
        c = world.clearance(tuple(float(x) for x in p))
        assert c is not None
        model_clear.append(c.distance)
    assert min(model_clear) >= spec.robot_radius - VIOLATION_TOL
    assert m.min_clearance >= min(model_clear) - m.desired_gap_max - 1e-9


# -- results -----------------------------------------------------------------------------------


def test_result_columns_metrics_and_summary() -> None:
    spec, run = scenario("fig6_1", plant="translational")
    res = run_quad(spec, run)
    cols = res.to_columns()
    assert {"t", "x", "y", "z", "vx", "ux", "zeta", "margin", "V", "clearance"} <= set(cols)
    assert all(len(c) == res.ticks for c in cols.values())
    m = res.metrics()
    assert m.time_to_goal == pytest.approx(res.t[-1])
    assert m.time_unsafe == pytest.approx(float(np.sum(res.zeta)) * res.dt)
    assert m.path_length >= float(np.linalg.norm(np.subtract(spec.goal, spec.start))) - 0.2
    intervals = res.unsafe_intervals()
    assert len(intervals) == m.switches
    line = summary_line("fig6_1", res)
    assert "reached_goal" in line and "switches" in line
    assert np.all(np.isfinite(res.lyapunov)) and np.all(res.lyapunov >= 0)
