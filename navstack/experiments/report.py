"""The report of a Monte Carlo results database: numbers first, then Markdown, HTML, figures.

:func:`summarize` groups the trials by spec, kind, scenario, law, planner and whether they ran
within the thesis's assumptions (trials outside them, e.g. a disturbance bound above δ̄, are
never mixed with the others) and returns a :class:`GroupStats` per group: success rate with
its Wilson 95% interval, exit-status counts, collisions and avoidance-region violations with
the worst clearance minus r and the seeds of every violating trial, and the samples of time
to goal, path length, switches, planning time and compute time per tick. :func:`build_report`
turns those into a :class:`Report` (blocks of headings, text, tables and figures) that
:meth:`Report.markdown` and :meth:`Report.html` render; :func:`write_report` writes
``report.md``, ``report.html`` and the PNGs (drawn in :mod:`navstack.viz.montecarlo`).
"""

from __future__ import annotations

import html
import json
import math
import re
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navstack.errors import NavstackError
from navstack.experiments.stats import (
    NO_TRIALS,
    GroupStats,
    is_violation,
    row_clearance,
    wilson_interval,
)
from navstack.experiments.store import ResultStore, export_csv, export_parquet, open_existing


def _floats(rows: Iterable[Mapping[str, Any]], key: str) -> NDArray[np.float64]:
    vals = [r.get(key) for r in rows]
    return np.array([float(v) for v in vals if v is not None and math.isfinite(float(v))])


_is_violation = is_violation


def group_key(
    row: Mapping[str, Any], ambiguous: frozenset[str] = frozenset()
) -> tuple[str, str, str, str, str, bool]:
    """The group a trial row belongs to; the spec is ``name@hash`` (8 digits) for the names in
    ``ambiguous`` (one name, several spec hashes in one database). A trial whose avoidance
    layer is not the shared controller is grouped under ``law [layer]``."""
    within = row.get("within_assumptions")
    law = str(row["law"])
    layer = row.get("param_layer")
    if layer and layer != "shared":
        law = f"{law} [{layer}]"
    name = str(row["spec_name"])
    if name in ambiguous:
        name = f"{name}@{str(row.get('spec_hash', ''))[:8]}"
    return (
        name,
        str(row["kind"]),
        str(row["scenario"]),
        law,
        str(row["planner"]),
        within is None or bool(within),  # errors before sampling: counted with the others
    )


def summarize(rows: Sequence[Mapping[str, Any]]) -> list[GroupStats]:
    """Group trial rows (see :func:`group_key`) and compute each group's numbers.

    Groups come in order of first appearance, the groups outside the assumptions after the
    ones within them. Two specs of one name (edited between runs into one database) are kept
    apart as ``name@hash``.
    """
    hashes: dict[str, set[str]] = {}
    for r in rows:
        hashes.setdefault(str(r["spec_name"]), set()).add(str(r.get("spec_hash", "")))
    ambiguous = frozenset(n for n, h in hashes.items() if len(h) > 1)
    groups: dict[tuple[str, str, str, str, str, bool], list[Mapping[str, Any]]] = {}
    for r in rows:
        groups.setdefault(group_key(r, ambiguous), []).append(r)
    out = [_stats(key, members) for key, members in groups.items()]
    return sorted(out, key=lambda g: not g.within)


def _stats(key: tuple[str, str, str, str, str, bool], rows: list[Mapping[str, Any]]) -> GroupStats:
    spec, kind, scenario, law, planner, within = key
    statuses = Counter(str(r["status"]) for r in rows)
    ran = [r for r in rows if r["status"] != "error"]
    ok = [r for r in ran if r["status"] == "reached_goal"]
    lo, hi = wilson_interval(len(ok), len(ran))
    bad = [r for r in ran if _is_violation(r)]
    with_c = [(c, r) for r in ran if (c := row_clearance(r)) is not None]
    worst_c, worst = min(with_c, key=lambda cr: cr[0], default=(math.nan, None))
    violating = tuple(
        {
            "trial_index": int(r["trial_index"]),
            "status": r["status"],
            "min_clearance_minus_r": r.get("min_clearance_minus_r"),
            "seed_sample": r.get("seed_sample"),
            "seed_sim": r.get("seed_sim"),
            "seed_planner": r.get("seed_planner"),
        }
        for r in bad
    )
    samples = {
        "min_clearance_minus_r": _floats(ran, "min_clearance_minus_r"),
        "time_to_goal": _floats(ok, "time_to_goal"),
        "path_length": _floats(ok, "path_length"),
        "switches": _floats(ran, "switches"),
        "planning_time": _floats(ran, "planning_time"),
        "compute_time_per_tick": _floats(ran, "compute_time_per_tick"),
        "unplanned_met": _floats(ran, "unplanned_met"),
    }
    reasons = tuple(sorted({str(r["assumptions"]) for r in rows if r.get("assumptions")}))
    return GroupStats(
        spec=spec,
        kind=kind,
        scenario=scenario,
        law=law,
        planner=planner,
        within=within,
        reasons=reasons,
        n=len(rows),
        errors=statuses.get("error", 0),
        statuses=dict(sorted(statuses.items())),
        successes=len(ok),
        success_low=lo,
        success_high=hi,
        collisions=statuses.get("collision", 0),
        violations=len(bad),
        worst_clearance_minus_r=worst_c,
        worst_trial=int(worst["trial_index"]) if worst is not None else -1,
        violating=violating,
        samples=samples,
    )


# -- the document --------------------------------------------------------------------------


@dataclass(frozen=True)
class Block:
    """One piece of a report: ``kind`` is ``h1``, ``h2``, ``p``, ``list``, ``table`` or
    ``image``; ``data`` is the text, the items, ``(header, rows)`` or ``(file, caption)``."""

    kind: str
    data: Any


@dataclass
class Report:
    """A report as blocks, rendered to Markdown or HTML."""

    title: str
    blocks: list[Block] = field(default_factory=list)

    def add(self, kind: str, data: Any) -> None:
        """Append a block."""
        self.blocks.append(Block(kind, data))

    def markdown(self) -> str:
        """The report as GitHub-flavoured Markdown."""
        lines = [f"# {self.title}", ""]
        for b in self.blocks:
            if b.kind in ("h1", "h2"):
                lines += [f"{'#' if b.kind == 'h1' else '##'} {b.data}", ""]
            elif b.kind == "p":
                lines += [str(b.data), ""]
            elif b.kind == "list":
                lines += [f"- {item}" for item in b.data] + [""]
            elif b.kind == "table":
                header, rows = b.data
                lines.append("| " + " | ".join(_md_cell(h) for h in header) + " |")
                lines.append("|" + "|".join("---" for _ in header) + "|")
                lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
                lines.append("")
            elif b.kind == "image":
                name, caption = b.data
                lines += [f"![{caption}]({name})", "", f"*{caption}*", ""]
        return "\n".join(lines).rstrip() + "\n"

    def html(self) -> str:
        """The report as a standalone HTML page."""
        e = html.escape
        parts = [
            "<!DOCTYPE html>",
            '<html><head><meta charset="utf-8">',
            f"<title>{e(self.title)}</title>",
            "<style>body{font-family:sans-serif;max-width:80em;margin:auto}"
            "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;"
            "font-size:90%}img{max-width:100%}</style></head><body>",
            f"<h1>{e(self.title)}</h1>",
        ]
        for b in self.blocks:
            if b.kind in ("h1", "h2"):
                parts.append(f"<h2>{e(str(b.data))}</h2>")
            elif b.kind == "p":
                parts.append(f"<p>{e(str(b.data))}</p>")
            elif b.kind == "list":
                parts.append("<ul>" + "".join(f"<li>{e(str(i))}</li>" for i in b.data) + "</ul>")
            elif b.kind == "table":
                header, rows = b.data
                head = "".join(f"<th>{e(str(h))}</th>" for h in header)
                body = "".join(
                    "<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in row) + "</tr>" for row in rows
                )
                parts.append(f"<table><tr>{head}</tr>{body}</table>")
            elif b.kind == "image":
                name, caption = b.data
                parts.append(
                    f'<figure><img src="{e(name)}" alt="{e(caption)}">'
                    f"<figcaption>{e(caption)}</figcaption></figure>"
                )
        parts.append("</body></html>")
        return "\n".join(parts) + "\n"


def _md_cell(value: object) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def _fmt(x: float, digits: int = 3, scale: float = 1.0) -> str:
    if math.isnan(x):
        return "–"
    return "not finite" if math.isinf(x) else f"{x * scale:.{digits}f}"


def _median_iqr(a: NDArray[np.float64], scale: float = 1.0, digits: int = 1) -> str:
    if a.size == 0:
        return "–"
    q1, q2, q3 = np.percentile(a, [25, 50, 75]) * scale
    return f"{q2:.{digits}f} [{q1:.{digits}f}, {q3:.{digits}f}]"


def _pct(fraction: float) -> str:
    """A fraction as a percentage with the digits it needs: one decimal, two significant digits
    below 1 % (a Wilson bound of 0 in 10,000 trials is 0.038 %, not 0.0 %), two decimals
    between 99.9 and 100 %."""
    v = 100.0 * fraction
    if 0.0 < v < 1.0:
        return f"{v:.2g}"
    if 99.9 < v < 100.0:
        return f"{v:.2f}"
    return f"{v:.1f}"


def success_text(g: GroupStats) -> str:
    """``97.3 % [96.1, 98.1]`` (success rate and Wilson 95 % interval, percent)."""
    if g.ran == 0:
        return "–"
    return f"{_pct(g.success_rate)} % [{_pct(g.success_low)}, {_pct(g.success_high)}]"


SUMMARY_HEADER = (
    "spec",
    "kind",
    "scenario",
    "law",
    "planner",
    "assumptions",
    "trials",
    "errors",
    "success (Wilson 95 %)",
    "exit statuses",
    "collisions",
    "violations",
    "worst clearance − r (m)",
    "time to goal (s), median [IQR]",
    "path length (m), median [IQR]",
    "switches, median [IQR]",
    "planning time (ms), median [IQR]",
    "compute per tick (µs), median [IQR]",
)


_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def merge_reasons(reasons: Sequence[str]) -> str:
    """One text for several reasons: those that differ only in their numbers become one, with
    each varying number shown as its range (``disturbance bound 0.031–0.06 > δ̄ = 0.03``); up
    to three such kinds are joined with "or", more are cut to the first and a count."""
    if not reasons:
        return "outside"
    kinds: dict[str, list[str]] = {}
    for r in reasons:
        kinds.setdefault(_NUMBER.sub("#", r), []).append(r)
    if len(kinds) > 3:
        return f"{reasons[0]} (+{len(reasons) - 1} other reason(s))"
    return " or ".join(_merge_numbers(group) for group in kinds.values())


def _merge_numbers(reasons: Sequence[str]) -> str:
    """Reasons of one template, each varying number as its range."""
    numbers = [[float(x) for x in _NUMBER.findall(r)] for r in reasons]
    parts = iter(
        f"{min(col):.3g}" if min(col) == max(col) else f"{min(col):.3g}–{max(col):.3g}"
        for col in zip(*numbers, strict=True)
    )
    return _NUMBER.sub(lambda _: next(parts), reasons[0])


def summary_row(g: GroupStats) -> list[str]:
    """One row of the summary table (columns :data:`SUMMARY_HEADER`)."""
    flag = "within" if g.within else f"⚠ OUTSIDE: {merge_reasons(g.reasons)}"
    s = g.samples
    return [
        g.spec,
        g.kind,
        g.scenario,
        g.law,
        g.planner,
        flag,
        str(g.n),
        str(g.errors),
        success_text(g),
        ", ".join(f"{k} {v}" for k, v in g.statuses.items()),
        str(g.collisions) if g.ran else NO_TRIALS,
        str(g.violations) if g.ran else NO_TRIALS,
        _fmt(g.worst_clearance_minus_r, 5),
        _median_iqr(s["time_to_goal"]),
        _median_iqr(s["path_length"]),
        _median_iqr(s["switches"], digits=0),
        _median_iqr(s["planning_time"], scale=1e3),
        _median_iqr(s["compute_time_per_tick"], scale=1e6),
    ]


ENCOUNTER_HEADER = (
    "group",
    "trials",
    "min",
    "median [IQR]",
    "max",
    "trials meeting 0 / 1 / 2 / ≥ 3",
)
"""Columns of the table of unplanned obstacles met per trial."""


def encounter_row(g: GroupStats) -> list[str]:
    """One row of the encounters table: the distribution of ``unplanned_met`` in ``g``."""
    a = g.samples["unplanned_met"]
    counts = [int(np.sum(a == k)) for k in (0, 1, 2)] + [int(np.sum(a >= 3))]
    return [
        g.label,
        str(a.size),
        f"{a.min():.0f}",
        _median_iqr(a, digits=0),
        f"{a.max():.0f}",
        " / ".join(map(str, counts)),
    ]


def claim_text(groups: Sequence[GroupStats]) -> str:
    """The safety claim as a number: violations among the trials within the assumptions."""
    inside = [g for g in groups if g.within]
    n = sum(g.ran for g in inside)
    v = sum(g.violations for g in inside)
    ran = [g for g in inside if g.ran and not math.isnan(g.worst_clearance_minus_r)]
    worst = min(ran, key=lambda g: g.worst_clearance_minus_r, default=None)
    where = ""
    if worst is not None and worst.worst_trial >= 0:
        who = f"{worst.label}, " if len(inside) > 1 else ""
        where = f" ({who}trial {worst.worst_trial})"
    value = worst.worst_clearance_minus_r if worst is not None else math.nan
    head = "Safety claim (no avoidance-region violation within the thesis's assumptions): "
    if n == 0:
        return head + "no trials within the assumptions, so the claim is not tested here."
    verdict = "holds" if v == 0 else "FAILS"
    low, high = wilson_interval(v, n)
    rate = (
        f"violation rate below {_pct(high)} % (Wilson 95 % upper bound)"
        if v == 0
        else f"violation rate {_pct(v / n)} % [{_pct(low)}, {_pct(high)}]"
    )
    return (
        f"{head}{v} violation(s) in {n} trial(s) ({rate}), worst min clearance − r = "
        f"{_fmt(value, 5)} m{where}: {verdict}."
    )


FIGURES: tuple[tuple[str, str, str, float], ...] = (
    ("time_to_goal", "time_to_goal.png", "Time to goal of the successful trials, s", 1.0),
    ("path_length", "path_length.png", "Driven path length of the successful trials, m", 1.0),
    ("switches", "switches.png", "Tracking → avoidance switches per trial", 1.0),
    ("planning_time", "planning_time.png", "Planning time per trial, ms", 1e3),
    ("compute_time_per_tick", "compute_per_tick.png", "Compute time per control tick, µs", 1e6),
)
"""Box-plot figures: (sample, file, caption, scale)."""


def build_report(
    groups: Sequence[GroupStats],
    specs: Sequence[Mapping[str, Any]],
    *,
    db_name: str,
    figures: bool = True,
    errors: Mapping[str, int] | None = None,
    faults: Sequence[Any] = (),
) -> Report:
    """The report document for ``groups`` (figure blocks name the PNGs :func:`write_report`
    draws); ``faults`` (:class:`~navstack.experiments.fault_report.FaultStats`) adds the
    fault-injection section."""
    rep = Report(f"Monte Carlo report: {', '.join(sorted({s['name'] for s in specs})) or db_name}")
    total = sum(g.n for g in groups)
    rep.add("p", f"Database {db_name}: {total} trial(s) in {len(groups)} group(s).")
    rep.add(
        "table",
        (
            ("spec", "hash", "kind", "stored / total", "description"),
            [
                (
                    s["name"],
                    s["spec_hash"],
                    s["kind"],
                    f"{s.get('stored', '?')} / {s['total']}",
                    s.get("description", ""),
                )
                for s in specs
            ],
        ),
    )
    rep.add("h2", "Safety")
    rep.add("p", claim_text(groups))
    violating = [(g, v) for g in groups for v in g.violating]
    if violating:
        rep.add(
            "table",
            (
                (
                    "group",
                    "trial",
                    "status",
                    "min clearance − r (m)",
                    "seeds (sample, sim, planner)",
                ),
                [
                    (
                        g.label,
                        v["trial_index"],
                        v["status"],
                        _fmt(float(v["min_clearance_minus_r"] or math.nan), 5),
                        f"{v['seed_sample']}, {v['seed_sim']}, {v['seed_planner']}",
                    )
                    for g, v in violating[:50]
                ],
            ),
        )
        if len(violating) > 50:
            rep.add("p", f"... and {len(violating) - 50} more violating trial(s).")
    inside = [g for g in groups if g.within]
    outside = [g for g in groups if not g.within]
    met = [g for g in groups if g.samples.get("unplanned_met", np.zeros(0)).size]
    if met:
        rep.add("h2", "Unplanned obstacles met per trial")
        rep.add(
            "p",
            "An unplanned obstacle is met when the robot centre comes within r + 0.5 m of its "
            "surface; trials with moving obstacles are not counted.",
        )
        rep.add("table", (ENCOUNTER_HEADER, [encounter_row(g) for g in met]))
    rep.add("h2", "Within the thesis's assumptions")
    if inside:
        rep.add("table", (SUMMARY_HEADER, [summary_row(g) for g in inside]))
    else:
        rep.add("p", "No trial ran within the thesis's assumptions.")
    if outside:
        rep.add("h2", "⚠ Outside the thesis's assumptions (not covered by the proof)")
        rep.add(
            "p",
            "These trials break an assumption of the safety claim (e.g. a unicycle "
            "disturbance bound above the thesis's δ̄ = 0.03 m/s, rad/s, a tenth of the "
            "controller's α = 0.3; a quad-rotor one above the preset's α_i); their numbers "
            "are reported apart and do not count toward the claim above.",
        )
        rep.add("table", (SUMMARY_HEADER, [summary_row(g) for g in outside]))
    if faults:
        from navstack.experiments.fault_report import fault_table

        rep.add("h2", "Fault injection: per fault and size")
        rep.add(
            "p",
            "Each fault breaks one assumption of the proof (all such trials are outside the "
            "assumptions above); the unfaulted trials (none) are the baseline. Violation: the "
            "robot entered the avoidance region (collisions included).",
        )
        rep.add("table", fault_table(faults))
        if figures:
            rep.add("image", ("faults.png", "Violation rate and worst clearance − r against size"))
    if errors:
        rep.add("h2", "Errors")
        rep.add("list", [f"{n} x {text}" for text, n in list(errors.items())[:20]])
    if figures and groups:
        rep.add("h2", "Figures")
        rep.add("image", ("success.png", "Success rate with its Wilson 95 % interval"))
        rep.add(
            "image",
            ("min_clearance.png", "Minimum clearance minus r per trial, m (< 0: violation)"),
        )
        for _, name, caption, _ in FIGURES:
            rep.add("image", (name, caption))
    return rep


def load_rows(
    store: ResultStore, spec: str | None = None
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The trial rows and spec records of a database, of one spec (name or hash) if given."""
    specs = store.specs()
    if spec is not None:
        specs = [s for s in specs if spec in (s["name"], s["spec_hash"])]
        if not specs:
            known = ", ".join(sorted({s["name"] for s in store.specs()}))
            raise NavstackError(f"{store.path}: no spec {spec!r}; stored: {known or 'none'}")
    rows: list[dict[str, Any]] = []

    for s in specs:
        got = store.rows(s["spec_hash"])
        s["stored"] = len(got)
        s["description"] = json.loads(s["document"]).get("description", "")
        rows.extend(got)
    return rows, specs


def write_report(
    db: str | Path, out: str | Path, *, spec: str | None = None, figures: bool = True
) -> list[Path]:
    """Write ``report.md``, ``report.html`` and the figures of a results database.

    Parameters
    ----------
    db : Path
        Results database.
    out : Path
        Report folder (created if missing; other files in it are left alone).
    spec : str, optional
        Only the spec of this name or hash.
    figures : bool
        Whether to draw the PNGs.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    with open_existing(db) as store:
        rows, specs = load_rows(store, spec)
    from navstack.experiments.fault_report import summarize_faults

    groups = summarize(rows)
    faults = summarize_faults(rows)
    errors = Counter(str(r["error"]) for r in rows if r["status"] == "error")
    rep = build_report(
        groups,
        specs,
        db_name=Path(db).name,
        figures=figures,
        errors=dict(errors.most_common()),
        faults=faults,
    )
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    if figures and groups:
        from navstack.viz import montecarlo as mcviz

        figs = {
            "success.png": mcviz.success_figure(groups),
            "min_clearance.png": mcviz.clearance_histogram(groups),
        }
        for key, name, caption, scale in FIGURES:
            figs[name] = mcviz.box_figure(groups, key, caption, scale=scale)
        if faults:
            from navstack.viz.faults import fault_figure

            figs["faults.png"] = fault_figure(faults)
        for name, fig in figs.items():
            p = out / name
            fig.savefig(p, dpi=100)
            written.append(p)
    for name, text in (("report.md", rep.markdown()), ("report.html", rep.html())):
        p = out / name
        p.write_text(text, encoding="utf-8")
        written.append(p)
    return written


def export_rows(
    db: str | Path,
    *,
    spec: str | None = None,
    csv: str | Path | None = None,
    parquet: str | Path | None = None,
) -> list[str]:
    """Export the rows to CSV and/or Parquet; return one line per file (or why not)."""
    lines: list[str] = []
    if csv is None and parquet is None:
        return lines
    with open_existing(db) as store:
        rows, _ = load_rows(store, spec)
    if csv is not None:
        n = export_csv(rows, csv)
        lines.append(f"wrote {n} row(s) to {csv}")
    if parquet is not None:
        if export_parquet(rows, parquet):
            lines.append(f"wrote {len(rows)} row(s) to {parquet}")
        else:
            lines.append(f"skipped {parquet}: Parquet export needs pyarrow (pip install pyarrow)")
    return lines
