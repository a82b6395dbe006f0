"""Plan and execute, for every robot: OMPL over the static map, then the waypoint sequencer
feeds the robot's shared controller in the one closed loop.

The planner's world is built from the map's static obstacles only; the simulated world holds
the unplanned ones too, and the controller learns of those only through its sensor.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from navstack.errors import ConfigError
from navstack.planning import PlannerConfig, PlanResult, PlanStatus
from navstack.planning.margins import plan_with_margins
from navstack.planning.ompl_planner import ProgressCallback
from navstack.robots.base import RobotKind
from navstack.robots.registry import robot_for_map
from navstack.sequencing import SequencerConfig, goal_source
from navstack.sequencing.navigator import Navigator, Replan, ReplanConfig, replan_summary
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
    replans : tuple of Replan
        Every replanning attempt during the run (empty without replanning).
    """

    plan: PlanResult | None
    sim: RunResult | None
    robot: str = "unicycle"
    replans: tuple[Replan, ...] = ()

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
        if self.plan is not None and self.sim is not None:
            out.update(replan_summary(self.replans))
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
    turning_radius: float | None = None,
) -> PlanResult:
    """Plan from the map's start to its goal over its static obstacles, lowering the margin
    where the start, the goal or the only passage needs it
    (:func:`~navstack.planning.margins.plan_with_margins`). A Dubins or Reeds-Shepp preset
    starts at the map's start heading; without a turning radius of its own it takes
    ``turning_radius`` (m: the robot's, :meth:`RobotKind.turning_radius`)."""
    cfg = config or PlannerConfig()
    if cfg.state_space != "real" and cfg.turning_radius is None:
        if turning_radius is None:
            raise ConfigError(
                f"planner state_space {cfg.state_space}: give the preset a turning_radius (this "
                "robot has none)"
            )
        cfg = replace(cfg, turning_radius=turning_radius)
    return plan_with_margins(
        planner_world(spec),
        spec.start,
        spec.goal,
        radius=spec.robot_radius,
        config=cfg,
        seed=seed,
        progress=progress,
        start_heading=spec.start_heading,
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
    replan: ReplanConfig | None = None,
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
        How the plan becomes goals: path following (default) or the thesis's waypoints.
    progress : callable, optional
        Called during planning with (elapsed s, best length m or NaN).
    extend_duration : bool
        Let the robot lengthen the run's time limit for a long plan
        (``RobotKind.suggested_duration``).
    replan : ReplanConfig, optional
        Replanning over the static map plus the sensed obstacles when the path ahead is
        blocked or progress stalls (:class:`~navstack.sequencing.navigator.Navigator`; on by
        default; ``ReplanConfig(enabled=False)`` keeps the one plan, as the thesis does).

    Returns
    -------
    MissionResult
        The plan (if any) and the run (``None`` when planning found no exact path).
    """
    kind = (
        robot_for_map(spec.dim, robot, spec.source)
        if robot is None or isinstance(robot, str)
        else robot
    )
    run = run if run is not None else kind.run_spec(spec, {})
    if not use_planner:
        return MissionResult(plan=None, sim=kind.simulate(spec, run), robot=kind.name)
    seed = run.seed if planner_seed is None else planner_seed
    result = plan_map(
        spec, planner, seed=seed, progress=progress, turning_radius=kind.turning_radius(run)
    )
    if result.status is not PlanStatus.EXACT:
        return MissionResult(plan=result, sim=None, robot=kind.name)
    follower = kind.follower(run)
    cfg = replan or ReplanConfig()
    if extend_duration:  # a replanned route may be longer than the first plan: twice the time
        run = kind.suggested_duration(run, result, slack=2.0 if cfg.enabled else 1.0)
    if not cfg.enabled:
        source = goal_source(result.path, sequencer, follower=follower)
        return MissionResult(plan=result, sim=kind.simulate(spec, run, source), robot=kind.name)
    nav = Navigator(
        spec=spec,
        path=result.path,
        planner=planner or PlannerConfig(),
        sequencer=sequencer,
        follower=follower,
        seed=seed + 1,
        config=cfg,
    )
    sim = kind.simulate(spec, run, nav)
    return MissionResult(plan=result, sim=sim, robot=kind.name, replans=tuple(nav.replans))
