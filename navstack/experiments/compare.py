"""The avoidance-layer comparison report: one row per scenario and layer, from a results database.

``python -m navstack.experiments.compare DB --out DIR`` reads every spec stored in ``DB`` (the
comparison study writes several specs, one per robot and obstacle set, into one database);
with ``--run SPEC...`` it first runs (or resumes) those specs into ``DB`` (``--workers N``,
``--limit N`` per spec), so the whole study and its report are one command. It
groups the trials by spec, scenario, planner, avoidance layer and whether they ran within the
kind's assumptions, and writes ``DIR/report.md``, ``DIR/table.csv`` and the figures
``success.png`` and ``clearance.png`` (:mod:`navstack.viz.compare`).

Columns (:data:`HEADER`): the spec (one scenario can appear in several, e.g. with random
obstacles added); trials stored / planned per cell; success rate (status
``reached_goal``) with its Wilson 95 % interval over the trials that did not raise; collisions;
avoidance-region violations (status ``avoidance_violation`` or ``collision``, or min clearance
less r below -1 mm) and the worst and median min clearance less r; time to goal (successful
trials); path length against the planned path (driven / planned: the plan's length with a
planner, the straight start-goal distance without one; successful trials); the fraction of
ticks in which the layer intervened (ζ = 1: the shared controller in avoidance, the others
changing the tracking command); compute time per tick (the trial's wall time over its ticks,
on the machine that ran it). Numbers are medians with the interquartile range.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navstack.errors import NavstackError
from navstack.experiments.report import load_rows
from navstack.experiments.stats import (
    NO_TRIALS,
    VIOLATION_TOLERANCE,
    LayerStats,
    wilson_interval,
)
from navstack.experiments.store import open_existing
from navstack.robots.registry import robot_for_trial_kind

F64 = NDArray[np.float64]

HEADER = (
    "robot",
    "spec",
    "scenario",
    "layer",
    "planner",
    "trials",
    "success (Wilson 95 %)",
    "collisions",
    "violations",
    "worst clearance − r (m)",
    "median clearance − r (m)",
    "time to goal (s)",
    "path / planned",
    "intervened (% of ticks)",
    "compute per tick (µs)",
    "exit statuses",
)


def _num(value: object) -> float:
    if value is None:
        return math.nan
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def _finite(values: Sequence[float]) -> F64:
    a = np.asarray(values, dtype=float)
    return np.asarray(a[np.isfinite(a)], dtype=np.float64)


def _straight_distances(specs: Sequence[Mapping[str, Any]]) -> dict[tuple[str, int], float]:
    """(spec hash, cell) -> straight start-goal distance of the cell's map, m."""
    out: dict[tuple[str, int], float] = {}
    for s in specs:
        doc = json.loads(s["document"]) if isinstance(s["document"], str) else s["document"]
        for i, cell in enumerate(doc.get("cells", [])):
            try:
                m = cell[4]["map"]
                out[(str(s["spec_hash"]), i)] = math.dist(m["start"], m["goal"])
            except (KeyError, IndexError, TypeError, ValueError):
                continue
    return out


def _path_ratio(row: Mapping[str, Any], straight: Mapping[tuple[str, int], float]) -> float:
    driven = _num(row.get("path_length"))
    planned = _num(row.get("plan_length"))
    if not (math.isfinite(planned) and planned > 0):
        start, goal = _params(row).get("start"), _params(row).get("goal")
        if isinstance(start, list) and isinstance(goal, list):
            planned = math.dist(start, goal)
        else:
            planned = straight.get((str(row.get("spec_hash")), int(row.get("cell") or 0)), math.nan)
    return driven / planned if planned > 0 else math.nan


def _params(row: Mapping[str, Any]) -> dict[str, Any]:
    raw = row.get("params")
    if isinstance(raw, str):
        try:
            out = json.loads(raw)
        except ValueError:
            return {}
        return out if isinstance(out, dict) else {}
    return {}


def _layer(row: Mapping[str, Any]) -> str:
    layer = row.get("param_layer") or _params(row).get("layer")
    return str(layer) if layer else "shared"


def _is_violation(row: Mapping[str, Any]) -> bool:
    if row["status"] in ("avoidance_violation", "collision"):
        return True
    return _num(row.get("min_clearance_minus_r")) < -VIOLATION_TOLERANCE


def compare(
    rows: Sequence[Mapping[str, Any]], specs: Sequence[Mapping[str, Any]]
) -> list[LayerStats]:
    """Group trial rows by spec, scenario, planner, layer and assumptions; compute each group.

    Groups come in the order of the specs, then of first appearance (the layers of a scenario
    stay together), the groups outside the assumptions after the others.
    """
    planned: dict[str, int] = {}
    for s in specs:
        doc = json.loads(s["document"]) if isinstance(s["document"], str) else s["document"]
        planned[str(s["spec_hash"])] = int(doc.get("trials", 0))
    straight = _straight_distances(specs)
    groups: dict[tuple[str, str, str, str, str, str, bool], list[Mapping[str, Any]]] = {}
    for r in rows:
        within = r.get("within_assumptions")
        key = (
            str(r["spec_hash"]),
            str(r["spec_name"]),
            str(r["kind"]),
            str(r["scenario"]),
            str(r["planner"]),
            _layer(r),
            within is None or bool(within),
        )
        groups.setdefault(key, []).append(r)
    order = {str(s["spec_hash"]): i for i, s in enumerate(specs)}
    keys = sorted(groups, key=lambda k: (not k[6], order.get(k[0], 0)))
    out = []
    for key in keys:
        spec_hash, name, kind, scenario, planner, layer, within = key
        members = groups[key]
        statuses = Counter(str(r["status"]) for r in members)
        ran = [r for r in members if r["status"] != "error"]
        ok = [r for r in ran if r["status"] == "reached_goal"]
        lo, hi = wilson_interval(len(ok), len(ran))
        samples = {
            "clearance": _finite([_num(r.get("min_clearance_minus_r")) for r in ran]),
            "time_to_goal": _finite([_num(r.get("time_to_goal")) for r in ok]),
            "path_ratio": _finite([_path_ratio(r, straight) for r in ok]),
            "intervened": _finite([_num(r.get("fraction_unsafe")) for r in ran]),
            "compute_per_tick": _finite([_num(r.get("compute_time_per_tick")) for r in ran]),
        }
        out.append(
            LayerStats(
                robot=robot_for_trial_kind(kind).name,
                spec=name,
                scenario=scenario,
                layer=layer,
                planner=planner,
                within=within,
                planned=planned.get(spec_hash, 0),
                n=len(members),
                errors=statuses.get("error", 0),
                successes=len(ok),
                success_low=lo,
                success_high=hi,
                collisions=statuses.get("collision", 0),
                violations=sum(1 for r in ran if _is_violation(r)),
                statuses=dict(sorted(statuses.items())),
                samples=samples,
            )
        )
    return out


def _median_iqr(a: F64, scale: float = 1.0, digits: int = 1) -> str:
    if a.size == 0:
        return "–"
    q1, med, q3 = (float(x) * scale for x in np.percentile(a, [25, 50, 75]))
    return f"{med:.{digits}f} [{q1:.{digits}f}, {q3:.{digits}f}]"


def success_text(g: LayerStats) -> str:
    """``97.3 % [96.1, 98.1]``: success rate and its Wilson 95 % interval, percent."""
    if g.ran == 0:
        return "–"
    return f"{100 * g.success_rate:.1f} % [{100 * g.success_low:.1f}, {100 * g.success_high:.1f}]"


def table_row(g: LayerStats) -> list[str]:
    """One row of the comparison table (columns :data:`HEADER`)."""
    s = g.samples
    worst = f"{float(s['clearance'].min()):+.4f}" if s["clearance"].size else "–"
    median = f"{float(np.median(s['clearance'])):+.3f}" if s["clearance"].size else "–"
    scenario = g.scenario if g.within else f"{g.scenario} ⚠ outside the assumptions"
    return [
        g.robot,
        g.spec,
        scenario,
        g.layer,
        g.planner,
        f"{g.n} / {g.planned}",
        success_text(g),
        str(g.collisions) if g.ran else NO_TRIALS,
        str(g.violations) if g.ran else NO_TRIALS,
        worst,
        median,
        _median_iqr(s["time_to_goal"]),
        _median_iqr(s["path_ratio"], digits=3),
        _median_iqr(s["intervened"], scale=100.0),
        _median_iqr(s["compute_per_tick"], scale=1e6, digits=0),
        ", ".join(f"{k} {v}" for k, v in g.statuses.items()),
    ]


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
    return lines


def markdown(groups: Sequence[LayerStats], specs: Sequence[Mapping[str, Any]], db_name: str) -> str:
    """The report as Markdown."""
    lines = [
        "# Avoidance layers compared",
        "",
        f"From `{db_name}`. Every layer runs the same trials (scenario, plan, sequencer, sensor,"
        " robot, disturbance and seeds): trial i of one layer differs from trial i of another"
        " only in the layer. Columns are described in `navstack/experiments/compare.py`;"
        " numbers are medians [interquartile range]; compute per tick is wall time on the"
        " machine that ran the study (2 cores shared with other work), so compare layers"
        " within this table only.",
        "",
        "## Specs",
        "",
    ]
    spec_rows = []
    for s in specs:
        spec_rows.append(
            [
                str(s["name"]),
                str(s["spec_hash"]),
                str(s["kind"]),
                f"{s.get('stored', '?')} / {s['total']}",
                str(s.get("description", "")),
            ]
        )
    lines += _md_table(("spec", "hash", "kind", "stored / total", "description"), spec_rows)
    for robot in ("unicycle", "quad"):
        mine = [g for g in groups if g.robot == robot]
        if not mine:
            continue
        lines += ["", f"## {robot}", ""]
        lines += _md_table(HEADER[1:], [table_row(g)[1:] for g in mine])
    lines += [
        "",
        "## Figures",
        "",
        "![success rate per scenario and layer](success.png)",
        "",
        "![minimum clearance less r per scenario and layer](clearance.png)",
        "",
    ]
    return "\n".join(lines)


def write_comparison(db: str | Path, out: str | Path, *, figures: bool = True) -> list[Path]:
    """Write ``report.md``, ``table.csv`` and (``figures``) the PNGs of a results database.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    with open_existing(db) as store:
        rows, specs = load_rows(store)
    groups = compare(rows, specs)
    if not groups:
        raise NavstackError(f"{db}: no trials stored")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    p = out / "report.md"
    p.write_text(markdown(groups, specs, Path(db).name), encoding="utf-8")
    written.append(p)
    p = out / "table.csv"
    with p.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(HEADER)
        w.writerows(table_row(g) for g in groups)
    written.append(p)
    if figures:
        from navstack.viz import compare as cviz

        for name, fig in (
            ("success.png", cviz.success_by_layer(groups)),
            ("clearance.png", cviz.clearance_by_layer(groups)),
        ):
            p = out / name
            fig.savefig(p, dpi=100)
            written.append(p)
    return written


def _run(path: str, db: str, workers: int | None, limit: int | None) -> None:
    """Run (or resume) one spec into ``db``; one line of what it did."""
    from navstack.experiments.backends import make_backend
    from navstack.experiments.runner import run_spec, worker_ready
    from navstack.experiments.spec import load_spec

    spec = load_spec(path)
    with make_backend(workers, None, worker_ready) as backend:
        summary = run_spec(spec, db, backend, limit=limit)
    print(f"{spec.name}: ran {summary.ran}, {summary.skipped} already stored of {spec.total}")


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m navstack.experiments.compare DB --out DIR [--run SPEC...] [--no-figures]``."""
    parser = argparse.ArgumentParser(
        prog="python -m navstack.experiments.compare",
        description="Write the avoidance-layer comparison report of a results database.",
    )
    parser.add_argument("db", help="results database (SQLite)")
    parser.add_argument("--out", required=True, help="report folder")
    parser.add_argument("--no-figures", action="store_true", help="skip the PNGs")
    parser.add_argument(
        "--run", nargs="+", metavar="SPEC", help="run (or resume) these specs into DB first"
    )
    parser.add_argument("--workers", type=int, default=None, help="worker processes for --run")
    parser.add_argument("--limit", type=int, default=None, help="at most N trials per spec")
    args = parser.parse_args(argv)
    try:
        for path in args.run or ():
            _run(path, args.db, args.workers, args.limit)
        files = write_comparison(args.db, args.out, figures=not args.no_figures)
    except NavstackError as err:
        print(f"compare: {err}", file=sys.stderr)
        return 2
    print(f"wrote {len(files)} files to {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
