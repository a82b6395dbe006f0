"""Quad-rotor closed-loop tick cost with 1, 10 and 100 obstacles, measured in one run.

For each obstacle count N a 3-D field of N obstacles (spheres and rotated boxes, seeded) is
laid between (0, 0, 5) and (60, 60, 5); the translational model flies it under the chapter-5
shared controller (preset ``thesis_sim``, 100 Hz). Reported per N (best of ``--repeats``):

- closed-loop cost per tick and its split: sense (FCL range query), control (switch, p_n
  search, laws), integrate, and the rest (recording, clearance query for the metrics);
- ticks near an obstacle (at least one candidate searched) and ticks in avoidance;
- one FCL broad-phase distance query (``World.clearance``) at the visited positions, and the
  ratio tick / query, so the figures compare across machines;
- the control step on avoidance ticks, replaying the same recorded states, with the default
  avoidance command (p_n's own margin held, ``QuadAvoidanceConfig.hold_pn``, and the slide
  along the surface, ``QuadAvoidanceConfig.slide``), without the slide (the controller before
  issue 14), and with neither, and the ratios to the last.

Target: at most 100 us per tick at 100 obstacles (report what you measure).

Usage::

    python benchmarks/quad_tick.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from navstack.robots.quad.laws import QuadAvoidanceConfig, StaticGoal
from navstack.robots.quad.loop import QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Obstacle, Sphere
from navstack.world.spec import MapSpec

START = (0.0, 0.0, 5.0)
GOAL = (60.0, 60.0, 5.0)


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


def measure(n: int, repeats: int) -> None:
    spec = field(n)
    run = QuadRunSpec(preset="thesis_sim", duration=60.0)
    world = World.from_map(spec, include_unplanned=True)
    model = TranslationalModel(run.model)
    cfg = QuadSimConfig(dt=run.dt, duration=run.duration)
    best = math.inf
    res = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = simulate_quad(
            sensor=QuadObstacleSensor(world, spec.robot_radius),
            controller=build_quad_controller(spec, run),
            goal=GOAL,
            start=np.asarray(START),
            plant=TranslationalPlant(model),
            disturbance=InputDisturbance(alpha=run.model.alpha),
            rng=np.random.default_rng(0),
            config=cfg,
        )
        best = min(best, (time.perf_counter() - t0) / res.ticks)
    assert res is not None

    # split of a tick, replaying the recorded states
    sensor = QuadObstacleSensor(world, spec.robot_radius)
    ctl = build_quad_controller(spec, run)
    goal = StaticGoal(GOAL)
    mem = ctl.initial_memory()
    t_sense = t_ctl = t_int = 0.0
    near = 0
    deltas = InputDisturbance(alpha=run.model.alpha).sample(np.random.default_rng(0), res.ticks)
    for k in range(res.ticks):
        p, v = res.position[k], res.velocity[k]
        t0 = time.perf_counter()
        centre, reach = ctl.sensing_ball(p, v, k * run.dt, goal, run.dt, mem)
        cands = sensor.sense(centre, reach)
        t1 = time.perf_counter()
        u, mem, _ = ctl.step(p, v, k * run.dt, goal, cands, run.dt, mem)
        t2 = time.perf_counter()
        model.step(model.initial(p), u, run.dt, deltas[k])
        t3 = time.perf_counter()
        near += bool(cands)
        t_sense += t1 - t0
        t_ctl += t2 - t1
        t_int += t3 - t2
    variants = {
        "default (hold + slide)": QuadAvoidanceConfig(),
        "hold, no slide": QuadAvoidanceConfig(slide=False),
        "neither": QuadAvoidanceConfig(hold_pn=False, slide=False),
    }
    held: dict[str, tuple[float, int]] = {}
    for name, avoidance in variants.items():
        r2 = replace(run, avoidance=avoidance)
        c2 = build_quad_controller(spec, r2)
        spent, count = math.inf, 0
        for _ in range(repeats):
            m2, total, count = c2.initial_memory(), 0.0, 0
            for k in range(res.ticks):
                p, v = res.position[k], res.velocity[k]
                centre, reach = c2.sensing_ball(p, v, k * run.dt, goal, run.dt, m2)
                cands = sensor.sense(centre, reach)
                t0 = time.perf_counter()
                _, m2, info = c2.step(p, v, k * run.dt, goal, cands, run.dt, m2)
                if info.zeta == 1:
                    total += time.perf_counter() - t0
                    count += 1
            spent = min(spent, total / max(count, 1))
        held[name] = (spent, count)
    q_best = math.inf
    pts = [tuple(float(x) for x in row) for row in res.position]
    for _ in range(repeats):
        t0 = time.perf_counter()
        for q in pts:
            world.clearance(q)
        q_best = min(q_best, (time.perf_counter() - t0) / len(pts))
    m = res.metrics()
    ticks = res.ticks
    rest = best - (t_sense + t_ctl + t_int) / ticks
    print(
        f"N = {n:3d}: {m.status}, {ticks} ticks, min clearance - r {m.min_clearance_minus_r:+.3f}"
        f" m, {m.switches} switches; {near / ticks:.0%} of ticks near an obstacle,"
        f" {float(np.mean(res.zeta)):.0%} in avoidance"
    )
    print(
        f"    {best * 1e6:7.1f} us per tick (best of {repeats}); split (us): "
        f"sense {t_sense / ticks * 1e6:.1f}, control {t_ctl / ticks * 1e6:.1f}, "
        f"integrate {t_int / ticks * 1e6:.1f}, record and checks {rest * 1e6:.1f}; "
        f"one FCL distance query {q_best * 1e6:.1f} us (tick / query {best / q_best:.1f})"
    )
    base = held["neither"][0]
    parts = [
        f"{name} {spent * 1e6:.1f} us ({count} ticks, x{spent / base:.2f})"
        for name, (spent, count) in held.items()
    ]
    print("    control on avoidance ticks: " + "; ".join(parts))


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
