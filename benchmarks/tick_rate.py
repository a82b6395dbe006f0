"""Unicycle closed-loop tick cost on the Bug Trap mission, against its targets, in CPU time.

Measures, in one process (CPU time, ``time.process_time``: the machine is shared, so wall
time means little):

- the closed-loop tick of the Bug Trap mission (RRT plan, path following, replanning, the
  saturation law; seed 0), the median over ``--repeats`` missions of CPU per tick (planning
  subtracted; replanning stays in);
- its split, timed inside one more mission so the parts add up: the compiled loop's ticks
  (:mod:`navstack.robots.unicycle.fast`), the ticks the Python loop runs (broad-phase
  refreshes, the navigator's checks and replans, the last tick) and the rest;
- one FCL broad-phase distance query (``World.clearance``) at the visited positions;
- sensing itself at the visited positions: ``World.within`` (the neighbour list and the
  compiled kernel) against ``World.broad_phase`` (the uncached FCL broad phase and one
  ``fcl.distance`` per candidate), the bare kernel call on the candidates, and the refreshes;
- numba's first-call cost of the distance kernels, in a fresh process: with an empty cache
  (compile) and with the cache warm (load), CPU.

Targets (issue 15): unicycle tick <= 10 us median on the Bug Trap; tick / one FCL broad-phase
query <= 1. Each is printed with whether it was met.

Usage::

    python benchmarks/tick_rate.py [--repeats 5] [--map maps/bug_trap.yaml]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from cpu_timing import per_call, timed

from navstack.kernels.batch import within_range
from navstack.mission import run_mission
from navstack.robots.unicycle.fast import FastLoop
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sim.loop import Simulation
from navstack.world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[1]
TICK_TARGET_US = 10.0
"""Unicycle tick target, us (median, Bug Trap)."""
RATIO_TARGET = 1.0
"""Target of tick / one FCL broad-phase query."""


def _met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def mission(spec: MapSpec) -> tuple[SimResult, float]:
    """One Bug Trap mission: its run and its closed-loop CPU time, s (planning subtracted)."""
    t0 = time.process_time()
    res = run_mission(spec, RunSpec(seed=0), extend_duration=True)
    cpu = time.process_time() - t0
    assert res.plan is not None and isinstance(res.sim, SimResult)
    return res.sim, cpu - res.plan.planning_time - res.plan.simplify_time


def split(spec: MapSpec) -> tuple[float, dict[str, float], int, int]:
    """CPU per tick of one instrumented mission and of its parts, s, with its tick count and
    the ticks that ran compiled.

    The parts add up to the tick: the compiled loop's calls (``FastLoop.__call__``: the ticks
    of :func:`navstack.robots.unicycle.fast.run_ticks` and their set-up), the ticks the Python
    loop ran (``Simulation.step``: broad-phase refreshes, the navigator's checks and replans,
    the last tick), and the rest (``Simulation.run`` itself, the result).
    """
    spent: dict[str, float] = {}
    compiled = [0]
    inner = FastLoop.__call__

    def counting(self: FastLoop, sim: Simulation[Any, Any]) -> int:
        done = inner(self, sim)
        compiled[0] += done
        return done

    FastLoop.__call__ = counting  # type: ignore[method-assign]
    try:
        with timed(FastLoop, "__call__", spent), timed(Simulation, "step", spent):
            sim, cpu = mission(spec)
    finally:
        FastLoop.__call__ = inner  # type: ignore[method-assign]
    n = sim.ticks
    parts = {
        "compiled ticks": spent.get("__call__", 0.0) / n,
        "Python ticks": spent.get("step", 0.0) / n,
    }
    parts["rest"] = cpu / n - sum(parts.values())
    return cpu / n, parts, n, compiled[0]


_FIRST_CALL = """
import time
t0 = time.process_time()
from navstack.world import Circle, World
t1 = time.process_time()
w = World([Circle(id="c", center=(0.0, 0.0), radius=1.0)], dim=2)
t2 = time.process_time()
w.within((2.0, 0.0), 3.0)
t3 = time.process_time()
w.within((2.1, 0.0), 3.0)
t4 = time.process_time()
print(t1 - t0, t3 - t2, t4 - t3)
"""


def first_call() -> tuple[list[float], list[float]]:
    """(import, first within, second within) CPU, s: with an empty numba cache, then warm."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        runs = []
        for _ in range(2):
            out = subprocess.run(
                [sys.executable, "-c", _FIRST_CALL], env=env, capture_output=True, text=True
            )
            runs.append([float(x) for x in out.stdout.split()])
    return runs[0], runs[1]


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--map", type=Path, default=ROOT / "maps" / "bug_trap.yaml")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    spec = load_map(args.map)

    # 1. closed loop: the median over missions of CPU per tick
    per_tick = []
    sim = None
    for _ in range(args.repeats):
        sim, cpu = mission(spec)
        per_tick.append(cpu / sim.ticks)
    assert sim is not None
    tick = statistics.median(per_tick)
    total, parts, n_split, n_compiled = split(spec)

    # 2. queries at the visited positions and times
    dt = 0.01
    pts = [tuple(p) for p in sim.state[:, :2].tolist()]
    n = len(pts)
    world = World.from_map(spec, include_unplanned=True)
    query = per_call(lambda k: world.clearance(pts[k]), n, args.repeats)

    def within(k: int) -> None:
        world.set_time(k * dt)
        world.within(pts[k], 3.0)

    def uncached(k: int) -> None:
        world.set_time(k * dt)
        world.broad_phase(pts[k], 3.0)

    sensing = World.from_map(spec, include_unplanned=True)
    for k in range(n):
        sensing.set_time(k * dt)
        sensing.within(pts[k], 3.0)
    refreshes = sensing.neighbours.refreshes
    t_within = per_call(within, n, args.repeats)
    t_fcl = per_call(uncached, n, args.repeats)
    busiest = max(range(n), key=lambda k: len(world.broad_phase(pts[k], 3.5)))
    idx, nc = world.neighbours.candidates(pts[busiest], 3.0, world.time)
    tb = world.piece_table
    q = np.array([pts[busiest][0], pts[busiest][1], 0.0])
    od, op, orow = np.zeros(tb.size), np.zeros((tb.size, 3)), np.zeros(tb.size, dtype=np.int64)

    def kernel(_: int) -> None:
        within_range(q, 3.0, idx, nc, tb.kind, tb.param, tb.ring, tb.verts, tb.offset, od, op, orow)

    t_kernel = per_call(kernel, n, args.repeats)
    cold, warm = first_call()

    print(f"map {spec.name}: mission of {sim.ticks} ticks, status {sim.status.value} (seed 0)")
    print(
        f"closed-loop tick: {tick * 1e6:.1f} us CPU (median of {args.repeats} missions; "
        f"range {min(per_tick) * 1e6:.1f}-{max(per_tick) * 1e6:.1f}); target <= "
        f"{TICK_TARGET_US:g} us: {_met(tick * 1e6 <= TICK_TARGET_US)}"
    )
    print(
        f"one FCL broad-phase distance query (World.clearance): {query * 1e6:.1f} us; "
        f"tick / query {tick / query:.2f}, target <= {RATIO_TARGET:g}: "
        f"{_met(tick / query <= RATIO_TARGET)}"
    )
    print(
        f"split of a tick (us per tick of the mission, one instrumented mission of {n_split} "
        f"ticks, {total * 1e6:.1f} us/tick with the timers; {n_compiled} ticks compiled, "
        f"{n_split - n_compiled} in the Python loop): "
        + ", ".join(f"{k} {v * 1e6:.2f}" for k, v in parts.items())
    )
    py = n_split - n_compiled
    print(
        f"  per tick of each kind: compiled "
        f"{parts['compiled ticks'] * n_split / max(n_compiled, 1) * 1e6:.2f} us, Python loop "
        f"{parts['Python ticks'] * n_split / max(py, 1) * 1e6:.1f} us"
    )
    print(
        f"sensing at the {n} visited positions: World.within {t_within * 1e6:.1f} us "
        f"(neighbour list + kernel; {refreshes} broad-phase refreshes, one per "
        f"{n / max(refreshes, 1):.0f} ticks), World.broad_phase {t_fcl * 1e6:.1f} us (FCL, "
        f"uncached), x{t_fcl / t_within:.1f}; the kernel call alone on {nc} candidates "
        f"(the busiest position) {t_kernel * 1e6:.2f} us"
    )
    print(
        f"numba first call of the distance kernels (fresh process, CPU): empty cache "
        f"{cold[1] * 1e3:.0f} ms (compile), warm cache {warm[1] * 1e3:.0f} ms (load); "
        f"import of navstack.world {cold[0] * 1e3:.0f} / {warm[0] * 1e3:.0f} ms; second call "
        f"{warm[2] * 1e6:.0f} us"
    )


if __name__ == "__main__":
    main()
