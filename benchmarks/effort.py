"""Validity checks per CPU-second of solves that run to their budget: what the default effort
budget (``navstack.planning.config.DEFAULT_EFFORT``) and the wall-clock fail-safe
(``DEFAULT_TIME_BUDGET``) were chosen from.

Each case is one solve with no effort limit that runs until its wall-clock budget ends it: RRT
(the ``rrt`` preset) through the liveness windows at margin 0.25 m, which no path fits (the
refused first rung of the margin ladder, ``--rrt-budget`` s, default 10, the old default), and
RRT* refining (``rrtstar`` preset, ``--rrtstar-budget`` s, default 5) on the bundled maps, in
straight segments and over Dubins curves. For each it prints the validity checks
(``PlanResult.checks``: state and motion checks asked of navstack's callbacks), the wall and
CPU time of the call (``time.process_time``), checks per CPU-second, and how long the default
effort would take at that rate. Then the refining presets (``rrtstar``, ``informed_rrtstar``,
``sorrtstar``, ``bitstar``), which stop at an effort of their own, as loaded: the CPU time
their effort takes on the Bug Trap and the obstacle field. CPU time is what a loaded machine
does not change much; the wall clock is what it does.

Usage::

    python benchmarks/effort.py [--rrt-budget 10] [--rrtstar-budget 5] [--seed 1]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

from navstack.mission import planner_world
from navstack.planning import PlannerConfig, PlanResult, load_preset, plan
from navstack.planning.config import DEFAULT_EFFORT, DEFAULT_TIME_BUDGET
from navstack.planning.turning import plan_turning
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[1]
WINDOWS = ("liveness/window_070", "liveness/window_080", "liveness/window_100")
REFINED = (
    "bug_trap",
    "obstacle_field",
    "office",
    "forest_arena",
    "narrow_passage",
    "fig6_3",
    "liveness/field_200",
)
CURVED = ("bug_trap", "office")
REFINING_PRESETS = ("rrtstar", "informed_rrtstar", "sorrtstar", "bitstar")
TURNING_RADIUS = 0.48
"""The unicycle's turning radius, m (its speed limit over its turn-rate limit)."""


def _solve(name: str, cfg: PlannerConfig, seed: int) -> tuple[PlanResult, float]:
    spec = load_map(ROOT / "maps" / f"{name}.yaml")
    world = planner_world(spec)
    c0 = time.process_time()
    if cfg.state_space == "real":
        res = plan(world, spec.start, spec.goal, radius=spec.robot_radius, config=cfg, seed=seed)
    else:
        res = plan_turning(
            world, spec.start, spec.goal, start_heading=spec.start_heading,
            radius=spec.robot_radius, config=cfg, seed=seed,
        )  # fmt: skip
    return res, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rrt-budget", type=float, default=10.0, help="s, RRT through the windows")
    ap.add_argument("--rrtstar-budget", type=float, default=5.0, help="s, RRT* refining")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rrt = replace(load_preset("rrt"), time_budget=args.rrt_budget, effort=None)
    star = replace(load_preset("rrtstar"), time_budget=args.rrtstar_budget, effort=None)
    curved = replace(star, state_space="dubins", turning_radius=TURNING_RADIUS)
    cases = [
        *((m, "rrt, margin 0.25 m", replace(rrt, margin=0.25)) for m in WINDOWS),
        *((m, "rrt* refining", star) for m in REFINED),
        *((m, "dubins rrt* refining", curved) for m in CURVED),
    ]
    print(
        f"Solves run to their wall-clock budget with no effort limit, seed {args.seed}; "
        f"default effort {DEFAULT_EFFORT} checks, fail-safe {DEFAULT_TIME_BUDGET:g} s"
    )
    print(
        f"{'map':<22} {'planner':<22} {'status':<12} {'stop':<5} {'checks':>8} {'wall s':>7} "
        f"{'CPU s':>6} {'checks/CPU-s':>12} {'default effort, CPU s':>22}"
    )
    rates: list[tuple[str, float]] = []
    for name, what, cfg in cases:
        res, cpu = _solve(name, cfg, args.seed)
        rate = res.checks / cpu
        rates.append((f"{name} ({what})", rate))
        print(
            f"{name:<22} {what:<22} {res.status.value:<12} {res.stop.value:<5} {res.checks:>8} "
            f"{res.planning_time:>7.2f} {cpu:>6.2f} {rate:>12.0f} {DEFAULT_EFFORT / rate:>22.1f}",
            flush=True,
        )
    slowest = min(rates, key=lambda r: r[1])
    print(
        f"slowest: {slowest[0]}, {slowest[1]:.0f} checks/CPU-s: the default effort takes "
        f"{DEFAULT_EFFORT / slowest[1]:.1f} CPU-s there, "
        f"{DEFAULT_TIME_BUDGET / (DEFAULT_EFFORT / slowest[1]):.1f}x inside the fail-safe"
    )
    print("\nRefining presets as loaded (their own effort and fail-safe):")
    for preset in REFINING_PRESETS:
        cfg = load_preset(preset)
        for name in ("bug_trap", "obstacle_field"):
            res, cpu = _solve(name, replace(cfg, adapt_margin=False), args.seed)
            print(
                f"  {preset:<17} {name:<15} effort {cfg.effort}, fail-safe {cfg.time_budget:g} s: "
                f"stop {res.stop.value}, {res.checks} checks, {cpu:.2f} CPU-s, "
                f"{res.planning_time:.2f} s wall, {res.status.value}, {res.length:.2f} m",
                flush=True,
            )


if __name__ == "__main__":
    main()
