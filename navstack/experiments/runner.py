"""Running a Monte Carlo spec: trials in batches on a back end, rows into the store.

:func:`run_spec` skips the trials the database already holds for the spec's hash (resume),
cuts the rest into tasks of ``batch_size`` trials, maps :func:`run_batch` over them on the
back end and writes each task's rows as it finishes. A trial that raises is stored with
status ``error`` and its error text; the batch goes on. Ctrl-C (``KeyboardInterrupt``), and
SIGTERM or SIGHUP under :func:`~navstack.experiments.backends.stop_on_signals`, stop it: every
finished task is already stored, and the next run picks up the rest. The database is locked
while the batch runs: a second batch on it is refused in one line.
"""

from __future__ import annotations

import os
import socket
import time
import traceback
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from navstack.experiments.backends import Backend
from navstack.experiments.kinds import get_kind
from navstack.experiments.params import Where
from navstack.experiments.progress import Progress
from navstack.experiments.seeding import trial_seeds
from navstack.experiments.spec import Cell, MonteCarloSpec
from navstack.experiments.store import ResultStore


def worker_ready() -> int:
    """A pool worker's warm-up (:class:`~navstack.experiments.backends.ProcessPoolBackend`):
    unpickling it imports this module and the whole stack (OMPL, FCL, the robots); returns the
    worker's process id."""
    return os.getpid()


@dataclass(frozen=True, kw_only=True)
class BatchTask:
    """Trials sent to one worker in one go.

    Attributes
    ----------
    spec_hash, spec_name : str
        The spec's identity.
    master_seed : int
        The spec's master seed.
    items : tuple of (int, Cell, mapping or None)
        Trial index, its combination and its overrides.
    """

    spec_hash: str
    spec_name: str
    master_seed: int
    items: tuple[tuple[int, Cell, Mapping[str, Any] | None], ...]


def _error_text(err: BaseException) -> str:
    last = traceback.extract_tb(err.__traceback__)[-1:] if err.__traceback__ else []
    where = f" (at {Path(last[0].filename).name}:{last[0].lineno})" if last else ""
    message = " ".join(str(err).split()) or type(err).__name__
    return f"{type(err).__name__}: {message}{where}"


def run_trial(
    cell: Cell,
    index: int,
    master_seed: int,
    overrides: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Run trial ``index`` of a combination and return its row (see :mod:`.store`).

    Exceptions (not ``KeyboardInterrupt``) become a row with status ``error``.
    """
    seeds = trial_seeds(master_seed, cell.seed_index(index))  # the layers share seeds
    row: dict[str, Any] = {
        "trial_index": index,
        "cell": cell.index,
        "kind": cell.kind,
        "scenario": cell.scenario,
        "law": cell.law,
        "planner": cell.planner,
        "master_seed": master_seed,
        "seed_sample": seeds.sample,
        "seed_sim": seeds.sim,
        "seed_planner": seeds.planner,
        "params": None,
        "metrics": None,
        "error": None,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
    }
    kind = get_kind(cell.kind)
    t0 = time.perf_counter()
    try:
        params = cell.params
        if overrides:
            params = kind.check({**params, **overrides}, Where(f"overrides of trial {index}"))
        realised = kind.sample(params, cell.context, seeds.sample_rng())
        row["params"] = realised
        reason = kind.assumptions(realised)
        row["assumptions"] = reason
        row["within_assumptions"] = int(not reason)
        t0 = time.perf_counter()
        metrics = kind.run(realised, cell.context, seeds)
        elapsed = time.perf_counter() - t0
    except Exception as err:
        row["status"] = "error"
        row["error"] = _error_text(err)
        row["compute_time"] = time.perf_counter() - t0
        return row
    row["metrics"] = metrics
    row["status"] = str(metrics.get("status", "unknown"))
    row["compute_time"] = elapsed
    ticks = metrics.get("ticks")
    row["compute_time_per_tick"] = elapsed / ticks if isinstance(ticks, int) and ticks > 0 else None
    return row


def run_batch(task: BatchTask) -> list[dict[str, Any]]:
    """Run the trials of one task (the function the back ends map over tasks)."""
    rows = []
    for index, cell, overrides in task.items:
        row = run_trial(cell, index, task.master_seed, overrides)
        row["spec_hash"] = task.spec_hash
        row["spec_name"] = task.spec_name
        rows.append(row)
    return rows


@dataclass(frozen=True, kw_only=True)
class BatchSummary:
    """What one :func:`run_spec` call did.

    Attributes
    ----------
    total : int
        Trials in the spec.
    skipped : int
        Trials already in the database (resumed past).
    ran : int
        Trials run and stored by this call.
    errors : int
        Of those, trials that raised.
    interrupted : bool
        Whether Ctrl-C stopped the batch early.
    wall_time : float
        Seconds from the first task sent to the last row stored.
    backend : str
        The back end's name.
    """

    total: int
    skipped: int
    ran: int
    errors: int
    interrupted: bool
    wall_time: float
    backend: str

    @property
    def trials_per_minute(self) -> float:
        """Trials run per minute of wall time."""
        return 60.0 * self.ran / self.wall_time if self.wall_time > 0 else 0.0


def make_tasks(spec: MonteCarloSpec, pending: list[int]) -> list[BatchTask]:
    """The pending trial indices cut into tasks of ``spec.batch_size`` trials."""
    tasks = []
    for k in range(0, len(pending), spec.batch_size):
        chunk = pending[k : k + spec.batch_size]
        items = tuple((i, spec.cell_of(i), spec.overrides.get(i)) for i in chunk)
        tasks.append(
            BatchTask(
                spec_hash=spec.spec_hash,
                spec_name=spec.name,
                master_seed=spec.master_seed,
                items=items,
            )
        )
    return tasks


def run_spec(
    spec: MonteCarloSpec,
    db: str | Path,
    backend: Backend,
    *,
    progress: TextIO | None = None,
    limit: int | None = None,
) -> BatchSummary:
    """Run the spec's trials not yet in ``db`` on ``backend``.

    Parameters
    ----------
    spec : MonteCarloSpec
        The spec.
    db : Path
        SQLite results file (created if missing).
    backend : Backend
        Where the tasks run (the caller opens and closes it).
    progress : TextIO, optional
        Stream for the progress line (``None``: silent).
    limit : int, optional
        Run at most this many of the pending trials (lowest indices first).

    Returns
    -------
    BatchSummary
        Counts and wall time; ``interrupted`` when Ctrl-C (or SIGTERM / SIGHUP inside
        :func:`~navstack.experiments.backends.stop_on_signals`) stopped it.

    Raises
    ------
    NavstackError
        The database is in use by another batch (it is locked while this one runs),
        corrupted, read-only or not a results database.
    """
    with ResultStore(db, lock=True) as store:
        store.register_spec(
            spec_hash=spec.spec_hash,
            name=spec.name,
            kind=spec.kind,
            source=spec.source,
            document=dict(spec.document),
            total=spec.total,
        )
        done = store.done_indices(spec.spec_hash)
        pending = [i for i in range(spec.total) if i not in done]
        if limit is not None:
            pending = pending[:limit]
        tasks = make_tasks(spec, pending)
        bar = Progress(len(pending), progress)
        ran = errors = 0
        interrupted = False
        t0 = time.perf_counter()
        try:
            for rows in backend.imap_unordered(run_batch, tasks):
                store.write(rows)
                failed = sum(r["status"] == "error" for r in rows)
                ran += len(rows)
                errors += failed
                bar.update(len(rows), failed)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            bar.close()
        wall = time.perf_counter() - t0
    return BatchSummary(
        total=spec.total,
        skipped=len(done),
        ran=ran,
        errors=errors,
        interrupted=interrupted,
        wall_time=wall,
        backend=backend.name,
    )
