"""Monte Carlo throughput: trials per minute on 1 and 2 local workers and on Dask, one run.

Runs the same spec (by default the first trials of ``experiments/montecarlo/bug_trap_1000.yaml``,
full Bug Trap missions) into fresh databases on

- the local process pool with 1 worker and with 2 workers: scaling efficiency
  ``rate(2) / (2 rate(1))`` (target: >= 90 %);
- a Dask LocalCluster of 2 single-threaded worker processes: ``rate(dask) / rate(pool, 2)``
  (target: within 10 %, i.e. >= 0.90);

each ``--rounds`` times, interleaved in a rotating order, keeping each back end's best round
(the machine may be shared: the load average is printed). Since other load on the machine
slows the trials themselves, each run also reports how busy its workers were with trials
(summed per-trial compute time / (workers x wall time)): the engine's own overhead (task
dispatch, result transfer, database writes, idle tails) is what is left. Rates count trials
from the first task sent to the last row stored; the back end's start-up (processes started
and the stack imported) is reported apart. The rows of every run are checked to be identical
(timing columns aside).

Usage::

    python benchmarks/montecarlo.py [--trials 60] [--batch-size 10] [--rounds 3]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from navstack.experiments.backends import Backend, DaskBackend, ProcessPoolBackend
from navstack.experiments.runner import run_spec, worker_ready
from navstack.experiments.spec import MonteCarloSpec, parse_spec
from navstack.experiments.store import TIMING_COLUMNS, ResultStore
from navstack.yamlsafe import load_yaml

ROOT = Path(__file__).resolve().parents[1]


def _spec(path: Path, trials: int, batch: int) -> MonteCarloSpec:
    doc = load_yaml(path.read_text(encoding="utf-8"))
    assert isinstance(doc, dict), path
    doc["trials"], doc["batch_size"] = trials, batch
    return parse_spec(doc, str(path), path.parent)


def _rows(db: Path) -> tuple[list[dict[str, Any]], float]:
    """The rows without their timing columns, and the summed compute time of the trials, s."""
    with ResultStore(db) as store:
        rows = store.rows()
    busy = sum(float(r["compute_time"] or 0.0) for r in rows)
    drop = TIMING_COLUMNS | {"metrics"}
    return [{k: v for k, v in r.items() if k not in drop} for r in rows], busy


def _make(name: str) -> Backend:
    if name == "pool-1":
        return ProcessPoolBackend(1, worker_ready)
    if name == "pool-2":
        return ProcessPoolBackend(2, worker_ready)
    return DaskBackend("local", 2)


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--spec", type=Path, default=ROOT / "experiments" / "montecarlo" / "bug_trap_1000.yaml"
    )
    ap.add_argument("--trials", type=int, default=60, help="trials per combination (60)")
    ap.add_argument("--batch-size", type=int, default=10, help="trials per task (10)")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (3)")
    args = ap.parse_args()
    spec = _spec(args.spec, args.trials, args.batch_size)
    names = ("pool-1", "pool-2", "dask-2")
    best: dict[str, float] = dict.fromkeys(names, 0.0)
    startup: dict[str, float] = dict.fromkeys(names, 0.0)
    utilisation: dict[str, float] = dict.fromkeys(names, 0.0)
    reference: list[dict[str, Any]] | None = None
    print(
        f"spec {spec.name}: {spec.total} trials, {spec.batch_size} per task; "
        f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start"
    )
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for name in names[k % 3 :] + names[: k % 3]:  # rotate the order each round
                db = Path(tmp) / f"{name}-{k}.sqlite"
                t0 = time.perf_counter()
                with _make(name) as backend:
                    up = time.perf_counter() - t0
                    summary = run_spec(spec, db, backend)
                rate = summary.trials_per_minute
                rows, busy = _rows(db)
                workers = 1 if name == "pool-1" else 2
                use = busy / (workers * summary.wall_time)
                print(
                    f"  round {k + 1} {name:>7}: {rate:6.1f} trials/min "
                    f"({summary.ran} in {summary.wall_time:.1f} s, start-up {up:.1f} s; "
                    f"{1000 * busy / summary.ran:.0f} ms per trial in the workers, "
                    f"workers busy {100 * use:.0f} % of the wall time; "
                    f"load {os.getloadavg()[0]:.2f})"
                )
                if rate > best[name]:
                    best[name], startup[name], utilisation[name] = rate, up, use
                if reference is None:
                    reference = rows
                elif rows != reference:
                    raise SystemExit(f"{name}: rows differ from the first run's")
    eff = best["pool-2"] / (2 * best["pool-1"])
    dask_ratio = best["dask-2"] / best["pool-2"]
    print(
        f"best trials/min: 1 worker {best['pool-1']:.1f}, 2 workers {best['pool-2']:.1f}, ", end=""
    )
    print(f"Dask LocalCluster (2 workers) {best['dask-2']:.1f}")
    print(f"scaling efficiency 1 -> 2 workers: {100 * eff:.0f} % (target >= 90 %)")
    print(f"Dask / process pool (2 workers): {dask_ratio:.2f} (target >= 0.90)")
    print(f"start-up: pool-1 {startup['pool-1']:.1f} s, pool-2 {startup['pool-2']:.1f} s, ", end="")
    print(f"dask-2 {startup['dask-2']:.1f} s; identical rows across every run: yes")
    shares = ", ".join(f"{n} {100 * u:.0f} %" for n, u in utilisation.items())
    print(
        f"workers busy with trials (engine overhead = the rest; independent of how fast "
        f"the shared CPUs are): {shares}"
    )


if __name__ == "__main__":
    main()
