"""CPU per closed-loop tick of each avoidance layer on a field where every layer has to avoid.

Replaces an older per-call measurement on a static scene of tiny obstacles, which made the
quad-rotor's shared controller look 20-25x cheaper than the CBF filter (it skips what lies
outside its braking ball, and there nothing was ever near) while in the closed loop it was
dearer. Here each layer flies a whole mission through the package's own run functions, in one
process and one run (CPU time, ``time.process_time``: the machine is shared), ``--repeats``
rounds interleaved over the layers (median per layer, with the range; a warm-up run of each
layer first, so compilation and first-call caches are not counted):

- unicycle: every layer of :data:`navstack.robots.unicycle.scenario.LAYERS` on
  ``maps/obstacle_field.yaml`` (the Fig 3.2 field: five obstacles on the straight line to the
  goal, the controller alone, no plan), :func:`navstack.robots.unicycle.scenario.run_unicycle`,
  seed 0. The shared controller's ticks run mostly inside the compiled loop
  (:mod:`navstack.robots.unicycle.fast`), where ``SharedController.step`` is not called: for it
  only the whole tick (CPU of the run / ticks) is comparable, and that is what the ratios use.
  One more row runs the shared controller with the compiled loop off
  (:func:`navstack.robots.unicycle.loop.simulate`, ``compiled=False``, the same parts as
  ``run_unicycle``), where its ``step`` is timed as the other layers' are;
- quad-rotor: every layer of :data:`navstack.robots.quad.scenario.QUAD_LAYERS` on the seeded 3-D
  fields of 10 and 100 spheres and rotated boxes of ``benchmarks/quad_tick.py`` (three of them
  on the straight path), :func:`navstack.robots.quad.scenario.run_quad`, preset ``thesis_sim``,
  the translational model, 100 Hz, seed 0. The shared controller's ticks run in the compiled
  loop (:mod:`navstack.robots.quad.fast`), the other layers' in the Python loop; as for the
  unicycle, one more row runs the shared controller with the compiled loop off
  (``run_quad(..., compiled=False)``), where its step is timed: the one compiled
  sense-and-control call per tick (``tick_kernel.sense_and_control``, sensing included, which
  the other layers' ``step`` leaves to the sensor).

Per layer: ticks and exit status of the run, the fraction of ticks it was avoiding (ζ = 1 in
the result: the shared controller's avoidance mode, the other layers' "intervened" flag), CPU
per tick of the whole run (set-up included: the world is built inside the run function), CPU
per tick of the layer's ``step`` (the class's ``step`` wrapped with a CPU timer inside the
loop), and the ratios of both to the shared controller's.

Targets (issue 15, for the shared controllers): unicycle tick <= 10 us (stated for the Bug Trap,
``benchmarks/tick_rate.py``; shown here on the field), quad-rotor tick <= 100 us at 100
obstacles in the closed loop. Each is printed with whether it was met.

Usage::

    python benchmarks/layers.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np
from cpu_timing import timed
from quad_tick import field

from navstack.robots.quad import tick_kernel
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QUAD_LAYERS, QuadRunSpec, run_quad
from navstack.robots.unicycle.loop import simulate
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import (
    LAYERS,
    RunSpec,
    build_controller,
    run_unicycle,
    thesis_disturbance,
)
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.world import World
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[1]
UNICYCLE_TARGET_US = 10.0
"""Unicycle tick target, us (issue 15; stated for the Bug Trap)."""
QUAD_TARGET_US = 100.0
"""Quad-rotor tick target at 100 obstacles in the closed loop, us (issue 15)."""
PYTHON_SHARED = "shared (Python loop)"
"""Row of a shared controller with the compiled loop off."""

Result = SimResult | QuadResult


def _met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def unicycle_python_loop(spec: MapSpec, run: RunSpec) -> SimResult:
    """``run_unicycle(spec, run)`` (no faults) with the compiled loop off."""
    return simulate(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(run.robot),
        controller=build_controller(spec, run),
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range, noise_bound=run.sensor_noise)),
        start=UnicycleState(spec.start[0], spec.start[1], spec.start_heading),
        goal=spec.goal,
        disturbance=thesis_disturbance(run.law, run.disturbance_bound),
        rng=np.random.default_rng(run.seed),
        config=run.sim,
        compiled=False,
    )


Timed = type | tuple[object, str]
"""What a row times inside its runs: a layer class's ``step``, or ``(obj, name)``."""


class Row:
    """One layer's runs: CPU per tick of the run and of ``step`` per round, s."""

    def __init__(self) -> None:
        self.tick: list[float] = []
        self.step: list[float] = []
        self.calls = 0
        self.result: Result | None = None

    def measure(self, owner: Timed, run: Callable[[], Result]) -> None:
        """One run with ``owner.step`` timed (``owner`` a class), or ``obj.name`` (``owner`` a
        pair ``(obj, name)``)."""
        obj, name = owner if isinstance(owner, tuple) else (owner, "step")
        spent: dict[str, float] = {}
        calls: dict[str, int] = {}
        with timed(obj, name, spent, calls):
            t0 = time.process_time()
            res = run()
            cpu = time.process_time() - t0
        n = res.ticks
        self.tick.append(cpu / n)
        self.step.append(spent.get(name, 0.0) / n)
        self.calls = calls.get(name, 0)
        self.result = res


def rounds(
    jobs: dict[str, tuple[Timed, Callable[[], Result], Callable[[], Result]]], repeats: int
) -> dict[str, Row]:
    """A short warm-up run of each job (compilation, first-call caches), then ``repeats``
    rounds interleaved over the jobs (the order rotated each round)."""
    for _owner, _run, warm in jobs.values():
        warm()
    rows = {name: Row() for name in jobs}
    names = list(jobs)
    for k in range(repeats):
        shift = k % len(names)
        for name in names[shift:] + names[:shift]:
            owner, run, _warm = jobs[name]
            rows[name].measure(owner, run)
    return rows


def table(rows: dict[str, Row], tick_ref: str, step_ref: str, compiled: set[str]) -> None:
    """Print one line per layer, with ratios of the tick to ``rows[tick_ref]`` and of the step
    to ``rows[step_ref]``; ``compiled`` rows have no step of their own to time."""
    ref_tick = statistics.median(rows[tick_ref].tick)
    ref_step = statistics.median(rows[step_ref].step)
    print(
        f"  {'layer':>20} | {'ticks':>5} {'status':>13} | {'zeta=1':>6} | "
        f"{'tick us (range)':>22} {'ratio':>7} | {'step us':>8} {'ratio':>7}"
    )
    for name, row in rows.items():
        res = row.result
        assert res is not None
        tick = statistics.median(row.tick)
        spread = f"{tick * 1e6:.1f} ({min(row.tick) * 1e6:.1f}-{max(row.tick) * 1e6:.1f})"
        if name in compiled:
            step_cells = f"{'compiled':>8} {'':>7}"
        else:
            step = statistics.median(row.step)
            step_cells = f"{step * 1e6:8.1f} {step / ref_step:6.2f}x"
        print(
            f"  {name:>20} | {res.ticks:5d} {res.status.value:>13} | "
            f"{100 * float(np.mean(res.zeta)):5.1f}% | {spread:>22} {tick / ref_tick:6.2f}x | "
            f"{step_cells}"
        )


def unicycle(repeats: int) -> None:
    spec = load_map(ROOT / "maps" / "obstacle_field.yaml")
    Job = tuple[Timed, Callable[[], Result], Callable[[], Result]]
    jobs: dict[str, Job] = {}
    names = ["shared", *(n for n in LAYERS.names() if n != "shared")]
    for name in names:
        run = RunSpec(layer=name, seed=0)
        owner = type(build_controller(spec, run))
        go = partial(run_unicycle, spec, run)
        jobs[name] = (owner, go, go)
    shared_run = RunSpec(seed=0)
    go = partial(unicycle_python_loop, spec, shared_run)
    jobs[PYTHON_SHARED] = (type(build_controller(spec, shared_run)), go, go)
    rows = rounds(jobs, repeats)
    shared = rows["shared"]
    print(
        f"unicycle on {spec.name} ({len(spec.obstacles)} obstacles, seed 0, the controller "
        f"alone, run_unicycle), CPU per tick, median of {repeats} interleaved rounds (range)."
    )
    print(
        "  tick: CPU of the run / its ticks, ratio to the shared controller's (compiled loop); "
        "step: the layer's step per tick, ratio to the shared controller's step in the Python "
        "loop; zeta=1: ticks avoiding"
    )
    table(rows, "shared", PYTHON_SHARED, {"shared"})
    assert shared.result is not None
    print(
        f"  the shared controller's step ran {shared.calls} times in the Python loop in its "
        f"{shared.result.ticks}-tick compiled run (the other ticks compiled, "
        "navstack.robots.unicycle.fast): its row's tick is the whole closed-loop tick"
    )
    tick = statistics.median(shared.tick) * 1e6
    print(
        f"  target (issue 15, stated for the Bug Trap): shared tick <= {UNICYCLE_TARGET_US:g} us; "
        f"here {tick:.1f} us: {_met(tick <= UNICYCLE_TARGET_US)}"
    )


def quad(repeats: int) -> None:
    for n in (10, 100):
        spec = field(n)
        jobs: dict[str, tuple[Timed, Callable[[], Result], Callable[[], Result]]] = {}
        for name in ["shared", *(m for m in QUAD_LAYERS.names() if m != "shared")]:
            run = QuadRunSpec(preset="thesis_sim", duration=60.0, layer=name)
            owner = type(QUAD_LAYERS.get(name)(spec, run))
            warm = partial(run_quad, spec, replace(run, duration=2.0))
            jobs[name] = (owner, partial(run_quad, spec, run), warm)
        # the Python loop calls the shared controller's compiled sense-and-control step
        # (sensing included, which the other layers' step leaves to the sensor) once per tick
        run = QuadRunSpec(preset="thesis_sim", duration=60.0)
        warm = partial(run_quad, spec, replace(run, duration=2.0), compiled=False)
        jobs[PYTHON_SHARED] = (
            (tick_kernel, "sense_and_control"),
            partial(run_quad, spec, run, compiled=False),
            warm,
        )
        rows = rounds(jobs, repeats)
        print(
            f"quad-rotor on {spec.name} ({n} obstacles, thesis_sim, translational model, seed 0, "
            f"run_quad), CPU per tick, median of {repeats} interleaved rounds (range); tick "
            "ratios to the shared controller's (compiled loop), step ratios to its step in the "
            "Python loop:"
        )
        table(rows, "shared", PYTHON_SHARED, {"shared"})
        if n == 100:
            for name, row in rows.items():
                tick = statistics.median(row.tick) * 1e6
                label = "target (issue 15)" if name == "shared" else "  the same bound"
                print(
                    f"  {label}: {name} tick <= {QUAD_TARGET_US:g} us at 100 obstacles; "
                    f"here {tick:.0f} us: {_met(tick <= QUAD_TARGET_US)}"
                )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--repeats", type=int, default=3, help="interleaved rounds (3)")
    args = ap.parse_args()
    unicycle(args.repeats)
    print()
    quad(args.repeats)


if __name__ == "__main__":
    main()
