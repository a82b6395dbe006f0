"""Assembling a tele-operated run: map + run spec + key source -> a Simulation stepper.

The same stepper serves the headless replay of a key script (:func:`run_script`) and the live
window (:mod:`navstack.teleop.window`), so a script reproduces exactly what a window session
with the same keys at the same ticks would do.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from navstack.errors import ConfigError
from navstack.robots.unicycle.kind import UnicycleKind
from navstack.robots.unicycle.loop import unicycle_simulation
from navstack.robots.unicycle.model import Unicycle, UnicycleState
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec, build_controller, thesis_disturbance
from navstack.sensors.range_sensor import RangeSensor, RangeSensorConfig
from navstack.sim.loop import SimConfig, Simulation
from navstack.teleop.goal import DirectionSource, TeleopGoal
from navstack.teleop.keys import KeyScript
from navstack.world.fcl_world import World
from navstack.world.spec import MapSpec


def teleop_run_spec(*, law: str = "saturation", seed: int = 0, duration: float = 60.0) -> RunSpec:
    """The run settings of the thesis's tele-operation run (Fig 3.3/3.4).

    Section 3.1: "the parameters are the same as the obstacle field simulation": the
    input-disturbance-and-saturation law (2.25) with its Fig 3.2 gains (the law's defaults),
    disturbance ``|δ_1|, |δ_3| <= 0.03``, 100 Hz. The avoidance radius r = 0.35 m comes from
    the map. The feedforward ν_d, ω_d of (2.13) is off (``"none"``): the tele-operation goal
    moves with the robot by construction, so its velocity estimated between ticks is the
    robot's own and would feed the robot's speed back into its command.

    Parameters
    ----------
    law : str
        Control law name (``"saturation"`` or ``"sensor_noise"``).
    seed : int
        Seed of the disturbance.
    duration : float
        Length of the run, s.
    """
    return RunSpec(
        law=law, seed=seed, feedforward="none", sim=SimConfig(dt=0.01, duration=duration)
    )


def teleop_simulation(
    spec: MapSpec, run: RunSpec, direction_at: DirectionSource
) -> Simulation[UnicycleState, SimResult]:
    """A stepper for a tele-operated unicycle on a 2-D map.

    Parameters
    ----------
    spec : MapSpec
        A 2-D map; the world holds its static and unplanned obstacles, the robot starts at
        ``spec.start`` with ``spec.start_heading``. The map's goal is not used.
    run : RunSpec
        Law, seed, disturbance, sensor and time settings (see :func:`teleop_run_spec`).
    direction_at : callable
        ``direction_at(t) -> (ux, uy) or None``, the operator's command at time ``t`` (s).

    Returns
    -------
    Simulation
        Not yet stepped; its goal source is a :class:`~navstack.teleop.goal.TeleopGoal`
        holding the start position until the first key.

    Raises
    ------
    ConfigError
        If the map is not 2-D.
    """
    if spec.dim not in UnicycleKind.dims:  # tele-operation drives the unicycle
        raise ConfigError(f"map {spec.name!r} is {spec.dim}-D; tele-operation needs a 2-D map")
    start = (float(spec.start[0]), float(spec.start[1]))
    return unicycle_simulation(
        world=World.from_map(spec, include_unplanned=True),
        robot=Unicycle(run.robot),
        controller=build_controller(spec, run),
        sensor=RangeSensor(RangeSensorConfig(range=run.sensor_range, noise_bound=run.sensor_noise)),
        start=UnicycleState(start[0], start[1], spec.start_heading),
        goal=TeleopGoal(direction_at=direction_at, hold=start),
        disturbance=thesis_disturbance(run.law, run.disturbance_bound),
        rng=np.random.default_rng(run.seed),
        config=run.sim,
    )


def run_script(
    spec: MapSpec, script: KeyScript, run: RunSpec | None = None, *, duration: float | None = None
) -> SimResult:
    """Replay a key script headless and return the run.

    Parameters
    ----------
    spec : MapSpec
        A 2-D map.
    script : KeyScript
        The timed keys; its ``end`` is the run's length unless ``duration`` is given.
    run : RunSpec, optional
        Settings; :func:`teleop_run_spec` by default. Its ``sim.duration`` is replaced by the
        script's end (or ``duration``).
    duration : float, optional
        Length of the run, s, overriding the script's end. The last tick is at the first
        multiple of ``dt`` at or after it.

    Returns
    -------
    SimResult
        Status ``ENDED`` for a clean run (``AVOIDANCE_VIOLATION`` or ``COLLISION`` otherwise).
    """
    run = run or teleop_run_spec()
    length = duration if duration is not None else script.end
    # a length that is a whole number of ticks ends on the tick at ``length``, whatever the
    # rounding of length / dt (2.7 / 0.01 = 270.00000000000006 would add a tick)
    run = replace(run, sim=replace(run.sim, duration=length * (1.0 - 1e-9)))
    return teleop_simulation(spec, run, script.direction_at).run()
