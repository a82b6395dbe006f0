"""The flying rigid body's speed on Fig 6.7: simulated seconds per CPU-second, compiled and not.

Flies ``maps/fig6_7.yaml`` with the rigid body in the loop (``plant: rigid``, the controller
alone, as ``navstack run maps/fig6_7.yaml --no-plan --plant rigid``) and counts the CPU time
spent inside the rigid-body plant's step (inner loop + RK4 sub-steps,
:func:`navstack.robots.quad.flight.fly`) apart from the rest of the tick. The same run is then
repeated in a child process with ``NUMBA_DISABLE_JIT=1``: the same source interpreted, the
package as it ran before its core was compiled. Both numbers come from this one run, so only
their ratio travels between machines.

Target (issue 15): the rigid body flies >= 50 simulated seconds per CPU-second.

Usage::

    python benchmarks/rigid_body.py [--duration 20]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

from navstack.robots.quad.plant import RigidBodyPlant
from navstack.robots.quad.scenario import QuadRunSpec, run_quad
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[1]
TARGET = 50.0
"""Simulated seconds per CPU-second the rigid body must reach."""


def measure(duration: float) -> dict[str, float]:
    """Fly Fig 6.7 once (warm-up), then again timing the plant's steps.

    Returns
    -------
    dict
        ``simulated_s``, ``plant_cpu_s`` (CPU inside the plant), ``run_cpu_s`` (the whole run).
    """
    spec = load_map(ROOT / "maps" / "fig6_7.yaml")
    run = replace(QuadRunSpec(preset="qdrone", plant="rigid"), duration=duration)
    spent = [0.0]
    original = RigidBodyPlant.step

    def timed(self: RigidBodyPlant, *args: object, **kwargs: object) -> object:
        t0 = time.process_time()
        out = original(self, *args, **kwargs)  # type: ignore[arg-type]
        spent[0] += time.process_time() - t0
        return out

    run_quad(spec, replace(run, duration=1.0))  # compile or load the cache
    RigidBodyPlant.step = timed  # type: ignore[assignment,method-assign]
    try:
        t0 = time.process_time()
        res = run_quad(spec, run)
        total = time.process_time() - t0
    finally:
        RigidBodyPlant.step = original  # type: ignore[method-assign]
    return {"simulated_s": float(res.t[-1]), "plant_cpu_s": spent[0], "run_cpu_s": total}


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(measure(args.duration)))
        return
    compiled = measure(args.duration)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, __file__, "--child", "--duration", str(args.duration)],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    interpreted = json.loads(out.stdout.strip().splitlines()[-1])
    for name, m in (("compiled", compiled), ("interpreted", interpreted)):
        rate = m["simulated_s"] / m["plant_cpu_s"]
        print(
            f"{name:>11}: plant {rate:7.1f} simulated s per CPU-s "
            f"({m['plant_cpu_s'] / m['simulated_s'] * 1e6 / 100:.1f} us per 10 ms tick); "
            f"whole closed loop {m['simulated_s'] / m['run_cpu_s']:.1f} simulated s per CPU-s"
        )
    rate = compiled["simulated_s"] / compiled["plant_cpu_s"]
    ratio = interpreted["plant_cpu_s"] / compiled["plant_cpu_s"]
    print(f"compiled / interpreted speed-up of the plant: {ratio:.1f}x")
    verdict = "met" if rate >= TARGET else "NOT met"
    print(f"target: rigid body >= {TARGET:.0f} simulated s per CPU-s: {rate:.1f}, {verdict}")


if __name__ == "__main__":
    main()
