"""Quad-rotor closed-loop tick cost with 1, 10 and 100 obstacles, measured in one run.

For each obstacle count N a 3-D field of N obstacles (spheres and rotated boxes, seeded) is
laid between (0, 0, 5) and (60, 60, 5); the translational model flies it under the chapter-5
shared controller (preset ``thesis_sim``, 100 Hz). Reported per N:

- closed-loop CPU per tick (median of ``--repeats``) with the whole-run compiled loop (the
  default, :mod:`navstack.robots.quad.fast`) and with every tick in the Python loop
  (``compiled=False``);
- the compiled loop's split, timed inside one more closed loop so the parts add up: the
  compiled ticks (``fast.run_ticks``: goal, clearance, sense and control, exit checks,
  record, integrate), the driver between its calls (set-up, both neighbour lists' FCL
  refreshes), the ticks the Python loop runs (``Simulation.step``: the last one, any that
  needs Python) and the rest (``Simulation.run``, the result); with how many ticks ran
  compiled and how often each list was refreshed;
- the Python loop's split, timed the same way: sense and control (the one kernel call per
  tick, ``tick_kernel.sense_and_control``: sensing ball, candidate pieces, switch, p_n
  search, laws; also the bulk of a compiled tick), the sensing neighbour list's refreshes
  (FCL's broad phase), the rest of ``QuadLoop.tick`` (its Python: reference rows, memory,
  outputs), the clearance for the metrics (``World.clearance_distance``), record, integrate,
  and the rest (the one loop: goal, exit checks);
- ticks near an obstacle (at least one candidate searched) and ticks in avoidance;
- one FCL broad-phase distance query (``World.clearance``) at the visited positions, and the
  ratio tick / query, so the figures compare across machines;
- the control step on avoidance ticks, replaying the same recorded states, with the default
  avoidance command (p_n's own margin held, ``QuadAvoidanceConfig.hold_pn``, and the slide
  along the surface, ``QuadAvoidanceConfig.slide``), without the slide (the controller before
  issue 14), and with neither, and the ratios to the last.

- the sense-and-control kernel's cost on avoidance ticks and on the others (the Python loop's
  calls, timed one by one), and from it the cost of an avoidance tick of the compiled loop.

Target: at most 100 us CPU per tick at 100 obstacles (issue 15), printed with whether it
was met, for the mean tick and for an avoidance tick.

Usage::

    python benchmarks/quad_tick.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from cpu_timing import per_call, timed

from navstack.robots.quad import fast, shared_kernel, tick_kernel
from navstack.robots.quad.fast import FastLoop
from navstack.robots.quad.laws import QuadAvoidanceConfig, StaticGoal
from navstack.robots.quad.loop import QuadLoop, QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.sim.loop import Simulation
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Obstacle, Sphere
from navstack.world.spec import MapSpec

START = (0.0, 0.0, 5.0)
GOAL = (60.0, 60.0, 5.0)
TICK_TARGET_US = 100.0
"""Closed-loop tick target at 100 obstacles, us (issue 15)."""


def field(n: int, seed: int = 0) -> MapSpec:
    """N obstacles in the box [0, 60]² x [0, 10], none within 4 m of the start or goal."""
    rng = np.random.default_rng(seed)
    obs: list[Obstacle] = []
    while len(obs) < n:
        # the first few sit on the straight path, so even N = 1 has to avoid something
        if len(obs) < 3:
            s = (len(obs) + 1) / 4.0
            c = np.array([60.0 * s, 60.0 * s, 5.0]) + rng.uniform(-0.5, 0.5, 3)
        else:
            c = rng.uniform([0.0, 0.0, 0.0], [60.0, 60.0, 10.0])
        if min(np.linalg.norm(c - START), np.linalg.norm(c - GOAL)) < 4.0:
            continue
        if len(obs) % 2 == 0:
            obs.append(
                Sphere(id=f"s{len(obs)}", center=tuple(c), radius=float(rng.uniform(0.5, 1.5)))
            )
        else:
            obs.append(
                Box(
                    id=f"b{len(obs)}",
                    center=tuple(c),
                    size=tuple(rng.uniform(0.5, 2.0, 3)),
                    yaw=float(rng.uniform(-math.pi, math.pi)),
                    pitch=float(rng.uniform(-0.5, 0.5)),
                )
            )
    return MapSpec(
        name=f"field{n}",
        dim=3,
        bounds_low=(-5.0, -5.0, -5.0),
        bounds_high=(65.0, 65.0, 15.0),
        robot_radius=0.2,
        start=START,
        start_heading=0.0,
        goal=GOAL,
        obstacles=tuple(obs),
    )


def closed_loop(
    spec: MapSpec, run: QuadRunSpec, world: World, compiled: bool = True
) -> tuple[QuadResult, float]:
    """One closed-loop flight of the field (``compiled``: with the whole-run compiled loop):
    its result and CPU time, s."""
    model = TranslationalModel(run.model)
    t0 = time.process_time()
    res = simulate_quad(
        sensor=QuadObstacleSensor(world, spec.robot_radius),
        controller=build_quad_controller(spec, run),
        goal=GOAL,
        start=np.asarray(START),
        plant=TranslationalPlant(model),
        disturbance=InputDisturbance(alpha=run.model.alpha),
        rng=np.random.default_rng(0),
        config=QuadSimConfig(dt=run.dt, duration=run.duration),
        compiled=compiled,
    )
    return res, time.process_time() - t0


def tick_cost(
    spec: MapSpec, run: QuadRunSpec, world: World, compiled: bool, repeats: int
) -> tuple[QuadResult, float]:
    """The median CPU per tick over ``repeats`` flights, s, and the last flight."""
    costs = []
    res = None
    for _ in range(repeats):
        res, cpu = closed_loop(spec, run, world, compiled)
        costs.append(cpu / res.ticks)
    assert res is not None
    return res, statistics.median(costs)


def compiled_split(
    spec: MapSpec, run: QuadRunSpec, world: World
) -> tuple[dict[str, float], int, int, float, int, int]:
    """The compiled loop's split (module docstring), s per tick, with the tick count, the
    ticks that ran compiled, the instrumented CPU per tick and both lists' refreshes."""
    spent: dict[str, float] = {}
    count = [0]
    inner = FastLoop.__call__

    def counting(self: FastLoop, sim: Simulation[Any, Any]) -> int:
        done = inner(self, sim)
        count[0] += done
        return done

    sensing0, nearest0 = world.neighbours.refreshes, world.nearest_list.refreshes
    FastLoop.__call__ = counting  # type: ignore[method-assign]
    try:
        with (
            timed(fast, "run_ticks", spent),
            timed(FastLoop, "__call__", spent),
            timed(Simulation, "step", spent),
        ):
            res, total = closed_loop(spec, run, world)
    finally:
        FastLoop.__call__ = inner  # type: ignore[method-assign]
    n = res.ticks
    kernel = spent.get("run_ticks", 0.0)
    parts = {
        "compiled ticks (run_ticks)": kernel,
        "driver and refreshes": spent.get("__call__", 0.0) - kernel,
        "Python ticks": spent.get("step", 0.0),
    }
    parts["rest"] = total - sum(parts.values())
    return (
        {k: v / n for k, v in parts.items()},
        n,
        count[0],
        total / n,
        world.neighbours.refreshes - sensing0,
        world.nearest_list.refreshes - nearest0,
    )


def by_mode(out: dict[bool, list[float]]) -> Callable[[tuple[Any, ...], Any, float], None]:
    """A ``timed(..., each=)`` callback for ``tick_kernel.sense_and_control``: appends each
    call's CPU time (s) to ``out[True]`` when the tick it computed is in avoidance (ζ = 1),
    else to ``out[False]``; a call that stopped for a neighbour-list refresh is left out."""

    def each(args: tuple[Any, ...], result: Any, seconds: float) -> None:
        if result[0] != tick_kernel.NEEDS_REFRESH:
            out[bool(args[-1][shared_kernel.O_ZETA] == 1.0)].append(seconds)

    return each


def measure(n: int, repeats: int) -> None:
    spec = field(n)
    run = QuadRunSpec(preset="thesis_sim", duration=60.0)
    world = World.from_map(spec, include_unplanned=True)
    res, tick = tick_cost(spec, run, world, True, repeats)
    res_py, tick_py = tick_cost(spec, run, world, False, repeats)
    assert (res_py.status, res_py.ticks) == (res.status, res.ticks)
    c_parts, c_ticks, c_compiled, c_total, c_sensing, c_nearest = compiled_split(spec, run, world)

    # split of a tick of the Python loop, timed inside one more closed loop so the parts add up
    spent: dict[str, float] = {}
    modes: dict[bool, list[float]] = {True: [], False: []}  # kernel CPU per call, avoiding?
    with (
        timed(tick_kernel, "sense_and_control", spent, each=by_mode(modes)),
        timed(world.neighbours, "refresh", spent),  # the sensing list only
        timed(QuadObstacleSensor, "clearance", spent),
        timed(QuadLoop, "tick", spent),
        timed(QuadLoop, "record", spent),
        timed(QuadLoop, "advance", spent),
    ):
        res_t, total = closed_loop(spec, run, world, compiled=False)
    ticks = res_t.ticks
    kernel = spent.get("sense_and_control", 0.0)
    refresh = spent.get("refresh", 0.0)
    parts = {
        "sense+control kernel": kernel,
        "neighbour refresh": refresh,
        "tick wrapper": spent["tick"] - kernel - refresh - spent["clearance"],
        "clearance": spent["clearance"],
        "record": spent["record"],
        "integrate": spent["advance"],
    }
    parts["rest"] = total - sum(parts.values())
    k_avoid, k_track = (statistics.fmean(modes[m]) if modes[m] else 0.0 for m in (True, False))
    k_mean = statistics.fmean(modes[True] + modes[False])

    # the control step on avoidance ticks, replaying the recorded states through the Python
    # wrapper (not the compiled sense-and-control call the loop makes): the variants' ratios
    sensor = QuadObstacleSensor(world, spec.robot_radius)
    goal = StaticGoal(GOAL)
    variants = {
        "default (hold + slide)": QuadAvoidanceConfig(),
        "hold, no slide": QuadAvoidanceConfig(slide=False),
        "neither": QuadAvoidanceConfig(hold_pn=False, slide=False),
    }
    held: dict[str, tuple[float, int]] = {}
    for name, avoidance in variants.items():
        r2 = replace(run, avoidance=avoidance)
        c2 = build_quad_controller(spec, r2)
        rounds = []
        count = 0
        for _ in range(repeats):
            m2, total_ctl, count, near = c2.initial_memory(), 0.0, 0, 0
            for k in range(res.ticks):
                p, v = res.position[k], res.velocity[k]
                centre, reach = c2.sensing_ball(p, v, k * run.dt, goal, run.dt, m2)
                cands = sensor.sense(centre, reach)
                near += bool(cands)
                t0 = time.process_time()
                _, m2, info = c2.step(p, v, k * run.dt, goal, cands, run.dt, m2)
                if info.zeta == 1:
                    total_ctl += time.process_time() - t0
                    count += 1
            rounds.append(total_ctl / max(count, 1))
        held[name] = (statistics.median(rounds), count)
    pts = [tuple(float(x) for x in row) for row in res.position]
    query = per_call(lambda k: world.clearance(pts[k]), len(pts), repeats)
    m = res.metrics()
    print(
        f"N = {n:3d}: {m.status}, {res.ticks} ticks, min clearance - r "
        f"{m.min_clearance_minus_r:+.3f} m, {m.switches} switches; {near / res.ticks:.0%} of "
        f"ticks near an obstacle, {float(np.mean(res.zeta)):.0%} in avoidance"
    )
    verdict = ""
    if n == 100:
        ok = tick * 1e6 <= TICK_TARGET_US
        verdict = (
            f"; target <= {TICK_TARGET_US:g} us at 100 obstacles: {'met' if ok else 'NOT met'}"
        )
    print(
        f"    {tick * 1e6:7.1f} us CPU per tick (median of {repeats}){verdict}; the Python loop "
        f"{tick_py * 1e6:.1f} us (x{tick_py / tick:.2f}); one FCL distance query "
        f"{query * 1e6:.1f} us (tick / query {tick / query:.1f})"
    )
    print(
        f"    compiled loop's split (us, one instrumented loop of {c_ticks} ticks, "
        f"{c_total * 1e6:.1f} us per tick with the timers; {c_compiled} ticks compiled, "
        f"{c_ticks - c_compiled} in the Python loop; {c_sensing} sensing and {c_nearest} "
        "clearance list refreshes): " + ", ".join(f"{k} {v * 1e6:.1f}" for k, v in c_parts.items())
    )
    print(
        f"    Python loop's split (us, one instrumented loop of {ticks} ticks, "
        f"{total / ticks * 1e6:.1f} us per tick with the timers): "
        + ", ".join(f"{k} {v / ticks * 1e6:.1f}" for k, v in parts.items())
    )
    print(
        f"    sense+control kernel per call (the Python loop's calls): {k_avoid * 1e6:.1f} us on "
        f"the {len(modes[True])} avoidance ticks, {k_track * 1e6:.1f} us on the "
        f"{len(modes[False])} others; so an avoidance tick of the compiled loop costs about "
        f"{(tick + k_avoid - k_mean) * 1e6:.1f} us (its mean tick with the kernel's avoidance "
        "cost in place of its mean)"
        + (
            f"; target <= {TICK_TARGET_US:g} us: "
            f"{'met' if (tick + k_avoid - k_mean) * 1e6 <= TICK_TARGET_US else 'NOT met'}"
            if n == 100
            else ""
        )
    )
    base = held["neither"][0]
    out = [
        f"{name} {spent_ * 1e6:.1f} us ({count} ticks, x{spent_ / base:.2f})"
        for name, (spent_, count) in held.items()
    ]
    print(
        "    control on avoidance ticks, through the Python wrapper (QuadSharedController.step"
        " on the sensor's candidate objects; the relative cost of the variants): " + "; ".join(out)
    )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    for n in (1, 10, 100):
        measure(n, args.repeats)


if __name__ == "__main__":
    main()
