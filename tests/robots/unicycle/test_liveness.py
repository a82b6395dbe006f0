"""Liveness of the unicycle's shared controller (issue 14): it reaches goals that are easy to
reach, and still never enters the avoidance region.

One small deterministic case per failure class found on the parent of the fix, each asserting
``reached_goal`` and ``min clearance - r >= -1 mm``:

- a straight line to the goal that grazes a circle by millimetres (the switch (2.4) read the
  current closest point as safe, the guard braked ν to 0 in tracking mode: parked), including
  the bundled Fig 3.1 map with the sensor-noise law and its plan;
- a goal just behind an obstacle near the straight line (the same parking, beside the rock);
- an L-shaped corridor (the blocked mode backed the robot down the corridor, or into a wall),
  also one as wide as the avoidance band, ``2 (r + hysteresis)``;
- a crosser faster than the robot (the sensor-noise law took the tangent on the side the
  crosser was heading and was hit from behind);

plus the guarantee in the recovery (blocked) mode, which goes beyond the thesis.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from navstack.mission import run_mission
from navstack.robots.unicycle.kind import UnicycleKind
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import (
    RunSpec,
    build_shared_controller,
    run_unicycle,
    thesis_disturbance,
)
from navstack.robots.unicycle.shared import SharedController
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.sequencing import SequencerConfig, WaypointSequencer
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map, parse_map
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[3]
TOLERANCE = 1e-3
BLOCKED = 2  # index of "blocked" in SimResult.mode


def _map(
    obstacles: Sequence[dict[str, Any]],
    start: tuple[float, float],
    heading_deg: float,
    goal: tuple[float, float],
    *,
    r: float = 0.5,
    unplanned: Sequence[dict[str, Any]] = (),
    low: tuple[float, float] = (-5.0, -12.0),
    high: tuple[float, float] = (20.0, 12.0),
) -> MapSpec:
    return parse_map(
        {
            "name": "liveness",
            "dimension": 2,
            "bounds": {"low": list(low), "high": list(high)},
            "robot_radius": r,
            "start": {"position": list(start), "heading_deg": heading_deg},
            "goal": list(goal),
            "obstacles": list(obstacles),
            "unplanned": list(unplanned),
        }
    )


def _run(
    spec: MapSpec,
    law: str,
    *,
    duration: float = 60.0,
    waypoints: Sequence[tuple[float, float]] | None = None,
) -> SimResult:
    run = RunSpec(law=law, seed=0, sim=SimConfig(duration=duration))
    goal = None
    if waypoints is not None:
        goal = WaypointSequencer(waypoints, SequencerConfig(acceptance_radius=0.5))
    return run_unicycle(spec, run, goal)


def _assert_live_and_safe(res: SimResult) -> None:
    m = res.metrics()
    assert res.status is ExitStatus.REACHED_GOAL, (res.status, m)
    assert m.min_clearance_minus_r >= -TOLERANCE, m


def _circle(x: float, y: float, radius: float = 1.0) -> dict[str, Any]:
    return {"id": "rock", "type": "circle", "center": [x, y], "radius": radius}


# ---------------------------------------------------------------------------------------------
# Grazing lines: the straight line to the goal passes within r of a circle by mm to cm
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("offset", [-0.02, -0.005])
def test_grazing_line_along_x(offset: float) -> None:
    """Line y = 0, rock of radius 1 whose surface lies ``r + offset`` from it."""
    spec = _map([_circle(5.0, 1.0 + 0.5 + offset)], (0.0, 0.0), 0.0, (10.0, 0.0))
    _assert_live_and_safe(_run(spec, "sensor_noise"))


@pytest.mark.parametrize("offset", [-0.01, 0.0])
def test_grazing_line_diagonal(offset: float) -> None:
    """Fig 3.1's diagonal, with the rock moved off it to leave ``r + offset`` to the line."""
    d = 1.0 + 0.5 + offset
    spec = _map(
        [_circle(5.0 - d / math.sqrt(2), 5.0 + d / math.sqrt(2))], (0.0, 0.0), 45.0, (10.0, 10.0)
    )
    _assert_live_and_safe(_run(spec, "sensor_noise"))


def test_fig3_1_sensor_noise_from_where_it_parked() -> None:
    """Fig 3.1's rock, the robot where the planned run parked (heading for the goal)."""
    spec = _map([_circle(5.0, 5.0)], (5.9, 3.66), math.degrees(1.0), (10.0, 10.0))
    _assert_live_and_safe(_run(spec, "sensor_noise"))


def test_fig3_1_map_with_its_plan_sensor_noise() -> None:
    """``navstack run maps/fig3_1.yaml --law sensor_noise --seed 0`` (it ended ``stalled``)."""
    spec = load_map(ROOT / "maps" / "fig3_1.yaml")
    kind = UnicycleKind()
    mission = run_mission(spec, kind.run_spec(spec, {"law": "sensor_noise", "seed": 0}), robot=kind)
    assert mission.sim is not None
    assert isinstance(mission.sim, SimResult)
    _assert_live_and_safe(mission.sim)


# ---------------------------------------------------------------------------------------------
# A goal just behind an obstacle near the straight line
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("goal", "rock_y"), [((7.7, 0.0), 0.3), ((8.0, 0.5), 0.4)])
def test_goal_just_behind_an_obstacle(goal: tuple[float, float], rock_y: float) -> None:
    spec = _map([_circle(5.0, rock_y)], (0.0, 0.0), 0.0, goal)
    _assert_live_and_safe(_run(spec, "sensor_noise"))


# ---------------------------------------------------------------------------------------------
# L-shaped corridor (and the recovery mode's guarantee)
# ---------------------------------------------------------------------------------------------


def _l_corridor(width: float, r: float, x: float = 8.0, y: float = 8.0) -> MapSpec:
    """A corridor along +x (|y| <= width/2) to x, then up +y; walls 0.2 m thick."""
    h = width / 2
    walls = [
        ("south", (x / 2 + h / 2, -h - 0.1), (x + h + 0.4, 0.2)),
        ("north", ((x - h) / 2 - 0.1, h + 0.1), (x - h + 0.2, 0.2)),
        ("east", (x + h + 0.1, y / 2), (0.2, y + 2 * h + 0.4)),
        ("west", (x - h - 0.1, (y + h) / 2 + 0.1), (0.2, y - h + 0.2)),
        ("back", (-1.1, 0.0), (0.2, width + 0.4)),
    ]
    obstacles = [{"id": n, "type": "box", "center": list(c), "size": list(s)} for n, c, s in walls]
    return _map(obstacles, (0.0, 0.0), 0.0, (x, y - 1.0), r=r)


@pytest.mark.parametrize("law", ["saturation", "sensor_noise"])
def test_l_shaped_corridor_corner_is_turned(law: str) -> None:
    """0.9 m wide for r = 0.3 (0.15 m each side, narrower than r + hysteresis), waypoints at
    the corner and up the leg, as a plan with a small margin gives them."""
    spec = _l_corridor(0.9, 0.3)
    res = _run(spec, law, waypoints=[(0.0, 0.0), (8.0, 0.0), (8.0, 7.0)])
    _assert_live_and_safe(res)


@pytest.mark.parametrize("law", ["saturation", "sensor_noise"])
@pytest.mark.parametrize("slack", [0.0, -0.02, 0.05])
def test_l_shaped_corridor_as_wide_as_the_avoidance_band(law: str, slack: float) -> None:
    """A corridor ``2 (r + hysteresis) + slack`` wide (r = 0.25 m, hysteresis 0.1 m): both
    walls lie inside the band, and no heading at the corner has ``r + hysteresis`` of room.
    The robot used to turn back down the corridor (the other tangent was tested against the
    pieces ahead only, not the wall behind), then keep backing out (the blocked mode found no
    heading with the full room on the chosen side): ``stalled`` for slack 0 (sensor-noise)
    and -0.02 m (both laws)."""
    spec = _l_corridor(2 * (0.25 + 0.1) + slack, 0.25)
    res = _run(spec, law, waypoints=[(0.0, 0.0), (8.0, 0.0), (8.0, 7.0)])
    _assert_live_and_safe(res)


@pytest.mark.parametrize("law", ["saturation", "sensor_noise"])
def test_recovery_mode_keeps_the_guarantee_in_a_dead_end(law: str) -> None:
    """A dead-end pocket 0.8 m wide (r = 0.3 m) with the goal beyond its end wall: the robot
    is driven into the recovery (blocked) mode, and stays out of the avoidance region (it
    does not reach). (With the pocket 0.9 m wide the sensor-noise law now stays in
    avoidance at its mouth, never blocked.)"""
    pocket = [
        {"id": "end", "type": "box", "center": [6.1, 0.0], "size": [0.2, 1.5]},
        {"id": "top", "type": "box", "center": [4.5, 0.5], "size": [3.0, 0.2]},
        {"id": "bottom", "type": "box", "center": [4.5, -0.5], "size": [3.0, 0.2]},
    ]
    spec = _map(pocket, (0.0, 0.0), 0.0, (8.0, 0.0), r=0.3)
    res = _run(spec, law, duration=30.0)
    m = res.metrics()
    assert int((res.mode == BLOCKED).sum()) > 0
    assert m.min_clearance_minus_r >= -TOLERANCE, m
    assert res.status is not ExitStatus.COLLISION


# ---------------------------------------------------------------------------------------------
# A crosser faster than the robot (outside the proof's assumptions: static obstacles)
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_fast_crosser_is_passed_behind(direction: float) -> None:
    """A circle crossing the robot's line at 2.5 m/s, due on the line when the robot is about
    a metre short of it (sensor-noise law, about 0.8 m/s)."""
    crosser = {
        "id": "crosser",
        "type": "circle",
        "center": [6.0, -direction * 2.5 * 7.5],
        "radius": 0.4,
        "motion": {"velocity": [0.0, direction * 2.5]},
    }
    spec = _map(
        [], (0.0, 0.0), 0.0, (14.0, 0.0), r=0.35, unplanned=[crosser], low=(-5, -30), high=(20, 30)
    )
    _assert_live_and_safe(_run(spec, "sensor_noise", duration=40.0))


def test_without_the_hand_over_the_switch_alone_parks() -> None:
    """The mechanism of the grazing fix: with ``handover=False`` (the switch (2.4) alone)
    the robot of :func:`test_fig3_1_sensor_noise_from_where_it_parked` parks in tracking mode
    with ζ = 0 throughout; with it, it reaches the goal."""
    spec = _map([_circle(5.0, 5.0)], (5.9, 3.66), math.degrees(1.0), (10.0, 10.0))
    run = RunSpec(law="sensor_noise", seed=0, sim=SimConfig(duration=40.0))
    on = build_shared_controller(spec, run)
    off = SharedController(on.law, dataclasses.replace(on.config, handover=False))
    world = World.from_map(spec, include_unplanned=True)
    results = {}
    for name, controller in (("on", on), ("off", off)):
        results[name] = simulate(
            world=world,
            robot=Unicycle(run.robot),
            controller=controller,
            sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range)),
            start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
            goal=spec.goal,
            disturbance=thesis_disturbance(run.law, run.disturbance_bound),
            rng=np.random.default_rng(0),
            config=run.sim,
        )
    assert results["off"].status is ExitStatus.STALLED
    assert int(results["off"].zeta.max()) == 0
    _assert_live_and_safe(results["on"])
