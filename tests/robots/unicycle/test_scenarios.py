"""Thesis Fig 3.1 and Fig 3.2: both laws, 20 disturbance seeds each, reach the goal and never
enter the avoidance region (tolerance 1 mm, measured on the true geometry every tick)."""

from __future__ import annotations

from pathlib import Path

import pytest

from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.sim.status import ExitStatus
from navstack.world.mapfile import load_map

MAPS = Path(__file__).resolve().parents[3] / "maps"
TOL = 1e-3  # m: documented numerical tolerance on "never enters the avoidance region"
SEEDS = range(20)


@pytest.mark.parametrize("law", ["saturation", "sensor_noise"])
@pytest.mark.parametrize("map_name", ["fig3_1.yaml", "obstacle_field.yaml"])
def test_reaches_goal_outside_avoidance_region(map_name: str, law: str) -> None:
    spec = load_map(MAPS / map_name)
    switches = []
    for seed in SEEDS:
        res = run_unicycle(spec, RunSpec(law=law, seed=seed))
        m = res.metrics()
        assert res.status is ExitStatus.REACHED_GOAL, (seed, m)
        assert m.min_clearance_minus_r >= -TOL, (seed, m)
        switches.append(m.switches)
    assert min(switches) >= 1  # the obstacle really was in the way


def test_obstacle_field_forces_several_switches() -> None:
    spec = load_map(MAPS / "obstacle_field.yaml")
    m = run_unicycle(spec, RunSpec(seed=0)).metrics()
    assert m.switches >= 4


def test_seed_reproduces_the_run_and_different_seeds_differ() -> None:
    spec = load_map(MAPS / "fig3_1.yaml")
    a = run_unicycle(spec, RunSpec(seed=3))
    b = run_unicycle(spec, RunSpec(seed=3))
    c = run_unicycle(spec, RunSpec(seed=4))
    assert a.metrics() == b.metrics()
    assert (a.state == b.state).all()
    assert a.state.shape != c.state.shape or (a.state != c.state).any()


def test_lyapunov_decreases_while_tracking_in_free_space() -> None:
    """Away from obstacles and the goal ball, V (2.17) falls tick after tick."""
    spec = load_map(MAPS / "fig3_1.yaml")
    res = run_unicycle(spec, RunSpec(seed=0))
    z = res.zeta
    v = res.lyapunov
    # the last tracking stretch (after the final switch back to ζ = 0) down to V = 1 m²
    last = int(max(i for i in range(1, res.ticks) if z[i - 1] == 1 and z[i] == 0))
    seg = v[last + 10 :]
    seg = seg[seg > 1.0]
    assert len(seg) > 100
    assert (seg[1:] <= seg[:-1] + 1e-9).all()
