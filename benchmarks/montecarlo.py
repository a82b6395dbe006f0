"""Monte Carlo throughput and CPU per trial on 1 and 2 local workers and on Dask, one run.

Runs the same spec (by default the first trials of ``experiments/montecarlo/bug_trap_1000.yaml``,
full Bug Trap missions) into fresh databases on the local process pool with 1 worker and with 2
workers, and on a Dask LocalCluster of 2 single-threaded worker processes, ``--rounds`` times,
interleaved in a rotating order. Every figure is the **median over the rounds** (with the range
across them), never a back end's luckiest round. Per run:

- CPU-seconds per trial: the CPU time of this process and of its worker processes (user +
  system, ``resource.getrusage``: the workers' CPU is counted when they exit, at the back end's
  close) over the trials; everything is in it (the workers' start-up, imports and compile-cache
  loads, task dispatch, result transfer, database writes). The start-up alone (the back end
  opened and closed with no trial, measured in the same round) is reported apart and taken out
  for the net CPU-s per trial. CPU time does not depend on what else the shared machine runs;
- trials per minute (wall time, from the first task sent to the last row stored), which does;
- how busy the workers were with trials (summed per-trial wall time in the workers /
  (workers x wall time)): the engine's own overhead (dispatch, transfer, database writes, idle
  tails) is the rest.

Comparisons, on the medians: scaling efficiency ``rate(2) / (2 rate(1))`` (target >= 90 %) and
``rate(dask) / rate(pool, 2)`` (target >= 0.90), both wall time and so hostage to the machine's
load; and their CPU counterparts, net CPU per trial of 1 worker / of 2 workers (>= 0.90: a
second worker adds no more than 10 % CPU per trial) and of the pool / of Dask (>= 0.90). The
rows of every run are checked to be identical (timing columns aside). Trial 0 is run once in
this process first, so that the numba kernels the trials need are compiled into the on-disk
cache before any measured run (a first run in a fresh clone otherwise compiles them, about
25 CPU-s, inside the first worker).

Usage::

    python benchmarks/montecarlo.py [--trials 60] [--batch-size 10] [--rounds 3]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from navstack.experiments.backends import Backend, DaskBackend, ProcessPoolBackend
from navstack.experiments.runner import make_tasks, run_batch, run_spec, worker_ready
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


def _cpu() -> float:
    """CPU seconds (user + system) of this process and of its waited-for children so far."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _median(values: list[float], fmt: str, scale: float = 1.0) -> str:
    """``median (min-max)`` of ``values`` x ``scale``, each formatted with ``fmt``."""
    lo, med, hi = (scale * v for v in (min(values), statistics.median(values), max(values)))
    return f"{med:{fmt}} ({lo:{fmt}}-{hi:{fmt}})"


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
    got: dict[str, dict[str, list[float]]] = {
        n: {k: [] for k in ("rate", "cpu", "startup_cpu", "net", "startup", "use")} for n in names
    }
    reference: list[dict[str, Any]] | None = None
    print(
        f"spec {spec.name}: {spec.total} trials, {spec.batch_size} per task; "
        f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start"
    )
    c0 = time.process_time()
    (task,) = make_tasks(replace(spec, batch_size=1), [0])
    run_batch(task)  # compiles what the trials need into the on-disk cache the workers load
    print(f"warm-up: trial 0 in this process, {time.process_time() - c0:.1f} CPU-s")
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for name in names[k % 3 :] + names[: k % 3]:  # rotate the order each round
                c0 = _cpu()
                with _make(name):
                    pass
                idle = _cpu() - c0
                db = Path(tmp) / f"{name}-{k}.sqlite"
                c0 = _cpu()
                t0 = time.perf_counter()
                with _make(name) as backend:
                    up = time.perf_counter() - t0
                    summary = run_spec(spec, db, backend)
                cpu = _cpu() - c0
                rate = summary.trials_per_minute
                rows, busy = _rows(db)
                workers = 1 if name == "pool-1" else 2
                use = busy / (workers * summary.wall_time)
                net = (cpu - idle) / summary.ran
                for key, v in (
                    ("rate", rate),
                    ("cpu", cpu / summary.ran),
                    ("startup_cpu", idle),
                    ("net", net),
                    ("startup", up),
                    ("use", use),
                ):
                    got[name][key].append(v)
                print(
                    f"  round {k + 1} {name:>7}: {cpu / summary.ran:.3f} CPU-s per trial "
                    f"({cpu:.1f} CPU-s for {summary.ran}; start-up alone {idle:.1f} CPU-s; "
                    f"net {net:.3f}); {rate:6.1f} trials/min ({summary.wall_time:.1f} s wall, "
                    f"start-up {up:.1f} s; {1000 * busy / summary.ran:.0f} ms wall per trial in "
                    f"the workers, busy {100 * use:.0f} %; load {os.getloadavg()[0]:.2f})"
                )
                if reference is None:
                    reference = rows
                elif rows != reference:
                    raise SystemExit(f"{name}: rows differ from the first run's")
    med = {n: {k: statistics.median(v) for k, v in got[n].items()} for n in names}
    print(f"medians over {args.rounds} interleaved rounds (range across the rounds):")
    for n in names:
        g = got[n]
        print(
            f"  {n:>7}: CPU-s per trial {_median(g['cpu'], '.3f')}, net of start-up "
            f"{_median(g['net'], '.3f')}; start-up {_median(g['startup_cpu'], '.1f')} CPU-s, "
            f"{_median(g['startup'], '.1f')} s wall; {_median(g['rate'], '.1f')} trials/min; "
            f"workers busy {_median(g['use'], '.0f', 100)} %"
        )
    eff = med["pool-2"]["rate"] / (2 * med["pool-1"]["rate"])
    dask_ratio = med["dask-2"]["rate"] / med["pool-2"]["rate"]
    cpu_eff = med["pool-1"]["net"] / med["pool-2"]["net"]
    cpu_dask = med["pool-2"]["net"] / med["dask-2"]["net"]
    print(
        f"scaling efficiency 1 -> 2 workers (median trials/min, wall): {100 * eff:.0f} % "
        f"(target >= 90 %: {_met(eff >= 0.9)}); in CPU, net CPU-s per trial of 1 worker / "
        f"2 workers: {cpu_eff:.2f} (>= 0.90: {_met(cpu_eff >= 0.9)})"
    )
    print(
        f"Dask / process pool, 2 workers (median trials/min, wall): {dask_ratio:.2f} "
        f"(target >= 0.90: {_met(dask_ratio >= 0.9)}); in CPU, pool / Dask net CPU-s per "
        f"trial: {cpu_dask:.2f} (>= 0.90: {_met(cpu_dask >= 0.9)})"
    )
    print("identical rows across every run: yes")


def _met(ok: bool) -> str:
    return "met" if ok else "NOT met"


if __name__ == "__main__":
    main()
