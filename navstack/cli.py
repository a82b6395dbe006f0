"""The ``navstack`` command line.

Verbs:

- ``navstack run MAP``: plan with OMPL over the map's static obstacles, then drive the plan
  with the waypoint sequencer and the shared controller (``--no-plan``: the controller alone,
  fed the final goal); write figures, metrics and per-tick CSVs to ``--out``; print a summary.
- ``navstack plan MAP``: plan only; print the result, write the tree-and-path figure.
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
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from navstack.control.laws import LAWS
from navstack.errors import ConfigError, NavstackError, UnknownNameError
from navstack.experiments import command as mc_command
from navstack.mission import MissionResult, plan_map, run_mission, run_quad_mission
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
from navstack.quad_scenario import QUAD_SCENARIOS, QuadRunSpec, summary_line
from navstack.registry import unknown_name_message
from navstack.reproduce import command as experiment_command
from navstack.scenario import LAYERS, RunSpec, run_unicycle
from navstack.sequencing import SequencerConfig
from navstack.sim.faults import FaultConfig, faults_from_mapping, parse_fault_option
from navstack.sim.quad_result import QuadResult
from navstack.sim.result import ExitStatus, SimResult
from navstack.sim.simulate import SimConfig
from navstack.teleop import command as teleop_command
from navstack.text import MAX_ERROR_LENGTH, printable
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

EXIT_BAD_INPUT = 2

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
    for n in names:
        if n not in LAWS:
            raise argparse.ArgumentTypeError(unknown_name_message("law", n, LAWS.names()))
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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``navstack`` command."""
    parser = argparse.ArgumentParser(
        prog="navstack",
        description=(
            "Navigation with a switching shared controller (Westbrook 2020): the robot "
            "tracks its goal while safe and avoids obstacles, sensed at run time, when not."
        ),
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
    run.add_argument("map", type=Path, help="map file (YAML), e.g. maps/obstacle_field.yaml")
    run.add_argument(
        "--law",
        type=_laws,
        default=["saturation"],
        help=f"control law, or several separated by commas ({', '.join(LAWS.names())}); "
        "default: saturation (2.25)",
    )
    run.add_argument(
        "--robot",
        choices=("unicycle", "quad"),
        default=None,
        help="the robot: the unicycle (2-D maps) or the quad-rotor (3-D maps); default: by the "
        "map's dimension",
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
        choices=LAYERS.names(),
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
        "--time-budget", type=_positive, default=None, help="override the preset's budget, s"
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
        "--acceptance-radius",
        type=_positive,
        default=1.0,
        help="move on to the next waypoint within this distance, m (1.0)",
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
        "disturbance=S (realised disturbance bound S x alpha), disturbance_hold=1 (the "
        "disturbance held at its bound, signs drawn once, instead of drawn afresh each tick; "
        "alone it stays inside the assumptions), accel=S (actuators deliver a "
        "fraction S in (0, 1] of the acceleration the proof needs; quad: of u_max), period=M "
        "(the controller updates every M ticks, with period M dt, and holds its command); the "
        "controller keeps assuming the run's own bounds",
    )
    run.add_argument("--no-figures", action="store_true", help="write metrics and CSVs only")

    plan = sub.add_parser(
        "plan",
        help="plan only: OMPL RRT / RRT* over the static map, figure of the tree and path",
        description="Plan a path from the map's start to its goal over its static obstacles "
        "and print the result; --out writes plan.json, plan_path.csv and plan.png.",
        epilog=_PLAN_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    plan.add_argument("map", type=Path, nargs="?", help="map file (YAML)")
    plan.add_argument(
        "--planner", default="rrt", metavar="NAME", help="planner preset (default: rrt)"
    )
    plan.add_argument("--seed", type=int, default=0, help="seed of OMPL's RNG (default 0)")
    plan.add_argument(
        "--time-budget", type=_positive, default=None, help="override the preset's budget, s"
    )
    plan.add_argument(
        "--out", type=path_arg, default=None, help="output folder (default: no files)"
    )
    plan.add_argument("--no-figures", action="store_true", help="write plan.json and CSV only")
    plan.add_argument(
        "--list-planners", action="store_true", help="list the planner presets and exit"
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


def _summary(label: str, res: SimResult) -> str:
    m = res.metrics()
    ttg = f"t = {m.time_to_goal:.2f} s" if m.reached_goal else f"not reached ({m.duration:.1f} s)"
    return (
        f"{label:>13}: {m.status:<19} goal {ttg}; path {m.path_length:.2f} m; "
        f"min clearance - r = {m.min_clearance_minus_r:+.4f} m; {m.switches} switch(es); "
        f"unsafe {100 * m.fraction_unsafe:.1f}% of the time"
    )


def _worst(statuses: Sequence[ExitStatus]) -> int:
    """The exit code of several runs: 0 only if every run succeeded, else the worst code."""
    return max((st.exit_code for st in statuses), default=0)


def _faults(args: argparse.Namespace) -> FaultConfig:
    """The ``--fault NAME=VALUE`` options as a :class:`FaultConfig` (ConfigError if bad)."""
    return faults_from_mapping(dict(parse_fault_option(text) for text in args.fault))


def _run_spec(args: argparse.Namespace, law: str) -> RunSpec:
    return RunSpec(
        faults=_faults(args),
        layer=args.layer,
        law=law,
        seed=args.seed,
        disturbance_bound=args.disturbance,
        sensor_range=args.sensor_range,
        sensor_noise=args.sensor_noise,
        feedforward=args.feedforward,
        guard=not args.no_guard,
        closing_horizon=args.closing_horizon,
        sim=SimConfig(dt=args.dt, duration=args.duration or 120.0),
    )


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
    return (
        f"{res.planner:>13}: {res.status.value:<11} {what}; planned in "
        f"{1000 * res.planning_time:.1f} ms, {res.vertex_count} vertices, seed {res.seed}"
    )


def _mission_summary(label: str, mission: MissionResult) -> str:
    if mission.sim is None:
        return f"{label:>13}: {mission.status.value}: nothing executed"
    m = mission.sim.metrics()
    ttg = f"t = {m.time_to_goal:.2f} s" if m.reached_goal else f"not reached ({m.duration:.1f} s)"
    return (
        f"{label:>13}: {m.status:<19} goal {ttg}; path {m.path_length:.2f} m; "
        f"min clearance - r = {m.min_clearance_minus_r:+.4f} m; {m.switches} switch(es)"
    )


def _preset(args: argparse.Namespace) -> PlannerConfig:
    config = load_preset(args.planner)
    if args.time_budget is not None:
        config = replace(config, time_budget=args.time_budget)
    return config


def _cmd_run(args: argparse.Namespace) -> int:
    spec = load_map(args.map)
    robot = args.robot or ("unicycle" if spec.dim == 2 else "quad")
    if (robot == "unicycle") != (spec.dim == 2):
        need = "the unicycle needs a 2-D map" if robot == "unicycle" else "the quad needs 3-D"
        raise ConfigError(f"{spec.source}: a {spec.dim}-D map, but {need}")
    if robot == "quad":
        return _run_quad(args, spec)
    print(
        f"navstack run: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m, seed {args.seed}"
    )
    faults = _faults(args)
    if faults.active:
        print(f"  faults: {faults.label} ({_fault_scope(faults)})")
    if args.no_plan:
        return _run_without_plan(args, spec)
    planner = _preset(args)
    missions: dict[str, MissionResult] = {}
    for law in args.law:
        missions[law] = run_mission(
            spec,
            _run_spec(args, law),
            planner,
            planner_seed=args.planner_seed,
            sequencer=SequencerConfig(acceptance_radius=args.acceptance_radius),
            progress=_progress_printer(planner.time_budget) if not missions else None,
            extend_duration=args.duration is None,
        )
    first = next(iter(missions.values()))
    if first.plan is not None:
        print(_plan_summary(first.plan))
    for law, mission in missions.items():
        label = law if args.layer == "shared" else f"{args.layer}/{law}"
        print(_mission_summary(label, mission))
    if args.out is not None:
        from navstack.outputs import write_mission

        files: list[Path] = []
        for law, mission in missions.items():
            folder = args.out if len(missions) == 1 else args.out / law
            files += write_mission(
                folder, spec, mission, _settings(args), figures=not args.no_figures
            )
        print(f"wrote {len(files)} files to {args.out}/")
    return _worst([m.status for m in missions.values()])


def _quad_run_spec(args: argparse.Namespace, spec: MapSpec) -> QuadRunSpec:
    """The thesis scenario's run for a bundled map of that name, else the defaults; then the
    options given on the command line."""
    run = QUAD_SCENARIOS.get(spec.name)().run if spec.name in QUAD_SCENARIOS else QuadRunSpec()
    changes: dict[str, object] = {
        "seed": args.seed,
        "dt": args.dt,
        "faults": _faults(args),
        "layer": args.layer,
    }
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.plant is not None:
        changes["plant"] = args.plant
    if args.quad_preset is not None:
        changes["preset"] = args.quad_preset
    if args.no_plan is False and run.target is not None:
        raise ConfigError(
            f"{spec.source}: this scenario follows a moving target; run it with --no-plan"
        )
    return replace(run, **changes)  # type: ignore[arg-type]


def _fault_scope(faults: FaultConfig) -> str:
    if faults.outside_assumptions:
        return "outside the proof's assumptions"
    return "a held disturbance within its bound: inside the assumptions"


def _run_quad(args: argparse.Namespace, spec: MapSpec) -> int:
    run = _quad_run_spec(args, spec)
    print(
        f"navstack run: {spec.name} ({spec.source}), quad-rotor ({run.preset}, {run.plant}), "
        f"r = {spec.robot_radius:g} m, seed {args.seed}"
    )
    if run.faults.active:
        print(f"  faults: {run.faults.label} ({_fault_scope(run.faults)})")
    mission = run_quad_mission(
        spec,
        run,
        _preset(args) if not args.no_plan else None,
        use_planner=not args.no_plan,
        planner_seed=args.planner_seed,
        sequencer=SequencerConfig(acceptance_radius=args.acceptance_radius),
    )
    if mission.plan is not None:
        print(_plan_summary(mission.plan))
    if isinstance(mission.sim, QuadResult):
        label = "quad" if run.layer == "shared" else f"quad/{run.layer}"
        print(f"{label:>13}: " + summary_line(run.plant, mission.sim))
    else:
        print(f"{'quad':>13}: {mission.status.value}: nothing executed")
    if args.out is not None:
        from navstack.outputs import write_mission

        files = write_mission(args.out, spec, mission, _settings(args), figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    return mission.status.exit_code


def _run_without_plan(args: argparse.Namespace, spec: MapSpec) -> int:
    results: dict[str, SimResult] = {}
    for law in args.law:
        results[law] = run_unicycle(spec, _run_spec(args, law))
    for label, res in results.items():
        print(_summary(label, res))
    if args.out is not None:
        from navstack.outputs import write_run

        files = write_run(args.out, spec, results, _settings(args), figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    return _worst([res.status for res in results.values()])


def _cmd_plan(args: argparse.Namespace) -> int:
    if args.list_planners:
        for name in preset_names():
            print(f"{name:>14}  {preset_description(name)}")
        return 0
    if args.map is None:
        raise ConfigError("plan: give a map file (or --list-planners)")
    spec = load_map(args.map)
    config = _preset(args)
    print(f"navstack plan: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m")
    progress = _progress_printer(config.time_budget)
    res = plan_map(spec, config, seed=args.seed, progress=progress)
    if progress is not None and sys.stderr.isatty():
        print(file=sys.stderr)
    print(_plan_summary(res))
    if args.out is not None:
        from navstack.outputs import write_plan

        files = write_plan(args.out, spec, res, _settings(args), figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    return 0 if res.status is PlanStatus.EXACT else ExitStatus.PLANNER_FAILED.exit_code


def _cmd_check(args: argparse.Namespace) -> int:
    spec = load_map(args.map)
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


if __name__ == "__main__":
    sys.exit(main())
