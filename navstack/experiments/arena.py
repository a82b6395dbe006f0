"""Planner runs of a Monte Carlo database as an OMPL benchmark log, for Planner Arena.

The log follows the format ``ompl::tools::Benchmark::saveResultsToFile`` writes (and
``ompl_benchmark_statistics`` reads): one experiment per spec and scenario, one planner per
planner preset (named ``geometric_<preset>``, its settings as the common properties), one
run per trial that planned. Run properties: OMPL's ``time``, ``solved``, ``approximate
solution``, ``status`` (OMPL's planner status enum: exact, approximate, timeout),
``solution length`` (raw path), ``simplified solution length``, ``simplification time``,
``graph states``, plus the trial's ``seed`` (OMPL's), and what the mission made of the plan:
``mission reached goal``, ``mission time to goal``, ``mission min clearance minus r``.

Convert with ``python -m ompl.ompl_benchmark_statistics LOG -d arena.db`` and open
``arena.db`` in Planner Arena (plannerarena.org or ``ompl.plannerarena``).
"""

from __future__ import annotations

import datetime as _dt
import importlib.metadata
import json
import math
import platform
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from navstack.experiments.report import load_rows
from navstack.experiments.store import open_existing

STATUS_ENUM = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)
"""OMPL's ``ompl::base::PlannerStatus::StatusType`` names, in enum order."""

_STATUS = {"exact": 6, "approximate": 5, "failed": 4}

RUN_PROPERTIES: tuple[tuple[str, str, str], ...] = (
    ("time", "REAL", "planning_time"),
    ("solved", "BOOLEAN", ""),
    ("approximate solution", "BOOLEAN", ""),
    ("status", "ENUM", ""),
    ("solution length", "REAL", "raw_plan_length"),
    ("simplified solution length", "REAL", "plan_length"),
    ("simplification time", "REAL", "simplify_time"),
    ("graph states", "INTEGER", "vertex_count"),
    ("seed", "INTEGER", "seed_planner"),
    ("mission reached goal", "BOOLEAN", "reached_goal"),
    ("mission time to goal", "REAL", "time_to_goal"),
    ("mission min clearance minus r", "REAL", "min_clearance_minus_r"),
)
"""(OMPL property name, type, database column) of every run."""

PLANNER_PROPERTIES = RUN_PROPERTIES[:9]
"""The planner's own run properties (no mission): time, solved, status, lengths, ..."""


def _value(row: Mapping[str, Any], name: str, column: str) -> str:
    status = str(row.get("plan_status"))
    if name == "solved":
        v: Any = int(status in ("exact", "approximate"))
    elif name == "approximate solution":
        v = int(status == "approximate")
    elif name == "status":
        v = _STATUS.get(status, 0)
    else:
        v = row.get(column)
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "nan"
    if isinstance(v, float):
        return f"{v:.9g}"
    return str(int(v)) if isinstance(v, bool | int) else str(v)


def benchmark_log(
    experiment: str,
    properties: Mapping[str, str],
    planners: Mapping[str, tuple[Mapping[str, Any], Sequence[Mapping[str, Any]]]],
    *,
    seed: int,
    time_limit: float,
    setup: str,
    run_properties: Sequence[tuple[str, str, str]] = RUN_PROPERTIES,
) -> str:
    """The text of one experiment in OMPL's benchmark log format.

    Parameters
    ----------
    experiment : str
        Experiment name.
    properties : mapping of str to str
        Experiment properties (stored as ``STRING`` columns of the experiments table).
    planners : mapping
        Planner name -> (its settings, its runs as database rows).
    seed : int
        The experiment's random seed (the spec's master seed).
    time_limit : float
        Time limit per run, s.
    setup : str
        Free text describing the problem (OMPL puts the space information here).
    run_properties : sequence of (name, type, column)
        The per-run properties (default :data:`RUN_PROPERTIES`; a planner comparison without
        a mission leaves out the mission's three).
    """
    ompl_version = _ompl_version()
    total = sum(float(r.get("planning_time") or 0.0) for _, runs in planners.values() for r in runs)
    counts = {len(runs) for _, runs in planners.values()}
    lines = [
        f"OMPL version {ompl_version}",
        f"Experiment {experiment}",
        f"{len(properties)} experiment properties",
        *(f"{k.replace(' ', '_')} STRING = {v}" for k, v in properties.items()),
        f"Running on {platform.node() or 'localhost'}",
        f"Starting at {_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M:%S')}",
        "<<<|",
        *setup.splitlines(),
        "|>>>",
        "<<<|",
        f"{platform.machine()} {platform.processor()}".strip(),
        "|>>>",
        f"{seed} is the random seed",
        f"{time_limit:g} seconds per run",
        "0 MB per run",
    ]
    if len(counts) == 1:
        lines.append(f"{counts.pop()} runs per planner")
    lines += [
        f"{total:.6g} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(STATUS_ENUM),
        f"{len(planners)} planners",
    ]
    for name, (settings, runs) in planners.items():
        lines.append(name)
        lines.append(f"{len(settings)} common properties")
        lines += [f"{k} = {v}" for k, v in settings.items()]
        lines.append(f"{len(run_properties)} properties for each run")
        lines += [f"{n} {t}" for n, t, _ in run_properties]
        lines.append(f"{len(runs)} runs")
        for r in runs:
            lines.append("".join(f"{_value(r, n, c)}; " for n, _, c in run_properties))
        lines.append(".")
    return "\n".join(lines) + "\n"


def _ompl_version() -> str:
    try:
        return importlib.metadata.version("ompl")
    except importlib.metadata.PackageNotFoundError:
        return "0.0.0"


def write_arena_log(db: str | Path, path: str | Path, *, spec: str | None = None) -> int:
    """Write the planner runs of a results database as an OMPL benchmark log.

    Trials without a planner (the controller alone) and errors are left out. The log holds
    one experiment per (spec, scenario); Planner Arena compares the planner presets within
    each. Returns the number of runs written.
    """
    with open_existing(db) as store:
        rows, specs = load_rows(store, spec)
    by_hash = {s["spec_hash"]: s for s in specs}
    experiments: dict[tuple[str, str], list[Mapping[str, Any]]] = {}
    for r in rows:
        if r["status"] != "error" and r.get("plan_status") is not None:
            experiments.setdefault((r["spec_hash"], r["scenario"]), []).append(r)
    parts: list[str] = []
    n = 0
    for (spec_hash, scenario), runs in experiments.items():
        s = by_hash[spec_hash]
        doc = json.loads(s["document"])
        planners: dict[str, tuple[dict[str, Any], list[Mapping[str, Any]]]] = {}
        for run in runs:
            name = f"geometric_{run['planner']}"
            if name not in planners:
                planners[name] = (_settings(run, doc), [])
            planners[name][1].append(run)
        limit = max((float(p[0].get("time_budget", 0.0)) for p in planners.values()), default=0.0)
        parts.append(
            benchmark_log(
                f"{s['name']}_{scenario}",
                {"spec": s["name"], "spec_hash": spec_hash, "scenario": scenario},
                planners,
                seed=int(doc.get("master_seed", 0)),
                time_limit=limit,
                setup=f"navstack Monte Carlo spec {s['name']} ({spec_hash}), scenario "
                f"{scenario}: planning over the static obstacles, robot radius r plus the "
                "preset's margin",
            )
        )
        n += len(runs)
    Path(path).write_text("".join(parts), encoding="utf-8")
    return n


def _settings(row: Mapping[str, Any], doc: Mapping[str, Any]) -> dict[str, Any]:
    """The planner's settings as run: from the fingerprint stored with the spec."""
    out: dict[str, Any] = {"preset": row["planner"]}
    for cell in doc.get("cells", []):
        if len(cell) == 5 and cell[2] == row["planner"] and isinstance(cell[4], dict):
            config = cell[4].get("planner")
            if isinstance(config, dict):
                out.update(config)
                break
    return out
