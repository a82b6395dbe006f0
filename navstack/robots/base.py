"""The robot protocol: what a robot kind tells the rest of the stack.

A robot kind is one object per robot (registered by name in :data:`navstack.robots.ROBOTS`).
The CLI, the plan-and-execute mission, the Monte Carlo trial kinds, the experiment runner and
the output writers dispatch through it; nothing outside a robot's package tests for a robot
type, a name prefix or a map dimension.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from navstack.planning.types import PlanResult
    from navstack.sequencing.follower import FollowerConfig
    from navstack.sim.loop import GoalSource, RunResult
    from navstack.world.spec import MapSpec


class RobotKind(Protocol):
    """One robot, as the stack sees it.

    Attributes
    ----------
    name : str
        Registry name (``"unicycle"``, ``"quad"``).
    description : str
        One line for ``--help`` and listings.
    dims : tuple of int
        The map dimensions it drives in (2 for the unicycle, 3 for the quad-rotor).
    trial_kind : str
        Name of its Monte Carlo trial kind (:mod:`navstack.experiments.kinds`).
    metric_columns : tuple of str
        The metric names of its ``metrics.csv``, in order.
    """

    name: str
    description: str
    dims: tuple[int, ...]
    trial_kind: str
    metric_columns: tuple[str, ...]

    def layer_names(self) -> list[str]:
        """Its avoidance layers by registry name (``"shared"`` first)."""
        ...

    def law_names(self) -> list[str]:
        """Its tracking laws by name (the CLI's ``--law`` choices)."""
        ...

    def run_spec(self, spec: MapSpec, options: Mapping[str, Any]) -> Any:
        """Its run spec for ``spec`` from CLI-style options (``vars(args)``; missing keys take
        the robot's defaults; ``law`` picks one law)."""
        ...

    def follower(self, run: Any) -> FollowerConfig:
        """Its path-following target's settings (speed, leash, deceleration to the goal)."""
        ...

    def suggested_duration(self, run: Any, plan: PlanResult | None, slack: float = 1.0) -> Any:
        """``run`` with its time limit lengthened for a long plan (``slack`` times the robot's
        own allowance: replanning may lengthen the route), or ``run`` unchanged."""
        ...

    def simulate(self, spec: MapSpec, run: Any, goal: GoalSource | None = None) -> RunResult:
        """Run it on ``spec`` in the one closed loop, toward ``goal`` (default: the map's goal
        or the run's own target)."""
        ...

    def turning_radius(self, run: Any | None) -> float | None:
        """Its smallest turning radius for curvature-bounded plans (Dubins, Reeds-Shepp), m;
        ``None`` for a robot that turns on the spot at any speed (the quad-rotor)."""
        ...

    def check_assumptions(self, spec: MapSpec, run: Any) -> list[str]:
        """Every stated assumption of its safety claim that ``run`` on ``spec`` falls outside
        (one short line each; empty when inside)."""
        ...

    def label(self, run: Any) -> str:
        """A short label of a run for summary lines (the law, the layer, the plant)."""
        ...

    def header(self, spec: MapSpec, run: Any) -> str:
        """The first line ``navstack run`` prints about a run."""
        ...

    def run_figures(self, spec: MapSpec, results: Mapping[str, Any]) -> dict[str, Any]:
        """Its figures of several runs by label (file name -> matplotlib figure)."""
        ...

    def plan_figures(self, spec: MapSpec, plan: PlanResult) -> dict[str, Any]:
        """Its figures of a plan alone (``navstack plan``)."""
        ...

    def mission_figures(
        self,
        spec: MapSpec,
        plan: PlanResult | None,
        sim: Any | None,
        replans: Sequence[Any] = (),
    ) -> dict[str, Any]:
        """Its figures of one plan-and-execute run (file name -> matplotlib figure); ``replans``
        are the paths replanning found, shape (n, dim) each."""
        ...

    def movie(
        self,
        spec: MapSpec,
        run: Any,
        sim: Any,
        plan: PlanResult | None = None,
        replans: Sequence[Any] = (),
        max_frames: int = 200,
    ) -> Any:
        """Its animation of a finished run (a :class:`~navstack.viz.animation.movie.Movie`),
        at most ``max_frames`` frames; ``replans`` are the mission's
        :class:`~navstack.sequencing.navigator.Replan` records."""
        ...


def robot_for_dims(kinds: Sequence[RobotKind], dim: int) -> RobotKind | None:
    """The first of ``kinds`` that drives in ``dim``-D maps, or ``None``."""
    return next((k for k in kinds if dim in k.dims), None)
