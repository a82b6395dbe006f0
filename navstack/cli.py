"""The ``navstack`` command line.

Verbs:

- ``navstack run MAP``: run the shared controller on a 2-D map file (the goal is fed straight
  to the controller), write figures, metrics and per-tick CSVs to ``--out``, print a summary.
- ``navstack check MAP``: validate a map file and print what it holds.

Exit codes: 0 success; 2 bad input (map, option); 3 timeout; 4 stalled; 5 collision or
avoidance-region violation.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from navstack.control.laws import LAWS
from navstack.errors import NavstackError, UnknownNameError
from navstack.registry import unknown_name_message
from navstack.scenario import RunSpec, run_unicycle
from navstack.sim.result import ExitStatus, SimResult
from navstack.sim.simulate import SimConfig
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

EXIT_BAD_INPUT = 2

_RUN_EPILOG = """\
examples:
  navstack run maps/obstacle_field.yaml --out out/fig3_2
      thesis Fig 3.2: the input-disturbance-and-saturation law (2.25) through a field
  navstack run maps/fig3_1.yaml --law sensor_noise,saturation --out out/fig3_1
      thesis Fig 3.1: both laws side by side on the same map and seed
  navstack run maps/fig3_1.yaml --seed 7 --no-guard
      the thesis's controller without the discrete-time safety guard, for comparison

The output folder gets metrics.json and metrics.csv (exit status, time to goal, path length,
minimum clearance minus r, switches, fraction of time unsafe), ticks_<law>.csv (every tick's
time, pose, command, zeta, V, clearance) and the figures path.png, velocities.png,
lyapunov.png, clearance.png, comparison.png.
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
        help="run the shared controller on a map and write figures and metrics",
        description="Simulate the unicycle with the shared controller on a 2-D map file. "
        "The goal is fed straight to the controller (no planner yet).",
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
    run.add_argument("--seed", type=int, default=0, help="seed of the disturbance (default 0)")
    run.add_argument("--out", type=Path, default=None, help="output folder (default: no files)")
    run.add_argument("--duration", type=_positive, default=120.0, help="time limit, s (120)")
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
    run.add_argument("--no-figures", action="store_true", help="write metrics and CSVs only")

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
        f"map {spec.name!r} ({spec.source}): {spec.dim}-D, bounds {bounds} m",
        f"  robot radius r = {spec.robot_radius:g} m",
        f"  start {tuple(round(x, 3) for x in spec.start)}, heading "
        f"{math.degrees(spec.start_heading):g} deg; goal {tuple(round(x, 3) for x in spec.goal)}",
        f"  {len(spec.obstacles)} static obstacle(s), {len(spec.unplanned)} unplanned:",
    ]
    for section, obs in (("static", spec.obstacles), ("unplanned", spec.unplanned)):
        for ob in obs:
            lines.append(f"    [{section}] {ob.id}: {type(ob).__name__.lower()}")
    return "\n".join(lines)


def _summary(label: str, res: SimResult) -> str:
    m = res.metrics()
    ttg = f"t = {m.time_to_goal:.2f} s" if m.reached_goal else f"not reached ({m.duration:.1f} s)"
    return (
        f"{label:>13}: {m.status:<19} goal {ttg}; path {m.path_length:.2f} m; "
        f"min clearance - r = {m.min_clearance_minus_r:+.4f} m; {m.switches} switch(es); "
        f"unsafe {100 * m.fraction_unsafe:.1f}% of the time"
    )


def _cmd_run(args: argparse.Namespace) -> int:
    spec = load_map(args.map)
    results: dict[str, SimResult] = {}
    for law in args.law:
        run = RunSpec(
            law=law,
            seed=args.seed,
            disturbance_bound=args.disturbance,
            sensor_range=args.sensor_range,
            sensor_noise=args.sensor_noise,
            feedforward=args.feedforward,
            guard=not args.no_guard,
            sim=SimConfig(dt=args.dt, duration=args.duration),
        )
        results[law] = run_unicycle(spec, run)
    print(
        f"navstack run: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m, seed {args.seed}"
    )
    for label, res in results.items():
        print(_summary(label, res))
    if args.out is not None:
        from navstack.outputs import write_run

        settings = {k: v for k, v in vars(args).items() if k not in ("map", "out", "verb")}
        settings["map"] = str(args.map)
        files = write_run(args.out, spec, results, settings, figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    statuses = [res.status for res in results.values()]
    worst = max((s.exit_code for s in statuses), default=0)
    if worst and all(s is ExitStatus.REACHED_GOAL for s in statuses):
        worst = 0
    return worst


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
        if args.verb == "run":
            return _cmd_run(args)
        return _cmd_check(args)
    except (NavstackError, UnknownNameError) as err:
        print(f"navstack: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("navstack: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
