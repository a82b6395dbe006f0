"""Compute time per tick of each avoidance layer at 10 and 100 detected obstacles.

In one process and one run (these machines are noisy, so the ratios to the shared controller
mean more than the microseconds): for each obstacle count, small round obstacles are placed
at random (seeded) 0.8-2.9 m round the robot, all within the 3 m sensor range, so every one
is a detection. Each layer's ``step`` is then timed on the same detections at a set of
headings, best of ``--repeats``; the sensing itself is not timed. The dynamic window decides
once per interval and checks the held arc on the ticks in between: both costs are shown
(``dwa`` = a deciding tick, ``dwa (held)`` = a tick in between).

The quad-rotor layers (:data:`navstack.robots.quad.scenario.QUAD_LAYERS`, Q-Drone limits) get the
same treatment in 3-D: small spheres 0.8-2.9 m round the robot, every one handed to each layer as a
sensed candidate, ``step`` timed at a set of velocities (0.3 m/s in directions spread over the
sphere) toward a goal 10 m away.

Usage::

    python benchmarks/layers.py [--repeats 5] [--ticks 200]
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from navstack.robots.quad.laws import StaticGoal
from navstack.robots.quad.scenario import QUAD_LAYERS, QuadRunSpec
from navstack.robots.quad.sensing import Candidate, QuadObstacleSensor
from navstack.robots.unicycle.layers.dwa import DWAMemory
from navstack.robots.unicycle.model import UnicycleState
from navstack.robots.unicycle.scenario import LAYERS, RunSpec, build_controller
from navstack.sensors import Detection, RangeSensor
from navstack.world import Circle, MapSpec, Sphere, World


def scene(n: int, seed: int = 0) -> tuple[MapSpec, list[Detection]]:
    """A map with ``n`` small obstacles round the origin and what the sensor sees there."""
    rng = np.random.default_rng(seed)
    rho = rng.uniform(0.8, 2.9, n)
    phi = rng.uniform(-math.pi, math.pi, n)
    obs = tuple(
        Circle(id=f"o{i}", center=(float(a * math.cos(b)), float(a * math.sin(b))), radius=0.05)
        for i, (a, b) in enumerate(zip(rho, phi, strict=True))
    )
    spec = MapSpec(
        name=f"ring{n}",
        dim=2,
        bounds_low=(-5.0, -5.0),
        bounds_high=(12.0, 5.0),
        robot_radius=0.35,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(10.0, 0.0),
        obstacles=obs,
        unplanned=(),
        source="<memory>",
    )
    dets = list(RangeSensor().sense(World(obs, dim=2), (0.0, 0.0)).detections)
    assert len(dets) == n
    return spec, dets


def time_layer(
    layer: Any, dets: Sequence[Detection], memory: Any, ticks: int, repeats: int
) -> float:
    """Best over ``repeats`` of the mean time of one ``step``, s."""
    states = [UnicycleState(0.0, 0.0, th) for th in np.linspace(-math.pi, math.pi, ticks)]
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for s in states:
            layer.step(s, (10.0, 0.0), dets, 0.01, memory)
        best = min(best, (time.perf_counter() - t0) / ticks)
    return best


def quad_scene(n: int, seed: int = 0) -> tuple[MapSpec, list[Candidate]]:
    """A 3-D map with ``n`` small spheres round the origin and every one as a candidate."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    c = d * rng.uniform(0.8, 2.9, n)[:, None]
    obs = tuple(
        Sphere(id=f"s{i}", center=(float(x), float(y), float(z)), radius=0.05)
        for i, (x, y, z) in enumerate(c)
    )
    spec = MapSpec(
        name=f"ball{n}",
        dim=3,
        bounds_low=(-5.0, -5.0, -5.0),
        bounds_high=(12.0, 5.0, 5.0),
        robot_radius=0.25,
        start=(0.0, 0.0, 0.0),
        start_heading=0.0,
        goal=(10.0, 0.0, 0.0),
        obstacles=obs,
        unplanned=(),
        source="<memory>",
    )
    cands = QuadObstacleSensor(World(obs, dim=3), spec.robot_radius).sense(np.zeros(3), 3.5)
    assert len(cands) == n
    return spec, cands


def time_quad_layer(layer: Any, cands: Sequence[Candidate], ticks: int, repeats: int) -> float:
    """Best over ``repeats`` of the mean time of one quad ``step``, s."""
    rng = np.random.default_rng(1)
    dirs = rng.normal(size=(ticks, 3))
    vels = 0.3 * dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    goal = StaticGoal((10.0, 0.0, 0.0))
    p = np.zeros(3)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for v in vels:
            layer.step(p, v, 0.0, goal, cands, 0.01, layer.initial_memory())
        best = min(best, (time.perf_counter() - t0) / ticks)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--ticks", type=int, default=200)
    args = ap.parse_args()
    rows: dict[str, dict[int, float]] = {}
    for n in (10, 100):
        spec, dets = scene(n)
        for name in LAYERS.names():
            layer = build_controller(spec, RunSpec(layer=name))
            mem = layer.initial_memory()
            if name == "dwa":
                mem = DWAMemory(0.5, 0.0)  # moving, deciding this tick
                rows.setdefault("dwa (held)", {})[n] = time_layer(
                    layer, dets, mem._replace(hold=0.1), args.ticks, args.repeats
                )
            rows.setdefault(name, {})[n] = time_layer(layer, dets, mem, args.ticks, args.repeats)
    print(f"compute time per tick, us (best of {args.repeats}; ratio to shared)")
    print(f"{'layer':>11} | {'10 obstacles':>18} | {'100 obstacles':>18}")
    for name in ("shared", "apf", "dwa", "dwa (held)", "cbf"):
        cells = []
        for n in (10, 100):
            t = rows[name][n]
            cells.append(f"{t * 1e6:8.1f} ({t / rows['shared'][n]:5.2f}x)")
        print(f"{name:>11} | {cells[0]:>18} | {cells[1]:>18}")
    quad: dict[str, dict[int, float]] = {}
    for n in (10, 100):
        spec3, cands = quad_scene(n)
        for name in QUAD_LAYERS.names():
            run = QuadRunSpec(preset="qdrone", layer=name)
            layer3 = QUAD_LAYERS.get(name)(spec3, run)
            quad.setdefault(name, {})[n] = time_quad_layer(layer3, cands, args.ticks, args.repeats)
    print(f"quad-rotor, compute time per tick, us (best of {args.repeats}; ratio to shared)")
    print(f"{'layer':>11} | {'10 obstacles':>18} | {'100 obstacles':>18}")
    for name in ("shared", "apf", "cbf"):
        cells = []
        for n in (10, 100):
            t = quad[name][n]
            cells.append(f"{t * 1e6:8.1f} ({t / quad['shared'][n]:5.2f}x)")
        print(f"{name:>11} | {cells[0]:>18} | {cells[1]:>18}")


if __name__ == "__main__":
    main()
