"""Writing a run's results to an output folder (metrics, per-tick CSV, figures).

Kept apart from the algorithms: simulate() returns results; this module alone writes files.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from navstack.sim.result import SimResult
from navstack.world.spec import MapSpec

METRIC_COLUMNS = (
    "status",
    "reached_goal",
    "time_to_goal",
    "path_length",
    "min_clearance",
    "min_clearance_minus_r",
    "switches",
    "fraction_unsafe",
    "duration",
    "ticks",
)


def _json_ready(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_run(
    out: Path,
    spec: MapSpec,
    results: Mapping[str, SimResult],
    settings: Mapping[str, Any],
    *,
    figures: bool = True,
) -> list[Path]:
    """Write metrics (JSON and CSV), each run's ticks (CSV) and the figures into ``out``.

    Parameters
    ----------
    out : Path
        Output folder; created if missing. Existing files of the same names are replaced,
        nothing else in the folder is touched.
    spec : MapSpec
        The map that was run.
    results : mapping of str to SimResult
        Runs by label (the law name).
    settings : mapping
        What the runs were made with (seed, law, ...), stored beside the metrics.
    figures : bool
        Whether to draw the PNG figures.

    Returns
    -------
    list of Path
        The files written.
    """
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    metrics = {label: res.metrics().to_dict() for label, res in results.items()}
    doc = {
        "map": spec.name,
        "map_file": spec.source,
        "robot_radius": spec.robot_radius,
        "settings": dict(settings),
        "runs": {k: {m: _json_ready(v) for m, v in d.items()} for k, d in metrics.items()},
    }
    p = out / "metrics.json"
    p.write_text(json.dumps(doc, indent=2) + "\n")
    written.append(p)
    p = out / "metrics.csv"
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", *METRIC_COLUMNS])
        for label, d in metrics.items():
            w.writerow([label, *(d[c] for c in METRIC_COLUMNS)])
    written.append(p)
    for label, res in results.items():
        p = out / f"ticks_{label}.csv"
        cols = res.to_columns()
        names = list(cols)
        with p.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(names)
            arrays = [np.asarray(cols[n]) for n in names]
            for k in range(res.ticks):
                w.writerow([a[k] for a in arrays])
        written.append(p)
    if figures:
        written += _write_figures(out, spec, results)
    return written


def _write_figures(out: Path, spec: MapSpec, results: Mapping[str, SimResult]) -> list[Path]:
    from navstack import viz  # plotting only here, at the edge

    figs = {
        "path.png": viz.path_figure(spec, results),
        "velocities.png": viz.velocity_figure(results),
        "lyapunov.png": viz.lyapunov_figure(results),
        "clearance.png": viz.clearance_figure(results),
        "comparison.png": viz.comparison_figure(spec, results),
    }
    written = []
    for name, fig in figs.items():
        p = out / name
        fig.savefig(p, dpi=120)
        written.append(p)
    return written
