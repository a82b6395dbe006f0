"""Closed-loop tick rate on the Fig 3.2 obstacle field, as a ratio to one FCL query.

Measures, in one process and one run (these machines are noisy, so only the ratios mean much):

- closed-loop ticks per second of ``simulate()`` on ``maps/obstacle_field.yaml``;
- the cost of one FCL broad-phase distance query (``World.clearance``) at the positions the
  robot visited;
- the ratio tick / query (target: <= 3) and the split of a tick into sense, control,
  integrate, and the rest (recording, exit checks).

Usage::

    python benchmarks/tick_rate.py [--repeats 3] [--map maps/obstacle_field.yaml]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.scenario import (
    RunSpec,
    build_controller,
    run_unicycle,
    thesis_disturbance,
)
from navstack.sensors import RangeSensor
from navstack.world import World
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--map", type=Path, default=ROOT / "maps" / "obstacle_field.yaml")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    spec = load_map(args.map)
    run = RunSpec(seed=0)

    # 1. closed loop, best of N
    best = float("inf")
    res = run_unicycle(spec, run)
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        res = run_unicycle(spec, run)
        best = min(best, (time.perf_counter() - t0) / res.ticks)

    # 2. one broad-phase distance query at the visited positions
    world = World.from_map(spec, include_unplanned=True)
    pts = [tuple(p) for p in res.state[:, :2].tolist()]
    q_best = float("inf")
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        for p in pts:
            world.clearance(p)
        q_best = min(q_best, (time.perf_counter() - t0) / len(pts))

    # 3. split of a tick, replaying the recorded states
    sensor = RangeSensor()
    ctl = build_controller(spec, run)
    robot = Unicycle(run.robot)
    rng = np.random.default_rng(0)
    mem = ctl.initial_memory()
    t_sense = t_ctl = t_int = 0.0
    dist = thesis_disturbance(run.law).sample(rng, len(pts))
    for k, row in enumerate(res.state):
        s = UnicycleState(float(row[0]), float(row[1]), float(row[2]))
        t0 = time.perf_counter()
        reading = sensor.sense(world, (s.x, s.y), rng)
        t1 = time.perf_counter()
        cmd, mem, _ = ctl.step(s, spec.goal, reading.detections, run.sim.dt, mem)
        t2 = time.perf_counter()
        robot.step(s, cmd, run.sim.dt, (float(dist[k, 0]), 0.0, float(dist[k, 2])))
        t3 = time.perf_counter()
        t_sense += t1 - t0
        t_ctl += t2 - t1
        t_int += t3 - t2
    n = len(pts)
    rest = best - (t_sense + t_ctl + t_int) / n
    print(f"map {spec.name}: {res.ticks} ticks, status {res.status.value}")
    print(
        f"closed loop: {1 / best:,.0f} ticks/s "
        f"({best * 1e6:.1f} us per tick, best of {args.repeats})"
    )
    print(f"one FCL broad-phase distance query: {q_best * 1e6:.1f} us")
    print(f"ratio tick / query: {best / q_best:.2f} (target <= 3)")
    print(
        f"split of a tick (us): sense {t_sense / n * 1e6:.1f}, "
        f"control {t_ctl / n * 1e6:.1f}, integrate {t_int / n * 1e6:.1f}, "
        f"record and checks {rest * 1e6:.1f}"
    )


if __name__ == "__main__":
    main()
