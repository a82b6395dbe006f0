"""The fault-injection table of a Monte Carlo report: per fault and size, how the claim fares.

Trials whose realised parameters carry ``faults`` (a spec with a ``faults:`` parameter, see
:mod:`navstack.experiments.fault_params`) are grouped by spec, scenario, law, planner and
fault label; :func:`summarize_faults` gives each group's trials, violations with the Wilson
95 % interval of the violation rate, collisions, the worst min clearance minus r and the
success rate. :func:`fault_table` lays them out for :class:`~navstack.experiments.report.
Report`; :func:`navstack.viz.faults.fault_figure` draws violation rate and worst clearance
against the fault size, one panel per fault.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

from navstack.experiments.stats import (
    NO_TRIALS,
    FaultStats,
    is_violation,
    row_clearance,
    wilson_interval,
)
from navstack.robots.unicycle.laws import LAWS as UNICYCLE_LAWS
from navstack.sim.faults import CONTROLLER_ALPHA, FAULT_NAMES, THESIS_DISTURBANCE_BOUND

__all__ = [
    "FAULT_HEADER",
    "FaultStats",
    "fault_table",
    "row_faults",
    "size_text",
    "summarize_faults",
]


def row_faults(row: Mapping[str, Any]) -> dict[str, float] | None:
    """The realised faults of a stored trial row (``{}``: unfaulted), or ``None`` when its
    spec had no ``faults:`` parameter."""
    params = row.get("params")
    if isinstance(params, str):
        try:
            params = json.loads(params)
        except ValueError:
            return None
    if not isinstance(params, Mapping) or "faults" not in params:
        return None
    f = params["faults"]
    return {str(k): float(v) for k, v in f.items()} if isinstance(f, Mapping) else None


def _name_size(faults: Mapping[str, float]) -> tuple[str, float]:
    names = [n for n in FAULT_NAMES if n in faults and n != "dropout_rate"]
    if not names:
        return ("none", 0.0) if "dropout_rate" not in faults else ("dropout_rate", 0.0)
    return "+".join(names), float(faults[names[0]])


def _violation(row: Mapping[str, Any]) -> bool:
    return is_violation(row)


def summarize_faults(rows: Sequence[Mapping[str, Any]]) -> list[FaultStats]:
    """Group the rows that carry faults (see the module docstring); ``[]`` if none does.

    Ordered by spec, scenario, law, planner, then ``none`` first and the faults in
    :data:`~navstack.sim.faults.FAULT_NAMES` order, each by size.
    """
    groups: dict[tuple[str, str, str, str, str], list[Mapping[str, Any]]] = {}
    sizes: dict[str, tuple[str, float]] = {}
    for r in rows:
        f = row_faults(r)
        if f is None:
            continue
        label = ",".join(f"{k}={v:g}" for k, v in f.items()) if f else "none"
        sizes[label] = _name_size(f)
        key = (str(r["spec_name"]), str(r["scenario"]), str(r["law"]), str(r["planner"]), label)
        groups.setdefault(key, []).append(r)
    order = {n: i for i, n in enumerate(("none", *FAULT_NAMES))}
    out = []
    for key, members in groups.items():
        spec, scenario, law, planner, label = key
        fault, size = sizes[label]
        ran = [m for m in members if m["status"] != "error"]
        bad = [m for m in ran if _violation(m)]
        ok = [m for m in ran if m["status"] == "reached_goal"]
        vals = [c for m in ran if (c := row_clearance(m)) is not None]
        v_lo, v_hi = wilson_interval(len(bad), len(ran))
        s_lo, s_hi = wilson_interval(len(ok), len(ran))
        out.append(
            FaultStats(
                spec=spec,
                scenario=scenario,
                law=law,
                planner=planner,
                fault=fault,
                size=size,
                label=label,
                n=len(ran),
                errors=len(members) - len(ran),
                violations=len(bad),
                violation_low=v_lo,
                violation_high=v_hi,
                collisions=sum(1 for m in ran if m["status"] == "collision"),
                worst_clearance_minus_r=min(vals) if vals else math.nan,
                successes=len(ok),
                success_low=s_lo,
                success_high=s_hi,
            )
        )
    return sorted(
        out,
        key=lambda s: (
            s.spec,
            s.scenario,
            s.law,
            s.planner,
            order.get(s.fault.split("+")[0], len(order)),
            s.fault,
            s.size,
            s.label,
        ),
    )


FAULT_HEADER = (
    "combination",
    "fault",
    "size",
    "trials",
    "violations",
    "violation rate (Wilson 95 %)",
    "collisions",
    "worst min clearance − r (m)",
    "success (Wilson 95 %)",
)


def _pct(x: float, lo: float, hi: float) -> str:
    if not math.isfinite(x):
        return "–"
    return f"{100 * x:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def size_text(fault: str, size: float, law: str) -> str:
    """A fault size for the table; a unicycle disturbance also in m/s and as a multiple of the
    controller's α: ``10 (0.3 m/s, 1 α)``.

    The unicycle's disturbance fault scales the thesis's realised bound δ̄ = 0.03 m/s, rad/s
    (:data:`~navstack.sim.faults.THESIS_DISTURBANCE_BOUND`), a tenth of the α = 0.3 its laws
    are designed for; a quad-rotor's scales the preset's α_i, the disturbance bound itself.
    """
    if fault == "none":
        return "–"
    first = fault.split("+")[0]
    if first == "disturbance" and law in UNICYCLE_LAWS:
        metres = size * THESIS_DISTURBANCE_BOUND
        return f"{size:g} ({metres:.3g} m/s, {metres / CONTROLLER_ALPHA:.3g} α)"
    return f"{size:g}"


def fault_table(stats: Sequence[FaultStats]) -> tuple[tuple[str, ...], list[list[str]]]:
    """``(header, rows)`` of the fault table (columns :data:`FAULT_HEADER`)."""
    rows = []
    for s in stats:
        worst = s.worst_clearance_minus_r
        rows.append(
            [
                f"{s.scenario} / {s.law} / {s.planner}",
                s.fault if s.label in ("none", f"{s.fault}={s.size:g}") else s.label,
                size_text(s.fault, s.size, s.law),
                str(s.n) + (f" (+{s.errors} errors)" if s.errors else ""),
                str(s.violations) if s.n else NO_TRIALS,
                _pct(s.violation_rate, s.violation_low, s.violation_high),
                str(s.collisions) if s.n else NO_TRIALS,
                "–" if not math.isfinite(worst) else f"{worst:+.4f}",
                _pct(s.success_rate, s.success_low, s.success_high),
            ]
        )
    return FAULT_HEADER, rows
