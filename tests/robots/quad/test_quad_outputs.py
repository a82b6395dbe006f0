"""Quad-rotor outputs (metrics, ticks, figures), unplanned obstacles, and degenerate starts."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from navstack.outputs import write_run
from navstack.robots.quad.figures import (
    quad_lyapunov_figure,
    quad_motion_figure,
    quad_path_figure,
    quad_position_figure,
)
from navstack.robots.quad.geometry import make_region
from navstack.robots.quad.kind import METRIC_COLUMNS as QUAD_METRIC_COLUMNS
from navstack.robots.quad.laws import StaticGoal
from navstack.robots.quad.scenario import QUAD_PRESETS, QuadRunSpec, run_quad, scenario
from navstack.robots.quad.sensing import Candidate, QuadObstacleSensor
from navstack.robots.quad.shared import QuadControllerConfig, QuadSharedController
from navstack.robots.registry import get_robot
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Sphere
from navstack.world.spec import MapSpec


def test_write_quad_run_writes_metrics_ticks_and_figures(tmp_path: Path) -> None:
    spec, run = scenario("fig6_1", plant="translational", duration=3.0)
    res = run_quad(spec, run)
    files = write_run(
        tmp_path, spec, {"translational": res}, {"preset": run.preset}, robot=get_robot("quad")
    )
    names = sorted(p.name for p in files)
    assert names == sorted(
        [
            "metrics.json",
            "metrics.csv",
            "ticks_translational.csv",
            "path.png",
            "position.png",
            "motion.png",
            "lyapunov.png",
        ]
    )
    doc = json.loads((tmp_path / "metrics.json").read_text())
    run_doc = doc["runs"]["translational"]
    assert run_doc["status"] == "timeout" and run_doc["time_to_goal"] is None
    assert doc["settings"] == {"preset": "thesis_sim"} and doc["robot_radius"] == 0.2
    with (tmp_path / "metrics.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["run", *QUAD_METRIC_COLUMNS]
    with (tmp_path / "ticks_translational.csv").open() as fh:
        ticks = list(csv.reader(fh))
    assert len(ticks) == res.ticks + 1 and ticks[0][:4] == ["t", "x", "y", "z"]
    assert all((tmp_path / n).stat().st_size > 1000 for n in names if n.endswith(".png"))


def test_figures_for_the_rigid_body_and_a_moving_target() -> None:
    spec, run = scenario("fig6_6", duration=1.0)
    res = run_quad(spec, run)
    results = {"rigid": res}
    for fig in (
        quad_path_figure(spec, results),
        quad_position_figure(results),
        quad_motion_figure(results),
        quad_lyapunov_figure(results),
    ):
        assert isinstance(fig, Figure) and fig.axes
    with pytest.raises(ValueError):
        quad_motion_figure({})


def test_to_pandas_matches_columns() -> None:
    pd = pytest.importorskip("pandas")
    spec, run = scenario("fig6_1", plant="translational", duration=0.5)
    res = run_quad(spec, run)
    frame = res.to_pandas()
    assert isinstance(frame, pd.DataFrame) and len(frame) == res.ticks
    assert list(frame.columns) == list(res.to_columns())


def _spec(obstacles: tuple[Sphere | Box, ...], unplanned: tuple[Sphere | Box, ...]) -> MapSpec:
    return MapSpec(
        name="line",
        dim=3,
        bounds_low=(-2.0, -5.0, -5.0),
        bounds_high=(22.0, 5.0, 5.0),
        robot_radius=0.2,
        start=(0.0, 0.0, 0.0),
        start_heading=0.0,
        goal=(20.0, 0.0, 0.0),
        obstacles=obstacles,
        unplanned=unplanned,
    )


def test_unplanned_obstacles_are_sensed_and_avoided() -> None:
    rock = Sphere(id="rock", center=(10.0, 0.3, 0.0), radius=1.0)
    res = run_quad(_spec((), (rock,)), QuadRunSpec(duration=20.0))
    assert res.status is ExitStatus.REACHED_GOAL
    assert float(np.min(res.clearance)) >= 0.2 - 1e-3
    assert res.switches >= 1  # it had to avoid it
    # and a rotated box among static obstacles
    beam = Box(id="beam", center=(10.0, 0.4, 0.0), size=(0.5, 2.0, 2.0), yaw=0.5, roll=0.3)
    res = run_quad(_spec((beam,), ()), QuadRunSpec(duration=20.0))
    assert res.status is ExitStatus.REACHED_GOAL
    assert float(np.min(res.clearance)) >= 0.2 - 1e-3


def test_start_inside_the_avoidance_region_pushes_out_along_the_normal() -> None:
    model = QUAD_PRESETS.get("thesis_sim")().model
    ctl = QuadSharedController(QuadControllerConfig(radius=0.2, model=model))
    sphere = Sphere(id="s", center=(1.1, 0.0, 0.0), radius=1.0)  # surface 0.1 m away, r = 0.2
    world = World([sphere], dim=3)
    sensor = QuadObstacleSensor(world, 0.2)
    p, v = np.zeros(3), np.zeros(3)
    goal = StaticGoal((5.0, 0.0, 0.0))
    centre, reach = ctl.sensing_ball(p, v, 0.0, goal, 0.01, ctl.initial_memory())
    cands = sensor.sense(centre, reach)
    assert [c.region.obstacle_id for c in cands] == ["s"]
    u, mem, info = ctl.step(p, v, 0.0, goal, cands, 0.01, ctl.initial_memory())
    assert info.zeta == 1 and mem.zeta == 1
    assert u[0] < 0 and abs(u[1]) < 1e-9 and abs(u[2]) < 1e-9  # straight out, away from s
    assert info.d_n == pytest.approx(-0.1)
    # with two obstacles unsafe at once, p_n is the worse of the two
    other = Candidate(
        make_region(Sphere(id="t", center=(-1.05, 0.0, 0.0), radius=1.0), 0.2), 0.05, p
    )
    _, _, info2 = ctl.step(p, v, 0.0, goal, [*cands, other], 0.01, ctl.initial_memory())
    assert info2.obstacle_id == "t"
