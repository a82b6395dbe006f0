"""CPU-seconds per Monte Carlo trial, in process: a 21-trial batch minus a 1-trial batch.

Runs the first trials of a committed spec (by default ``experiments/montecarlo/bug_trap_1000.yaml``)
through the runner's own batch function (:func:`navstack.experiments.runner.run_batch`, what a
worker runs) in this process: a batch of trial 0 alone and a batch of trials 0-20, ``--rounds``
times, interleaved. The CPU time of the 21-trial batch minus the 1-trial batch, over 20, is the
cost of a trial with start-up, imports, compilation and first-call caches taken out. The median
over the rounds is reported, with the spread, and the CPU per tick of the same trials.

Target (issue 15): a Bug Trap trial of the committed spec costs <= 0.12 CPU-s, i.e. 10,000
trials in 10 minutes on 2 cores.

Usage::

    python benchmarks/trial_cpu.py [--spec experiments/montecarlo/bug_trap_1000.yaml] [--rounds 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace
from pathlib import Path

from navstack.experiments.runner import BatchTask, make_tasks, run_batch
from navstack.experiments.spec import MonteCarloSpec, load_spec

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.12
"""CPU-seconds per Bug Trap trial (issue 15)."""


def batch_cpu(spec: MonteCarloSpec, trials: list[int]) -> tuple[float, int]:
    """CPU seconds of one in-process batch of ``trials``, and the ticks they simulated."""
    (task,) = make_tasks_one(spec, trials)
    t0 = time.process_time()
    rows = run_batch(task)
    cpu = time.process_time() - t0
    bad = [r for r in rows if r["status"] == "error"]
    if bad:
        raise SystemExit(f"trial {bad[0]['trial_index']} failed: {bad[0]['error']}")
    ticks = sum(int(r["metrics"].get("ticks", 0)) for r in rows)
    return cpu, ticks


def make_tasks_one(spec: MonteCarloSpec, trials: list[int]) -> list[BatchTask]:
    """The trials as one task (whatever the spec's batch size)."""
    return make_tasks(replace(spec, batch_size=len(trials)), trials)


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--spec", type=Path, default=ROOT / "experiments" / "montecarlo" / "bug_trap_1000.yaml"
    )
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (3)")
    ap.add_argument("--trials", type=int, default=21, help="trials of the long batch (21)")
    args = ap.parse_args()
    spec = load_spec(args.spec)
    first = time.process_time()
    batch_cpu(spec, [0])  # imports, compilation, caches
    print(f"spec {spec.name}: first trial with start-up {time.process_time() - first:.2f} CPU-s")
    per_trial: list[float] = []
    per_tick: list[float] = []
    long = list(range(args.trials))
    for k in range(args.rounds):
        order = ((False, True), (True, False))[k % 2]
        got: dict[bool, tuple[float, int]] = {}
        for is_long in order:
            got[is_long] = batch_cpu(spec, long if is_long else [0])
        (c_long, t_long), (c_one, t_one) = got[True], got[False]
        per_trial.append((c_long - c_one) / (len(long) - 1))
        per_tick.append((c_long - c_one) / max(t_long - t_one, 1))
        print(
            f"  round {k + 1}: {per_trial[-1]:.3f} CPU-s per trial, "
            f"{per_tick[-1] * 1e6:.1f} us per tick ({(t_long - t_one) / (len(long) - 1):.0f} "
            f"ticks per trial)"
        )
    med = statistics.median(per_trial)
    print(
        f"median {med:.3f} CPU-s per trial (range {min(per_trial):.3f}-{max(per_trial):.3f}), "
        f"{statistics.median(per_tick) * 1e6:.1f} us per tick; 10,000 trials on 2 cores: "
        f"{10_000 * med / 2 / 60:.0f} min"
    )
    verdict = "met" if med <= TARGET else "NOT met"
    print(f"target: <= {TARGET} CPU-s per trial: {med:.3f}, {verdict}")


if __name__ == "__main__":
    main()
