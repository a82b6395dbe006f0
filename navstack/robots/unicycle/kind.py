"""The unicycle as a robot kind (:class:`~navstack.robots.base.RobotKind`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from navstack.planning.types import PlanResult
from navstack.robots.unicycle.assumptions import check_unicycle
from navstack.robots.unicycle.laws import LAWS
from navstack.robots.unicycle.model import UnicycleConfig
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import (
    GOAL_SLACK,
    LAYERS,
    RunSpec,
    goal_tolerance,
    run_unicycle,
)
from navstack.sequencing.follower import FollowerConfig
from navstack.sim.faults import FaultConfig
from navstack.sim.loop import GoalSource, SimConfig
from navstack.world.spec import MapSpec

METRIC_COLUMNS = (
    "status",
    "reached_goal",
    "time_to_goal",
    "path_length",
    "min_clearance",
    "min_clearance_minus_r",
    "switches",
    "fraction_unsafe",
    "duration",
    "ticks",
)
"""The columns of a unicycle run's ``metrics.csv``."""

FOLLOW_SPEED = 0.5
"""Speed of the path-following target, m/s: below the saturation law's cruising speed toward a
static goal (``k_x + α`` = 0.6 m/s), so the robot keeps up with it on open ground."""

CRUISE_SPEED = 0.3
"""Speed at which a plan's length sets the time limit, m/s: half the cruising speed of the
saturation law (2.25) toward a static goal (``k_x + α`` = 0.6 m/s), leaving room for detours."""


class UnicycleKind:
    """The kinematic unicycle of thesis chapters 2-3 on 2-D maps."""

    name = "unicycle"
    description = "kinematic unicycle (thesis ch. 2-3) on 2-D maps"
    dims: tuple[int, ...] = (2,)
    trial_kind = "unicycle_mission"
    metric_columns: tuple[str, ...] = METRIC_COLUMNS

    def layer_names(self) -> list[str]:
        return LAYERS.names()

    def law_names(self) -> list[str]:
        return LAWS.names()

    def run_spec(self, spec: MapSpec, options: Mapping[str, Any]) -> RunSpec:
        o = dict(options)
        d = RunSpec()
        return RunSpec(
            faults=o.get("faults") or FaultConfig(),
            layer=o.get("layer") or d.layer,
            law=o.get("law") or d.law,
            seed=o.get("seed", d.seed),
            disturbance_bound=_pick(o, "disturbance", d.disturbance_bound),
            sensor_range=_pick(o, "sensor_range", d.sensor_range),
            sensor_noise=_pick(o, "sensor_noise", d.sensor_noise),
            feedforward=o.get("feedforward") or d.feedforward,
            guard=not o.get("no_guard", False),
            closing_horizon=_pick(o, "closing_horizon", d.closing_horizon),
            sim=SimConfig(dt=_pick(o, "dt", d.sim.dt), duration=o.get("duration") or 120.0),
        )

    def follower(self, run: RunSpec) -> FollowerConfig:
        return FollowerConfig(speed=FOLLOW_SPEED)  # kinematic: stops within a tick

    def suggested_duration(
        self, run: RunSpec, plan: PlanResult | None, slack: float = 1.0
    ) -> RunSpec:
        limit = max(run.sim.duration, slack * suggested_duration(plan))
        return replace(run, sim=replace(run.sim, duration=limit))

    def simulate(self, spec: MapSpec, run: RunSpec, goal: GoalSource | None = None) -> SimResult:
        return run_unicycle(spec, run, goal=goal)

    def turning_radius(self, run: RunSpec | None) -> float | None:
        """ν_max / ω_max of its model's limits (the tightest circle at full speed), m."""
        robot = run.robot if run is not None else UnicycleConfig()
        return robot.v_limit / robot.omega_limit

    def check_assumptions(self, spec: MapSpec, run: RunSpec) -> list[str]:
        return check_unicycle(spec, run)

    def label(self, run: RunSpec) -> str:
        return run.law if run.layer == "shared" else f"{run.layer}/{run.law}"

    def header(self, spec: MapSpec, run: RunSpec) -> str:
        line = (
            f"navstack run: {spec.name} ({spec.source}), unicycle, r = {spec.robot_radius:g} m, "
            f"seed {run.seed}"
        )
        tol = goal_tolerance(run)
        if tol != run.sim.goal_tolerance:  # a push held at the bound parks the robot that far
            line += (
                f"\n  goal tolerance {tol:.3g} m: {GOAL_SLACK:g} x the {run.law} law's ultimate"
                f" radius at disturbance bound {run.disturbance_bound:g} (a push held at the"
                f" bound stops it that far from the goal; {run.sim.goal_tolerance:g} m could"
                " not be met)"
            )
        return line

    def run_figures(self, spec: MapSpec, results: Mapping[str, Any]) -> dict[str, Any]:
        from navstack.robots.unicycle import figures  # plotting only at the edge

        return {
            "path.png": figures.path_figure(spec, results),
            "velocities.png": figures.velocity_figure(results, map_name=spec.name),
            "lyapunov.png": figures.lyapunov_figure(results, map_name=spec.name),
            "clearance.png": figures.clearance_figure(results, spec=spec),
            "comparison.png": figures.comparison_figure(spec, results),
        }

    def plan_figures(self, spec: MapSpec, plan: PlanResult) -> dict[str, Any]:
        from navstack.viz import planning as viz  # plotting only at the edge

        return {"plan.png": viz.plan_figure(spec, plan)}

    def mission_figures(
        self,
        spec: MapSpec,
        plan: PlanResult | None,
        sim: Any | None,
        replans: Sequence[Any] = (),
    ) -> dict[str, Any]:
        from navstack.robots.unicycle import figures
        from navstack.viz import planning as viz  # plotting only at the edge

        figs: dict[str, Any] = {}
        if plan is not None:
            figs["path.png"] = viz.plan_figure(spec, plan, sim, replans)
        elif sim is not None:
            figs["path.png"] = figures.path_figure(spec, {"run": sim})
        if sim is not None:
            figs["components.png"] = viz.components_figure(
                sim, reference_label="waypoint reference" if plan is not None else "goal"
            )
            label = "plan and execute" if plan is not None else "controller alone"
            figs["velocities.png"] = figures.velocity_figure({label: sim}, map_name=spec.name)
            figs["lyapunov.png"] = figures.lyapunov_figure({label: sim}, map_name=spec.name)
            figs["clearance.png"] = figures.clearance_figure({label: sim}, spec=spec)
        return figs

    def movie(
        self,
        spec: MapSpec,
        run: RunSpec,
        sim: Any,
        plan: PlanResult | None = None,
        replans: Sequence[Any] = (),
        max_frames: int = 200,
    ) -> Any:
        from navstack.viz.animation.unicycle import unicycle_movie  # plotting only at the edge

        return unicycle_movie(
            spec, sim, sensing_range=run.sensor_range, plan=plan, replans=replans,
            max_frames=max_frames,
        )  # fmt: skip


def suggested_duration(result: PlanResult | None, *, floor: float = 120.0) -> float:
    """A time limit for driving a plan: its length at :data:`CRUISE_SPEED`, at least ``floor``
    s."""
    if result is None or not math.isfinite(result.length):
        return floor
    return max(floor, result.length / CRUISE_SPEED)


def _pick(options: Mapping[str, Any], key: str, default: Any) -> Any:
    value = options.get(key)
    return default if value is None else value
