"""The compiled sense-and-control step gives the Python path's run bit for bit.

``QuadLoop`` runs the chapter-5 controller through one kernel call per tick
(``tick_kernel.sense_and_control``) on a world without moving obstacles; a sensor of any other
type takes the Python path (``QuadObstacleSensor.sense``, ``QuadSharedController.step``). Both
fly the same seeded field here, in the Python loop (the whole-run compiled loop, which calls
the same kernel, is ``test_quad_fast_loop.py``'s); every recorded column must be the same
bytes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from navstack.robots.quad import tick_kernel
from navstack.robots.quad.loop import QuadSimConfig, TranslationalPlant, simulate_quad
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QuadRunSpec, build_quad_controller
from navstack.robots.quad.sensing import QuadObstacleSensor
from navstack.robots.quad.translational import InputDisturbance, TranslationalModel
from navstack.world.fcl_world import World
from navstack.world.shapes import Box, Obstacle, Sphere
from navstack.world.spec import MapSpec

START = (0.0, 0.0, 2.0)
GOAL = (12.0, 12.0, 2.0)
COLUMNS = ("t", "position", "velocity", "desired", "command", "margin", "p_n", "lyapunov",
           "error", "reference", "clearance", "zeta", "goal_index")  # fmt: skip


class PythonPathSensor(QuadObstacleSensor):
    """The same sensor; its type sends the loop down the Python path."""


def _field(seed: int) -> MapSpec:
    rng = np.random.default_rng(seed)
    obs: list[Obstacle] = []
    while len(obs) < 24:
        if len(obs) < 3:  # on the straight path
            c = np.array(GOAL) * (len(obs) + 1) / 4.0 + rng.uniform(-0.3, 0.3, 3)
        else:
            c = rng.uniform([0.0, 0.0, 0.0], [12.0, 12.0, 4.0])
        if min(np.linalg.norm(c - START), np.linalg.norm(c - GOAL)) < 2.0:
            continue
        if len(obs) % 2 == 0:
            obs.append(
                Sphere(id=f"s{len(obs)}", center=tuple(c), radius=float(rng.uniform(0.3, 0.8)))
            )
        else:
            obs.append(
                Box(
                    id=f"b{len(obs)}",
                    center=tuple(c),
                    size=tuple(rng.uniform(0.3, 1.2, 3)),
                    yaw=float(rng.uniform(-math.pi, math.pi)),
                    pitch=float(rng.uniform(-0.5, 0.5)),
                )
            )
    return MapSpec(
        name=f"field{seed}", dim=3, bounds_low=(-3.0, -3.0, -3.0), bounds_high=(15.0, 15.0, 7.0),
        robot_radius=0.2, start=START, start_heading=0.0, goal=GOAL, obstacles=tuple(obs),
    )  # fmt: skip


def _fly(spec: MapSpec, sensor_type: type[QuadObstacleSensor]) -> QuadResult:
    run = QuadRunSpec(preset="thesis_sim", duration=40.0)
    world = World.from_map(spec, include_unplanned=True)
    return simulate_quad(
        sensor=sensor_type(world, spec.robot_radius),
        controller=build_quad_controller(spec, run),
        goal=GOAL,
        start=np.asarray(START),
        plant=TranslationalPlant(TranslationalModel(run.model)),
        disturbance=InputDisturbance(alpha=run.model.alpha),
        rng=np.random.default_rng(7),
        config=QuadSimConfig(dt=run.dt, duration=run.duration),
        compiled=False,  # one kernel call per tick (the whole-run loop: test_quad_fast_loop)
    )


@pytest.mark.parametrize("seed", [0, 1])
def test_compiled_tick_equals_python_path_bit_for_bit(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = _field(seed)
    calls = {"n": 0}
    kernel = tick_kernel.sense_and_control

    def counted(*args: object) -> tuple[int, float, int]:
        calls["n"] += 1
        return kernel(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(tick_kernel, "sense_and_control", counted)
    fast = _fly(spec, QuadObstacleSensor)
    assert calls["n"] >= fast.ticks  # every tick went through the kernel
    ran = calls["n"]
    slow = _fly(spec, PythonPathSensor)
    assert calls["n"] == ran  # and none of the Python path's
    assert (fast.status, fast.ticks) == (slow.status, slow.ticks)
    assert int(np.sum(fast.zeta)) > 20  # the field is really avoided
    for name in COLUMNS:
        a = np.ascontiguousarray(getattr(fast, name))
        b = np.ascontiguousarray(getattr(slow, name))
        assert a.tobytes() == b.tobytes(), name
