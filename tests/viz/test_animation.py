"""Animations of finished runs: frame selection, what each frame draws, and the GIF written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.patches import Circle as CirclePatch
from PIL import Image

from navstack.cli import main
from navstack.errors import ConfigError
from navstack.mission import run_mission
from navstack.outputs import write_animation
from navstack.planning import load_preset
from navstack.robots import get_robot
from navstack.robots.quad.scenario import run_quad, scenario
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sim.loop import SimConfig
from navstack.viz.animation import frame_ticks
from navstack.viz.animation.movie import AVOIDANCE_COLOR, TRACKING_COLOR
from navstack.world import Box, Circle, MapSpec
from navstack.world.motion import ConstantVelocity

ROOT = Path(__file__).resolve().parents[2]


def _spec() -> MapSpec:
    """7 m to the goal past a rock, with a crate the planner never saw walking across."""
    return MapSpec(
        name="anim",
        dim=2,
        bounds_low=(-2.0, -2.0),
        bounds_high=(7.0, 7.0),
        robot_radius=0.5,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(5.0, 5.0),
        obstacles=(Circle(id="rock", center=(3.0, 2.0), radius=0.5),),
        unplanned=(Box(id="crate", center=(4.5, 1.0), size=(0.6, 0.6), yaw=0.3),),
        motion={"crate": ConstantVelocity(velocity=(0.0, 0.1))},
    )


@pytest.fixture(scope="module")
def mission() -> object:
    run = RunSpec(seed=0, sim=SimConfig(duration=20.0))
    m = run_mission(_spec(), run, load_preset("rrt"))
    assert m.sim is not None and m.sim.ticks > 100
    return m


def test_frame_ticks_evenly_spaced_capped_first_and_last() -> None:
    t = np.arange(14_039) * 0.01
    idx = frame_ticks(t, max_frames=200)
    assert idx.shape == (200,) and idx[0] == 0 and idx[-1] == t.size - 1
    assert np.all(np.diff(idx) > 0)
    gaps = np.diff(t[idx])
    assert gaps.max() - gaps.min() < 0.011  # even to one tick
    short = frame_ticks(np.arange(101) * 0.01, max_frames=200)  # 1 s: one frame per 0.1 s
    assert short.tolist() == list(range(0, 101, 10))
    assert frame_ticks(np.array([0.0]), max_frames=5).tolist() == [0]


def test_frame_ticks_refuses_fewer_than_two_frames() -> None:
    with pytest.raises(ConfigError, match="at least 2 frames"):
        frame_ticks(np.arange(10.0), max_frames=1)


def test_unicycle_gif_frame_count_size_and_what_a_frame_draws(
    mission: object, tmp_path: Path
) -> None:
    m = mission
    kind = get_robot("unicycle")
    run = RunSpec(seed=0, sim=SimConfig(duration=20.0))
    movie = kind.movie(_spec(), run, m.sim, m.plan, m.replans, max_frames=12)  # type: ignore[attr-defined]
    assert movie.frames == 12
    files = write_animation(tmp_path, movie, mp4=False)
    assert [p.name for p in files] == ["animation.gif"]
    with Image.open(files[0]) as im:
        assert im.n_frames == 12
        assert im.size == (round(8.4 * 80), round(6.0 * 80))
        first = np.asarray(im.convert("RGB"), dtype=float)
        im.seek(11)
        last = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(first - last).mean() > 0.1  # the frames differ
    ax = movie.figure.axes[0]
    sim = m.sim  # type: ignore[attr-defined]
    disc = next(p for p in ax.patches if p.get_gid() == "robot")
    crate = next(p for p in ax.patches if p.get_gid() == "obstacle:crate")
    sensing = next(p for p in ax.patches if p.get_gid() == "sensing")
    for i, k in enumerate(movie.ticks):
        movie.update(i)
        assert isinstance(disc, CirclePatch)
        assert disc.center == pytest.approx(tuple(sim.state[k, :2]))
        assert disc.radius == pytest.approx(0.5) and sensing.radius == pytest.approx(3.0)
        want = AVOIDANCE_COLOR if sim.zeta[k] else TRACKING_COLOR
        if sim.mode[k] != 2:
            assert to_rgb(disc.get_facecolor()) == pytest.approx(to_rgb(want))
        # the crate drawn where it stands: its patch moved by 0.1 m/s x t in y
        moved = crate.get_transform().transform((4.5, 1.0)) - ax.transData.transform((4.5, 1.0))
        expect = ax.transData.transform((4.5, 1.0 + 0.1 * sim.t[k])) - ax.transData.transform(
            (4.5, 1.0)
        )
        assert moved == pytest.approx(expect, abs=1e-6)
    clock = next(t for t in ax.texts if t.get_gid() == "clock")
    assert clock.get_text().startswith(f"t = {sim.t[movie.ticks[-1]]:6.1f} s")
    # detections: lines from the robot to the nearest point of every piece within 3 m
    dets = next(c for c in ax.collections if c.get_gid() == "detections")
    segs = dets.get_segments()
    assert segs, "something is within 3 m at the end (the rock or the crate)"
    assert all(np.hypot(*(s[1] - s[0])) <= 3.0 + 1e-9 for s in segs)


def test_quad_gif_has_top_down_and_side_panels(tmp_path: Path) -> None:
    spec, run = scenario("fig6_1", plant="translational", duration=3.0)
    res = run_quad(spec, run)
    movie = get_robot("quad").movie(spec, run, res, max_frames=8)
    titles = [ax.get_title() for ax in movie.figure.axes]
    assert titles[0].endswith("top-down (xy)") and "side" in titles[1]
    files = write_animation(tmp_path, movie, name="flight", mp4=False)
    with Image.open(files[0]) as im:
        assert im.n_frames == movie.frames == 8
        assert im.size == (960, 448)
    movie.update(movie.frames - 1)
    p = res.position[-1]
    for ax, (i, j) in zip(
        movie.figure.axes, ((0, 1), (0 if "xz" in titles[1] else 1, 2)), strict=True
    ):
        disc = next(a for a in ax.patches if str(a.get_gid()).startswith("robot:"))
        assert disc.center == pytest.approx((p[i], p[j]))


def test_cli_animate_needs_out(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["run", str(ROOT / "maps" / "fig3_1.yaml"), "--no-plan", "--animate"])
    assert code == 2
    assert "--animate writes into the output folder: give --out DIR" in capsys.readouterr().err


def test_cli_animate_writes_the_gif(tmp_path: Path) -> None:
    code = main(
        ["run", str(ROOT / "maps" / "fig3_1.yaml"), "--no-plan", "--duration", "3",
         "--out", str(tmp_path), "--animate", "--animate-frames", "5", "--no-figures"]
    )  # fmt: skip
    assert code == 3  # timeout at 3 s
    with Image.open(tmp_path / "animation.gif") as im:
        assert im.n_frames == 5
