"""3-D plan-and-execute: OMPL plans in 3-D, the quad-rotor flies the waypoints."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from navstack.cli import main
from navstack.mission import planner_world, run_mission
from navstack.planning import load_preset, path_is_valid
from navstack.robots.quad.scenario import scenario
from navstack.sequencing import SequencerConfig
from navstack.sim.status import ExitStatus

MAPS = Path(__file__).resolve().parents[3] / "maps"


@pytest.mark.parametrize("seed", range(3))
def test_fig6_3_planned_and_flown_safely(seed: int) -> None:
    spec, run = scenario("fig6_3", seed=seed)
    # the thesis's configuration: one vertex at a time, its avoidance law without the slide
    # (with the slide, seed 1 slides under a sphere along the floor: the test below)
    run = replace(run, avoidance=replace(run.avoidance, slide=False))
    waypoints = SequencerConfig(follow="waypoints")
    mission = run_mission(spec, run, load_preset("rrt"), sequencer=waypoints)
    assert mission.plan is not None and mission.plan.solved
    assert mission.plan.path.shape[1] == 3
    assert path_is_valid(planner_world(spec), mission.plan.path, spec.robot_radius + 0.25)
    assert mission.status is ExitStatus.REACHED_GOAL
    m = mission.metrics()
    assert m["min_clearance_minus_r"] >= -1e-3
    sim = mission.sim
    assert sim is not None
    # the controller was handed the plan's waypoints, ending with the goal
    assert np.allclose(sim.reference[-1], spec.goal)
    handed = {tuple(np.round(p, 9)) for p in sim.reference}
    assert handed <= {tuple(np.round(p, 9)) for p in mission.plan.path}
    # the sequencer's waypoint index is recorded, moves forward only and ends on the goal
    assert (np.diff(sim.goal_index) >= 0).all() and sim.goal_index[0] == 1
    assert sim.goal_index[-1] == mission.plan.path.shape[0] - 1
    assert m["waypoints_reached"] == mission.plan.path.shape[0] - 1


def test_fig6_3_with_the_slide_stays_inside_the_bounds_and_arrives() -> None:
    """Seed 1 with the slide, one vertex at a time: the slide takes the quad under the large
    sphere and down along it; without the bounds as barrier rows it left the flight space
    through the floor (``out_of_bounds`` at t = 9.4 s). With them it slides along the floor,
    7 mm above it, and arrives."""
    spec, run = scenario("fig6_3", seed=1)
    run = replace(run, avoidance=replace(run.avoidance, slide=True))
    waypoints = SequencerConfig(follow="waypoints")
    mission = run_mission(spec, run, load_preset("rrt"), sequencer=waypoints)
    assert mission.status is ExitStatus.REACHED_GOAL
    assert mission.metrics()["min_clearance_minus_r"] >= -1e-3
    sim = mission.sim
    assert sim is not None
    low, high = np.asarray(spec.bounds_low), np.asarray(spec.bounds_high)
    inside = np.minimum(sim.position - low, high - sim.position)
    assert float(np.min(inside)) >= 0.0
    assert float(np.min(sim.position[:, 2])) < low[2] + 0.1  # it did fly along the floor


def test_cli_runs_a_3d_map_with_the_quad(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "q"
    assert main(["run", str(MAPS / "fig6_3.yaml"), "--out", str(out), "--no-figures"]) == 0
    text = capsys.readouterr().out
    assert "quad-rotor (thesis_sim, translational)" in text and "rrt: exact" in text
    # one layout for every robot: metrics.json and the tick table at the top of --out
    assert (out / "metrics.json").is_file() and (out / "ticks.csv").is_file()
    assert not (out / "flight").exists()
    assert main(["run", str(MAPS / "fig6_3.yaml"), "--robot", "unicycle"]) == 2
    assert "the unicycle needs a 2-D map" in capsys.readouterr().err
    assert main(["run", str(MAPS / "fig6_6.yaml")]) == 2  # a moving target is not planned for
    assert "--no-plan" in capsys.readouterr().err


@pytest.mark.parametrize("seed", range(2))
def test_fig6_3_path_following_keeps_to_the_plan(seed: int) -> None:
    """The default: a target along the plan, its velocity the tracking law's ṗ_g; the flight
    stays near the plan's segments and arrives."""
    spec, run = scenario("fig6_3", seed=seed)
    mission = run_mission(spec, run, load_preset("rrt"))
    sim, plan = mission.sim, mission.plan
    assert sim is not None and plan is not None
    assert sim.status is ExitStatus.REACHED_GOAL
    assert sim.metrics().min_clearance_minus_r >= -1e-3
    # the references handed out lie on the plan's segments (not only at its vertices)
    from navstack.sequencing import PathFollower

    follower = PathFollower(plan.path)
    for p in sim.reference[:: max(1, sim.ticks // 50)]:
        s = follower.project(p, 0.0, follower.length)
        assert np.linalg.norm(follower.point(s) - p) < 1e-6
