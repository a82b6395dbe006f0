"""The quad-rotor alternative layers on hand-made cases, and on the thesis's quad maps.

- the CBF-QP filter leaves a safe command untouched, modifies an unsafe one exactly to the
  analytic projection onto its one barrier row (the row tight), and brakes fully when the QP is
  infeasible (never the unfiltered command);
- the potential field is the tracking law when nothing is sensed, and its local minimum (a
  goal straight behind a sphere) is a hover at rest short of the sphere until the time limit,
  not an endless loop;
- both plug into the quad loop by name (QUAD_LAYERS, QuadRunSpec.layer) and keep out of the
  avoidance regions of Fig 6.3 and Fig 6.7.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from navstack.errors import ConfigError, UnknownNameError
from navstack.robots.quad.laws import Reference, tracking_command
from navstack.robots.quad.layers.apf import QuadAPFConfig, field_command
from navstack.robots.quad.layers.cbf import (
    QuadCBFConfig,
    barrier_rows,
    hocbf_filter,
    max_braking,
)
from navstack.robots.quad.layers.common import Piece, velocity_cutoff
from navstack.robots.quad.scenario import QUAD_LAYERS, QUAD_PRESETS, QuadRunSpec, run_quad, scenario
from navstack.robots.quad.shared import QuadControllerConfig, QuadSharedController
from navstack.world.shapes import Sphere
from navstack.world.spec import MapSpec

THESIS = QUAD_PRESETS.get("thesis_sim")().model
QDRONE = QUAD_PRESETS.get("qdrone")().model


def _piece(distance: float, normal: tuple[float, float, float]) -> Piece:
    n = np.asarray(normal, dtype=float)
    n /= np.linalg.norm(n)
    return Piece(distance, np.zeros(3), n, "o")


def test_default_gain_keeps_one_row_feasible_at_top_speed() -> None:
    cfg = QuadCBFConfig(radius=0.2, model=THESIS)
    v_cap = float(np.linalg.norm(THESIS.v_max))
    assert cfg.k == pytest.approx((3.0 - THESIS.alpha_max) / v_cap)
    # at the edge of the set (ψ_1 = 0) at top speed, straight at a plane along each axis
    for axis in range(3):
        n = np.zeros(3)
        n[axis] = 1.0
        h = v_cap / cfg.k
        v = -v_cap * n  # approaching at the largest speed the cut-off allows
        _, b = barrier_rows(v, [Piece(h + cfg.buffer, np.zeros(3), n, "o")], cfg)
        assert b[0] <= THESIS.u_max[axis] + 1e-9


def test_cbf_leaves_a_safe_command_untouched() -> None:
    cfg = QuadCBFConfig(radius=0.2, model=THESIS)
    v = np.array([1.0, 0.0, 0.0])
    u = np.array([0.5, -0.2, 0.1])
    # a plane 5 m behind the robot's direction of travel, and one far ahead
    found = [_piece(5.0, (1.0, 0.0, 0.0)), _piece(30.0, (-1.0, 0.0, 0.0))]
    res = hocbf_filter(v, u, found, cfg, 0.01)
    assert res.status == "untouched"
    np.testing.assert_array_equal(res.u, u)
    assert res is not None and bool(np.all(res.rows @ u >= res.bounds))


def test_cbf_modifies_an_unsafe_command_just_enough() -> None:
    cfg = QuadCBFConfig(radius=0.2, model=THESIS)
    n = np.array([-1.0, 0.0, 0.0])  # the region is ahead in +x: its normal points back at us
    v = np.array([2.0, 0.5, 0.0])
    u_n = np.array([1.0, 0.3, -0.2])
    found = [Piece(6.0, np.array([6.0, 0.0, 0.0]), n, "ahead")]
    a, b = barrier_rows(v, found, cfg)
    assert float(a[0] @ u_n) < b[0]  # unsafe as commanded
    res = hocbf_filter(v, u_n, found, cfg, 0.01)
    assert res.status == "filtered"
    # the minimum-norm change: the projection onto the half-space a·u >= b
    expected = u_n + (b[0] - a[0] @ u_n) / float(a[0] @ a[0]) * a[0]
    assert bool(np.all(np.abs(expected) <= np.asarray(THESIS.u_max)))  # the box is not active
    np.testing.assert_allclose(res.u, expected, atol=1e-9)
    assert float(a[0] @ res.u) == pytest.approx(b[0], abs=1e-9)  # tight: no more than needed
    # only the component along the normal changed
    np.testing.assert_allclose(res.u[1:], u_n[1:], atol=1e-12)


def test_cbf_infeasible_qp_brakes_fully_never_the_unfiltered_command() -> None:
    cfg = QuadCBFConfig(radius=0.2, model=QDRONE)
    v = np.array([0.4, -0.3, 0.1])
    u_n = np.array([1.0, 0.0, 0.0])
    # two planes on either side, both already violated: no command keeps both rows
    found = [_piece(-0.05, (-1.0, 0.0, 0.0)), _piece(-0.05, (1.0, 0.0, 0.0))]
    res = hocbf_filter(v, u_n, found, cfg, 0.01)
    assert res.status == "fallback"
    np.testing.assert_allclose(res.u, [-1.0, 1.0, -1.5])
    assert not np.allclose(res.u, u_n)
    # an axis slower than one tick of braking is stopped exactly
    slow = max_braking(np.array([0.005, 0.0, -2.0]), np.array([1.0, 1.0, 1.5]), 0.01)
    np.testing.assert_allclose(slow, [-0.5, 0.0, 1.5])


def test_cbf_config_errors_are_one_line() -> None:
    with pytest.raises(ConfigError, match="gain"):
        QuadCBFConfig(radius=0.2, model=THESIS, gain=-1.0)
    with pytest.raises(ConfigError, match="buffer"):
        QuadCBFConfig(radius=0.2, model=THESIS, buffer=float("nan"))


def test_velocity_cutoff_is_the_shared_controllers() -> None:
    shared = QuadSharedController(QuadControllerConfig(radius=0.25, model=QDRONE))
    rng = np.random.default_rng(3)
    for _ in range(300):
        u = rng.uniform(-2, 2, 3)
        v = rng.uniform(-0.7, 0.7, 3)
        np.testing.assert_array_equal(
            velocity_cutoff(u, v, 0.01, QDRONE), shared.velocity_cutoff(u, v, 0.01)
        )


def test_apf_is_the_tracking_law_when_nothing_is_sensed_or_in_range() -> None:
    cfg = QuadAPFConfig(radius=0.25, model=QDRONE)
    ref = Reference(np.array([1.0, 0.5, 0.2]), np.zeros(3), np.zeros(3))
    p, v = np.zeros(3), np.array([0.1, 0.0, -0.1])
    alpha, u_max = np.asarray(QDRONE.alpha), np.asarray(QDRONE.u_max)
    for found in ([], [_piece(cfg.influence + 0.01, (1.0, 0.0, 0.0))]):
        u, u_track, active = field_command(p, v, ref, found, cfg)
        assert not active
        np.testing.assert_allclose(u, tracking_command(p, v, ref, alpha, u_max))
        np.testing.assert_allclose(u_track, u)
    u, _, active = field_command(p, v, ref, [_piece(0.3, (-1.0, 0.0, 0.0))], cfg)
    assert active and u[0] < tracking_command(p, v, ref, alpha, u_max)[0]  # pushed back


def test_apf_local_minimum_is_a_hover_that_the_stall_rule_ends() -> None:
    """A goal straight behind a sphere, no disturbance: attraction and repulsion balance on the
    line; the run rests short of the sphere, and the one loop's stall rule (no 0.25 m of
    progress in 30 s) ends it ``stalled`` before its time limit."""
    spec = MapSpec(
        name="apf_trap",
        dim=3,
        bounds_low=(-5.0, -5.0, -5.0),
        bounds_high=(15.0, 5.0, 5.0),
        robot_radius=0.25,
        start=(0.0, 0.0, 0.0),
        start_heading=0.0,
        goal=(10.0, 0.0, 0.0),
        obstacles=(Sphere(id="ball", center=(5.0, 0.0, 0.0), radius=1.0),),
    )
    run = QuadRunSpec(preset="qdrone", layer="apf", disturbance="none", duration=40.0)
    res = run_quad(spec, run)
    m = res.metrics()
    assert m.status == "stalled" and not m.reached_goal
    assert res.ticks < 4000  # ended by the stall rule, not at its limit
    assert m.min_clearance_minus_r > 0.0
    end = res.position[-1]
    assert 3.0 < end[0] < 5.0 - 1.0 - 0.25 and abs(end[1]) < 1e-6 and abs(end[2]) < 1e-6
    assert float(np.linalg.norm(res.velocity[-1])) < 1e-3  # at rest in the well
    assert np.all(res.zeta[-100:] == 1)  # the repulsion holds it there


def test_layers_by_name_with_did_you_mean() -> None:
    assert set(QUAD_LAYERS.names()) == {"shared", "apf", "cbf"}
    with pytest.raises(UnknownNameError, match="did you mean 'cbf'"):
        QuadRunSpec(layer="cbff")
    with pytest.raises(UnknownNameError, match="quad avoidance layer 'dwa'"):
        QuadRunSpec(layer="dwa")


LEAVE_THE_MAP = {("fig6_3", "cbf"), ("fig6_7", "apf"), ("fig6_7", "cbf")}
"""Runs that leave the map's bounds (the bounds end a run ``out_of_bounds``): the CBF filter
climbs or swings wide of Fig 6.3's spheres, and both layers pass Fig 6.7's wall_b on the far
side, a few mm beyond x = 1.75 m; neither layer knows the bounds. Measured, seed 1."""


@pytest.mark.parametrize("layer", ["apf", "cbf"])
@pytest.mark.parametrize("name", ["fig6_3", "fig6_7"])
def test_thesis_maps_are_flown_clear_of_the_regions(name: str, layer: str) -> None:
    spec, run = scenario(name)
    res = run_quad(spec, replace(run, layer=layer, plant="translational", seed=1))
    m = res.metrics()
    expected = "out_of_bounds" if (name, layer) in LEAVE_THE_MAP else "reached_goal"
    assert m.status == expected, (name, layer, m.status)
    assert m.min_clearance_minus_r > 0.0
    assert 0.0 < m.fraction_unsafe < 1.0 or layer == "apf" or expected == "out_of_bounds"


def test_cbf_rows_use_the_velocity_relative_to_a_moving_region() -> None:
    """ḣ = n·(v − v_o): a region approaching at v_o asks exactly 2 k n·v_o more, the same
    as the robot flying at it with −v_o; a static region is unchanged."""
    cfg = QuadCBFConfig(radius=0.2, model=THESIS)
    n = np.array([1.0, 0.0, 0.0])
    v = np.array([-0.3, 0.1, 0.0])
    vo = np.array([0.5, 0.0, 0.2])  # closing at 0.5 m/s along the normal
    still = Piece(2.0, np.zeros(3), n, "o")
    moving = Piece(2.0, np.zeros(3), n, "o", vo)
    _, b0 = barrier_rows(v, [still], cfg)
    _, b1 = barrier_rows(v, [moving], cfg)
    _, b2 = barrier_rows(v - vo, [still], cfg)
    assert b1[0] - b0[0] == pytest.approx(2.0 * cfg.k * 0.5, abs=1e-12)
    assert b1[0] == pytest.approx(b2[0], abs=1e-12)


@pytest.mark.parametrize("layer", ["cbf", "apf"])
def test_quad_layers_fly_clear_of_moving_spheres(layer: str) -> None:
    from pathlib import Path

    from navstack.world.mapfile import load_map

    spec = load_map(Path(__file__).resolve().parents[3] / "maps" / "quad_moving.yaml")
    res = run_quad(spec, QuadRunSpec(layer=layer, seed=0))
    assert res.metrics().min_clearance_minus_r >= 0.0
