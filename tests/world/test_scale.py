"""A 10,000-obstacle map, generated in memory, loads, is checked and runs a few ticks.

Timings and memory at scale are in ``benchmarks/scale.py``; this only checks it works.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navstack.robots.unicycle.assumptions import check_unicycle
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world import World
from navstack.world.mapfile import parse_map


def _grid_map(n: int) -> dict[str, Any]:
    rng = np.random.default_rng(1)
    side = math.ceil(math.sqrt(n + 1))
    obstacles: list[dict[str, Any]] = []
    for i in range(side):
        for j in range(side):
            if (i, j) == (0, 0) or len(obstacles) >= n:
                continue
            c = [3.0 * i + 1.5 + float(rng.uniform(-0.3, 0.3)), 3.0 * j + 1.5]
            if (i + j) % 2:
                obstacles.append({"type": "circle", "center": c, "radius": 0.5})
            else:
                obstacles.append({"type": "box", "center": c, "size": [0.8, 0.6], "yaw_deg": 30})
    return {
        "dimension": 2,
        "bounds": {"low": [0, 0], "high": [3.0 * side, 3.0 * side]},
        "robot_radius": 0.3,
        "start": {"position": [1.5, 1.5], "heading_deg": 0},
        "goal": [4.5, 1.5 + 1.5],
        "obstacles": obstacles,
    }


def test_ten_thousand_obstacles_load_check_and_run() -> None:
    spec = parse_map(_grid_map(10_000), source="<scale>")
    assert len(spec.obstacles) == 10_000
    world = World.from_map(spec)
    assert world.num_pieces == 10_000
    c = world.clearance(spec.start)
    assert c is not None and c.distance > spec.robot_radius
    run = RunSpec(sim=SimConfig(duration=1.0))
    assert check_unicycle(spec, run) == []
    res = run_unicycle(spec, run)
    assert res.status is ExitStatus.TIMEOUT and res.ticks == 101
    assert res.metrics().min_clearance_minus_r >= -1e-3
