"""The ``navstack teleop`` verb: steer the robot with the arrow keys, the controller keeps it safe.

:func:`add_parser` adds the sub-command to the CLI's sub-parsers; :func:`run` executes parsed
arguments and returns the process exit code (0 for a run that ended outside every avoidance
region, 5 for an avoidance-region violation or a collision). Bad input (map, key script, no
display) raises :class:`~navstack.errors.NavstackError`, which the CLI prints on one line
(exit code 2).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from navstack.outpaths import check_folder, path_arg
from navstack.robots.unicycle.laws import LAWS
from navstack.robots.unicycle.result import SimResult
from navstack.teleop.keys import KeyScript, format_key_script, load_key_script
from navstack.teleop.session import run_script, teleop_run_spec
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

WINDOW_DURATION = 300.0
"""Longest a live window session lasts unless ``--duration`` says otherwise, s."""

_DESCRIPTION = """\
Tele-operation (thesis section 3.1, Fig 3.3/3.4). The operator's command is the safe vector:
1 m in the direction of the last arrow key pressed (up +y, down -y, left -x, right +x),
recomputed every tick from the robot's position. The shared controller tracks it while that
is safe and takes over when it is not, to keep the robot out of every avoidance region however
it is steered (the run reports its minimum clearance minus r). Before the first key the robot
holds its start position. The run has no destination: it ends at its time limit, or when you
press q or close the window.

Without --script a live window opens (needs a display): it shows the map, the robot with its
heading, the reference (the goal the controller is given) and the robot's trail, stepped in
real time. With --script FILE the key presses are replayed headless from a file:

    # comments start with '#'
    0.0  right     # TIME (s, increasing) and KEY (up, down, left, right)
    12.5 up
    30   end       # required last entry: the length of the run

The defaults are the thesis's: the input-disturbance-and-saturation law (2.25) with the
Fig 3.2 gains, disturbance bound 0.03, 100 Hz; the avoidance radius r comes from the map.
"""

_EPILOG = """\
examples:
  navstack teleop maps/teleop.yaml
      drive the robot yourself: arrow keys steer, q ends the run
  navstack teleop maps/teleop.yaml --script experiments/teleop_fig3_3.keys --out out/fig3_3
      thesis Fig 3.3/3.4: replay the scripted session headless and write its figures
  navstack teleop maps/teleop.yaml --out out/mine --duration 120
      a live session of at most 120 s; out/mine/session.keys replays it later with --script

The output folder gets metrics.json and metrics.csv (exit status, duration, path length,
minimum clearance minus r, switches, fraction of time unsafe), ticks_teleop.csv (every tick;
goal_x, goal_y is the reference), session.keys (the keys, as a script) and the figures
path.png (Fig 3.3), components.png (Fig 3.4), velocities.png and clearance.png.
"""


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
    return v


def add_parser(subparsers: Any) -> None:
    """Add the ``teleop`` sub-command.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers()`` returned.
    """
    p = subparsers.add_parser(
        "teleop",
        help="steer the robot with the arrow keys (or a key script); the controller keeps it safe",
        description=_DESCRIPTION,
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("map", type=Path, help="map file (YAML), e.g. maps/teleop.yaml")
    p.add_argument(
        "--script",
        type=Path,
        default=None,
        metavar="FILE",
        help="replay the timed key presses in FILE headless instead of opening a window",
    )
    p.add_argument("--out", type=path_arg, default=None, metavar="DIR", help="output folder")
    p.add_argument("--seed", type=int, default=0, help="seed of the disturbance (default 0)")
    p.add_argument(
        "--duration",
        type=_positive,
        default=None,
        metavar="SECONDS",
        help="length of the run, s (default: the script's 'end'; "
        f"{WINDOW_DURATION:g} s at most for a live window)",
    )
    p.add_argument(
        "--law",
        choices=LAWS.names(),
        default="saturation",
        help="control law (default: saturation, (2.25), as in the thesis's Fig 3.3)",
    )
    p.add_argument("--no-figures", action="store_true", help="write metrics and CSVs only")


def run(args: argparse.Namespace) -> int:
    """Run the ``teleop`` sub-command.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by a parser that :func:`add_parser` set up.

    Returns
    -------
    int
        Exit code: 0 when the run ended outside every avoidance region, otherwise the exit
        status's code (5 for a violation or a collision).

    Raises
    ------
    NavstackError
        For a bad map or key script, or no display for the live window.
    """
    check_folder(args.out, "--out")  # before the run, not after it
    spec = load_map(args.map)
    script: KeyScript | None = None
    if args.script is not None:
        script = load_key_script(args.script)
        duration = args.duration if args.duration is not None else script.end
        spec_run = teleop_run_spec(law=args.law, seed=args.seed, duration=duration)
        result = run_script(spec, script, spec_run, duration=duration)
        source = f"script {args.script}"
    else:
        from navstack.teleop.window import open_window  # matplotlib window only on demand

        duration = args.duration if args.duration is not None else WINDOW_DURATION
        spec_run = teleop_run_spec(law=args.law, seed=args.seed, duration=duration)
        result, script = open_window(spec, spec_run)
        source = "live window"
    print(
        f"navstack teleop: {spec.name} ({spec.source}), r = {spec.robot_radius:g} m, "
        f"law {args.law}, seed {args.seed}, {source}"
    )
    print(summary(result))
    if args.out is not None:
        settings = {
            "law": args.law,
            "seed": args.seed,
            "duration": duration,
            "script": str(args.script) if args.script is not None else None,
            "map": str(args.map),
        }
        files = write_teleop(args.out, spec, result, script, settings, figures=not args.no_figures)
        print(f"wrote {len(files)} files to {args.out}/")
    return result.status.exit_code


def summary(result: SimResult) -> str:
    """One line: exit status, duration, path length, min clearance - r, switches."""
    if result.ticks == 0:
        return f"{result.status.value}: no ticks were simulated"
    m = result.metrics()
    return (
        f"{m.status}: {m.duration:.2f} s, path {m.path_length:.2f} m; "
        f"min clearance - r = {m.min_clearance_minus_r:+.4f} m; {m.switches} switch(es); "
        f"unsafe {100 * m.fraction_unsafe:.1f}% of the time"
    )


def write_teleop(
    out: Path,
    spec: MapSpec,
    result: SimResult,
    script: KeyScript | None,
    settings: dict[str, Any],
    *,
    figures: bool = True,
) -> list[Path]:
    """Write a tele-operated run: metrics, ticks, the keys and the figures.

    Parameters
    ----------
    out : Path
        Output folder (created if missing; other files in it are left alone).
    spec : MapSpec
        The map.
    result : SimResult
        The run (label ``"teleop"`` in the metrics and ``ticks_teleop.csv``).
    script : KeyScript or None
        The keys of the run, written as ``session.keys``.
    settings : dict
        What the run was made with, stored in ``metrics.json``.
    figures : bool
        Whether to draw ``path.png`` (Fig 3.3), ``components.png`` (Fig 3.4),
        ``velocities.png`` and ``clearance.png``; skipped for a run without ticks.

    Returns
    -------
    list of Path
        The files written.
    """
    from navstack.outputs import write_run

    written = write_run(out, spec, {"teleop": result}, settings, figures=False)
    if script is not None:
        p = out / "session.keys"
        p.write_text(format_key_script(script.presses, script.end))
        written.append(p)
    if figures and result.ticks > 0:
        from navstack.robots.unicycle import figures as viz  # plotting only here, at the edge
        from navstack.viz.teleop import teleop_components_figure, teleop_path_figure

        runs = {"teleop": result}
        figs = {
            "path.png": teleop_path_figure(spec, result),
            "components.png": teleop_components_figure(result),
            "velocities.png": viz.velocity_figure(runs, map_name=spec.name),
            "clearance.png": viz.clearance_figure(runs, spec=spec),
        }
        for name, fig in figs.items():
            p = out / name
            fig.savefig(p, dpi=120)
            written.append(p)
    return written
