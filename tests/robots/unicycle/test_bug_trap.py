"""Thesis Fig 3.5/3.6: the Bug Trap. Controller alone stays trapped; RRT + sequencer gets out
(the thesis's Algorithm 1: one plan, waypoint by waypoint); the default path following with
replanning gets out too, keeping the plan's margin."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from navstack.mission import run_mission
from navstack.planning import load_preset
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sequencing import SequencerConfig
from navstack.sequencing.navigator import ReplanConfig
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

MAPS = Path(__file__).resolve().parents[3] / "maps"
SEEDS = range(10)
THESIS = {"sequencer": SequencerConfig(follow="waypoints"), "replan": ReplanConfig(enabled=False)}
"""The thesis's Algorithm 1: one plan, handed over waypoint by waypoint."""


@pytest.fixture(scope="module")
def spec() -> MapSpec:
    return load_map(MAPS / "bug_trap.yaml")


@pytest.mark.parametrize("seed", SEEDS)
def test_the_controller_alone_stays_trapped(spec: MapSpec, seed: int) -> None:
    mission = run_mission(
        spec, RunSpec(seed=seed, sim=SimConfig(duration=400.0)), use_planner=False
    )
    res = mission.sim
    assert res is not None and mission.plan is None
    assert res.status is ExitStatus.STALLED  # a defined exit status, well before the limit
    assert res.t[-1] < 400.0
    # trapped: it never got out of the trap's box (x in [51.5, 72.5], y in [37, 63])
    x, y = res.state[:, 0], res.state[:, 1]
    assert np.all((x > 51.5) & (x < 72.5) & (y > 37.0) & (y < 63.0))
    assert res.metrics().min_clearance_minus_r >= -1e-3  # and yet it stayed safe


@pytest.mark.parametrize("seed", SEEDS)
def test_rrt_sequencer_and_shared_control_reach_the_goal_safely(spec: MapSpec, seed: int) -> None:
    mission = run_mission(
        spec,
        RunSpec(seed=seed, sim=SimConfig(duration=120.0)),
        load_preset("rrt"),
        extend_duration=True,
        **THESIS,  # type: ignore[arg-type]
    )
    assert mission.plan is not None and mission.plan.solved
    res = mission.sim
    assert res is not None
    assert res.status is ExitStatus.REACHED_GOAL, res.status
    m = res.metrics()
    # measured on the true geometry, unplanned obstacles included
    assert m.min_clearance_minus_r >= -1e-3
    assert res.goal_index[-1] == mission.plan.path.shape[0] - 1


def test_the_unplanned_obstacles_are_met_on_the_way(spec: MapSpec) -> None:
    """Over the seeds, the run switches to avoidance near unplanned obstacles at least once."""
    unplanned_only = World.from_map(replace(spec, obstacles=()), include_unplanned=True)
    met = 0
    for seed in range(4):
        mission = run_mission(
            spec,
            RunSpec(seed=seed),
            load_preset("rrt"),
            extend_duration=True,
            **THESIS,  # type: ignore[arg-type]
        )
        assert mission.sim is not None
        res = mission.sim
        for k in np.flatnonzero(np.diff(res.zeta.astype(int)) == 1) + 1:
            c = unplanned_only.clearance(tuple(res.state[k, :2]))
            met += c is not None and c.distance < 3.0
    assert met >= 1


@pytest.mark.parametrize("seed", range(4))
def test_path_following_and_replanning_reach_the_goal_keeping_the_margin(
    spec: MapSpec, seed: int
) -> None:
    """The default: a target along the plan, and a replan round the unplanned rocks the plan
    runs into. Every run arrives, replans at least once over the seeds' rocks, and keeps
    clear of the regions."""
    mission = run_mission(spec, RunSpec(seed=seed), load_preset("rrt"), extend_duration=True)
    res = mission.sim
    assert res is not None and res.status is ExitStatus.REACHED_GOAL, res and res.status
    assert res.metrics().min_clearance_minus_r >= -1e-3
    m = mission.metrics()
    assert m["replans"] == len(mission.replans) <= 5
    for r in mission.replans:
        assert r.reason in ("blocked", "stalled") and r.remembered >= 1
        if r.status == "exact":  # a new plan from where the robot was, to the goal
            assert np.allclose(r.path[-1], spec.goal) and r.length > 0
