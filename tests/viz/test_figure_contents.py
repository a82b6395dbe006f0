"""Figures say what they draw: each defect of the figure review has a test on the artists
(found by gid), for the 2-D plan and run figures and the quad-rotor's 3-D figures."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch
from matplotlib.text import Text

from navstack.cli import main
from navstack.mission import MissionResult, plan_map, run_mission
from navstack.planning import load_preset
from navstack.robots import get_robot
from navstack.robots.quad.figures import quad_path_figure, quad_plan_figure
from navstack.robots.unicycle.figures import clearance_figure, path_figure
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sim.loop import SimConfig
from navstack.viz.map_artist import TRACK_MARK_STEP
from navstack.viz.planning import plan_figure
from navstack.viz.projection import STATIC_3D_COLOR, UNPLANNED_3D_COLOR
from navstack.world import Box, Circle, MapSpec
from navstack.world.mapfile import load_map
from navstack.world.motion import ConstantVelocity

matplotlib.use("Agg")
ROOT = Path(__file__).resolve().parents[2]


def _spec(*, unplanned: bool = True) -> MapSpec:
    return MapSpec(
        name="contents",
        dim=2,
        bounds_low=(-2.0, -2.0),
        bounds_high=(7.0, 7.0),
        robot_radius=0.5,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(5.0, 5.0),
        obstacles=(Circle(id="rock", center=(3.0, 2.0), radius=0.5),),
        unplanned=(Box(id="crate", center=(4.5, 1.0), size=(0.6, 0.6), yaw=0.3),)
        if unplanned
        else (),
        motion={"crate": ConstantVelocity(velocity=(0.0, 0.1))} if unplanned else {},
    )


def _labels(fig: Figure) -> list[str]:
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes if ax.get_legend())]
    return [t.get_text() for leg in legends for t in leg.get_texts()]


def _gid(ax: Axes, gid: str) -> list[object]:
    return [a for a in ax.get_children() if a.get_gid() == gid]


@pytest.fixture(scope="module")
def mission() -> MissionResult:
    m = run_mission(_spec(), RunSpec(seed=0, sim=SimConfig(duration=20.0)), load_preset("rrt"))
    assert m.sim is not None and bool(np.any(m.sim.zeta)), "the run must switch for the legend"
    return m


@pytest.fixture(scope="module")
def quad() -> tuple[MapSpec, MissionResult]:
    spec = load_map("quad_moving")
    kind = get_robot("quad")
    m = run_mission(spec, kind.run_spec(spec, {"seed": 0, "duration": 4.0}), load_preset("rrt"))
    assert m.sim is not None and m.plan is not None
    return spec, m


# --- legends list only what is drawn ---------------------------------------------------------


def test_plan_without_run_has_no_avoidance_or_final_entries() -> None:
    spec = _spec(unplanned=False)
    labels = _labels(plan_figure(spec, plan_map(spec, load_preset("rrt"))))
    assert not any(lb.startswith(("avoidance (ζ", "final position")) for lb in labels)
    assert "unplanned obstacle" not in labels  # the map has none
    assert not any("track" in lb for lb in labels)
    assert {"start", "goal", "static obstacle", "avoidance region"} <= set(labels)


def test_run_with_switches_and_unplanned_lists_them(mission: MissionResult) -> None:
    assert mission.plan is not None and mission.sim is not None
    labels = _labels(plan_figure(_spec(), mission.plan, mission.sim))
    assert {"avoidance (ζ = 1)", "final position", "unplanned obstacle"} <= set(labels)
    assert any(lb.startswith("moving obstacle's track") for lb in labels)


def test_raw_rrt_path_is_in_the_legend_and_styled_apart(mission: MissionResult) -> None:
    plan = mission.plan
    assert plan is not None and plan.simplified
    fig = plan_figure(_spec(), plan)
    ax = fig.axes[0]
    raw = _gid(ax, "plan:raw")[0]
    final = _gid(ax, "plan")[0]
    assert to_rgb(raw.get_color()) != to_rgb(final.get_color())  # type: ignore[attr-defined]
    assert any(lb.startswith("raw rrt path, before simplifying") for lb in _labels(fig))


# --- moving obstacles' tracks --------------------------------------------------------------


def test_moving_track_has_an_arrow_along_the_motion_and_time_marks() -> None:
    spec = _spec()
    fig = path_figure(spec, {"run": run_mission(spec, RunSpec(seed=0), use_planner=False).sim})  # type: ignore[dict-item]
    ax = fig.axes[0]
    (arrow,) = _gid(ax, "track-arrow:crate")
    assert isinstance(arrow, FancyArrowPatch)
    tail, head = arrow._posA_posB
    assert head[1] > tail[1] and head[0] == pytest.approx(tail[0])  # +y, as v = (0, 0.1)
    assert tail[0] == pytest.approx(4.5) and tail[1] > 1.0  # on the track, past the start
    (marks,) = _gid(ax, "track-marks:crate")
    xy = np.asarray(marks.get_xydata())  # type: ignore[attr-defined]
    assert xy[0] == pytest.approx((4.5, 1.0))
    assert np.diff(xy[:, 1]) == pytest.approx(0.1 * TRACK_MARK_STEP)  # one dot per 10 s


# --- time-series titles and the clearance annotation ---------------------------------------


def test_time_series_titles_name_the_map(mission: MissionResult) -> None:
    figs = get_robot("unicycle").mission_figures(_spec(), mission.plan, mission.sim)
    for name in ("velocities.png", "lyapunov.png", "clearance.png"):
        assert figs[name].axes[0].get_title().startswith("contents: plan and execute\n")


def test_clearance_annotation_names_the_obstacle_and_sits_outside_the_axes(
    mission: MissionResult,
) -> None:
    sim = mission.sim
    assert sim is not None
    fig = clearance_figure({"run": sim}, spec=_spec())
    ax = fig.axes[0]
    (note,) = [t for t in ax.texts if t.get_gid() == "min:label"]
    k = int(np.argmin(sim.clearance))
    assert f"min {sim.clearance[k] - sim.r:+.3f} m at t = {sim.t[k]:.1f} s" in note.get_text()
    assert note.get_text().endswith(("to rock", "to crate"))
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    box = Text.get_window_extent(note, renderer)  # the text alone, not its leader line
    area = ax.get_window_extent(renderer)
    assert box.y0 >= area.y1 - 1  # above the plotting area: it hides no data
    assert not box.overlaps(ax.title.get_window_extent(renderer))


# --- the quad-rotor's 3-D figures --------------------------------------------------------------


def test_flight_path_draws_the_plan_with_its_waypoints_and_a_top_down_panel(
    quad: tuple[MapSpec, MissionResult],
) -> None:
    spec, m = quad
    assert m.plan is not None and m.sim is not None
    figs = get_robot("quad").mission_figures(spec, m.plan, m.sim)
    fig = figs["path.png"]
    ax3, top = fig.axes[0], fig.axes[1]
    (plan3,) = _gid(ax3, "plan")
    xs, ys, zs = plan3.get_data_3d()  # type: ignore[attr-defined]
    assert np.column_stack([xs, ys, zs]) == pytest.approx(m.plan.path)
    assert plan3.get_marker() == "o"  # type: ignore[attr-defined]  # waypoints drawn
    assert top.get_title() == "top-down (x, y)"
    (plan_top,) = _gid(top, "plan:top")
    assert np.asarray(plan_top.get_xydata()) == pytest.approx(m.plan.path[:, :2])  # type: ignore[attr-defined]
    (flown,) = [a for a in top.get_lines() if str(a.get_gid()).startswith("path:")]
    assert np.asarray(flown.get_xydata()) == pytest.approx(m.sim.position[:, :2])
    labels = _labels(fig)
    assert "start" in labels and "final position" in labels
    assert any(lb.startswith("plan (exact") for lb in labels)


def test_static_and_unplanned_obstacles_look_different_in_3d(
    quad: tuple[MapSpec, MissionResult],
) -> None:
    spec, m = quad
    fig = quad_path_figure(spec, {"run": m.sim}, plan=m.plan)  # type: ignore[dict-item]
    top = fig.axes[1]
    static = [p for p in top.patches if str(p.get_gid()).startswith("obstacle:")]
    unplanned = [p for p in top.patches if str(p.get_gid()).startswith("unplanned:")]
    assert len(static) == len(spec.obstacles) and len(unplanned) == len(spec.unplanned)
    assert {to_rgb(p.get_facecolor()) for p in static} == {to_rgb(STATIC_3D_COLOR)}
    assert {to_rgb(p.get_facecolor()) for p in unplanned} == {to_rgb(UNPLANNED_3D_COLOR)}
    labels = _labels(fig)
    assert {"static obstacle", "unplanned obstacle"} <= set(labels)
    assert any(lb.startswith("moving obstacle's track") for lb in labels)
    assert _gid(top, "track-arrow:crosser-1:top")


def test_3d_legend_leaves_out_unplanned_on_a_map_without_them() -> None:
    spec = load_map("fig6_3")
    assert not spec.unplanned
    labels = _labels(quad_plan_figure(spec, plan_map(spec, load_preset("rrt"))))
    assert "unplanned obstacle" not in labels and "static obstacle" in labels
    assert "start" in labels and "goal" in labels


def test_quad_time_series_titles_name_the_map(quad: tuple[MapSpec, MissionResult]) -> None:
    spec, m = quad
    figs = get_robot("quad").mission_figures(spec, m.plan, m.sim)
    for name in ("position.png", "motion.png", "lyapunov.png"):
        assert figs[name].axes[0].get_title().startswith("quad_moving")


def test_navstack_plan_on_a_3d_map_writes_its_figure(tmp_path: Path) -> None:
    code = main(["plan", str(ROOT / "maps" / "fig6_3.yaml"), "--out", str(tmp_path)])
    assert code == 0
    assert (tmp_path / "plan.png").stat().st_size > 20_000
    fig = quad_plan_figure(load_map("fig6_3"), plan_map(load_map("fig6_3"), load_preset("rrt")))
    assert _gid(fig.axes[0], "tree") and _gid(fig.axes[1], "tree:top")
