"""The fault-injection figure: violation rate and worst clearance against the fault size.

Built from :class:`~navstack.experiments.fault_report.FaultStats` without pyplot; the caller
saves it. One column per fault (of the first combination that has faults): the top panel is
the violation rate with its Wilson 95 % interval, the bottom one the worst min clearance
minus r (below the red line: inside the avoidance region). The unfaulted trials are the
dashed grey line in every panel. Sizes spanning more than a decade are drawn on a log axis.
Artists carry a ``gid``: ``"rate:<fault>"`` and ``"worst:<fault>"`` for the curves,
``"baseline"`` for the unfaulted lines, ``"zero"`` for the r boundary.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from matplotlib.figure import Figure

from navstack.experiments.stats import FaultStats

UNITS = {
    "dropout": "ticks lost per dropout",
    "latency": "ticks late",
    "noise": "noise bound, × 0.1 r",
    "disturbance": "disturbance bound, × the stated bound",
    "accel": "acceleration, × what the proof needs",
    "period": "control period, × dt",
}
"""The x-axis label of each fault's panels."""


def fault_figure(stats: Sequence[FaultStats]) -> Figure:
    """Violation rate and worst clearance − r against size, one column per fault."""
    if not stats:
        raise ValueError("no fault statistics to draw")
    first = stats[0]
    combo = [
        s
        for s in stats
        if (s.spec, s.scenario, s.law, s.planner)
        == (first.spec, first.scenario, first.law, first.planner)
    ]
    base = next((s for s in combo if s.fault == "none"), None)
    faults: list[str] = []
    for s in combo:
        if s.fault != "none" and s.fault not in faults:
            faults.append(s.fault)
    cols = max(1, len(faults))
    fig = Figure(figsize=(2.6 * cols + 0.6, 5.2), layout="constrained")
    axes = fig.subplots(2, cols, squeeze=False, sharey="row")
    for j, name in enumerate(faults or ["none"]):
        pts = sorted((s for s in combo if s.fault == name), key=lambda s: s.size)
        top, bottom = axes[0][j], axes[1][j]
        xs = [s.size for s in pts]
        rate = [100 * s.violation_rate for s in pts]
        lo = [r - 100 * s.violation_low for r, s in zip(rate, pts, strict=True)]
        hi = [100 * s.violation_high - r for r, s in zip(rate, pts, strict=True)]
        line = top.errorbar(xs, rate, yerr=[lo, hi], marker="o", capsize=3, color="tab:red")
        line.lines[0].set_gid(f"rate:{name}")
        worst = [s.worst_clearance_minus_r for s in pts]
        (w,) = bottom.plot(xs, worst, marker="s", color="tab:blue")
        w.set_gid(f"worst:{name}")
        bottom.axhline(0.0, color="red", linewidth=1.0, gid="zero")
        if base is not None:
            top.axhline(100 * base.violation_rate, color="grey", linestyle="--", gid="baseline")
            if math.isfinite(base.worst_clearance_minus_r):
                bottom.axhline(
                    base.worst_clearance_minus_r, color="grey", linestyle="--", gid="baseline"
                )
        positive = [x for x in xs if x > 0]
        if positive and max(positive) / min(positive) >= 10:
            top.set_xscale("log")
            bottom.set_xscale("log")
        for ax in (top, bottom):  # tick at the sizes the study ran
            ax.set_xticks(xs, [f"{x:g}" for x in xs], fontsize=7)
            ax.minorticks_off()
        top.set_title(f"{name} (n ≈ {round(sum(s.n for s in pts) / max(len(pts), 1))})")
        top.set_ylim(-5, 105)
        bottom.set_xlabel(UNITS.get(name, "size"), fontsize=8)
    axes[0][0].set_ylabel("violation rate, % (Wilson 95 %)")
    axes[1][0].set_ylabel("worst min clearance − r, m")
    fig.suptitle(
        f"{first.scenario} / {first.law} / {first.planner}: faults against size "
        "(dashed: unfaulted)",
        fontsize=10,
    )
    return fig
