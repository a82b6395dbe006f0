"""The ``navstack experiment`` verb: regenerate a thesis figure and check its claims."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from navstack.errors import UnknownNameError
from navstack.outpaths import check_folder, path_arg
from navstack.registry import unknown_name_message
from navstack.reproduce.report import (
    claims_tally,
    summary_line,
    thesis_tally,
    write_experiment,
    write_index,
)
from navstack.reproduce.runner import ExperimentResult, RunOutcome, run_experiment
from navstack.reproduce.spec import ExperimentSpec, load_experiment
from navstack.text import printable

EXPERIMENT_DIR = Path(__file__).resolve().parents[2] / "experiments"
"""The repository's ``experiments/`` folder: one spec per thesis figure."""

EXIT_CLAIM_FAILED = 8

_EPILOG = """\
examples:
  navstack experiment --list
      the thesis figures there are specs for
  navstack experiment fig3_5
      the Bug Trap: controller alone (trapped) against RRT + shared control (reached)
  navstack experiment --all --out out/experiments
      every figure and its numbers in one go

Each experiment writes out/experiments/<name>/report.md (the guarantees as numbers, the
thesis's stated results with their quotes, held or not reproduced and why, the metrics table,
the figures), claims.json, metrics.csv, sweep.csv/sweep.png when the spec sweeps a setting,
and one folder per run. Exit code 0 when every guarantee holds, 8 when one fails (the report
says which; a thesis result not reproduced does not fail the run), 2 for a bad spec or name.
"""


def spec_names(directory: Path = EXPERIMENT_DIR) -> list[str]:
    """Names of the experiment specs in ``directory``."""
    return sorted(p.stem for p in directory.glob("*.yaml"))


def find_experiment(name: str, directory: Path = EXPERIMENT_DIR) -> ExperimentSpec:
    """The spec called ``name`` (or the spec file ``name`` points to)."""
    path = Path(name)
    if not (path.suffix in (".yaml", ".yml") and path.is_file()):
        path = directory / f"{name}.yaml"
        if not path.is_file():
            raise UnknownNameError(unknown_name_message("experiment", name, spec_names(directory)))
    return load_experiment(path)


def add_parser(subparsers: Any) -> None:
    """Add the ``experiment`` sub-command to the CLI's sub-parsers."""
    p = subparsers.add_parser(
        "experiment",
        help="regenerate a thesis figure from its spec in experiments/ and check its claims",
        description="Run an experiment spec (one per thesis figure, in experiments/): every "
        "run it lists, its figures, a metrics table, each guarantee of the package as a number "
        "that holds or fails, and each result the thesis states for the figure as holds or not "
        "reproduced (with the reason and, where a sweep finds one, the condition under which "
        "it holds).",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("names", nargs="*", metavar="NAME", help="experiment names or spec files")
    p.add_argument("--all", action="store_true", help="run every spec in experiments/")
    p.add_argument("--list", action="store_true", help="list the specs and exit")
    p.add_argument(
        "--out", type=path_arg, default=Path("out/experiments"), help="reports go to OUT/<name>/"
    )
    p.add_argument("--no-figures", action="store_true", help="metrics and claims only")


def run(args: argparse.Namespace) -> int:
    """Run the ``experiment`` sub-command; returns the exit code."""
    if args.list:
        for name in spec_names():
            spec = load_experiment(EXPERIMENT_DIR / f"{name}.yaml")
            print(f"{name:>10}  Fig {printable(spec.figure):<8} {printable(spec.title)}")
        return 0
    names = spec_names() if args.all else list(args.names)
    if not names:
        print("navstack experiment: give NAME(s), --all or --list", file=sys.stderr)
        return 2
    specs = [find_experiment(n) for n in names]  # every name checked before anything runs
    check_folder(args.out, "--out")
    failed: list[str] = []
    results: list[ExperimentResult] = []
    for spec in specs:
        print(
            f"experiment {printable(spec.name)} (Fig {printable(spec.figure)}): "
            f"{printable(spec.title, 200)}"
        )

        def progress(outcome: RunOutcome) -> None:
            m = outcome.metrics
            print(
                f"  {outcome.label}: {m.get('status')}, min clearance - r = "
                f"{m.get('min_clearance_minus_r', float('nan')):+.4f} m",
                flush=True,
            )

        result = run_experiment(spec, on_run=progress)
        for c in result.claims:
            print(f"  {'ok  ' if c.holds else 'FAIL'} {c.text()}")
        conditions = {id(c.claim): c for c in result.conditions}
        for c in result.thesis:
            print(f"  thesis {c.text()}")
            if id(c.claim) in conditions:
                print(f"    condition: {conditions[id(c.claim)].text()}")
        folder = args.out / spec.name
        files = write_experiment(folder, result, figures=not args.no_figures)
        print(f"  wrote {len(files)} files to {folder}/")
        results.append(result)
        if not result.all_hold:
            failed.append(spec.name)
    summary = summary_line(*claims_tally(results), *thesis_tally(results))
    index = write_index(args.out, results)
    print(f"{summary} in {len(results)} experiment(s); index: {index[0]}")
    if failed:
        print(f"claims failed in: {', '.join(failed)}", file=sys.stderr)
        return EXIT_CLAIM_FAILED
    return 0
