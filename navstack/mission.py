"""Plan and execute, for every robot: OMPL over the static map, then the waypoint sequencer
feeds the robot's shared controller in the one closed loop.

The planner's world is built from the map's static obstacles only; the simulated world holds
the unplanned ones too, and the controller learns of those only through its sensor.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navstack.planning import PlannerConfig, PlanResult, PlanStatus, plan
from navstack.planning.ompl_planner import ProgressCallback
from navstack.robots.base import RobotKind
from navstack.robots.registry import robot_for_map
from navstack.sequencing import SequencerConfig, WaypointSequencer
from navstack.sim.loop import RunResult
from navstack.sim.status import ExitStatus
from navstack.world.fcl_world import World
from navstack.world.spec import MapSpec


@dataclass(frozen=True, kw_only=True)
class MissionResult:
    """A plan and its execution.

    Attributes
    ----------
    plan : PlanResult or None
        The global plan (``None`` when the controller ran alone, fed the final goal).
    sim : RunResult or None
        The closed-loop run (``None`` when planning failed and nothing was executed).
    robot : str
        The robot's registry name.
    """

    plan: PlanResult | None
    sim: RunResult | None
    robot: str = "unicycle"

    @property
    def status(self) -> ExitStatus:
        """The run's exit status, or ``PLANNER_FAILED`` when no exact plan was found."""
        if self.sim is None:
            return ExitStatus.PLANNER_FAILED
        return self.sim.status

    def metrics(self) -> dict[str, Any]:
        """Run metrics and plan metrics in one flat dict (JSON-ready)."""
        out: dict[str, Any] = {"status": self.status.value}
        if self.sim is not None:
            out.update(self.sim.metrics().to_dict())
        if self.plan is not None:
            out.update(self.plan.to_dict())
        if self.sim is not None and self.sim.ticks:
            out["waypoints_reached"] = int(max(self.sim.goal_index.max(), 0))
        return out

    def summary(self, label: str) -> str:
        """The run's summary line (or that nothing was executed)."""
        if self.sim is None:
            return f"{label:>13}: {self.status.value}: nothing executed"
        return self.sim.summary(label)


def planner_world(spec: MapSpec) -> World:
    """The world the planner sees: the static obstacles only, never the unplanned ones."""
    return World.from_map(spec, include_unplanned=False)


def plan_map(
    spec: MapSpec,
    config: PlannerConfig | None = None,
    *,
    seed: int = 0,
    progress: ProgressCallback | None = None,
) -> PlanResult:
    """Plan from the map's start to its goal over its static obstacles (see :func:`plan`)."""
    return plan(
        planner_world(spec),
        spec.start,
        spec.goal,
        radius=spec.robot_radius,
        config=config,
        seed=seed,
        progress=progress,
    )


def run_mission(
    spec: MapSpec,
    run: Any | None = None,
    planner: PlannerConfig | None = None,
    *,
    robot: str | RobotKind | None = None,
    use_planner: bool = True,
    planner_seed: int | None = None,
    sequencer: SequencerConfig | None = None,
    progress: ProgressCallback | None = None,
    extend_duration: bool = False,
) -> MissionResult:
    """Plan over the static map, then run the robot's controller along the plan.

    Parameters
    ----------
    spec : MapSpec
        The map (2-D for the unicycle, 3-D for the quad-rotor).
    run : run spec, optional
        The robot's run spec (``RunSpec``, ``QuadRunSpec``); the robot's defaults if omitted.
    planner : PlannerConfig, optional
        Planner and parameters (default: RRT, goal bias 0.05).
    robot : str or RobotKind, optional
        The robot (default: the one that drives in the map's dimension).
    use_planner : bool
        ``False`` feeds the final goal (or the run's moving target) straight to the controller
        (the thesis's controller alone), with no plan.
    planner_seed : int, optional
        Seed of OMPL's RNG (default: the run's seed).
    sequencer : SequencerConfig, optional
        The waypoint acceptance radius.
    progress : callable, optional
        Called during planning with (elapsed s, best length m or NaN).
    extend_duration : bool
        Let the robot lengthen the run's time limit for a long plan
        (``RobotKind.suggested_duration``).

    Returns
    -------
    MissionResult
        The plan (if any) and the run (``None`` when planning found no exact path).
    """
    kind = robot if robot is not None and not isinstance(robot, str) else None
    kind = kind or robot_for_map(spec.dim, robot if isinstance(robot, str) else None, spec.source)
    run = run if run is not None else kind.run_spec(spec, {})
    if not use_planner:
        return MissionResult(plan=None, sim=kind.simulate(spec, run), robot=kind.name)
    seed = run.seed if planner_seed is None else planner_seed
    result = plan_map(spec, planner, seed=seed, progress=progress)
    if result.status is not PlanStatus.EXACT:
        return MissionResult(plan=result, sim=None, robot=kind.name)
    if extend_duration:
        run = kind.suggested_duration(run, result)
    source = WaypointSequencer(result.path, sequencer)
    return MissionResult(plan=result, sim=kind.simulate(spec, run, source), robot=kind.name)
