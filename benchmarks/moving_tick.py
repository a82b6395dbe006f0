"""What moving obstacles cost per tick, measured in one run (ratios mean more than times here).

For ``maps/moving_field.yaml`` (unicycle) and ``maps/quad_moving.yaml`` (quad-rotor), each
flown from its map as ``navstack run`` would (RRT plan, sequencer, shared controller):

- the closed-loop cost per tick with the map's motions, and with the same obstacles frozen
  where they stand at ``t = 0`` (the runs differ in path, so the ratio includes the extra
  avoidance a moving obstacle causes);
- the cost of ``World.set_time`` alone (translating the moving FCL objects and updating the
  broad-phase managers).

Usage::

    python benchmarks/moving_tick.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

from navstack.mission import run_mission
from navstack.robots.quad.scenario import QuadRunSpec
from navstack.world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[1]


def _per_tick(spec: MapSpec, repeats: int) -> tuple[float, int, str]:
    """Best wall time per tick (s), ticks and status of the map's mission."""
    best, ticks, status = float("inf"), 0, ""
    for _ in range(repeats):
        t0 = time.perf_counter()
        mission = run_mission(spec) if spec.dim == 2 else run_mission(spec, QuadRunSpec())
        wall = time.perf_counter() - t0
        sim = mission.sim
        assert sim is not None
        ticks = sim.ticks if hasattr(sim, "ticks") else len(sim.t)
        status = mission.status.value
        best = min(best, wall / max(ticks, 1))
    return best, ticks, status


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    for name in ("moving_field.yaml", "quad_moving.yaml"):
        spec = load_map(ROOT / "maps" / name)
        frozen = dataclasses.replace(spec, motion={})
        moving_t, moving_n, moving_s = _per_tick(spec, args.repeats)
        frozen_t, frozen_n, frozen_s = _per_tick(frozen, args.repeats)
        world = World.from_map(spec, include_unplanned=True)
        n = 5000
        t0 = time.perf_counter()
        for k in range(n):
            world.set_time(k * 0.01)
        set_time = (time.perf_counter() - t0) / n
        print(f"{spec.name}: {len(spec.motion)} moving of {len(spec.all_obstacles)} obstacles")
        print(f"  moving: {moving_t * 1e6:.1f} us per tick ({moving_n} ticks, {moving_s})")
        print(f"  frozen: {frozen_t * 1e6:.1f} us per tick ({frozen_n} ticks, {frozen_s})")
        print(f"  ratio moving / frozen: {moving_t / frozen_t:.2f}")
        print(f"  World.set_time: {set_time * 1e6:.1f} us")


if __name__ == "__main__":
    main()
