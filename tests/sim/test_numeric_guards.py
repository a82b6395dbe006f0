"""Numeric guards: NaN/inf end a run with NUMERIC_ERROR at the right tick; absurd
parameters are rejected at load with the one-line error."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from navstack.errors import NavstackError
from navstack.robots.unicycle.guard import GuardConfig
from navstack.robots.unicycle.laws import SaturationLaw
from navstack.robots.unicycle.loop import unicycle_simulation
from navstack.robots.unicycle.model import (
    Disturbance,
    Unicycle,
    UnicycleCommand,
    UnicycleConfig,
    UnicycleState,
)
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec
from navstack.robots.unicycle.shared import (
    ControlInfo,
    ControllerMemory,
    SharedController,
    SharedControllerConfig,
)
from navstack.sensors import RangeSensor, RangeSensorConfig
from navstack.sensors.range_sensor import Detection, SensorReading
from navstack.sim.loop import SimConfig, Simulation
from navstack.sim.status import ExitStatus
from navstack.world import Circle, World
from navstack.world.mapfile import parse_map

NAN, INF = math.nan, math.inf
BAD_TICK = 37
DT = 0.01


class _LateGoal:
    """A static goal that turns into ``value`` from tick BAD_TICK on."""

    final_goal = (6.0, 0.0)

    def __init__(self, value: float) -> None:
        self.value = value

    def __call__(self, t: float, position: tuple[float, ...]) -> tuple[float, ...]:
        return (self.value, 0.0) if t >= BAD_TICK * DT - 1e-9 else self.final_goal


class _BadSensor(RangeSensor):
    """A sensor whose first detection gets a NaN point (or an infinite distance) at BAD_TICK."""

    def __init__(self, field: str) -> None:
        super().__init__(RangeSensorConfig(range=3.0))
        self.field, self.calls = field, 0

    def sense(
        self, world: World, position: tuple[float, ...], rng: np.random.Generator | None = None
    ) -> SensorReading:
        reading = super().sense(world, position, rng)
        self.calls += 1
        if self.calls - 1 == BAD_TICK:
            det = reading.detections[0]
            bad = (
                Detection((NAN, det.point[1]), det.distance, det.obstacle_id, det.piece)
                if self.field == "point"
                else Detection(det.point, INF, det.obstacle_id, det.piece)
            )
            return SensorReading((bad, *reading.detections[1:]), reading.exact)
        return reading


class _BadController(SharedController):
    """The shared controller, with a NaN turn rate from tick BAD_TICK on."""

    calls = 0

    def step(
        self,
        state: UnicycleState,
        goal: Sequence[float],
        detections: Sequence[Detection],
        dt: float,
        memory: ControllerMemory,
        goal_velocity: Sequence[float] | None = None,
    ) -> tuple[UnicycleCommand, ControllerMemory, ControlInfo]:
        cmd, mem, info = super().step(state, goal, detections, dt, memory, goal_velocity)
        self.calls += 1
        if self.calls - 1 >= BAD_TICK:
            cmd = UnicycleCommand(cmd.v, NAN)
        return cmd, mem, info


class _BadRobot(Unicycle):
    """A robot whose integration returns an infinite x at the step that starts BAD_TICK."""

    calls = 0

    def step(
        self,
        state: UnicycleState,
        command: UnicycleCommand,
        dt: float,
        disturbance: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> UnicycleState:
        self.calls += 1
        nxt = super().step(state, command, dt, disturbance)
        return UnicycleState(INF, nxt.y, nxt.theta) if self.calls == BAD_TICK else nxt


def _sim(**parts: Any) -> Simulation[UnicycleState, SimResult]:
    world = World([Circle(id="rock", center=(3.0, 0.3), radius=0.5)], dim=2)
    controller_cls: Callable[..., SharedController] = parts.pop("controller_cls", SharedController)
    kwargs: dict[str, Any] = {
        "world": world,
        "robot": Unicycle(),
        "controller": controller_cls(
            SaturationLaw(), SharedControllerConfig(radius=0.3, guard=GuardConfig())
        ),
        "sensor": RangeSensor(RangeSensorConfig(range=3.0)),
        "start": UnicycleState(0.0, 0.0, 0.0),
        "goal": (6.0, 0.0),
        "disturbance": Disturbance(forward=0.03, angular=0.03),
        "rng": np.random.default_rng(0),
        "config": SimConfig(dt=DT, duration=5.0),
    }
    kwargs.update(parts)
    return unicycle_simulation(**kwargs)


@pytest.mark.parametrize(
    ("what", "parts"),
    [
        ("goal", {"goal": _LateGoal(NAN)}),
        ("goal", {"goal": _LateGoal(INF)}),
        ("detection", {"sensor": _BadSensor("point")}),
        ("detection", {"sensor": _BadSensor("distance")}),
        ("command", {"controller_cls": _BadController}),
        ("state", {"robot": _BadRobot()}),
    ],
    ids=["goal-nan", "goal-inf", "detection-point", "detection-distance", "command", "state"],
)
def test_non_finite_values_end_the_run_at_their_tick(what: str, parts: dict[str, Any]) -> None:
    sim = _sim(**parts)
    res = sim.run()
    assert res.status is ExitStatus.NUMERIC_ERROR
    assert res.status.exit_code == 7
    assert res.numeric_tick == BAD_TICK and res.numeric_what == what
    assert res.ticks == BAD_TICK  # the bad tick is not recorded; the ones before it are
    assert np.all(np.isfinite(res.state)) and np.all(np.isfinite(res.command))
    assert res.metrics().status == "numeric_error"
    assert not sim.step()  # a finished run stays finished


def test_a_clean_run_has_no_numeric_tick() -> None:
    res = _sim().run()
    assert res.status is ExitStatus.TIMEOUT and res.ticks == 501  # 5 s: not there yet
    assert res.numeric_tick is None and res.numeric_what == ""


# ---------------------------------------------------------------------------------------------
# Absurd parameters are rejected where they are loaded
# ---------------------------------------------------------------------------------------------

_MAP = yaml.safe_load((Path(__file__).resolve().parents[2] / "maps" / "fig3_1.yaml").read_text())


def _map_with(**changes: Any) -> dict[str, Any]:
    doc = {**_MAP, **changes}
    return doc


ABSURD_MAPS = {
    "r larger than the map": _map_with(
        robot_radius=8.0, bounds={"low": [-2, -2], "high": [12, 12]}
    ),
    "r wider than a narrow map": _map_with(
        robot_radius=0.6, bounds={"low": [-2, -0.5], "high": [12, 0.5]}, goal=[10, 0]
    ),
    "zero radius": _map_with(robot_radius=0),
    "negative radius": _map_with(robot_radius=-0.5),
    "nan radius": _map_with(robot_radius=NAN),
    "bounds of zero extent": _map_with(bounds={"low": [0, 0], "high": [0, 12]}),
    "inverted bounds": _map_with(bounds={"low": [12, 12], "high": [-2, -2]}),
    "infinite bounds": _map_with(bounds={"low": [-INF, -2], "high": [12, 12]}),
    "huge bounds": _map_with(bounds={"low": [-1e300, -2], "high": [1e300, 12]}),
    "far obstacle": _map_with(obstacles=[{"type": "circle", "center": [1e200, 0], "radius": 1.0}]),
    "huge obstacle": _map_with(obstacles=[{"type": "box", "center": [5, 5], "size": [1e300, 1]}]),
    "zero-size box": _map_with(obstacles=[{"type": "box", "center": [5, 5], "size": [0, 1]}]),
    "zero-radius circle": _map_with(
        obstacles=[{"type": "circle", "center": [5, 5], "radius": 0.0}]
    ),
    "collinear polygon": _map_with(
        obstacles=[{"type": "polygon", "vertices": [[4, 4], [5, 5], [6, 6]]}]
    ),
}


@pytest.mark.parametrize("doc", ABSURD_MAPS.values(), ids=ABSURD_MAPS.keys())
def test_absurd_maps_are_rejected(doc: dict[str, Any]) -> None:
    with pytest.raises(NavstackError) as info:
        parse_map(doc)
    assert "\n" not in str(info.value)


ABSURD_CONFIGS: dict[str, Callable[[], object]] = {
    "sensor range 0": lambda: RangeSensorConfig(range=0.0),
    "sensor range < 0": lambda: RangeSensorConfig(range=-1.0),
    "sensor range nan": lambda: RangeSensorConfig(range=NAN),
    "sensor noise < 0": lambda: RangeSensorConfig(noise_bound=-0.1),
    "v_limit 0": lambda: UnicycleConfig(v_limit=0.0),
    "omega_limit < 0": lambda: UnicycleConfig(omega_limit=-1.0),
    "v_limit inf": lambda: UnicycleConfig(v_limit=INF),
    "dt 0": lambda: SimConfig(dt=0.0),
    "dt < 0": lambda: SimConfig(dt=-0.01),
    "dt > duration": lambda: SimConfig(dt=2.0, duration=1.0),
    "duration inf": lambda: SimConfig(duration=INF),
    "too many ticks": lambda: SimConfig(dt=1e-6, duration=1e4),
    "goal tolerance 0": lambda: SimConfig(goal_tolerance=0.0),
    "run sensor range 0": lambda: RunSpec(sensor_range=0.0),
    "run sensor range < 0": lambda: RunSpec(sensor_range=-3.0),
    "run sensor noise nan": lambda: RunSpec(sensor_noise=NAN),
    "run hysteresis < 0": lambda: RunSpec(hysteresis=-0.1),
    "run disturbance < 0": lambda: RunSpec(disturbance_bound=-0.03),
    "run disturbance inf": lambda: RunSpec(disturbance_bound=INF),
    "run negative seed": lambda: RunSpec(seed=-1),
    "run unknown law": lambda: RunSpec(law="saturaton"),
    "run unknown feedforward": lambda: RunSpec(feedforward="both"),  # type: ignore[arg-type]
    "controller radius 0": lambda: SharedControllerConfig(radius=0.0),
    "controller v_limit < 0": lambda: SharedControllerConfig(radius=0.3, v_limit=-1.0),
    "guard rate 0": lambda: GuardConfig(rate=0.0),
    "guard negative bound": lambda: GuardConfig(forward_bound=-0.1),
    "disturbance nan": lambda: Disturbance(forward=NAN),
}


@pytest.mark.parametrize("make", ABSURD_CONFIGS.values(), ids=ABSURD_CONFIGS.keys())
def test_absurd_parameters_are_rejected(make: Callable[[], object]) -> None:
    with pytest.raises(NavstackError) as info:
        make()
    assert "\n" not in str(info.value)
