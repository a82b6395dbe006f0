"""The quad-rotor as a robot kind (:class:`~navstack.robots.base.RobotKind`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from navstack.errors import ConfigError
from navstack.planning.types import PlanResult
from navstack.robots.quad.assumptions import check_quad
from navstack.robots.quad.result import QuadResult
from navstack.robots.quad.scenario import QUAD_LAYERS, QUAD_SCENARIOS, QuadRunSpec, run_quad
from navstack.sequencing.follower import FollowerConfig
from navstack.sim.loop import GoalSource
from navstack.world.spec import MapSpec

METRIC_COLUMNS = (
    "status",
    "reached_goal",
    "time_to_goal",
    "path_length",
    "min_clearance",
    "min_clearance_minus_r",
    "switches",
    "time_unsafe",
    "fraction_unsafe",
    "peak_acceleration",
    "peak_speed",
    "peak_velocity_ratio",
    "tracking_error_rms",
    "tracking_error_max",
    "desired_gap_rms",
    "desired_gap_max",
    "duration",
    "ticks",
)
"""The columns of a quad-rotor run's ``metrics.csv``."""

LAW = "chapter5"
"""The quad-rotor's one law: tracking (5.14)/(5.21) with the chapter-5 avoidance law."""


class QuadKind:
    """The quad-rotor of thesis chapters 4-6 on 3-D maps."""

    name = "quad"
    description = "quad-rotor (thesis ch. 4-6) on 3-D maps"
    dims: tuple[int, ...] = (3,)
    trial_kind = "quad_mission"
    metric_columns: tuple[str, ...] = METRIC_COLUMNS

    def layer_names(self) -> list[str]:
        return QUAD_LAYERS.names()

    def law_names(self) -> list[str]:
        return [LAW]

    def run_spec(self, spec: MapSpec, options: Mapping[str, Any]) -> QuadRunSpec:
        """The thesis scenario's run for a bundled map of that name, else the defaults; then
        the options given."""
        o = dict(options)
        law = o.get("law")
        if law not in (None, LAW):
            raise ConfigError(f"the quad-rotor has one law, {LAW!r}; got {law!r}")
        run = QUAD_SCENARIOS.get(spec.name)().run if spec.name in QUAD_SCENARIOS else QuadRunSpec()
        changes: dict[str, Any] = {}
        fields = ("seed", "dt", "faults", "layer", "duration", "plant", "quad_preset")
        for key in fields:
            if o.get(key) is not None:
                changes["preset" if key == "quad_preset" else key] = o[key]
        if o.get("no_slide"):  # the thesis's avoidance: no slide, no bounds
            changes["avoidance"] = replace(run.avoidance, slide=False)
        if not o.get("no_plan", True) and run.target is not None:
            raise ConfigError(
                f"{spec.source}: this scenario follows a moving target; run it with --no-plan"
            )
        return replace(run, **changes)

    def follower(self, run: QuadRunSpec) -> FollowerConfig:
        """Speed three quarters of the preset's smallest velocity cut-off (1 m/s without one);
        the target slows to the goal at half the braking the disturbance leaves,
        ``(min_i u_i,max - α_max) / 2``. The tracking law gets its velocity as ṗ_g of (5.4)."""
        m = run.model
        speed = 0.75 * float(min(m.v_max)) if m.v_max is not None else 1.0
        return FollowerConfig(speed=speed, decel=0.5 * (min(m.u_max) - m.alpha_max))

    def suggested_duration(
        self, run: QuadRunSpec, plan: PlanResult | None, slack: float = 1.0
    ) -> QuadRunSpec:
        return run

    def simulate(
        self, spec: MapSpec, run: QuadRunSpec, goal: GoalSource | None = None
    ) -> QuadResult:
        return run_quad(spec, run, goal)

    def turning_radius(self, run: QuadRunSpec | None) -> float | None:
        return None  # holonomic in translation: no curvature bound

    def check_assumptions(self, spec: MapSpec, run: QuadRunSpec) -> list[str]:
        return check_quad(spec, run)

    def label(self, run: QuadRunSpec) -> str:
        return "quad" if run.layer == "shared" else f"quad/{run.layer}"

    def header(self, spec: MapSpec, run: QuadRunSpec) -> str:
        return (
            f"navstack run: {spec.name} ({spec.source}), quad-rotor ({run.preset}, {run.plant}), "
            f"r = {spec.robot_radius:g} m, seed {run.seed}"
        )

    def run_figures(self, spec: MapSpec, results: Mapping[str, Any]) -> dict[str, Any]:
        from navstack.robots.quad import figures  # plotting only at the edge

        return {
            "path.png": figures.quad_path_figure(spec, results),
            "position.png": figures.quad_position_figure(results, map_name=spec.name, spec=spec),
            "motion.png": figures.quad_motion_figure(results, map_name=spec.name),
            "lyapunov.png": figures.quad_lyapunov_figure(results, map_name=spec.name),
        }

    def plan_figures(self, spec: MapSpec, plan: PlanResult) -> dict[str, Any]:
        from navstack.robots.quad import figures  # plotting only at the edge

        return {"plan.png": figures.quad_plan_figure(spec, plan)}

    def mission_figures(
        self,
        spec: MapSpec,
        plan: PlanResult | None,
        sim: Any | None,
        replans: Sequence[Any] = (),
    ) -> dict[str, Any]:
        from navstack.robots.quad import figures  # plotting only at the edge

        if sim is None:
            return {}
        label = "plan and execute" if plan is not None else "direct"
        figs = self.run_figures(spec, {label: sim})
        paths = [p for p in replans if p.shape[0]]
        figs["path.png"] = figures.quad_path_figure(spec, {label: sim}, plan=plan, replans=paths)
        return figs

    def movie(
        self,
        spec: MapSpec,
        run: QuadRunSpec,
        sim: Any,
        plan: PlanResult | None = None,
        replans: Sequence[Any] = (),
        max_frames: int = 200,
    ) -> Any:
        from navstack.robots.quad.assumptions import quad_sensing_range
        from navstack.viz.animation.quad import quad_movie  # plotting only at the edge

        return quad_movie(
            spec, sim, sensing_range=quad_sensing_range(spec, run), plan=plan, replans=replans,
            max_frames=max_frames,
        )  # fmt: skip
