"""Running an :class:`~navstack.reproduce.spec.ExperimentSpec` and checking its claims.

Kinds are a registry (:data:`EXPERIMENT_KINDS`): a kind's runner takes the spec and one
:class:`~navstack.reproduce.spec.RunDef` and returns a :class:`RunOutcome` (the run's flat
metrics dict plus the result object the writers draw from). Nothing here writes files.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from navstack.errors import ConfigError
from navstack.registry import Registry
from navstack.reproduce.derived import derived_metrics
from navstack.reproduce.spec import THESIS, Claim, ExperimentSpec, RunDef, Scalar, SweepDef
from navstack.world.mapfile import load_map


@dataclass(frozen=True, kw_only=True)
class RunOutcome:
    """One run of an experiment.

    Attributes
    ----------
    label : str
        The run's label.
    metrics : dict
        Flat metrics (``status``, ``min_clearance_minus_r``, ``time_to_goal``, ...).
    result : object
        What the run produced (a ``MissionResult``, a ``SimResult``, a quad result), for the
        writers and figures.
    settings : dict
        The settings it ran with.
    """

    label: str
    metrics: dict[str, Any]
    result: Any
    settings: dict[str, Scalar]


@dataclass(frozen=True, kw_only=True)
class ClaimResult:
    """A claim checked against the runs: the numbers and whether it holds."""

    claim: Claim
    values: dict[str, Any]
    holds: bool

    @property
    def verdict(self) -> str:
        """``holds``, or ``FAILS`` (a guarantee) / ``not reproduced`` (a thesis result)."""
        if self.holds:
            return "holds"
        return "not reproduced" if self.claim.kind == THESIS else "FAILS"

    def text(self) -> str:
        """One line, e.g. ``min_clearance_minus_r = +0.0517 >= 0 (run): holds`` or
        ``time_to_goal = +26.84 (saturation) < +19.15 (sensor_noise): not reproduced``."""
        c = self.claim
        if c.than is not None:
            left = f"{_fmt(self.values.get(c.run, math.nan))} ({c.run})"
            right = f"{_fmt(self.values.get(c.than, math.nan))} ({c.than})"
            tol = f" within {100 * c.rel_tol:g} %" if c.rel_tol is not None else ""
            return f"{c.metric} = {left} {c.op} {right}{tol}: {self.verdict}"
        parts = [f"{_fmt(v)} ({label})" for label, v in self.values.items()]
        bound = c.value if isinstance(c.value, str) else f"{c.value:g}"
        return f"{c.metric} = {', '.join(parts)} {c.op} {bound}: {self.verdict}"


@dataclass(frozen=True, kw_only=True)
class SweepResult:
    """The sweep's runs: the metrics of every swept run at every value.

    Attributes
    ----------
    sweep : SweepDef
        What was swept.
    metrics : dict
        Run label -> one metrics dict per swept value (in ``sweep.values`` order).
    """

    sweep: SweepDef
    metrics: dict[str, list[dict[str, Any]]]

    def series(self, label: str, metric: str) -> list[float]:
        """``metric`` of run ``label`` at every swept value (NaN where missing)."""
        out: list[float] = []
        for m in self.metrics[label]:
            v = m.get(metric, math.nan)
            out.append(float(v) if isinstance(v, int | float) else math.nan)
        return out


@dataclass(frozen=True, kw_only=True)
class ConditionResult:
    """Where in the sweep a thesis result holds.

    Attributes
    ----------
    claim : Claim
        The thesis result.
    setting : str
        The swept setting.
    values : tuple of float
        The swept values.
    holds_at : tuple of bool
        Whether it holds at each swept value.
    threshold : float or None
        The smallest swept value from which it holds at every larger swept value (None when
        it does not hold at the largest).
    crossing : float or None
        For a comparison of two runs, the value at which the difference of their metrics
        crosses zero, interpolated linearly between the swept values either side of
        ``threshold`` (None without a comparison or a threshold).
    """

    claim: Claim
    setting: str
    values: tuple[float, ...]
    holds_at: tuple[bool, ...]
    threshold: float | None
    crossing: float | None

    def text(self) -> str:
        """One line, e.g. ``holds for target_speed >= 0.32 (crossing 0.318; swept 0-0.8)``."""
        span = f"swept {self.values[0]:g}-{self.values[-1]:g} in {len(self.values)} values"
        if self.threshold is None:
            return f"does not hold at any {self.setting} swept ({span})"
        if self.threshold == self.values[0]:
            return f"holds at every {self.setting} swept ({span})"
        cross = f"crossing at {self.crossing:.3g}; " if self.crossing is not None else ""
        return f"holds for {self.setting} >= {self.threshold:g} ({cross}{span})"


@dataclass(frozen=True, kw_only=True)
class ExperimentResult:
    """Every run of an experiment, its guarantees, thesis results and their conditions."""

    spec: ExperimentSpec
    runs: dict[str, RunOutcome]
    claims: tuple[ClaimResult, ...]
    thesis: tuple[ClaimResult, ...] = ()
    sweeps: tuple[SweepResult, ...] = ()
    conditions: tuple[ConditionResult, ...] = ()

    @property
    def all_hold(self) -> bool:
        """Whether every guarantee holds (thesis results never fail a run)."""
        return all(c.holds for c in self.claims)


RunFunction = Callable[[ExperimentSpec, RunDef], RunOutcome]
EXPERIMENT_KINDS: Registry[RunOutcome] = Registry("experiment kind")


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:+.4g}" if abs(v) < 1e4 else f"{v:.4g}"
    return str(v)


def _num(settings: dict[str, Scalar], key: str, default: float) -> float:
    v = settings.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ConfigError(f"setting {key!r} must be a number, got {v!r}")
    return float(v)


def _int(settings: dict[str, Scalar], key: str, default: int) -> int:
    v = settings.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConfigError(f"setting {key!r} must be a whole number, got {v!r}")
    return v


def _bool(settings: dict[str, Scalar], key: str, default: bool) -> bool:
    v = settings.get(key, default)
    if not isinstance(v, bool):
        raise ConfigError(f"setting {key!r} must be true or false, got {v!r}")
    return v


def _str(settings: dict[str, Scalar], key: str, default: str) -> str:
    v = settings.get(key, default)
    if not isinstance(v, str):
        raise ConfigError(f"setting {key!r} must be a name, got {v!r}")
    return v


@EXPERIMENT_KINDS.register("unicycle")
def run_unicycle_experiment(spec: ExperimentSpec, run: RunDef) -> RunOutcome:
    """A unicycle run: plan-and-execute (``planner: NAME``) or the controller alone (``none``)."""
    from navstack.mission import run_mission
    from navstack.planning import load_preset
    from navstack.robots.unicycle.scenario import RunSpec
    from navstack.sequencing import SequencerConfig
    from navstack.sequencing.navigator import ReplanConfig
    from navstack.sim.loop import SimConfig

    assert spec.map is not None
    s = run.settings
    duration = s.get("duration")
    run_spec = RunSpec(
        law=_str(s, "law", "saturation"),
        seed=_int(s, "seed", 0),
        disturbance_bound=_num(s, "disturbance", 0.03),
        sensor_range=_num(s, "sensor_range", 3.0),
        sensor_noise=_num(s, "sensor_noise", 0.0),
        feedforward=_str(s, "feedforward", "goal"),  # type: ignore[arg-type]
        guard=bool(s.get("guard", True)),
        target_speed=_num(s, "target_speed", 0.0),
        sim=SimConfig(dt=_num(s, "dt", 0.01), duration=_num(s, "duration", 120.0)),
    )
    planner = _str(s, "planner", "none")
    planner_seed = s.get("planner_seed")
    mission = run_mission(
        load_map(spec.map),
        run_spec,
        load_preset(planner) if planner != "none" else None,
        use_planner=planner != "none",
        planner_seed=planner_seed if isinstance(planner_seed, int) else None,
        # the thesis's figures follow the plan waypoint by waypoint (its Algorithm 1)
        sequencer=SequencerConfig(
            follow=_str(s, "follow", "waypoints"),  # type: ignore[arg-type]
            acceptance_radius=_num(s, "acceptance_radius", 1.0),
        ),
        extend_duration=duration is None,
        replan=ReplanConfig(enabled=False),  # the thesis plans once
    )
    metrics = {**_metrics(mission), **_unplanned_met(spec, mission)}
    return RunOutcome(label=run.label, metrics=metrics, result=mission, settings=s)


def _metrics(mission: Any) -> dict[str, Any]:
    """A mission's metrics, the derived metrics of its run and, with a plan,
    ``path_over_plan`` (driven path length over planned length)."""
    out = {**mission.metrics(), **derived_metrics(mission.sim)}
    path, plan = out.get("path_length"), out.get("plan_length")
    if isinstance(path, int | float) and isinstance(plan, int | float) and plan > 0:
        out["path_over_plan"] = float(path) / float(plan)
    return out


def _unplanned_met(spec: ExperimentSpec, mission: Any) -> dict[str, Any]:
    """``unplanned_met``: the map's static unplanned circles the unicycle came near
    (:func:`~navstack.reproduce.derived.obstacles_met`); empty without any."""
    import numpy as np

    from navstack.reproduce.derived import obstacles_met
    from navstack.world.shapes import Circle

    assert spec.map is not None
    m = load_map(spec.map)
    circles = [o for o in m.unplanned if isinstance(o, Circle)]
    if not circles or mission.sim is None or m.motion:
        return {}
    centers = np.array([c.center for c in circles], dtype=float)
    radii = np.array([c.radius for c in circles], dtype=float)
    met = obstacles_met(mission.sim.state[:, :2], centers, radii, m.robot_radius)
    return {"unplanned_met": met, "unplanned_count": len(circles)}


@EXPERIMENT_KINDS.register("teleop")
def run_teleop_experiment(spec: ExperimentSpec, run: RunDef) -> RunOutcome:
    """A tele-operation run replaying the key ``script`` (a path relative to the spec)."""
    from navstack.teleop.keys import load_key_script
    from navstack.teleop.session import run_script, teleop_run_spec

    assert spec.map is not None
    s = run.settings
    script_path = (spec.source.parent / _str(s, "script", "")).resolve()
    if not script_path.is_file():
        raise ConfigError(f"{spec.source}: {run.label}: no key script {s.get('script')!r}")
    script = load_key_script(script_path)
    duration = s.get("duration")
    res = run_script(
        load_map(spec.map),
        script,
        teleop_run_spec(law=_str(s, "law", "saturation"), seed=_int(s, "seed", 0)),
        duration=float(duration) if isinstance(duration, int | float) else None,
    )
    metrics = {"status": res.status.value, **res.metrics().to_dict(), **derived_metrics(res)}
    return RunOutcome(label=run.label, metrics=metrics, result=res, settings=s)


@EXPERIMENT_KINDS.register("quad")
def run_quad_experiment(spec: ExperimentSpec, run: RunDef) -> RunOutcome:
    """A quad-rotor run: a thesis ``scenario`` (its map, limits and reference) with overrides.

    ``planner: NAME`` plans over the static obstacles and flies the waypoints; the default
    ``none`` flies at the scenario's goal or follows its moving target, as in the thesis.
    The avoidance is the thesis's (``slide: false`` unless a run sets it).
    """
    from navstack.mission import run_mission
    from navstack.planning import load_preset
    from navstack.robots.quad.scenario import scenario
    from navstack.sequencing import SequencerConfig
    from navstack.sequencing.navigator import ReplanConfig

    s = run.settings
    overrides: dict[str, object] = {"seed": _int(s, "seed", 0)}
    for key in ("plant", "preset"):
        if key in s:
            overrides[key] = _str(s, key, "")
    if "duration" in s:
        overrides["duration"] = _num(s, "duration", 40.0)
    map_spec, quad_run = scenario(_str(s, "scenario", spec.name), **overrides)
    # the thesis's figures fly its avoidance law: no slide, no bounds (``slide: true`` adds them)
    slide = _bool(s, "slide", False)
    quad_run = replace(quad_run, avoidance=replace(quad_run.avoidance, slide=slide))
    if spec.map is not None:
        map_spec = load_map(spec.map)
    planner = _str(s, "planner", "none")
    mission = run_mission(
        map_spec,
        quad_run,
        load_preset(planner) if planner != "none" else None,
        use_planner=planner != "none",
        # the thesis's figures follow the plan waypoint by waypoint
        sequencer=SequencerConfig(follow=_str(s, "follow", "waypoints")),  # type: ignore[arg-type]
        replan=ReplanConfig(enabled=False),  # the thesis plans once
    )
    return RunOutcome(label=run.label, metrics=_metrics(mission), result=mission, settings=s)


_OPS: dict[str, Callable[[Any, Any], bool]] = {
    ">=": operator.ge,
    "<=": operator.le,
    ">": operator.gt,
    "<": operator.lt,
    "==": operator.eq,
    "!=": operator.ne,
}


def _numeric(x: Any) -> bool:
    """Whether ``x`` is a number (not a bool) that is not NaN."""
    return isinstance(x, int | float) and not isinstance(x, bool) and not math.isnan(x)


def _compare(op: str, v: Any, bound: Any) -> bool:
    """``v op bound``; names compare as text, numbers never hold with a NaN or a missing one."""
    if isinstance(bound, str):
        return bool(_OPS[op](str(v), bound))
    return _numeric(v) and _numeric(bound) and bool(_OPS[op](v, bound))


def check_claim(claim: Claim, runs: dict[str, RunOutcome]) -> ClaimResult:
    """Evaluate ``claim`` on the runs' metrics (a missing metric or NaN never holds)."""
    if claim.than is not None:
        v = runs[claim.run].metrics.get(claim.metric, math.nan)
        w = runs[claim.than].metrics.get(claim.metric, math.nan)
        values = {claim.run: v, claim.than: w}
        if claim.rel_tol is not None:
            ok = _numeric(v) and _numeric(w) and abs(v - w) <= claim.rel_tol * abs(w)
            return ClaimResult(claim=claim, values=values, holds=ok)
        return ClaimResult(claim=claim, values=values, holds=_compare(claim.op, v, w))
    labels = list(runs) if claim.run == "all" else [claim.run]
    values = {}
    holds = bool(labels)  # a claim over no run is not shown to hold
    for label in labels:
        v = runs[label].metrics.get(claim.metric, math.nan)
        values[label] = v
        holds = holds and _compare(claim.op, v, claim.value)
    return ClaimResult(claim=claim, values=values, holds=holds)


def run_sweep(
    spec: ExperimentSpec, sweep: SweepDef, *, on_value: Callable[[float], None] | None = None
) -> SweepResult:
    """Re-run the sweep's runs at every swept value."""
    kind = EXPERIMENT_KINDS.get(spec.kind)
    by_label = {r.label: r for r in spec.runs}
    metrics: dict[str, list[dict[str, Any]]] = {label: [] for label in sweep.runs}
    for value in sweep.values:
        for label in sweep.runs:
            run = by_label[label]
            settings = {**run.settings, sweep.setting: value}
            metrics[label].append(kind(spec, RunDef(label=label, settings=settings)).metrics)
        if on_value is not None:
            on_value(value)
    return SweepResult(sweep=sweep, metrics=metrics)


def check_condition(claim: Claim, sweep: SweepResult) -> ConditionResult:
    """Where in ``sweep`` the thesis result ``claim`` holds (see :class:`ConditionResult`)."""
    values = sweep.sweep.values
    holds: list[bool] = []
    for i in range(len(values)):
        runs = {
            label: RunOutcome(label=label, metrics=m[i], result=None, settings={})
            for label, m in sweep.metrics.items()
        }
        holds.append(check_claim(claim, runs).holds)
    threshold: float | None = None
    first = len(values)
    while first > 0 and holds[first - 1]:
        first -= 1
    if first < len(values):
        threshold = values[first]
    crossing: float | None = None
    if claim.than is not None and threshold is not None and first > 0:
        a = sweep.series(claim.run, claim.metric)
        b = sweep.series(claim.than, claim.metric)
        d0, d1 = a[first - 1] - b[first - 1], a[first] - b[first]
        if all(map(math.isfinite, (d0, d1))) and d0 != d1 and d0 * d1 <= 0:
            x0, x1 = values[first - 1], values[first]
            crossing = x0 + (x1 - x0) * d0 / (d0 - d1)
    return ConditionResult(
        claim=claim,
        setting=sweep.sweep.setting,
        values=values,
        holds_at=tuple(holds),
        threshold=threshold,
        crossing=crossing,
    )


def run_experiment(
    spec: ExperimentSpec, *, on_run: Callable[[RunOutcome], None] | None = None
) -> ExperimentResult:
    """Run every run of ``spec`` (in order), check its guarantees and thesis results, and run
    its sweeps for the thesis results with a ``condition``.

    Parameters
    ----------
    spec : ExperimentSpec
        The experiment.
    on_run : callable, optional
        Called with each finished run (for progress output).
    """
    kind = EXPERIMENT_KINDS.get(spec.kind)
    runs: dict[str, RunOutcome] = {}
    for run in spec.runs:
        outcome = kind(spec, run)
        runs[run.label] = outcome
        if on_run is not None:
            on_run(outcome)
    claims = tuple(check_claim(c, runs) for c in spec.claims)
    thesis = tuple(check_claim(c, runs) for c in spec.thesis)
    sweeps = {sw.setting: run_sweep(spec, sw) for sw in spec.sweeps}
    conditions = tuple(
        check_condition(c, sweeps[c.condition]) for c in spec.thesis if c.condition is not None
    )
    return ExperimentResult(
        spec=spec,
        runs=runs,
        claims=claims,
        thesis=thesis,
        sweeps=tuple(sweeps.values()),
        conditions=conditions,
    )
