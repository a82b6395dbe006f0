"""Writing runs to an output folder (metrics, per-tick CSV, figures), one layout for every robot.

Kept apart from the algorithms: the loop returns results; this module alone writes files, and
asks the robot kind for its metric columns and its figures.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from navstack.errors import ConfigError
from navstack.mission import MissionResult
from navstack.planning.types import PlanResult
from navstack.robots.base import RobotKind
from navstack.robots.registry import get_robot, robot_for_map
from navstack.sim.loop import RunResult
from navstack.world.spec import MapSpec


def json_ready(value: Any) -> Any:
    """``value``, with NaN and infinities as ``None`` (JSON has no such numbers)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class RecordedRun(Protocol):
    """What the table writers need of a run (any :class:`~navstack.sim.loop.RunResult`)."""

    @property
    def ticks(self) -> int:
        """Number of recorded ticks."""
        ...

    def metrics(self) -> Any:
        """The run's metrics, with ``to_dict()``."""
        ...

    def to_columns(self) -> Mapping[str, Any]:
        """Per-tick columns by name."""
        ...


def write_tables(
    out: Path,
    spec: MapSpec,
    results: Mapping[str, RecordedRun],
    settings: Mapping[str, Any],
    columns: Sequence[str],
) -> list[Path]:
    """``metrics.json``, ``metrics.csv`` (the given metric ``columns``) and ``ticks_<label>.csv``.

    Parameters
    ----------
    out : Path
        Existing output folder.
    spec : MapSpec
        The map that was run.
    results : mapping of str to a recorded run
        Runs by label.
    settings : mapping
        What the runs were made with, stored beside the metrics.
    columns : sequence of str
        Metric names of the CSV, in order.

    Returns
    -------
    list of Path
        The files written.
    """
    metrics = {label: res.metrics().to_dict() for label, res in results.items()}
    doc = {
        "map": spec.name,
        "map_file": spec.source,
        "robot_radius": spec.robot_radius,
        "settings": {k: json_ready(v) for k, v in settings.items()},
        "runs": {k: {m: json_ready(v) for m, v in d.items()} for k, d in metrics.items()},
    }
    written = [out / "metrics.json"]
    written[0].write_text(json.dumps(doc, indent=2, default=str) + "\n")
    p = out / "metrics.csv"
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", *columns])
        for label, d in metrics.items():
            w.writerow([label, *(d[c] for c in columns)])
    written.append(p)
    for label, res in results.items():
        written.append(_write_ticks(out / f"ticks_{label}.csv", res))
    return written


def write_run(
    out: Path,
    spec: MapSpec,
    results: Mapping[str, RunResult],
    settings: Mapping[str, Any],
    *,
    robot: RobotKind | None = None,
    figures: bool = True,
) -> list[Path]:
    """Write runs without a plan into ``out``: ``metrics.json``, ``metrics.csv`` and each run's
    ``ticks_<label>.csv``, then the robot's figures.

    Parameters
    ----------
    out : Path
        Output folder; created if missing. Existing files of the same names are replaced,
        nothing else in the folder is touched.
    spec : MapSpec
        The map that was run.
    results : mapping of str to RunResult
        Runs by label (the law, the plant, the seed).
    settings : mapping
        What the runs were made with (seed, law, ...), stored beside the metrics.
    robot : RobotKind, optional
        The robot that ran (default: the one for the map's dimension).
    figures : bool
        Whether to draw the PNG figures.

    Returns
    -------
    list of Path
        The files written.
    """
    kind = robot or robot_for_map(spec.dim, None, spec.source)
    out.mkdir(parents=True, exist_ok=True)
    written = write_tables(out, spec, results, settings, kind.metric_columns)
    if figures:
        written += _save(out, kind.run_figures(spec, results))
    return written


def _write_json(
    p: Path, spec: MapSpec, settings: Mapping[str, Any], key: str, values: Mapping[str, Any]
) -> Path:
    """``{"map": ..., "settings": ..., key: values}`` as JSON (NaN and inf become null)."""
    doc = {
        "map": spec.name,
        "map_file": spec.source,
        "robot_radius": spec.robot_radius,
        "settings": dict(settings),
        key: {k: json_ready(v) for k, v in values.items()},
    }
    p.write_text(json.dumps(doc, indent=2) + "\n")
    return p


def _write_ticks(p: Path, res: RecordedRun) -> Path:
    cols = res.to_columns()
    names = list(cols)
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        arrays = [np.asarray(cols[n]) for n in names]
        for k in range(res.ticks):
            w.writerow([a[k] for a in arrays])
    return p


def _save(out: Path, figs: Mapping[str, Any]) -> list[Path]:
    written = []
    for name, fig in figs.items():
        p = out / name
        fig.savefig(p, dpi=120, bbox_inches="tight")
        written.append(p)
    return written


def write_plan(
    out: Path, spec: MapSpec, plan: PlanResult, settings: Mapping[str, Any], *, figures: bool = True
) -> list[Path]:
    """Write a plan: ``plan.json`` (summary), ``plan_path.csv`` (waypoints), ``plan.png``.

    Parameters
    ----------
    out : Path
        Output folder; created if missing.
    spec : MapSpec
        The map that was planned on.
    plan : PlanResult
        The plan.
    settings : mapping
        The planner preset and seed, stored beside the summary.
    figures : bool
        Whether to draw ``plan.png`` (2-D maps only).

    Returns
    -------
    list of Path
        The files written.
    """
    out.mkdir(parents=True, exist_ok=True)
    written = [_write_json(out / "plan.json", spec, settings, "plan", plan.to_dict())]
    written.append(_write_path(out / "plan_path.csv", plan))
    if figures:
        kind = robot_for_map(spec.dim, None, spec.source)
        written += _save(out, kind.plan_figures(spec, plan))
    return written


def _write_replans(p: Path, mission: MissionResult) -> Path:
    """One row per replanning attempt: time, reason, outcome, new length, margin, memory."""
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t", "reason", "status", "length", "margin", "remembered"])
        for r in mission.replans:
            w.writerow([r.t, r.reason, r.status, json_ready(r.length), r.margin, r.remembered])
    return p


def _write_path(p: Path, plan: PlanResult) -> Path:
    axes = ("x", "y", "z")[: plan.path.shape[1]]
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["index", *axes])
        for i, row in enumerate(plan.path):
            w.writerow([i, *(float(v) for v in row)])
    return p


def write_mission(
    out: Path,
    spec: MapSpec,
    mission: MissionResult,
    settings: Mapping[str, Any],
    *,
    figures: bool = True,
) -> list[Path]:
    """Write a plan-and-execute run into ``out``, the same layout for every robot.

    Files: ``metrics.json`` (the run's and the plan's metrics, the settings), ``ticks.csv``
    (every tick, with the waypoint index), ``plan_path.csv``, ``replans.csv`` (one row per
    replanning attempt, if any), and the robot's figures (the
    unicycle: ``path.png`` with tree, plan and driven path as thesis Fig 3.5,
    ``components.png`` as Fig 3.6, ``velocities.png``, ``lyapunov.png``, ``clearance.png``;
    the quad-rotor: ``path.png``, ``position.png``, ``motion.png``, ``lyapunov.png``). Files
    of other names in ``out`` are left alone.

    Parameters
    ----------
    out : Path
        Output folder; created if missing.
    spec : MapSpec
        The map.
    mission : MissionResult
        The plan (if any) and the run (if planning succeeded).
    settings : mapping
        What the run was made with, stored beside the metrics.
    figures : bool
        Whether to draw the PNG figures.

    Returns
    -------
    list of Path
        The files written.
    """
    kind = get_robot(mission.robot)
    out.mkdir(parents=True, exist_ok=True)
    metrics = mission.metrics()
    written = [_write_json(out / "metrics.json", spec, settings, "metrics", metrics)]
    sim, plan = mission.sim, mission.plan
    if plan is not None:
        written.append(_write_path(out / "plan_path.csv", plan))
    if sim is not None:
        written.append(_write_ticks(out / "ticks.csv", sim))
    if mission.replans:
        written.append(_write_replans(out / "replans.csv", mission))
    if not figures:
        return written
    replanned = [r.path for r in mission.replans if r.path.shape[0]]
    return written + _save(out, kind.mission_figures(spec, plan, sim, replanned))


def write_animation(
    out: Path, movie: Any, *, name: str = "animation", dpi: int = 80, mp4: bool | None = None
) -> list[Path]:
    """Write a :class:`~navstack.viz.animation.movie.Movie` as ``<name>.gif`` (Pillow: no
    external program) and, when ffmpeg is on the PATH, ``<name>.mp4`` (H.264).

    The map and everything else that does not change is rasterised once; each frame then
    restores that background and draws only the movie's ``animated`` artists (matplotlib's
    blitting), so a frame costs a few milliseconds however detailed the map.

    Parameters
    ----------
    out : Path
        Output folder; created if missing.
    movie : Movie
        The frames to write.
    name : str
        File stem.
    dpi : int
        Resolution of the frames (the figure's size in inches times this, pixels).
    mp4 : bool, optional
        Also write the MP4 (default: when ``ffmpeg`` is found on the PATH).

    Returns
    -------
    list of Path
        The files written.
    """
    import shutil
    import subprocess

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    out.mkdir(parents=True, exist_ok=True)
    fig = movie.figure
    fig.set_dpi(dpi)
    canvas: Any = FigureCanvasAgg(fig)  # matplotlib leaves its Agg canvas untyped
    for a in movie.animated:
        a.set_animated(True)
    movie.update(0)
    canvas.draw()  # the background: every artist but the animated ones
    background = canvas.copy_from_bbox(fig.bbox)
    frames = []
    for i in range(movie.frames):
        movie.update(i)
        canvas.restore_region(background)
        for a in movie.animated:
            fig.draw_artist(a)
        frames.append(
            Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba()).copy()
        )
    gif = out / f"{name}.gif"
    duration = max(round(1000 / movie.fps), 20)
    rgb = [f.convert("RGB") for f in frames]
    rgb[0].save(gif, save_all=True, append_images=rgb[1:], duration=duration, loop=0)
    written = [gif]
    ffmpeg = shutil.which("ffmpeg")
    if mp4 if mp4 is not None else ffmpeg is not None:
        if ffmpeg is None:
            raise ConfigError("an MP4 needs ffmpeg on the PATH")
        w, h = canvas.get_width_height()
        video = out / f"{name}.mp4"
        cmd = [
            ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba",
            "-s", f"{w}x{h}", "-r", str(movie.fps), "-i", "-", "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-c:v", "libx264", str(video),
        ]  # fmt: skip
        subprocess.run(cmd, input=b"".join(f.tobytes() for f in frames), check=True)
        written.append(video)
    return written
