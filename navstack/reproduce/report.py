"""Writing an experiment's report folder: per-run outputs, a metrics table, the claims.

Layout of ``out/<experiment>/``: ``report.md`` (what was run, the metrics table, each
guarantee as a number with holds/FAILS, each thesis result with its quote and holds / not
reproduced and the reason, the conditions found by the sweep, the figures), ``claims.json``,
``metrics.csv``, ``sweep_<setting>.csv`` and ``.png`` for every setting the spec sweeps, a
``runs.png`` overview for multi-run unicycle experiments, and one sub-folder per run with that
run's own outputs (figures, ticks, metrics).
"""

from __future__ import annotations

import csv
import html
import json
import math
import re
from pathlib import Path
from typing import Any

from navstack.outputs import json_ready
from navstack.reproduce.runner import (
    ClaimResult,
    ConditionResult,
    ExperimentResult,
    RunOutcome,
    SweepResult,
)
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

TABLE_COLUMNS = (
    "status",
    "time_to_goal",
    "path_length",
    "min_clearance_minus_r",
    "switches",
    "fraction_unsafe",
    "plan_status",
    "plan_length",
    "planning_time",
    "tracking_error_rms",
    "tracking_starts_at",
    "settled_at",
    "tracking_error_max_settled",
    "max_tracking_gap",
)
"""Metrics shown in the report table when any run has them (with every metric a claim checks,
and the tick count beside a Lyapunov rise)."""


def slug(label: str) -> str:
    """A folder name for a run label (``"rrt + shared control"`` -> ``"rrt_shared_control"``)."""
    return re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_") or "run"


def _run_map(result: ExperimentResult, run: RunOutcome) -> MapSpec:
    """The map a run flew: the spec's ``map``, else (a quad spec without one) its scenario's."""
    if result.spec.map is not None:
        return load_map(result.spec.map)
    from navstack.robots.quad.scenario import scenario

    return scenario(str(run.settings.get("scenario", result.spec.name)))[0]


def _write_run(
    folder: Path, result: ExperimentResult, run: RunOutcome, figures: bool
) -> list[Path]:
    from navstack.mission import MissionResult

    spec = result.spec
    settings = {"experiment": spec.name, "label": run.label, **run.settings}
    payload = run.result
    if isinstance(payload, MissionResult):
        from navstack.outputs import write_mission

        return write_mission(folder, _run_map(result, run), payload, settings, figures=figures)
    if spec.kind == "teleop":
        from navstack.teleop.command import write_teleop
        from navstack.teleop.keys import load_key_script

        assert spec.map is not None
        script = load_key_script((spec.source.parent / str(run.settings["script"])).resolve())
        return write_teleop(folder, load_map(spec.map), payload, script, settings, figures=figures)
    writer = getattr(payload, "write", None)
    if callable(writer):
        files: list[Path] = writer(folder, settings, figures=figures)
        return files
    raise TypeError(f"no writer for the result of run {run.label!r}")


def _overview(out: Path, result: ExperimentResult) -> list[Path]:
    """All runs of one robot on one map in one figure (thesis Fig 3.1 style), when the robot
    draws a ``comparison.png`` of several runs."""
    from navstack.mission import MissionResult
    from navstack.robots.registry import get_robot

    sims: dict[str, Any] = {}
    robots = set()
    for label, run in result.runs.items():
        if not isinstance(run.result, MissionResult) or run.result.sim is None:
            return []
        sims[label] = run.result.sim
        robots.add(run.result.robot)
    if len(sims) < 2 or result.spec.map is None or len(robots) != 1:
        return []
    figs = get_robot(robots.pop()).run_figures(load_map(result.spec.map), sims)
    fig = figs.get("comparison.png")
    if fig is None:
        return []
    p = out / "runs.png"
    fig.savefig(p, dpi=120, bbox_inches="tight")
    return [p]


def write_experiment(out: Path, result: ExperimentResult, *, figures: bool = True) -> list[Path]:
    """Write the report folder of ``result`` into ``out`` (created if missing).

    Returns
    -------
    list of Path
        Every file written. Files of other names already in ``out`` are left alone.
    """
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    run_files: dict[str, list[Path]] = {}
    for label, run in result.runs.items():
        run_files[label] = _write_run(out / slug(label), result, run, figures)
        written += run_files[label]
    if figures:
        written += _overview(out, result)
    claimed = [c.claim.metric for c in (*result.claims, *result.thesis)]
    claimed += [m.replace("_rise_max_", "_rising_ticks_") for m in claimed if "_rise_max_" in m]
    if any(m.startswith("lyapunov_") for m in claimed):  # with V's counts by cause
        claimed += [m for r in result.runs.values() for m in r.metrics if m.startswith("lyapunov_")]
    wanted = list(dict.fromkeys([*TABLE_COLUMNS, *claimed]))
    columns = [c for c in wanted if any(c in r.metrics for r in result.runs.values())]
    p = out / "metrics.csv"
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", *columns])
        for label, run in result.runs.items():
            w.writerow([label, *(run.metrics.get(c, "") for c in columns)])
    written.append(p)
    for sweep in result.sweeps:
        written += _write_sweep(out, result, sweep, figures)
    p = out / "claims.json"
    conditions = {id(c.claim): c for c in result.conditions}
    doc = {
        "experiment": result.spec.name,
        "figure": result.spec.figure,
        "all_hold": result.all_hold,
        "claims": [_claim_doc(c) for c in result.claims],
        "thesis": [_claim_doc(c, conditions.get(id(c.claim))) for c in result.thesis],
    }
    p.write_text(json.dumps(doc, indent=2) + "\n")
    written.append(p)
    p = out / "report.md"
    p.write_text(_markdown(result, columns, run_files, out))
    written.append(p)
    return written


def _claim_doc(c: ClaimResult, condition: ConditionResult | None = None) -> dict[str, Any]:
    """One claim of ``claims.json``."""
    doc: dict[str, Any] = {
        "kind": c.claim.kind,
        "run": c.claim.run,
        "metric": c.claim.metric,
        "op": c.claim.op,
        **({"than": c.claim.than} if c.claim.than else {"value": c.claim.value}),
        "values": {k: json_ready(v) for k, v in c.values.items()},
        "holds": c.holds,
        "outcome": c.verdict,
        "why": c.claim.why,
        "text": c.text(),
    }
    if c.claim.quote:
        doc["quote"] = c.claim.quote
    if c.claim.reason and not c.holds:
        doc["reason"] = c.claim.reason
    if condition is not None:
        doc["condition"] = {
            "setting": condition.setting,
            "threshold": condition.threshold,
            "crossing": condition.crossing,
            "holds_at": dict(zip(map(str, condition.values), condition.holds_at, strict=True)),
            "text": condition.text(),
        }
    return doc


SETTING_UNITS = {"target_speed": "m/s", "disturbance": "m/s, rad/s", "sensor_noise": "m"}
"""Units of the settings a sweep may vary, for the figure's axis."""


def _sweep_stem(sweep: SweepResult) -> str:
    return f"sweep_{slug(sweep.sweep.setting)}"


def _write_sweep(
    out: Path, result: ExperimentResult, sweep: SweepResult, figures: bool
) -> list[Path]:
    """``sweep_<setting>.csv`` (one row per swept value and run) and ``sweep_<setting>.png``
    (the metrics its conditions compare, against the swept value)."""
    mine = [c for c in result.conditions if c.setting == sweep.sweep.setting]
    metrics = list(dict.fromkeys(c.claim.metric for c in mine))
    columns = list(dict.fromkeys([*metrics, "status", "min_clearance_minus_r", "switches"]))
    p = out / f"{_sweep_stem(sweep)}.csv"
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([sweep.sweep.setting, "run", *columns])
        for label, rows in sweep.metrics.items():
            for value, m in zip(sweep.sweep.values, rows, strict=True):
                w.writerow([f"{value:g}", label, *(m.get(c, "") for c in columns)])
    files = [p]
    if figures and metrics:
        from navstack.viz.sweep import sweep_figure

        panels = {m: {label: sweep.series(label, m) for label in sweep.metrics} for m in metrics}
        thresholds = {c.claim.metric: c.crossing or c.threshold for c in mine}
        fig = sweep_figure(
            sweep.sweep.setting,
            sweep.sweep.values,
            panels,
            thresholds,
            unit=SETTING_UNITS.get(sweep.sweep.setting, ""),
        )
        p = out / f"{_sweep_stem(sweep)}.png"
        fig.savefig(p, dpi=120, bbox_inches="tight")
        files.append(p)
    return files


def _sweep_safety(sweep: SweepResult) -> str:
    """How the swept runs ended and their worst clearance, in one sentence."""
    rows = [m for ms in sweep.metrics.values() for m in ms]
    statuses: dict[str, int] = {}
    for m in rows:
        statuses[str(m.get("status"))] = statuses.get(str(m.get("status")), 0) + 1
    ends = ", ".join(f"{n} {k}" for k, n in sorted(statuses.items()))
    margins = [m.get("min_clearance_minus_r", math.nan) for m in rows]
    finite = [float(v) for v in margins if isinstance(v, int | float) and math.isfinite(v)]
    worst = f"; worst min_clearance_minus_r {min(finite):+.4f} m" if finite else ""
    return f"The {len(rows)} swept runs: {ends}{worst}."


def _cell(metric: str, v: Any) -> str:
    """A table cell: signed for clearance margins, 4 significant digits otherwise."""
    if isinstance(v, bool) or not isinstance(v, float):
        return str(v)
    if math.isnan(v):
        return "–"
    return f"{v:+.4f}" if metric == "min_clearance_minus_r" else f"{v:.4g}"


def _markdown(
    result: ExperimentResult, columns: list[str], run_files: dict[str, list[Path]], out: Path
) -> str:
    spec = result.spec
    lines = [
        f"# {spec.title}",
        "",
        f"Thesis figure {spec.figure}. Spec: `{spec.source.name}` (kind `{spec.kind}`"
        + (f", map `{spec.map.name}`" if spec.map else "")
        + f"). Reproduce with `navstack experiment {spec.name}`.",
        "",
    ]
    if spec.notes:
        lines += [spec.notes.strip(), ""]
    held, total = sum(c.holds for c in result.claims), len(result.claims)
    t_held = sum(c.holds for c in result.thesis)
    lines += [f"{summary_line(held, total, t_held, len(result.thesis))}.", ""]
    lines += ["## Guarantees", "", "What the package promises; a false one fails the run.", ""]
    for c in result.claims:
        why = f" ({c.claim.why})" if c.claim.why else ""
        lines.append(f"- {'✅' if c.holds else '❌'} {c.text()}{why}")
    if not result.claims:
        lines.append("- (none)")
    if result.thesis:
        lines += [
            "",
            "## Thesis results",
            "",
            "What the thesis states for this figure, checked on the same runs; a result not "
            "reproduced is reported with the reason and does not fail the run.",
            "",
        ]
        conditions = {id(c.claim): c for c in result.conditions}
        for c in result.thesis:
            mark = "✅" if c.holds else "➖"
            lines.append(f"- {mark} \u201c{c.claim.quote}\u201d: {c.text()}")
            if c.claim.why:
                lines.append(f"  - checked as: {c.claim.why}")
            if c.claim.reason and not c.holds:
                lines.append(f"  - why not: {c.claim.reason}")
            cond = conditions.get(id(c.claim))
            if cond is not None:
                stem = f"sweep_{slug(cond.setting)}"
                lines.append(f"  - condition: {cond.text()} (`{stem}.csv`, `{stem}.png`)")
    lines += ["", "## Runs", "", "| run | " + " | ".join(columns) + " |"]
    lines.append("|---" * (len(columns) + 1) + "|")
    for label, run in result.runs.items():
        cells = [_cell(c, run.metrics.get(c, "")) for c in columns]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "Settings:", ""]
    for label, run in result.runs.items():
        s = ", ".join(f"{k} = {v}" for k, v in run.settings.items()) or "defaults"
        lines.append(f"- {label}: {s}")
    for sweep in result.sweeps:
        sw = sweep.sweep
        lines += [
            "",
            f"## Sweep of {sw.setting}",
            "",
            f"{', '.join(sw.runs)} re-run at {len(sw.values)} values of `{sw.setting}` "
            f"from {sw.values[0]:g} to {sw.values[-1]:g}"
            + (f": {sw.why.strip()}" if sw.why else "")
            + f". Every value's metrics are in `{_sweep_stem(sweep)}.csv`.",
            "",
            _sweep_safety(sweep),
        ]
    lines += ["", "## Figures", ""]
    if (out / "runs.png").exists():
        lines += ["![all runs](runs.png)", ""]
    for sweep in result.sweeps:
        stem = _sweep_stem(sweep)
        if (out / f"{stem}.png").exists():
            lines += [f"![sweep of {sweep.sweep.setting}]({stem}.png)", ""]
    for label, files in run_files.items():
        for f in files:
            if f.suffix == ".png":
                rel = f.relative_to(out).as_posix()
                lines.append(f"![{label}: {f.stem}]({rel})")
    return "\n".join(lines) + "\n"


def claims_tally(results: list[ExperimentResult]) -> tuple[int, int]:
    """(guarantees that hold, guarantees checked) over ``results``."""
    return (
        sum(c.holds for r in results for c in r.claims),
        sum(len(r.claims) for r in results),
    )


def thesis_tally(results: list[ExperimentResult]) -> tuple[int, int]:
    """(thesis results that hold, thesis results checked) over ``results``."""
    return (
        sum(c.holds for r in results for c in r.thesis),
        sum(len(r.thesis) for r in results),
    )


def summary_line(held: int, total: int, thesis_held: int, thesis_total: int) -> str:
    """E.g. ``25/25 guarantees hold; thesis results: 3 hold, 1 not reproduced``."""
    line = f"{held}/{total} guarantees hold"
    if thesis_total:
        line += f"; thesis results: {thesis_held} hold, {thesis_total - thesis_held} not reproduced"
    return line


def write_index(out: Path, results: list[ExperimentResult]) -> list[Path]:
    """Write ``index.md`` and ``index.html`` in ``out``: one line per experiment (figure, title,
    claims that hold of those checked), linking its ``report.md``.

    Returns
    -------
    list of Path
        The two files.
    """
    out.mkdir(parents=True, exist_ok=True)
    summary = summary_line(*claims_tally(results), *thesis_tally(results))
    md = [
        "# Thesis experiments",
        "",
        f"{summary} in {len(results)} experiments.",
        "",
        "| experiment | figure | title | guarantees | thesis results |",
        "|---|---|---|---|---|",
    ]
    rows_html = []
    for r in results:
        s = r.spec
        n_ok = sum(c.holds for c in r.claims)
        mark = "" if r.all_hold else " (FAILED)"
        t_ok = sum(c.holds for c in r.thesis)
        thesis = f"{t_ok} hold, {len(r.thesis) - t_ok} not reproduced" if r.thesis else "–"
        md.append(
            f"| [{s.name}]({s.name}/report.md) | {s.figure} | {s.title} | "
            f"{n_ok}/{len(r.claims)}{mark} | {thesis} |"
        )
        rows_html.append(
            f'<tr><td><a href="{html.escape(s.name)}/report.md">{html.escape(s.name)}</a></td>'
            f"<td>{html.escape(s.figure)}</td><td>{html.escape(s.title)}</td>"
            f"<td>{n_ok}/{len(r.claims)}{html.escape(mark)}</td><td>{html.escape(thesis)}</td></tr>"
        )
    p_md = out / "index.md"
    p_md.write_text("\n".join(md) + "\n")
    page = (
        '<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>Thesis experiments</title>'
        "</head><body>\n<h1>Thesis experiments</h1>\n"
        f"<p>{html.escape(summary)} in {len(results)} experiments.</p>\n"
        "<table><tr><th>experiment</th><th>figure</th><th>title</th><th>guarantees</th>"
        "<th>thesis results</th></tr>\n" + "\n".join(rows_html) + "\n</table>\n</body></html>\n"
    )
    p_html = out / "index.html"
    p_html.write_text(page)
    return [p_md, p_html]
