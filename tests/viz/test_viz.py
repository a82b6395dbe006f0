"""Tests of the figures in navstack.viz: what is drawn, not only that drawing runs."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TypeVar

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
import shapely
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Patch
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import NDArray

from navstack.errors import ConfigError
from navstack.robots.unicycle.figures import (
    clearance_figure,
    comparison_figure,
    lyapunov_figure,
    outcome_text,
    path_figure,
    velocity_figure,
)
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.viz import draw_map
from navstack.world import Box, Circle, MapSpec, Polygon, Sphere

matplotlib.use("Agg")

LAWS = ("saturation", "sensor_noise")

A = TypeVar("A", bound=Artist)


def _spec() -> MapSpec:
    """A short 2-D run (goal 7 m away) that passes the rock with a couple of switches."""
    return MapSpec(
        name="viz",
        dim=2,
        bounds_low=(-2.0, -2.0),
        bounds_high=(7.0, 7.0),
        robot_radius=0.5,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(5.0, 5.0),
        obstacles=(
            Circle(id="rock", center=(3.0, 2.0), radius=0.5),
            Polygon(id="wall", vertices=((-1.0, 3.0), (0.5, 3.0), (0.0, 5.0))),
        ),
        unplanned=(Box(id="crate", center=(4.5, 1.0), size=(0.6, 0.6), yaw=0.3),),
    )


@pytest.fixture(scope="module")
def spec() -> MapSpec:
    return _spec()


@pytest.fixture(scope="module")
def results(spec: MapSpec) -> dict[str, SimResult]:
    out = {
        law: run_unicycle(spec, RunSpec(law=law, seed=0, sim=SimConfig(duration=20.0)))
        for law in LAWS
    }
    # The figures are only tested meaningfully if the runs switched at least once.
    assert all(r.unsafe_intervals() for r in out.values())
    return out


@pytest.fixture(scope="module")
def single(results: dict[str, SimResult]) -> dict[str, SimResult]:
    return {"saturation": results["saturation"]}


@pytest.fixture
def ax() -> Iterator[Axes]:
    fig = Figure()
    yield fig.add_subplot()


def _by_gid(artists: Iterable[A], gid: str) -> list[A]:
    return [a for a in artists if a.get_gid() == gid]


def _gid_prefix(artists: Iterable[A], prefix: str) -> list[A]:
    return [a for a in artists if (a.get_gid() or "").startswith(prefix)]


def _xy(line: Line2D) -> NDArray[np.float64]:
    """A line's data as an (n, 2) float array."""
    return np.asarray(line.get_xydata(), dtype=np.float64)


def _span_x(patch: Patch) -> tuple[float, float]:
    """Data x-extent of an ``axvspan`` patch (a Rectangle or a Polygon, by version)."""
    xy = patch.get_patch_transform().transform(patch.get_path().vertices)
    return float(np.min(xy[:, 0])), float(np.max(xy[:, 0]))


def _polygon_area(xy: NDArray[np.float64]) -> float:
    return float(shapely.Polygon(xy).area)


# --- draw_map -------------------------------------------------------------------------------


def test_draw_map_one_patch_and_one_region_per_obstacle(ax: Axes, spec: MapSpec) -> None:
    draw_map(ax, spec)
    ids = [o.id for o in spec.all_obstacles]
    assert len(ax.patches) == 2 * len(ids)
    assert sorted(str(p.get_gid()) for p in _gid_prefix(ax.patches, "obstacle:")) == sorted(
        f"obstacle:{i}" for i in ids
    )
    assert sorted(str(p.get_gid()) for p in _gid_prefix(ax.patches, "region:")) == sorted(
        f"region:{i}" for i in ids
    )


def test_draw_map_colours_static_black_unplanned_red(ax: Axes, spec: MapSpec) -> None:
    draw_map(ax, spec)
    for obstacle in spec.obstacles:
        (body,) = _by_gid(ax.patches, f"obstacle:{obstacle.id}")
        assert isinstance(body, Patch)
        assert body.get_fill()
        assert to_rgb(body.get_facecolor()) == to_rgb("black")
    (crate,) = _by_gid(ax.patches, "obstacle:crate")
    assert isinstance(crate, Patch)
    assert to_rgb(crate.get_facecolor()) == to_rgb("red")


def test_draw_map_regions_are_dashed_light_outlines_in_obstacle_colour(
    ax: Axes, spec: MapSpec
) -> None:
    draw_map(ax, spec)
    for obstacle, colour in [(o, "black") for o in spec.obstacles] + [
        (o, "red") for o in spec.unplanned
    ]:
        (ring,) = _by_gid(ax.patches, f"region:{obstacle.id}")
        assert isinstance(ring, Patch)
        assert not ring.get_fill()
        assert ring.get_linestyle() == "--"
        assert to_rgb(ring.get_edgecolor()) == to_rgb(colour)
        alpha = ring.get_alpha()
        assert alpha is not None and 0.0 < alpha < 1.0


def test_draw_map_region_geometry_is_obstacle_dilated_by_r(ax: Axes, spec: MapSpec) -> None:
    draw_map(ax, spec)
    r = spec.robot_radius
    (rock_ring,) = _by_gid(ax.patches, "region:rock")
    (rock_body,) = _by_gid(ax.patches, "obstacle:rock")
    assert isinstance(rock_ring, CirclePatch) and isinstance(rock_body, CirclePatch)
    assert rock_body.get_radius() == pytest.approx(0.5)
    assert rock_ring.get_radius() == pytest.approx(0.5 + r)
    assert rock_ring.get_center() == pytest.approx((3.0, 2.0))

    (crate_body,) = _by_gid(ax.patches, "obstacle:crate")
    assert isinstance(crate_body, PolygonPatch)
    crate = spec.unplanned[0]
    assert isinstance(crate, Box)
    np.testing.assert_allclose(crate_body.get_xy()[:4], crate.corners_2d())

    wall = spec.obstacles[1]
    assert isinstance(wall, Polygon)
    for name, base in (("wall", np.asarray(wall.vertices)), ("crate", crate.corners_2d())):
        (ring,) = _by_gid(ax.patches, f"region:{name}")
        assert isinstance(ring, PolygonPatch)
        expected = shapely.Polygon(base).buffer(r)
        assert _polygon_area(ring.get_xy()) == pytest.approx(expected.area, rel=1e-6)
        # every outline vertex is exactly r from the obstacle
        poly = shapely.Polygon(base)
        d = [poly.exterior.distance(shapely.Point(p)) for p in ring.get_xy()]
        np.testing.assert_allclose(d, r, atol=1e-9)


def test_draw_map_markers_limits_aspect_labels(ax: Axes, spec: MapSpec) -> None:
    draw_map(ax, spec)
    (start,) = _by_gid(ax.lines, "start")
    (goal,) = _by_gid(ax.lines, "goal")
    assert isinstance(start, Line2D) and isinstance(goal, Line2D)
    np.testing.assert_allclose(_xy(start), [spec.start])
    np.testing.assert_allclose(_xy(goal), [spec.goal])
    assert to_rgb(start.get_color()) == to_rgb("green")
    assert to_rgb(goal.get_color()) == to_rgb("magenta")
    assert ax.get_xlim() == pytest.approx((spec.bounds_low[0], spec.bounds_high[0]))
    assert ax.get_ylim() == pytest.approx((spec.bounds_low[1], spec.bounds_high[1]))
    assert ax.get_aspect() == 1.0
    assert ax.get_xlabel() == "x (m)"
    assert ax.get_ylabel() == "y (m)"


def test_draw_map_without_regions(ax: Axes, spec: MapSpec) -> None:
    draw_map(ax, spec, show_regions=False)
    assert len(ax.patches) == len(spec.all_obstacles)
    assert not _gid_prefix(ax.patches, "region:")


def test_draw_map_rejects_3d(ax: Axes) -> None:
    spec3 = MapSpec(
        name="cube",
        dim=3,
        bounds_low=(0.0, 0.0, 0.0),
        bounds_high=(5.0, 5.0, 5.0),
        robot_radius=0.3,
        start=(0.0, 0.0, 1.0),
        start_heading=0.0,
        goal=(4.0, 4.0, 1.0),
        obstacles=(Sphere(id="ball", center=(2.0, 2.0, 1.0), radius=0.5),),
    )
    with pytest.raises(ConfigError, match="2-D"):
        draw_map(ax, spec3)
    with pytest.raises(ConfigError, match="2-D"):
        path_figure(spec3, {"x": _fake_result()})


# --- path_figure ----------------------------------------------------------------------------


def test_path_figure_single_run_line_is_the_result_path(
    spec: MapSpec, single: dict[str, SimResult]
) -> None:
    fig = path_figure(spec, single)
    (ax,) = fig.axes
    res = single["saturation"]
    (path,) = _by_gid(ax.lines, "path:saturation")
    assert isinstance(path, Line2D)
    np.testing.assert_array_equal(path.get_xdata(), res.state[:, 0])
    np.testing.assert_array_equal(path.get_ydata(), res.state[:, 1])
    assert to_rgb(path.get_color()) == to_rgb("tab:blue")
    assert ax.get_aspect() == 1.0
    # the map is underneath: one patch per obstacle plus its region
    assert len(ax.patches) == 2 * len(spec.all_obstacles)
    (final,) = _by_gid(ax.lines, "final:saturation")
    assert isinstance(final, Line2D)
    np.testing.assert_allclose(_xy(final), [res.state[-1, :2]])


def test_path_figure_overdraws_exactly_the_avoidance_ticks(
    spec: MapSpec, single: dict[str, SimResult]
) -> None:
    fig = path_figure(spec, single)
    res = single["saturation"]
    (avoid,) = _by_gid(fig.axes[0].lines, "avoidance:saturation")
    assert isinstance(avoid, Line2D)
    x = np.asarray(avoid.get_xdata(), dtype=float)
    drawn = ~np.isnan(x)
    on = res.zeta.astype(bool)
    after = np.zeros_like(on)
    after[1:] = on[:-1]
    assert np.all(drawn[on]), "every ζ = 1 tick is overdrawn"
    np.testing.assert_array_equal(drawn, on | after)  # plus the tick where it switched back
    np.testing.assert_array_equal(x[drawn], res.state[drawn, 0])
    assert to_rgb(avoid.get_color()) != to_rgb("tab:blue")


def test_path_figure_several_runs_distinct_colours_and_legend(
    spec: MapSpec, results: dict[str, SimResult]
) -> None:
    fig = path_figure(spec, results)
    ax = fig.axes[0]
    paths = [ax_line for ax_line in ax.lines if (ax_line.get_gid() or "").startswith("path:")]
    assert [p.get_gid() for p in paths] == [f"path:{law}" for law in LAWS]
    assert len({to_rgb(p.get_color()) for p in paths}) == len(LAWS)
    for law, p in zip(LAWS, paths, strict=True):
        np.testing.assert_array_equal(_xy(p), results[law].state[:, :2])
    legend = ax.get_legend()
    assert legend is not None
    texts = [t.get_text() for t in legend.get_texts()]
    for law in LAWS:
        assert f"{law}: {outcome_text(results[law])}" in texts


# --- time-series figures --------------------------------------------------------------------


def test_velocity_figure_layout_data_shading_titles(results: dict[str, SimResult]) -> None:
    fig = velocity_figure(results)
    axes = np.asarray(fig.axes).reshape(2, len(LAWS))
    for j, law in enumerate(LAWS):
        res = results[law]
        intervals = res.unsafe_intervals()
        for i, (gid, column) in enumerate((("nu", 0), ("omega", 1))):
            ax = axes[i, j]
            spans = _by_gid(ax.patches, "unsafe")
            assert len(spans) == len(intervals)
            extents = sorted(_span_x(s) for s in spans if isinstance(s, Patch))
            np.testing.assert_allclose(extents, intervals)
            (line,) = _by_gid(ax.lines, gid)
            assert isinstance(line, Line2D)
            np.testing.assert_array_equal(line.get_xdata(), res.t)
            np.testing.assert_array_equal(line.get_ydata(), res.command[:, column])
        title = axes[0, j].get_title()
        assert law in title
        assert outcome_text(res) in title
        assert "reached goal at t = " in title
    assert axes[0, 0].get_ylabel() == "ν (m/s)"
    assert axes[1, 0].get_ylabel() == "ω (rad/s)"
    assert axes[1, 0].get_xlabel() == "t (s)"


def test_lyapunov_figure_data_log_axis_and_shading(results: dict[str, SimResult]) -> None:
    fig = lyapunov_figure(results)
    assert len(fig.axes) == len(LAWS)
    for ax, law in zip(fig.axes, LAWS, strict=True):
        res = results[law]
        (line,) = _by_gid(ax.lines, "V")
        assert isinstance(line, Line2D)
        np.testing.assert_array_equal(line.get_ydata(), res.lyapunov)
        assert len(_by_gid(ax.patches, "unsafe")) == len(res.unsafe_intervals())
        assert ax.get_yscale() == ("log" if np.all(res.lyapunov > 0) else "linear")
        assert law in ax.get_title()


def test_lyapunov_figure_linear_axis_when_v_touches_zero(
    results: dict[str, SimResult],
) -> None:
    res = results["saturation"]
    zeroed = dataclasses.replace(res, lyapunov=np.where(res.t > 5.0, 0.0, res.lyapunov))
    fig = lyapunov_figure({"a": res, "b": zeroed})
    assert [ax.get_yscale() for ax in fig.axes] == ["linear", "linear"]


def test_clearance_figure_margin_boundary_minimum(results: dict[str, SimResult]) -> None:
    fig = clearance_figure(results)
    for ax, law in zip(fig.axes, LAWS, strict=True):
        res = results[law]
        margin = res.clearance - res.r
        (line,) = _by_gid(ax.lines, "clearance")
        assert isinstance(line, Line2D)
        np.testing.assert_allclose(np.asarray(line.get_ydata(), dtype=float), margin)
        (boundary,) = _by_gid(ax.lines, "boundary")
        assert isinstance(boundary, Line2D)
        np.testing.assert_array_equal(np.asarray(boundary.get_ydata(), dtype=float), [0.0, 0.0])
        (low,) = _by_gid(ax.lines, "min")
        assert isinstance(low, Line2D)
        k = int(np.argmin(margin))
        np.testing.assert_allclose(_xy(low), [[res.t[k], margin[k]]])
        notes = [t.get_text() for t in ax.texts]
        assert any(f"{margin[k]:+.3f} m" in n for n in notes)
        assert math.isclose(res.metrics().min_clearance_minus_r, margin[k])
        assert len(_by_gid(ax.patches, "unsafe")) == len(res.unsafe_intervals())


def test_clearance_figure_without_obstacles_has_no_minimum() -> None:
    empty = dataclasses.replace(_spec(), obstacles=(), unplanned=())
    res = run_unicycle(empty, RunSpec(sim=SimConfig(duration=3.0)))
    assert not np.any(np.isfinite(res.clearance))
    fig = clearance_figure({"free": res})
    ax = fig.axes[0]
    assert not _by_gid(ax.lines, "min")
    assert not ax.texts
    assert not _by_gid(ax.patches, "unsafe")


def test_comparison_figure_layout(spec: MapSpec, results: dict[str, SimResult]) -> None:
    fig = comparison_figure(spec, results)
    n = len(LAWS)
    assert len(fig.axes) == 4 * n
    maps = [a for a in fig.axes if a.get_xlabel() == "x (m)"]
    assert len(maps) == n
    assert all(a.get_aspect() == 1.0 for a in maps)
    for ax_map, law in zip(maps, LAWS, strict=True):
        assert ax_map.get_title() == law
        (path,) = _by_gid(ax_map.lines, f"path:{law}")
        assert isinstance(path, Line2D)
        np.testing.assert_array_equal(_xy(path), results[law].state[:, :2])
    series = [a for a in fig.axes if a not in maps]
    assert len(series) == 3 * n
    for ax in series:
        (line,) = [ln for ln in ax.lines if ln.get_gid() in ("nu", "omega", "V")]
        law = LAWS[0] if np.array_equal(line.get_xdata(), results[LAWS[0]].t) else LAWS[1]
        assert len(_by_gid(ax.patches, "unsafe")) == len(results[law].unsafe_intervals())
    bottom = [a.get_xlabel() for a in series if a.get_xlabel()]
    for law in LAWS:
        ttg = f"time to goal: {results[law].metrics().time_to_goal:.1f} s"
        assert any(ttg in label for label in bottom)


# --- shared behaviour -----------------------------------------------------------------------


def _fake_result(status: ExitStatus = ExitStatus.TIMEOUT, reached: bool = False) -> SimResult:
    rec = SimResult.allocate(3, r=0.5, dt=0.5)
    for k in range(3):
        rec.t[k] = 0.5 * k
    rec.clearance[:] = 2.0
    rec.lyapunov[:] = 1.0
    return rec.finish(3, status, reached_goal=reached)


def test_outcome_text() -> None:
    assert outcome_text(_fake_result(ExitStatus.REACHED_GOAL, True)) == "reached goal at t = 1.0 s"
    assert outcome_text(_fake_result(ExitStatus.STALLED)) == "stalled at t = 1.0 s"
    assert (
        outcome_text(_fake_result(ExitStatus.AVOIDANCE_VIOLATION, True))
        == "avoidance violation, reached goal at t = 1.0 s"
    )


def test_empty_results_rejected(spec: MapSpec) -> None:
    for make in (velocity_figure, lyapunov_figure, clearance_figure):
        with pytest.raises(ConfigError, match="no results"):
            make({})
    for make_map in (path_figure, comparison_figure):
        with pytest.raises(ConfigError, match="no results"):
            make_map(spec, {})


def test_figures_save_as_png_and_leave_pyplot_alone(
    tmp_path: Path, spec: MapSpec, results: dict[str, SimResult]
) -> None:
    before = plt.get_fignums()
    figures = {
        "path": path_figure(spec, results),
        "velocity": velocity_figure(results),
        "lyapunov": lyapunov_figure(results),
        "comparison": comparison_figure(spec, results),
        "clearance": clearance_figure(results),
    }
    assert plt.get_fignums() == before  # built without pyplot: no managed figures
    for name, fig in figures.items():
        assert isinstance(fig, Figure)
        out = tmp_path / f"{name}.png"
        fig.savefig(out, dpi=40)
        assert out.stat().st_size > 1000
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"{n}.png" for n in figures)


def test_core_does_not_import_viz() -> None:
    code = (
        "import sys, navstack, navstack.robots.unicycle.scenario, navstack.sim, navstack.world; "
        "print('navstack.viz' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "False"
