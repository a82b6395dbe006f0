"""The ``navstack montecarlo`` and ``navstack report`` verbs.

Each verb has ``add_*_parser(subparsers)`` and ``run_*(args) -> int``; :func:`add_parser`
adds both. Bad input raises :class:`~navstack.errors.NavstackError` (one line, exit code 2
in the CLI). ``python -m navstack.experiments VERB ...`` runs them without the main CLI.

Exit codes of ``montecarlo``: 0 every trial of the spec is stored and none raised; 1 some
trials raised (their rows hold the error text); 2 bad input, checked before any trial runs
(spec, ``--db``/``--report`` paths, a database in use by another batch, corrupted or
read-only); 130 stopped by Ctrl-C, SIGTERM or SIGHUP (what finished is stored; run again to
resume).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from navstack.errors import NavstackError
from navstack.experiments.backends import MAX_WORKERS
from navstack.experiments.stats import GroupStats
from navstack.outpaths import check_args, check_file, check_folder, path_arg

EXIT_ERRORS = 1
EXIT_INTERRUPTED = 130

_MC_DESCRIPTION = """\
Run a Monte Carlo spec: every combination of its scenarios, laws and planners, `trials`
times each, with what the spec varies drawn per trial (disturbance bound and realisation,
sensor noise, planner seed, unplanned obstacle placement, start and goal). Trial i is seeded
from numpy.random.SeedSequence(master_seed, spawn_key=(i,)): the same spec gives the same
results whatever the worker count or back end. One SQLite row per trial is written as its
task finishes; running the same spec again resumes (finished trials are skipped), and a
trial that raises is stored with its error text while the batch goes on. Ctrl-C, SIGTERM and
SIGHUP stop cleanly with what finished saved. A second batch on a database in use is refused.
Limits: at most 1,000,000 trials per spec, master_seed at most 2**63 - 1, --workers at most
the CPU count (--oversubscribe: up to 256).
"""

_MC_EPILOG = """\
examples:
  navstack montecarlo experiments/montecarlo/smoke.yaml
      a quick check of the machinery (20 short trials)
  navstack montecarlo experiments/montecarlo/bug_trap_1000.yaml --workers 2
      1,000 Bug Trap trials on two local processes; then
      navstack report out/montecarlo/bug_trap_1000.sqlite --out out/bug_trap_report
  navstack montecarlo SPEC --dask local --workers 4
      a Dask LocalCluster (127.0.0.1 only, no dashboard) of 4 single-threaded workers
  navstack montecarlo SPEC --dask tcp://10.0.0.5:8786
      join a running scheduler (start its workers with --nthreads 1: OMPL's RNG is per process)

Exit code 0 when every trial is stored and none raised, 1 when some raised, 2 bad input,
130 on Ctrl-C, SIGTERM or SIGHUP.
"""

_REPORT_DESCRIPTION = """\
Write the report of a Monte Carlo results database: report.md and report.html with one
table of every kind/scenario/law/planner side by side (success rate with its Wilson 95%
interval, exit statuses, collisions and avoidance-region violations with the worst clearance
minus r, time to goal, path length, switches, planning time, compute time per tick) and the
figures beside them. Trials run outside the thesis's assumptions (a unicycle disturbance bound
above the stated 0.03, a tenth of the controller's alpha = 0.3) get their own rows, flagged,
never mixed with the others.
"""


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {n}")
    return n


def add_montecarlo_parser(subparsers: Any) -> None:
    """Add the ``montecarlo`` sub-command to ``subparsers`` (from ``add_subparsers()``)."""
    p = subparsers.add_parser(
        "montecarlo",
        help="run a Monte Carlo spec: seeded trials into a SQLite database, resumable",
        description=_MC_DESCRIPTION,
        epilog=_MC_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "spec", type=Path, help="Monte Carlo spec (YAML), e.g. experiments/montecarlo/smoke.yaml"
    )
    p.add_argument(
        "--db",
        type=path_arg,
        default=None,
        metavar="FILE",
        help="results database (default: out/montecarlo/<spec name>.sqlite)",
    )
    p.add_argument(
        "--workers",
        type=_workers,
        default=None,
        metavar="N",
        help="worker processes (default: the number of CPUs; 0: run in this process); more "
        "than the CPUs are cut to their number unless --oversubscribe",
    )
    p.add_argument(
        "--oversubscribe",
        action="store_true",
        help=f"allow --workers above the CPU count (up to {MAX_WORKERS})",
    )
    p.add_argument(
        "--dask",
        default=None,
        metavar="local|tcp://HOST:PORT",
        help="run on Dask: 'local' starts a LocalCluster of --workers processes, "
        "tcp://HOST:PORT joins a running scheduler",
    )
    p.add_argument(
        "--limit", type=_workers, default=None, metavar="N", help="run at most N pending trials"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    p.add_argument(
        "--report",
        type=path_arg,
        default=None,
        metavar="DIR",
        help="write the report of the database to DIR when the batch is done",
    )


def add_report_parser(subparsers: Any) -> None:
    """Add the ``report`` sub-command to ``subparsers``."""
    p = subparsers.add_parser(
        "report",
        help="report of a Monte Carlo database: Markdown/HTML tables and figures",
        description=_REPORT_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("db", type=Path, help="results database written by navstack montecarlo")
    p.add_argument(
        "--out",
        type=path_arg,
        default=None,
        metavar="DIR",
        help="report folder (default: <db folder>/<db name>_report)",
    )
    p.add_argument(
        "--spec",
        default=None,
        metavar="NAME",
        help="only the spec of this name or hash (default: every spec in the database)",
    )
    p.add_argument(
        "--csv", type=path_arg, default=None, metavar="FILE", help="also export the rows as CSV"
    )
    p.add_argument(
        "--parquet",
        type=path_arg,
        default=None,
        metavar="FILE",
        help="also export the rows as Parquet (needs pyarrow)",
    )
    p.add_argument(
        "--arena",
        type=path_arg,
        default=None,
        metavar="FILE",
        help="also write the planner runs as an OMPL benchmark log (for Planner Arena)",
    )
    p.add_argument("--no-figures", action="store_true", help="tables only, no PNGs")


def add_parser(subparsers: Any) -> None:
    """Add both ``montecarlo`` and ``report``."""
    add_montecarlo_parser(subparsers)
    add_report_parser(subparsers)


def run_montecarlo(args: argparse.Namespace) -> int:
    """Run the ``montecarlo`` sub-command; return the exit code (see the module docstring)."""
    from navstack.experiments.backends import (
        StopRequested,
        make_backend,
        resolve_workers,
        stop_on_signals,
    )
    from navstack.experiments.runner import run_spec, worker_ready
    from navstack.experiments.spec import load_spec
    from navstack.experiments.store import ResultStore

    spec = load_spec(args.spec)
    db = args.db or Path("out") / "montecarlo" / f"{spec.name}.sqlite"
    check_file(db, "--db")
    check_folder(args.report, "--report")
    workers, note = resolve_workers(args.workers, oversubscribe=args.oversubscribe)
    ResultStore(db, lock=True).close()  # in use, corrupted, read-only: one line, before workers
    if note:
        print(f"navstack montecarlo: {note}", file=sys.stderr)
    print(
        f"navstack montecarlo: {spec.name} ({spec.source}), hash {spec.spec_hash}: "
        f"{spec.total} trials = {spec.trials} x {len(spec.cells)} combination(s), "
        f"master seed {spec.master_seed}, {spec.batch_size} per task"
    )
    try:
        with stop_on_signals(), make_backend(workers, args.dask, worker_ready) as backend:
            print(f"  back end: {backend.name} ({backend.workers} worker(s)); results: {db}")
            summary = run_spec(
                spec,
                db,
                backend,
                progress=None if args.no_progress else sys.stderr,
                limit=args.limit,
            )
    except StopRequested as stop:  # while the workers started: nothing ran
        print(f"navstack montecarlo: stopped by {stop}; nothing ran", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(
        f"  ran {summary.ran} trial(s) in {summary.wall_time:.1f} s "
        f"({summary.trials_per_minute:.0f} trials/min), {summary.skipped} already stored, "
        f"{summary.errors} error(s)"
    )
    _print_outcome(db, spec.spec_hash)
    if summary.interrupted:
        print(
            "navstack montecarlo: interrupted; run the same command again to resume",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    if args.report is not None:
        from navstack.experiments.report import write_report

        files = write_report(db, args.report)
        print(f"  wrote the report ({len(files)} files) to {args.report}/")
    return EXIT_ERRORS if summary.errors else 0


def outcome_line(g: GroupStats) -> str:
    """One group's line after a batch: trials, success, violations and the worst clearance,
    or that no trial ran (every one raised) instead of counts over none."""
    from navstack.experiments.report import success_text

    if g.ran == 0:
        return f"{g.label}: {g.n} trial(s), no trials ran ({g.errors} raised)"
    return (
        f"{g.label}: {g.n} trial(s), success {success_text(g)}, "
        f"{g.violations} violation(s), worst clearance - r = {g.worst_clearance_minus_r:+.4f} m"
    )


def _print_outcome(db: Path, spec_hash: str) -> None:
    """One line per group (success rate, violations) and the safety claim."""
    from navstack.experiments.report import claim_text, load_rows, summarize
    from navstack.experiments.store import open_existing

    with open_existing(db) as store:
        rows, _ = load_rows(store, spec_hash)
    groups = summarize(rows)
    for g in groups:
        print(f"  {outcome_line(g)}")
    print(f"  {claim_text(groups)}")


def run_report(args: argparse.Namespace) -> int:
    """Run the ``report`` sub-command; return 0."""
    from navstack.experiments.report import export_rows, write_report
    from navstack.experiments.store import open_existing

    out = args.out or args.db.parent / f"{args.db.stem}_report"
    check_folder(out, "--out")
    open_existing(args.db).close()  # a missing, corrupted or foreign database: one line, now
    files = write_report(args.db, out, spec=args.spec, figures=not args.no_figures)
    print(f"navstack report: wrote {len(files)} files to {out}/ ({out / 'report.md'})")
    for line in export_rows(args.db, spec=args.spec, csv=args.csv, parquet=args.parquet):
        print(f"  {line}")
    if args.arena is not None:
        from navstack.experiments.arena import write_arena_log

        n = write_arena_log(args.db, args.arena, spec=args.spec)
        print(
            f"  wrote {n} planner run(s) to {args.arena} "
            f"(convert: python -m ompl.ompl_benchmark_statistics {args.arena} -d arena.db)"
        )
    return 0


def run(args: argparse.Namespace) -> int:
    """Dispatch on ``args.verb`` (``montecarlo`` or ``report``)."""
    return run_montecarlo(args) if args.verb == "montecarlo" else run_report(args)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m navstack.experiments montecarlo|report ...``."""
    parser = argparse.ArgumentParser(prog="python -m navstack.experiments")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    add_parser(sub)
    args = parser.parse_args(argv)
    try:
        check_args(args)
        return run(args)
    except NavstackError as err:
        print(f"navstack: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("navstack: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
