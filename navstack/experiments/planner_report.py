"""Files of a planner comparison (``navstack plan MAP --compare ... --out DIR``).

- ``arena.log``: OMPL's benchmark log (:func:`navstack.experiments.arena.benchmark_log`, the
  writer the Monte Carlo runner's ``--arena`` uses): one experiment (the map), one planner per
  preset (``geometric_<preset>``, its settings as common properties), one run per seed;
- ``arena.db``: that log converted by OMPL's own ``ompl_benchmark_statistics``: the SQLite
  database Planner Arena opens (tables ``experiments``, ``plannerConfigs``, ``runs``,
  ``progress``, ``enums``);
- ``table.md`` and ``table.csv``: success (Wilson 95 %), planning time and path length
  (median and interquartile range), vertices, per preset;
- ``comparison.png``: the same as a figure (:func:`navstack.viz.planners.comparison_figure`).
"""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from navstack.errors import NavstackError
from navstack.experiments.arena import PLANNER_PROPERTIES, benchmark_log
from navstack.experiments.planners import PlannerStats
from navstack.planning import PlanResult, load_preset
from navstack.world.spec import MapSpec

TABLE_HEADER = (
    "preset",
    "planner",
    "runs",
    "success (Wilson 95 %)",
    "time median (ms)",
    "time IQR (ms)",
    "length median (m)",
    "length IQR (m)",
    "shortest (m)",
    "vertices (median)",
)


def _ms(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{1000 * x:.1f}"


def _m(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.2f}"


def table_rows(stats: Sequence[PlannerStats]) -> list[list[str]]:
    """The comparison table's rows (strings, in :data:`TABLE_HEADER` order)."""
    rows = []
    for s in stats:
        rows.append(
            [
                s.preset,
                s.algorithm,
                str(s.runs),
                f"{s.solved}/{s.runs} = {100 * s.success:.0f} % "
                f"[{100 * s.success_low:.0f}, {100 * s.success_high:.0f}]",
                _ms(s.time_median),
                f"{_ms(s.time_q1)}–{_ms(s.time_q3)}",
                _m(s.length_median),
                f"{_m(s.length_q1)}–{_m(s.length_q3)}",
                _m(s.length_min),
                f"{s.vertices_median:g}",
            ]
        )
    return rows


def table_markdown(spec: MapSpec, stats: Sequence[PlannerStats], *, seed: int) -> str:
    """The comparison table as Markdown, headed by the map and the seeds."""
    n = max((s.runs for s in stats), default=0)
    lines = [
        f"# Planner comparison on {spec.name}",
        "",
        f"{n} runs per preset, OMPL seeds {seed}..{seed + n - 1}; time: OMPL's solve of the "
        "plan returned; length: the simplified path of the runs with an exact path; "
        "spread: the interquartile range.",
        "",
        "| " + " | ".join(TABLE_HEADER) + " |",
        "|" + "---|" * len(TABLE_HEADER),
    ]
    lines += ["| " + " | ".join(r) + " |" for r in table_rows(stats)]
    return "\n".join(lines) + "\n"


def _run_row(res: PlanResult) -> dict[str, Any]:
    return {**res.to_dict(), "seed_planner": res.seed}


def write_planner_comparison(
    out: Path,
    spec: MapSpec,
    results: Mapping[str, Sequence[PlanResult]],
    stats: Sequence[PlannerStats],
    *,
    seed: int,
    time_budget: float | None = None,
    figures: bool = True,
) -> list[Path]:
    """Write a planner comparison into ``out`` (created if missing): ``arena.log``,
    ``arena.db``, ``table.md``, ``table.csv`` and ``comparison.png``.

    Parameters
    ----------
    out : Path
        Output folder.
    spec : MapSpec
        The map.
    results : mapping of str to sequence of PlanResult
        The runs by preset.
    stats : sequence of PlannerStats
        Their numbers (:func:`~navstack.experiments.planners.planner_stats`).
    seed : int
        Seed of the first run.
    time_budget : float, optional
        The budget that overrode every preset's, s (stored with the settings).
    figures : bool
        Whether to draw ``comparison.png``.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    NavstackError
        If OMPL's ``ompl_benchmark_statistics`` fails to convert the log.
    """
    out.mkdir(parents=True, exist_ok=True)
    planners: dict[str, tuple[dict[str, Any], list[dict[str, Any]]]] = {}
    for name, runs in results.items():
        cfg = asdict(load_preset(name))
        if time_budget is not None:
            cfg["time_budget"] = time_budget
        settings = {"preset": name, **{k: v for k, v in cfg.items() if k != "description"}}
        planners[f"geometric_{Path(name).stem}"] = (settings, [_run_row(r) for r in runs])
    limit = max((float(s[0].get("time_budget", 0.0)) for s in planners.values()), default=0.0)
    log = out / "arena.log"
    log.write_text(
        benchmark_log(
            spec.name,
            {"map": spec.name, "map_file": spec.source},
            planners,
            seed=seed,
            time_limit=limit,
            setup=f"navstack planner comparison on {spec.name} ({spec.source}): planning over "
            f"the static obstacles, robot radius r = {spec.robot_radius:g} m plus each "
            "preset's margin",
            run_properties=PLANNER_PROPERTIES,
        ),
        encoding="utf-8",
    )
    db = out / "arena.db"
    db.unlink(missing_ok=True)  # the converter appends to an existing database
    proc = subprocess.run(
        [sys.executable, "-m", "ompl.ompl_benchmark_statistics", str(log), "-d", str(db)],
        capture_output=True,
        text=True,
        check=False,
        cwd=out,
    )
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or ["no output"]
        raise NavstackError(f"ompl_benchmark_statistics could not read {log}: {tail[0]}")
    written = [log, db]
    md = out / "table.md"
    md.write_text(table_markdown(spec, stats, seed=seed), encoding="utf-8")
    written.append(md)
    table = out / "table.csv"
    with table.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(asdict(stats[0])) if stats else [])
        for s in stats:
            w.writerow(list(asdict(s).values()))
    written.append(table)
    if figures:
        from navstack.viz.planners import comparison_figure  # plotting only at the edge

        p = out / "comparison.png"
        comparison_figure(spec, results).savefig(p, dpi=120, bbox_inches="tight")
        written.append(p)
    return written
