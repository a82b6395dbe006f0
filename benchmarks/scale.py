"""Scale: maps of 100 and 10,000 obstacles loaded, planned and run in one process.

The maps are generated here (never stored): one obstacle per 3 m x 3 m cell, a circle, a
rotated box or a convex polygon with some jitter, the start cell and the goal cell left free,
so the obstacle density is the same at every size and the per-tick cost can be compared.
For each size it reports:

- load time: YAML text -> :func:`~navstack.world.mapfile.load_map` (parsing and validation),
  and :meth:`World.from_map <navstack.world.fcl_world.World.from_map>` (FCL objects);
- memory: peak Python allocations during load + world (``tracemalloc``) and the growth of
  the process's peak resident set (``resource.getrusage``, which also sees FCL's C++ heap);
- planning: OMPL RRT through :func:`~navstack.mission.plan_map` (time including the
  planner's world, vertices, status);
- the closed loop: :func:`~navstack.mission.run_mission` along the plan for a fixed simulated
  time (ticks, clearance), and the CPU cost of one tick, timed on the same run with the
  world built beforehand;

and the ratios of the large case to the small one. Times are CPU seconds of this process
(``time.process_time``), so that other work on a shared machine does not inflate them.

Usage::

    python benchmarks/scale.py [--sizes 100 10000] [--sim-time 20] [--seed 0]
"""

from __future__ import annotations

import argparse
import gc
import math
import resource
import tempfile
import time
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from navstack.mission import plan_map, run_mission
from navstack.planning import PlannerConfig, PlanStatus
from navstack.robots.unicycle.loop import unicycle_simulation
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.scenario import RunSpec, build_controller, thesis_disturbance
from navstack.sensors import RangeSensor, RangeSensorConfig
from navstack.sequencing import WaypointSequencer
from navstack.sim.loop import SimConfig
from navstack.world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

CELL = 3.0
"""Side of the cell holding one obstacle, m."""


def scale_map(n: int, seed: int = 0) -> dict[str, Any]:
    """A map document (the YAML form) with about ``n`` obstacles on a square grid of cells.

    Parameters
    ----------
    n : int
        Number of obstacles (the grid has ``ceil(sqrt(n + 2))`` cells a side; the start and
        goal cells stay empty).
    seed : int
        Seed of the layout.

    Returns
    -------
    dict
        The map, ready for ``yaml.safe_dump`` or :func:`~navstack.world.mapfile.parse_map`.
    """
    rng = np.random.default_rng(seed)
    side = math.ceil(math.sqrt(n + 2))
    extent = side * CELL
    obstacles: list[dict[str, Any]] = []
    for i in range(side):
        for j in range(side):
            if (i, j) in ((0, 0), (side - 1, side - 1)) or len(obstacles) >= n:
                continue
            cx = (i + 0.5) * CELL + float(rng.uniform(-0.3, 0.3))
            cy = (j + 0.5) * CELL + float(rng.uniform(-0.3, 0.3))
            kind = int(rng.integers(3))
            oid = f"o{len(obstacles)}"
            if kind == 0:
                r = float(rng.uniform(0.2, 0.6))
                obstacles.append({"id": oid, "type": "circle", "center": [cx, cy], "radius": r})
            elif kind == 1:
                size = [float(rng.uniform(0.3, 1.0)), float(rng.uniform(0.3, 1.0))]
                yaw = float(rng.uniform(0.0, 180.0))
                obstacles.append(
                    {"id": oid, "type": "box", "center": [cx, cy], "size": size, "yaw_deg": yaw}
                )
            else:
                k = int(rng.integers(3, 7))
                phase = float(rng.uniform(0.0, 2.0 * math.pi))  # a regular k-gon, turned
                angles = np.linspace(0.0, 2.0 * math.pi, k, endpoint=False) + phase
                rad = float(rng.uniform(0.3, 0.6))
                verts = [[cx + rad * math.cos(a), cy + rad * math.sin(a)] for a in angles]
                obstacles.append({"id": oid, "type": "polygon", "vertices": verts})
    return {
        "name": f"scale_{n}",
        "dimension": 2,
        "bounds": {"low": [0.0, 0.0], "high": [extent, extent]},
        "robot_radius": 0.3,
        "start": {"position": [0.5 * CELL, 0.5 * CELL], "heading_deg": 45.0},
        "goal": [extent - 0.5 * CELL, extent - 0.5 * CELL],
        "obstacles": obstacles,
    }


def _max_rss_mb() -> float:
    """Peak resident set of this process so far, MB (Linux reports kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _tick_cost(spec: MapSpec, run: RunSpec, path: NDArray[np.float64]) -> tuple[int, float]:
    """Ticks and CPU seconds of the closed loop alone along ``path`` (the world prebuilt)."""
    sim = unicycle_simulation(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(run.robot),
        controller=build_controller(spec, run),
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range)),
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=WaypointSequencer(path),
        disturbance=thesis_disturbance(run.law, run.disturbance_bound),
        rng=np.random.default_rng(run.seed),
        config=run.sim,
    )
    t0 = time.process_time()
    res = sim.run()
    return res.ticks, time.process_time() - t0


def measure(n: int, seed: int, sim_time: float, folder: Path) -> dict[str, float]:
    """Load, plan and run the ``n``-obstacle map; the figures listed in the module docstring."""
    path = folder / f"scale_{n}.yaml"
    path.write_text(yaml.safe_dump(scale_map(n, seed), sort_keys=False))
    gc.collect()
    t0 = time.process_time()
    spec = load_map(path)
    t1 = time.process_time()
    world = World.from_map(spec, include_unplanned=True)
    t2 = time.process_time()
    del world
    # memory in a second pass: tracemalloc slows every allocation down
    gc.collect()
    rss0 = _max_rss_mb()
    tracemalloc.start()
    spec = load_map(path)
    world = World.from_map(spec, include_unplanned=True)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss1 = _max_rss_mb()
    del world

    cfg = PlannerConfig(range=5.0, time_budget=60.0)
    t3 = time.process_time()
    plan = plan_map(spec, cfg, seed=seed)
    plan_time = time.process_time() - t3

    run = RunSpec(seed=seed, sim=SimConfig(duration=sim_time, stall_window=max(sim_time, 30.0)))
    mission = run_mission(spec, run, cfg, planner_seed=seed)
    sim = mission.sim
    ticks, loop = _tick_cost(spec, run, plan.path) if sim is not None else (0, math.nan)
    return {
        "obstacles": float(len(spec.obstacles)),
        "load_s": t1 - t0,
        "world_s": t2 - t1,
        "py_peak_mb": peak / 2**20,
        "rss_growth_mb": rss1 - rss0,
        "plan_s": plan_time,
        "plan_exact": float(plan.status is PlanStatus.EXACT),
        "plan_vertices": float(plan.vertex_count),
        "mission_ticks": float(sim.ticks if sim is not None else 0),
        "tick_us": 1e6 * loop / ticks if ticks else math.nan,
        "min_clearance_minus_r": (
            sim.metrics().min_clearance_minus_r if sim is not None else math.nan
        ),
    }


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 10_000])
    ap.add_argument("--sim-time", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rows: list[dict[str, float]] = []
    with tempfile.TemporaryDirectory() as d:
        for n in sorted(args.sizes):
            rows.append(measure(n, args.seed, args.sim_time, Path(d)))
    keys = list(rows[0])
    print(f"{'':24}" + "".join(f"{int(r['obstacles']):>14d}" for r in rows))
    for k in keys[1:]:
        print(f"{k:24}" + "".join(f"{r[k]:>14.4g}" for r in rows))
    if len(rows) > 1:
        small, large = rows[0], rows[-1]
        print(f"\nratios {int(large['obstacles'])} / {int(small['obstacles'])} obstacles:")
        for k in ("load_s", "world_s", "py_peak_mb", "rss_growth_mb", "plan_s", "tick_us"):
            ratio = large[k] / small[k] if small[k] > 0 else math.nan
            print(f"  {k:22} {ratio:8.3g}")


if __name__ == "__main__":
    main()
