"""The ``navstack`` command line.

Verbs:

- ``navstack run MAP``: plan with OMPL over the map's static obstacles, then drive the plan
  with the waypoint sequencer and the shared controller (``--no-plan``: the controller alone,
  fed the final goal); write figures, metrics and per-tick CSVs to ``--out`` (``--animate``:
  also an animated GIF); print a summary.
- ``navstack plan MAP``: plan only; print the result, write the tree-and-path figure
  (``--compare A,B --runs N``: compare planner presets, with a Planner Arena database).
- ``navstack teleop MAP``: steer with the arrow keys in a live window (or ``--script FILE``
  headless); the shared controller keeps the robot safe.
- ``navstack experiment NAME`` / ``--all``: regenerate a thesis figure from its spec in
  ``experiments/`` and check its claims.
- ``navstack montecarlo SPEC``: a seeded, resumable batch of trials into SQLite (process pool
  or Dask); ``navstack report DB``: its Markdown/HTML report.
- ``navstack check MAP``: validate a map file and print what it holds.

Exit codes: 0 success; 2 bad input (map, option, preset); 3 timeout; 4 stalled; 5 collision or
avoidance-region violation; 6 planner failure (no exact path within the budget); 7 numeric
error (NaN or inf in a state, goal, detection or command); 8 an experiment's claim failed.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import replace
from importlib import metadata
from pathlib import Path

from navstack.argparsing import SuggestingParser
from navstack.errors import ConfigError, NavstackError, UnknownNameError
from navstack.experiments import command as mc_command
from navstack.mission import MissionResult, plan_map, run_mission
from navstack.outpaths import check_args, path_arg
from navstack.planning import (
    PlannerConfig,
    PlanResult,
    PlanStatus,
    load_preset,
    path_length,
    preset_names,
)
from navstack.planning.ompl_planner import ProgressCallback
from navstack.planning.presets import preset_description
from navstack.registry import unknown_name_message
from navstack.reproduce import command as experiment_command
from navstack.robots.base import RobotKind
from navstack.robots.registry import ROBOTS, get_robot, robot_for_map
from navstack.sequencing import SequencerConfig
from navstack.sequencing.navigator import ReplanConfig
from navstack.sim.faults import FaultConfig, faults_from_mapping, parse_fault_option
from navstack.sim.loop import RunResult
from navstack.sim.status import ExitStatus
from navstack.teleop import command as teleop_command
from navstack.text import MAX_ERROR_LENGTH, printable
from navstack.world.overrides import load_with_overrides
from navstack.world.spec import MapSpec

EXIT_BAD_INPUT = 2

NO_FILES_HINT = "no files written (add --out DIR for the metrics, per-tick CSVs and figures)"


def _all_names(what: str) -> list[str]:
    """Every robot's layer or law names, sorted, without repeats."""
    names: set[str] = set()
    for n in ROBOTS.names():
        kind = get_robot(n)
        names.update(kind.layer_names() if what == "layer" else kind.law_names())
    return sorted(names)


_RUN_EPILOG = """\
examples:
  navstack run maps/bug_trap.yaml --out out/bug_trap
      thesis Fig 3.5/3.6: RRT plans round the trap, the shared controller drives the plan and
      avoids the unplanned (red) obstacles it meets on the way
  navstack run maps/bug_trap.yaml --no-plan
      the thesis's negative result: the controller alone, fed the goal, stays trapped (exit 4)
  navstack run maps/obstacle_field.yaml --no-plan --out out/fig3_2
      thesis Fig 3.2: the input-disturbance-and-saturation law (2.25) through a field
  navstack run maps/fig3_1.yaml --no-plan --law sensor_noise,saturation --out out/fig3_1
      thesis Fig 3.1: both laws side by side on the same map and seed
  navstack run maps/bug_trap.yaml --planner rrtstar --seed 3
      RRT* for a 1 s budget instead of the first RRT path (see planners/README.md)
  navstack run maps/fig6_3.yaml --out out/fig6_3
      a 3-D map: RRT plans in 3-D, the quad-rotor's shared controller (chapter 5) flies it
  navstack run maps/fig6_7.yaml --plant rigid --no-plan
      thesis Fig 6.7: the rigid body with its inner loop, flying straight at the goal
  navstack run maps/bug_trap.yaml --layer cbf
      the same plan, with a control-barrier-function filter as the avoidance layer
  navstack run maps/obstacle_field.yaml --no-plan --fault dropout=20 --fault dropout_rate=0.05
      fault injection: the sensor loses 20 ticks of detections, starting with probability
      0.05 per delivered reading (see --fault; the run is outside the proof's assumptions)
  navstack run maps/fig6_3.yaml --robot quad --layer cbf
      the quad-rotor behind the second-order CBF-QP filter

With a plan, the output folder gets metrics.json (the run's exit status, time to goal, path
length, minimum clearance minus r, switches, and the plan's status, length, planning time and
vertex count), plan_path.csv, ticks.csv (every tick's time, pose, command, zeta, V, clearance,
waypoint index) and the figures path.png (tree, plan and driven path), components.png (x, y
and the waypoint reference over time), velocities.png, lyapunov.png, clearance.png. Several
laws go to one sub-folder each. With --no-plan: metrics.json, metrics.csv, ticks_<law>.csv and
path.png, velocities.png, lyapunov.png, clearance.png, comparison.png.
"""

_PLAN_EPILOG = """\
examples:
  navstack plan maps/bug_trap.yaml --out out/bug_trap_plan
      RRT round the Bug Trap; plan.png shows the tree (grey), the plan and the obstacles
  navstack plan maps/bug_trap.yaml --planner rrtstar --time-budget 5
      RRT* refining for 5 s, with a progress line while it runs
  navstack plan --list-planners
      the presets in planners/ and what each is for

The planner sees the static obstacles only; unplanned obstacles are drawn red but never
planned round. States and segments keep r + margin from every static obstacle (margin: a key of
the preset). Exit code 0 for an exact path, 6 when the budget ran out first.
"""


def _laws(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError("expected one or more law names")
    known = _all_names("law")
    for n in names:
        if n not in known:
            raise argparse.ArgumentTypeError(unknown_name_message("law", n, known))
    return names


def _number(text: str, *, strict: bool) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and (v > 0 if strict else v >= 0)):
        raise argparse.ArgumentTypeError(
            f"expected a {'positive number' if strict else 'number >= 0'}, got {text}"
        )
    return v


def _positive(text: str) -> float:
    return _number(text, strict=True)


def _nonnegative(text: str) -> float:
    return _number(text, strict=False)


def _checks(text: str) -> int:
    """A whole number of validity checks >= 1 (the planner's effort budget)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number of checks >= 1, got {text}"
        ) from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of checks >= 1, got {text}")
    return v


def _version() -> str:
    """The installed package's version (the source tree's when not installed)."""
    try:
        return metadata.version("navstack")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def _add_overrides(parser: argparse.ArgumentParser) -> None:
    """``--start``, ``--goal`` and ``--radius``, replacing the map's."""
    parser.add_argument(
        "--start",
        metavar="X,Y[,H|Z]",
        help="start instead of the map's: x,y or x,y,heading_deg on a 2-D map, x,y,z on a "
        "3-D map, m (checked like the map's: inside the bounds, r clear of every obstacle)",
    )
    parser.add_argument(
        "--goal", metavar="X,Y[,Z]", help="goal instead of the map's: x,y (2-D) or x,y,z, m"
    )
    parser.add_argument(
        "--radius", type=_positive, metavar="R", help="avoidance radius r instead of the map's, m"
    )


def _load(args: argparse.Namespace) -> MapSpec:
    """The map (or occupancy grid) of ``args.map`` with ``--start``/``--goal``/``--radius``."""
    return load_with_overrides(
        args.map,
        start=getattr(args, "start", None),
        goal=getattr(args, "goal", None),
        radius=getattr(args, "radius", None),
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``navstack`` command."""
    parser = SuggestingParser(
        prog="navstack",
        description=(
            "Navigation with a switching shared controller (Westbrook 2020): the robot "
            "tracks its goal while safe and avoids obstacles, sensed at run time, when not."
        ),
    )
    parser.add_argument(
        "--version", action="version", version=f"navstack {_version()}", help="print the version"
    )
    sub = parser.add_subparsers(dest="verb", metavar="VERB", required=True)

    run = sub.add_parser(
        "run",
        help="plan and execute on a map: OMPL plan, waypoint sequencer, shared controller",
        description="Plan a path over the map's static obstacles (OMPL RRT by default), then "
        "simulate the unicycle driving it: the waypoint sequencer hands the shared controller "
        "one waypoint at a time, and the controller avoids what its range sensor finds, "
        "including the unplanned obstacles the planner never saw.",
        epilog=_RUN_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument(
        "map",
        type=Path,
        help="map file (YAML), e.g. maps/obstacle_field.yaml, or a ROS map_server occupancy "
        "grid YAML (give --start and --goal)",
    )
    _add_overrides(run)
    run.add_argument(
        "--law",
        type=_laws,
        default=None,
        help="control law, or several separated by commas (unicycle: "
        f"{', '.join(get_robot('unicycle').law_names())}; quad-rotor: "
        f"{', '.join(get_robot('quad').law_names())}); default: saturation (2.25) for the "
        "unicycle, chapter5 for the quad-rotor",
    )
    run.add_argument(
        "--robot",
        choices=ROBOTS.names(),
        default=None,
        help="the robot: "
        + "; ".join(f"{n}: {get_robot(n).description}" for n in ROBOTS.names())
        + " (default: the one for the map's dimension)",
    )
    run.add_argument(
        "--plant",
        choices=("translational", "rigid"),
        default=None,
        help="quad-rotor only: fly the translational model (4.1) or the rigid body with its inner "
        "loop (Fig 6.5); default: the thesis scenario's choice for a bundled map, else "
        "translational",
    )
    run.add_argument(
        "--quad-preset",
        default=None,
        metavar="NAME",
        help="quad-rotor limits preset (thesis_sim: Fig 6.1-6.3; qdrone: Fig 6.6/6.7); default: "
        "the scenario's for a bundled map, else thesis_sim",
    )
    run.add_argument(
        "--layer",
        choices=_all_names("layer"),
        default="shared",
        help="avoidance layer: the thesis's switching shared controller (default), an "
        "artificial potential field (apf), the dynamic window (dwa, unicycle only) or a CBF-QP "
        "safety filter (cbf; second order for the quad-rotor)",
    )
    run.add_argument(
        "--planner",
        default="rrt",
        metavar="NAME",
        help="planner preset from planners/ (or a preset .yaml file); default: rrt",
    )
    run.add_argument(
        "--time-budget",
        type=_positive,
        default=None,
        help="override the preset's wall-clock fail-safe, s",
    )
    run.add_argument(
        "--effort",
        type=_checks,
        default=None,
        help="override the preset's effort budget, validity checks (repeatable on any machine)",
    )
    run.add_argument(
        "--no-plan",
        action="store_true",
        help="no planner: feed the map's goal straight to the controller (thesis Fig 3.1/3.2)",
    )
    run.add_argument(
        "--seed", type=int, default=0, help="seed of the disturbance and the planner (default 0)"
    )
    run.add_argument(
        "--planner-seed", type=int, default=None, help="seed of the planner alone (default: --seed)"
    )
    run.add_argument(
        "--follow",
        choices=("path", "waypoints"),
        default="path",
        help="how the plan becomes goals: path (default) moves a target along the plan's "
        "segments, so the robot keeps the plan's margin and passes openings along them; "
        "waypoints is the thesis's sequencer, one vertex at a time within --acceptance-radius",
    )
    run.add_argument(
        "--no-replan",
        action="store_true",
        help="keep the one plan (the thesis's); by default the robot remembers the obstacles "
        "its sensor saw and replans over the static map plus them when the path ahead is "
        "blocked or it stops making progress (at most 5 times)",
    )
    run.add_argument(
        "--no-slide",
        action="store_true",
        help="quad-rotor: the thesis's avoidance law alone; by default it also slides along a "
        "wide obstacle met head-on and keeps the robot inside the map's bounds (both beyond "
        "the thesis)",
    )
    run.add_argument(
        "--follow-speed",
        type=_positive,
        default=None,
        help="speed of the path-following target, m/s (default: the robot's, 0.5 for the "
        "unicycle, the velocity cut-off for the quad-rotor)",
    )
    run.add_argument(
        "--acceptance-radius",
        type=_positive,
        default=1.0,
        help="with --follow waypoints: move on to the next waypoint within this distance, m (1.0)",
    )
    run.add_argument("--out", type=path_arg, default=None, help="output folder (default: no files)")
    run.add_argument(
        "--duration",
        type=_positive,
        default=None,
        help="time limit, s (default 120, lengthened for long plans to their length / 0.3 m/s)",
    )
    run.add_argument("--dt", type=_positive, default=0.01, help="control period, s (0.01)")
    run.add_argument(
        "--disturbance",
        type=_nonnegative,
        default=0.03,
        help="bound of each velocity disturbance component, m/s and rad/s (0.03, the thesis's)",
    )
    run.add_argument("--sensor-range", type=_positive, default=3.0, help="sensing range, m (3.0)")
    run.add_argument(
        "--sensor-noise", type=_nonnegative, default=0.0, help="closest-point noise bound, m (0)"
    )
    run.add_argument(
        "--feedforward",
        choices=("goal", "target", "none"),
        default="goal",
        help="source of the target velocities nu_d, omega_d of (2.13) (default: goal)",
    )
    run.add_argument(
        "--no-guard", action="store_true", help="turn the discrete-time safety guard off"
    )
    run.add_argument(
        "--closing-horizon",
        type=_nonnegative,
        default=2.0,
        help="unicycle, moving obstacles: the switch sees each approaching obstacle moved in by "
        "its closing speed x T seconds (T = 2.0; 0: off; static obstacles are unaffected)",
    )
    run.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="inject a fault (repeat for several): dropout=K (K ticks without detections, "
        "starting with probability dropout_rate=P per delivered reading, default 0.02; "
        "dropout_hold=1 is the mitigation: the stack re-uses the last reading through it), "
        "latency=K (detections K ticks old), noise=S (sensor noise bound S x 0.1 r; the quad "
        "perceives each obstacle displaced by up to S x 0.1 r), "
        "disturbance=S (realised disturbance bound S x the stated bound: unicycle 0.03 m/s, "
        "rad/s, a tenth of its controller's alpha = 0.3; quad the preset's alpha_i), "
        "disturbance_hold=1 (the "
        "disturbance held at its bound, signs drawn once, instead of drawn afresh each tick; "
        "alone it stays inside the assumptions), accel=S (actuators deliver a "
        "fraction S in (0, 1] of the acceleration the proof needs; quad: of u_max), period=M "
        "(the controller updates every M ticks, with period M dt, and holds its command); the "
        "controller keeps assuming the run's own bounds",
    )
    run.add_argument("--no-figures", action="store_true", help="write metrics and CSVs only")
    run.add_argument(
        "--animate",
        action="store_true",
        help="also write animation.gif into --out (and animation.mp4 when ffmpeg is on the "
        "PATH): the robot with its avoidance region coloured by zeta, its sensing range and "
        "detections, the plan and any replans, moving obstacles where they are, a clock; the "
        "quad-rotor top-down and from the side; at most --animate-frames frames",
    )
    run.add_argument(
        "--animate-frames",
        type=int,
        default=200,
        metavar="N",
        help="most frames in the animation, evenly spaced in time (default 200, at least 2)",
    )
    run.add_argument(
        "--strict",
        action="store_true",
        help="refuse a run that falls outside the robot's stated safety assumptions (exit 2); "
        "without it such a run goes ahead and each assumption it breaks is printed first",
    )

    plan = sub.add_parser(
        "plan",
        help="plan only: OMPL RRT / RRT* over the static map, figure of the tree and path",
        description="Plan a path from the map's start to its goal over its static obstacles "
        "and print the result; --out writes plan.json, plan_path.csv and plan.png.",
        epilog=_PLAN_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    plan.add_argument("map", type=Path, nargs="?", help="map file (YAML)")
    _add_overrides(plan)
    plan.add_argument(
        "--planner", default="rrt", metavar="NAME", help="planner preset (default: rrt)"
    )
    plan.add_argument("--seed", type=int, default=0, help="seed of OMPL's RNG (default 0)")
    plan.add_argument(
        "--time-budget",
        type=_positive,
        default=None,
        help="override the preset's wall-clock fail-safe, s",
    )
    plan.add_argument(
        "--effort",
        type=_checks,
        default=None,
        help="override the preset's effort budget, validity checks (repeatable on any machine)",
    )
    plan.add_argument(
        "--out", type=path_arg, default=None, help="output folder (default: no files)"
    )
    plan.add_argument("--no-figures", action="store_true", help="write plan.json and CSV only")
    plan.add_argument(
        "--list-planners", action="store_true", help="list the planner presets and exit"
    )
    plan.add_argument(
        "--compare",
        default=None,
        metavar="PRESET,...",
        help="compare planner presets (e.g. rrt,rrtconnect,prmstar): each runs --runs times, "
        "seeds --seed, --seed+1, ...; prints a table (success, time, length, with spread); "
        "--out writes arena.log and arena.db (OMPL's benchmark format, for Planner Arena), "
        "table.md, table.csv and comparison.png",
    )
    plan.add_argument(
        "--runs", type=int, default=10, metavar="N", help="with --compare: runs per preset (10)"
    )

    teleop_command.add_parser(sub)
    experiment_command.add_parser(sub)
    mc_command.add_parser(sub)

    check = sub.add_parser(
        "check",
        help="validate a map file and print what it holds",
        description="Load and validate a map file; print its contents, or one line naming "
        "the problem (exit code 2).",
    )
    check.add_argument("map", type=Path, help="map file (YAML)")
    _add_overrides(check)
    return parser


def _describe_map(spec: MapSpec) -> str:
    lo, hi = spec.bounds_low, spec.bounds_high
    bounds = " x ".join(f"[{a:g}, {b:g}]" for a, b in zip(lo, hi, strict=True))
    lines = [
        f"map {printable(repr(spec.name))} ({printable(spec.source)}): {spec.dim}-D, "
        f"bounds {bounds} m",
        f"  robot radius r = {spec.robot_radius:g} m",
        f"  start {tuple(round(x, 3) for x in spec.start)}, heading "
        f"{math.degrees(spec.start_heading):g} deg; goal {tuple(round(x, 3) for x in spec.goal)}",
        f"  {len(spec.obstacles)} static obstacle(s), {len(spec.unplanned)} unplanned:",
    ]
    for section, obs in (("static", spec.obstacles), ("unplanned", spec.unplanned)):
        for ob in obs:
            moves = ", moving" if ob.id in spec.motion else ""
            oid = printable(ob.id)
            lines.append(f"    [{section}] {oid}: {type(ob).__name__.lower()}{moves}")
    return "\n".join(lines)


def _worst(statuses: Sequence[ExitStatus]) -> int:
    """The exit code of several runs: 0 only if every run succeeded, else the worst code."""
    return max((st.exit_code for st in statuses), default=0)


def _faults(args: argparse.Namespace) -> FaultConfig:
    """The ``--fault NAME=VALUE`` options as a :class:`FaultConfig` (ConfigError if bad)."""
    return faults_from_mapping(dict(parse_fault_option(text) for text in args.fault))


def _settings(args: argparse.Namespace) -> dict[str, object]:
    settings = {k: v for k, v in vars(args).items() if k not in ("map", "out", "verb")}
    settings["map"] = str(args.map)
    return {k: (str(v) if isinstance(v, Path) else v) for k, v in settings.items()}


def _progress_printer(budget: float) -> ProgressCallback | None:
    """A progress line on stderr for solves that may take over a second."""
    if budget <= 1.0:
        return None
    tty = sys.stderr.isatty()
    last = [0.0]

    def report(elapsed: float, best: float) -> None:
        if not tty and elapsed - last[0] < 1.0:
            return
        last[0] = elapsed
        cost = f", best path {best:.2f} m" if math.isfinite(best) else ""
        line = f"  planning: {elapsed:4.1f} s of {budget:g} s{cost}"
        print(f"\r{line}" if tty else line, end="" if tty else "\n", file=sys.stderr, flush=True)

    return report


def _plan_summary(res: PlanResult) -> str:
    if res.status is PlanStatus.EXACT:
        what = f"exact path, {res.length:.2f} m, {res.path.shape[0]} waypoints"
        if res.simplified:
            what += f" (simplified from {path_length(res.raw_path):.2f} m)"
    elif res.status is PlanStatus.APPROXIMATE:
        what = f"no exact path; the nearest vertex is {res.goal_distance:.2f} m from the goal"
    else:
        what = "no path"
    line = (
        f"{res.planner:>13}: {res.status.value:<11} {what}; planned in "
        f"{1000 * res.planning_time:.1f} ms, {res.vertex_count} vertices, seed {res.seed}; "
        f"stopped: {res.stop.value}, {res.checks} checks"
    )
    if res.time_limited:  # the wall clock decided: another machine may plan differently
        line += (
            f"\n{'':>13}  the time budget ended a solve: this plan depends on the machine's speed"
        )
    if res.margin_notes:  # the preset's margin was lowered: say to what, and why
        why = "; ".join(res.margin_notes)
        line += f"\n{'':>13}  planning margin {res.margin:g} m ({why})"
    return line


def _preset(args: argparse.Namespace) -> PlannerConfig:
    config = load_preset(args.planner)
    if args.time_budget is not None:
        config = replace(config, time_budget=args.time_budget)
    if args.effort is not None:
        config = replace(config, effort=args.effort)
    return config


def _cmd_run(args: argparse.Namespace) -> int:
    spec = _load(args)
    kind = robot_for_map(spec.dim, args.robot, spec.source)
    if args.layer not in kind.layer_names():
        known = kind.layer_names()
        raise ConfigError(unknown_name_message(f"{kind.name} avoidance layer", args.layer, known))
    laws = args.law or kind.law_names()[:1]
    for law in laws:
        if law not in kind.law_names():
            raise ConfigError(unknown_name_message(f"{kind.name} law", law, kind.law_names()))
    if args.animate and args.out is None:
        raise ConfigError("--animate writes into the output folder: give --out DIR")
    if args.animate_frames < 2:
        raise ConfigError(f"--animate-frames must be at least 2, got {args.animate_frames}")
    options = {**vars(args), "faults": _faults(args)}
    runs = {law: kind.run_spec(spec, {**options, "law": law}) for law in laws}
    first = next(iter(runs.values()))
    outside = [line for run in runs.values() for line in kind.check_assumptions(spec, run)]
    outside = list(dict.fromkeys(outside))  # once each, in order
    if outside and args.strict:
        raise ConfigError(
            f"{spec.source}: outside the {kind.name}'s stated assumptions: " + "; ".join(outside)
        )
    print(kind.header(spec, first))
    for line in outside:  # the safety claim does not cover this run: say why, before it runs
        print(f"  outside the assumptions: {line}")
    if first.faults.active:
        print(f"  faults: {first.faults.label} ({_fault_scope(first.faults)})")
    if args.no_plan:
        return _run_without_plan(args, spec, kind, runs)
    planner = _preset(args)
    missions: dict[str, MissionResult] = {}
    for law, run in runs.items():
        missions[law] = run_mission(
            spec,
            run,
            planner,
            robot=kind,
            planner_seed=args.planner_seed,
            sequencer=SequencerConfig(
                follow=args.follow,
                speed=args.follow_speed,
                acceptance_radius=args.acceptance_radius,
            ),
            progress=_progress_printer(planner.time_budget) if not missions else None,
            extend_duration=args.duration is None,
            replan=ReplanConfig(enabled=not args.no_replan),
        )
    plan = next(iter(missions.values())).plan
    if plan is not None:
        print(_plan_summary(plan))
    for law, mission in missions.items():
        print(mission.summary(kind.label(runs[law])))
        for r in mission.replans:
            print(
                f"{'':>13}  replan at t = {r.t:.1f} s ({r.reason}): {r.status}"
                + (f", {r.length:.2f} m" if r.status == "exact" else "")
            )
    if args.out is not None:
        from navstack.outputs import write_mission

        files: list[Path] = []
        for law, mission in missions.items():
            folder = args.out if len(missions) == 1 else args.out / law
            files += write_mission(
                folder, spec, mission, _settings(args), figures=not args.no_figures
            )
            if args.animate and mission.sim is not None:
                movie = kind.movie(
                    spec, runs[law], mission.sim, mission.plan, mission.replans,
                    max_frames=args.animate_frames,
                )  # fmt: skip
                files += _write_movie(folder, movie, "animation")
        print(f"wrote {len(files)} files to {args.out}/")
    else:
        print(NO_FILES_HINT)
    return _worst([m.status for m in missions.values()])


def _write_movie(folder: Path, movie: object, name: str) -> list[Path]:
    """Write an animation and say how many frames and how long rendering took (CPU s)."""
    import time

    from navstack.outputs import write_animation

    t0 = time.process_time()
    files = write_animation(folder, movie, name=name)
    frames = getattr(movie, "frames", 0)
    print(f"{'':>13}  {name}: {frames} frames, rendered in {time.process_time() - t0:.1f} s CPU")
    return files


def _fault_scope(faults: FaultConfig) -> str:
    if faults.outside_assumptions:
        return "outside the proof's assumptions"
    return "a held disturbance within its bound: inside the assumptions"


def _run_without_plan(
    args: argparse.Namespace, spec: MapSpec, kind: RobotKind, runs: dict[str, object]
) -> int:
    results: dict[str, RunResult] = {law: kind.simulate(spec, run) for law, run in runs.items()}
    for law, res in results.items():
        print(res.summary(kind.label(runs[law])))
    if args.out is not None:
        from navstack.outputs import write_run

        files = write_run(
            args.out, spec, results, _settings(args), robot=kind, figures=not args.no_figures
        )
        if args.animate:
            for law, res in results.items():
                movie = kind.movie(spec, runs[law], res, max_frames=args.animate_frames)
                name = "animation" if len(results) == 1 else f"animation_{law}"
                files += _write_movie(args.out, movie, name)
        print(f"wrote {len(files)} files to {args.out}/")
    else:
        print(NO_FILES_HINT)
    return _worst([res.status for res in results.values()])


def _cmd_plan(args: argparse.Namespace) -> int:
    if args.list_planners:
        for name in preset_names():
            print(f"{name:>14}  {preset_description(name)}")
        return 0
    if args.map is None:
        raise ConfigError("plan: give a map file (or --list-planners)")
    spec = _load(args)
    if args.compare is not None:
        return _compare_planners(args, spec)
    config = _preset(args)
    print(f"navstack plan: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m")
    progress = _progress_printer(config.time_budget)
    turning = robot_for_map(spec.dim, None, spec.source).turning_radius(None)
    res = plan_map(spec, config, seed=args.seed, progress=progress, turning_radius=turning)
    if progress is not None and sys.stderr.isatty():
        print(file=sys.stderr)
    print(_plan_summary(res))
    if args.out is not None:
        from navstack.outputs import write_plan

        files = write_plan(args.out, spec, res, _settings(args), figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    else:
        print(NO_FILES_HINT)
    return 0 if res.status is PlanStatus.EXACT else ExitStatus.PLANNER_FAILED.exit_code


def _compare_planners(args: argparse.Namespace, spec: MapSpec) -> int:
    """``navstack plan MAP --compare A,B,... --runs N``: the table, and the files with --out."""
    from navstack.experiments.planner_report import TABLE_HEADER, table_rows
    from navstack.experiments.planners import compare_planners, parse_presets, planner_stats

    presets = parse_presets(args.compare)
    print(
        f"navstack plan: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m; comparing "
        f"{', '.join(presets)}, {args.runs} runs each, seeds {args.seed}.."
        f"{args.seed + args.runs - 1}"
    )
    results = compare_planners(
        spec,
        presets,
        runs=args.runs,
        seed=args.seed,
        time_budget=args.time_budget,
        turning_radius=robot_for_map(spec.dim, None, spec.source).turning_radius(None),
    )
    stats = planner_stats(results)
    rows = [list(TABLE_HEADER), *table_rows(stats)]
    widths = [max(len(r[k]) for r in rows) for k in range(len(TABLE_HEADER))]
    for r in rows:
        print("  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)))
    if args.out is not None:
        from navstack.experiments.planner_report import write_planner_comparison

        files = write_planner_comparison(
            args.out, spec, results, stats, seed=args.seed, time_budget=args.time_budget,
            figures=not args.no_figures,
        )  # fmt: skip
        print(f"wrote {len(files)} files to {args.out}/")
    else:
        print(
            NO_FILES_HINT.replace(
                "metrics, per-tick CSVs and figures", "Planner Arena database, table and figure"
            )
        )
    solved_any = any(s.solved for s in stats)
    return 0 if solved_any else ExitStatus.PLANNER_FAILED.exit_code


def _cmd_check(args: argparse.Namespace) -> int:
    spec = _load(args)
    print(_describe_map(spec))
    print("ok")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``navstack`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        check_args(args)  # every output path, before any work
        commands = {
            "run": _cmd_run,
            "plan": _cmd_plan,
            "teleop": teleop_command.run,
            "experiment": experiment_command.run,
            "montecarlo": mc_command.run_montecarlo,
            "report": mc_command.run_report,
            "check": _cmd_check,
        }
        return commands[args.verb](args)
    except (NavstackError, UnknownNameError) as err:
        print(f"navstack: error: {printable(err, MAX_ERROR_LENGTH)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("navstack: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (navstack plan --list-planners | head)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes at exit
        return 141


if __name__ == "__main__":
    sys.exit(main())
