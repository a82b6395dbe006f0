"""Tele-operation (thesis section 3.1, Fig 3.3/3.4): keys, key scripts, goal source, headless
replay at obstacles, the live window driven by synthetic matplotlib events, and the CLI verb."""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backend_bases import CloseEvent, KeyEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from navstack.errors import ConfigError, NavstackError
from navstack.robots.unicycle.result import SimResult
from navstack.sim.status import ExitStatus
from navstack.teleop import (
    KEY_DIRECTIONS,
    KeyPress,
    KeyScript,
    KeyScriptError,
    KeyState,
    TeleopGoal,
    load_key_script,
    parse_key_script,
    run_script,
    teleop_run_spec,
    teleop_simulation,
)
from navstack.teleop.command import add_parser, run
from navstack.teleop.keys import format_key_script
from navstack.teleop.window import TeleopWindow
from navstack.viz.teleop import teleop_components_figure, teleop_path_figure
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map, parse_map
from navstack.world.spec import MapSpec

ROOT = Path(__file__).resolve().parents[2]
TELEOP_MAP = ROOT / "maps" / "teleop.yaml"
FIG3_3_KEYS = ROOT / "experiments" / "teleop_fig3_3.keys"
R = 0.35


def _map(*obstacles: dict[str, object]) -> MapSpec:
    return parse_map(
        {
            "dimension": 2,
            "bounds": {"low": [-3, -4], "high": [14, 6]},
            "robot_radius": R,
            "start": {"position": [0, 0], "heading_deg": 0},
            "goal": [0, 0],
            "obstacles": list(obstacles),
        }
    )


def _assert_safe(res: SimResult) -> None:
    m = res.metrics()
    assert m.min_clearance_minus_r >= -1e-3, m
    assert res.status is ExitStatus.ENDED and res.status.exit_code == 0


# --- keys and key scripts ------------------------------------------------------------------


def test_keys_are_the_thesis_directions() -> None:
    assert KEY_DIRECTIONS == {
        "up": (0.0, 1.0),
        "down": (0.0, -1.0),
        "left": (-1.0, 0.0),
        "right": (1.0, 0.0),
    }


def test_parse_key_script_times_keys_and_end() -> None:
    text = "# a comment\n\n0.5 Right   # trailing comment\n  2 up\n3.25 LEFT\n10 end\n"
    s = parse_key_script(text, "demo.keys")
    assert s.presses == (KeyPress(0.5, "right"), KeyPress(2.0, "up"), KeyPress(3.25, "left"))
    assert s.end == 10.0 and s.source == "demo.keys"
    assert s.key_at(0.0) is None and s.direction_at(0.49) is None
    assert s.key_at(0.5) == "right" and s.key_at(1.99) == "right"
    assert s.direction_at(2.0) == (0.0, 1.0)
    assert s.direction_at(9.0) == (-1.0, 0.0)
    assert parse_key_script(format_key_script(s.presses, s.end)) == KeyScript(
        presses=s.presses, end=s.end, source="<string>"
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0 right\nsoon up\n5 end\n", "bad.keys: line 2: expected a time in seconds, got 'soon'"),
        ("0 right\n\n0 up\n5 end\n", "bad.keys: line 3: time 0 s is not after the previous"),
        ("0 rigth\n5 end\n", "bad.keys: line 1: unknown key 'rigth' (did you mean 'right'?)"),
        ("0 right\n5 end\n6 up\n", "bad.keys: line 3: entry after 'end' (at t = 5 s)"),
        ("0 right now\n5 end\n", "bad.keys: line 1: expected 'TIME KEY', got '0 right now'"),
        ("-1 right\n5 end\n", "bad.keys: line 1: time must be a finite number >= 0 s, got -1"),
        ("nan right\n5 end\n", "bad.keys: line 1: time must be a finite number >= 0 s"),
        ("0 end\n", "bad.keys: line 1: 'end' must come at a time > 0 s"),
        ("0 right\n# no end\n", "bad.keys: no 'TIME end' entry"),
    ],
)
def test_key_script_errors_name_file_and_line(text: str, message: str) -> None:
    with pytest.raises(KeyScriptError) as err:
        parse_key_script(text, "bad.keys")
    assert str(err.value).startswith(message), str(err.value)
    assert "\n" not in str(err.value)
    assert isinstance(err.value, ConfigError) and isinstance(err.value, NavstackError)


def test_load_key_script_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "absent.keys"
    with pytest.raises(KeyScriptError, match=r"absent\.keys: cannot read the key script"):
        load_key_script(path)
    path.write_text("1 up\n2 end\n")
    assert load_key_script(path).source == str(path)


def test_key_script_built_in_code_is_validated() -> None:
    with pytest.raises(ConfigError, match="increasing"):
        KeyScript(presses=(KeyPress(1.0, "up"), KeyPress(1.0, "down")), end=2.0)
    with pytest.raises(ConfigError, match="unknown key"):
        KeyScript(presses=(KeyPress(0.0, "north"),), end=2.0)
    with pytest.raises(ConfigError, match="after the last key press"):
        KeyScript(presses=(KeyPress(3.0, "up"),), end=2.0)


# --- goal source ---------------------------------------------------------------------------


def test_goal_holds_start_until_a_key_then_leads_by_one_metre() -> None:
    keys = KeyState()
    goal = TeleopGoal(direction_at=keys.direction_at, hold=(0.5, -1.0))
    assert goal.final_goal is None
    assert goal(0.0, (3.0, 4.0)) == (0.5, -1.0)
    assert not keys.press("a") and keys.key is None  # only arrow keys count
    for key, expected in (("up", (3.0, 5.0)), ("Left", (2.0, 4.0)), ("down", (3.0, 3.0))):
        assert keys.press(key)
        assert goal(1.0, (3.0, 4.0)) == pytest.approx(expected)
        assert math.dist(goal(2.0, (-7.0, 2.5)), (-7.0, 2.5)) == pytest.approx(1.0)
    with pytest.raises(ConfigError, match="reach"):
        TeleopGoal(direction_at=keys.direction_at, hold=(0.0, 0.0), reach=0.0)


@pytest.mark.parametrize("end", [0.07, 0.29, 1.1, 2.7, 66.0, 123.45])
def test_a_script_ends_on_the_tick_at_its_end_time(end: float) -> None:
    big = replace(_map(), bounds_low=(-300.0, -300.0), bounds_high=(300.0, 300.0))
    res = run_script(big, KeyScript(presses=(KeyPress(0.0, "up"),), end=end))
    assert res.ticks == round(end / 0.01) + 1
    assert float(res.t[-1]) == pytest.approx(end)
    text = format_key_script((KeyPress(1234.56789, "up"),), 12345.67)
    assert parse_key_script(text).presses[0].t == 1234.56789
    assert parse_key_script(text).end == 12345.67


def test_before_the_first_key_the_robot_holds_position() -> None:
    res = run_script(_map(), parse_key_script("3 right\n6 end\n"))
    before = res.t < 3.0 - 1e-9
    assert np.allclose(res.goal[before], 0.0)
    assert float(np.max(np.linalg.norm(res.state[before, :2], axis=1))) < 0.05
    after = ~before
    assert np.allclose(res.waypoint_distance[after], 1.0)  # the reference leads by 1 m
    assert np.allclose(res.goal[after] - res.state[after, :2], [1.0, 0.0])
    assert res.state[-1, 0] > 1.0


# --- headless runs at obstacles ------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_driven_head_on_at_a_rock_the_controller_keeps_it_out(seed: int) -> None:
    """'right' held for 20 s straight at a rock on the x axis: the reference runs through the
    rock, the robot goes round it, never inside the avoidance region, and carries on."""
    spec = _map({"id": "rock", "type": "circle", "center": [4.0, 0.0], "radius": 1.0})
    res = run_script(spec, parse_key_script("0 right\n20 end\n"), teleop_run_spec(seed=seed))
    _assert_safe(res)
    m = res.metrics()
    assert m.switches >= 1 and m.duration == pytest.approx(20.0)
    world = World.from_map(spec, include_unplanned=True)
    ref_clear = [world.clearance((float(x), float(y))) for x, y in res.goal[::10]]
    assert min(c.distance for c in ref_clear if c is not None) <= 0.0  # commanded into it
    assert res.state[-1, 0] > 6.0  # got past the rock
    assert float(np.min(res.clearance)) == pytest.approx(m.min_clearance)


def test_pushed_into_a_wall_it_slides_along_and_never_enters() -> None:
    wall = {"id": "wall", "type": "box", "center": [0.0, 2.5], "size": [24.0, 1.0]}
    res = run_script(_map(wall), parse_key_script("0 up\n25 end\n"))
    _assert_safe(res)
    assert res.metrics().switches >= 1
    assert float(np.max(res.state[:, 1])) < 2.0 - R + 1e-3  # wall face at y = 2
    assert abs(res.state[-1, 0]) > 1.0  # it slid along the wall


def test_fig3_3_script_reproduces_the_thesis_run() -> None:
    spec = load_map(TELEOP_MAP)
    assert spec.robot_radius == R and spec.start == (0.0, 0.0) and spec.start_heading == 0.0
    script = load_key_script(FIG3_3_KEYS)
    assert {p.key for p in script.presses} == set(KEY_DIRECTIONS)
    res = run_script(spec, script)
    _assert_safe(res)
    m = res.metrics()
    assert m.duration == pytest.approx(script.end)
    assert m.switches >= 4  # the controller took over on every leg
    first = script.presses[0].t
    on = res.t >= first
    assert np.allclose(res.waypoint_distance[on], 1.0)


def test_teleop_figures_show_reference_and_components() -> None:
    spec = _map({"id": "rock", "type": "circle", "center": [4.0, 0.0], "radius": 1.0})
    res = run_script(spec, parse_key_script("0 right\n1 up\n2 right\n12 end\n"))
    fig = teleop_path_figure(spec, res)
    lines = {ln.get_gid(): ln for ln in fig.axes[0].get_lines()}
    assert {"path", "reference", "avoidance", "start", "final"} <= set(lines)
    assert "goal" not in lines  # a teleop run has no destination
    assert np.allclose(np.asarray(lines["reference"].get_xydata()), res.goal)
    assert np.allclose(np.asarray(lines["final"].get_xydata())[0], res.state[-1, :2])
    assert lines["reference"].get_linestyle() == ":"
    comp = teleop_components_figure(res)
    got = {ln.get_gid(): ln for ax in comp.axes for ln in ax.get_lines()}
    assert np.allclose(np.asarray(got["position:x"].get_ydata()), res.state[:, 0])
    assert np.allclose(np.asarray(got["reference:y"].get_ydata()), res.goal[:, 1])
    shaded = [p for ax in comp.axes for p in ax.patches if p.get_gid() == "unsafe"]
    assert len(shaded) == 2 * len(res.unsafe_intervals()) > 0


# --- the live window on an Agg canvas ------------------------------------------------------


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _window(duration: float = 30.0) -> tuple[TeleopWindow, _Clock, Figure]:
    spec = _map({"id": "rock", "type": "circle", "center": [3.0, 0.0], "radius": 0.8})
    keys = KeyState()
    sim = teleop_simulation(spec, teleop_run_spec(duration=duration), keys.direction_at)
    fig = Figure()
    FigureCanvasAgg(fig)
    clock = _Clock()
    return TeleopWindow(fig, spec, sim, keys, clock=clock, interval_ms=40), clock, fig


def _press(fig: Figure, key: str) -> None:
    event = KeyEvent("key_press_event", fig.canvas, key)
    fig.canvas.callbacks.process("key_press_event", event)


def _tick(window: TeleopWindow, clock: _Clock, seconds: float) -> None:
    (callback, args, kwargs) = window.timer.callbacks[0]
    clock.now += seconds
    callback(*args, **kwargs)


def test_window_steps_in_real_time_and_steers_with_arrow_keys() -> None:
    w, clock, fig = _window()
    gids = {a.get_gid() for a in fig.axes[0].get_children()}
    assert {"robot", "heading", "reference", "safe_vector", "trail", "status", "start"} <= gids
    w.start()
    for _ in range(12):
        _tick(w, clock, 0.04)
    assert w.sim.k == 49  # ticks t = 0 .. 0.48 s
    assert w.sim.state[:2] == pytest.approx((0.0, 0.0), abs=0.02)  # no key: holds position
    _press(fig, "up")
    _press(fig, "x")  # not an arrow key: ignored
    assert w.keys.key == "up"
    for _ in range(25):
        _tick(w, clock, 0.04)
    assert w.sim.k == 149 and w.sim.t == pytest.approx(1.49)
    s = w.sim.state
    assert s.y > 0.05
    ref = np.asarray(w.artists["reference"].get_xydata())[0]
    assert ref == pytest.approx((s.x, s.y + 1.0))
    vector = np.asarray(w.artists["safe_vector"].get_xydata())
    assert vector == pytest.approx(np.array([[s.x, s.y], [s.x, s.y + 1.0]]))
    robot = np.asarray(w.artists["robot"].get_xydata())[0]
    assert robot == pytest.approx((s.x, s.y))
    assert len(w.artists["trail"].get_xdata()) == w.sim.k + 1
    assert "key: up" in w.artists["status"].get_text()
    # a stalled machine (2 s late): no burst, at most max_steps ticks per firing
    k = w.sim.k
    _tick(w, clock, 2.0)
    assert w.sim.k - k == w.max_steps == 16
    _tick(w, clock, 0.04)
    assert w.sim.k - k == w.max_steps + 4  # back on the clock
    fig.canvas.draw()  # the artists render


def test_window_q_key_ends_the_run_and_replays_as_a_script() -> None:
    w, clock, fig = _window()
    w.start()
    _tick(w, clock, 0.16)
    _press(fig, "right")
    for _ in range(30):  # 16 ticks a firing: fewer redraws, the test stays fast
        _tick(w, clock, 0.16)
    _press(fig, "down")
    _press(fig, "left")  # two keys before one tick: the last one wins
    for _ in range(12):
        _tick(w, clock, 0.16)
    _press(fig, "q")
    assert w.finished and w.sim.status is ExitStatus.ENDED
    k = w.sim.k
    _tick(w, clock, 1.0)
    assert w.sim.k == k  # the timer does nothing once the run has ended
    res = w.sim.result()
    _assert_safe(res)
    assert res.metrics().switches >= 1  # the rock is on the 'right' leg
    assert "[ended]" in w.artists["status"].get_text()
    script = w.key_script()
    assert [p.key for p in script.presses] == ["right", "left"]
    replay = run_script(w.spec, script)
    assert replay.ticks == res.ticks
    assert np.allclose(replay.state, res.state)


def test_window_closing_ends_the_run_and_the_time_limit_too() -> None:
    w, clock, fig = _window()
    w.start()
    _tick(w, clock, 0.3)
    fig.canvas.callbacks.process("close_event", CloseEvent("close_event", fig.canvas))
    assert w.finished and w.sim.result().status is ExitStatus.ENDED
    w2, clock2, _ = _window(duration=0.5)
    w2.start()
    for _ in range(20):
        _tick(w2, clock2, 0.04)
    assert w2.finished and w2.sim.done
    assert w2.sim.result().ticks == 51


def test_window_module_needs_no_pyplot_and_refuses_a_headless_backend() -> None:
    code = (
        "import sys\n"
        "import navstack.teleop.command, navstack.teleop.window\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
        "from navstack.errors import ConfigError\n"
        "from navstack.teleop.window import open_window\n"
        "from navstack.teleop import teleop_run_spec\n"
        "from navstack.world.mapfile import load_map\n"
        f"spec = load_map({str(TELEOP_MAP)!r})\n"
        "try:\n"
        "    open_window(spec, teleop_run_spec())\n"
        "except ConfigError as err:\n"
        "    print(err)\n"
    )
    env = {**os.environ, "MPLBACKEND": "agg"}
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert "no interactive matplotlib backend" in proc.stdout and "--script" in proc.stdout


# --- the CLI verb ----------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="navstack")
    add_parser(parser.add_subparsers(dest="verb", required=True))
    return parser


def test_cli_teleop_script_writes_metrics_keys_and_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    args = _parser().parse_args(
        ["teleop", str(TELEOP_MAP), "--script", str(FIG3_3_KEYS), "--out", str(out)]
    )
    assert run(args) == 0
    text = capsys.readouterr().out
    assert "ended: 66.00 s" in text and "min clearance - r = +" in text
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["runs"]["teleop"]["status"] == "ended"
    assert doc["runs"]["teleop"]["min_clearance_minus_r"] >= -1e-3
    for name in ("path.png", "components.png", "velocities.png", "clearance.png"):
        assert (out / name).stat().st_size > 0
    assert load_key_script(out / "session.keys").presses == load_key_script(FIG3_3_KEYS).presses
    header = (out / "ticks_teleop.csv").read_text().splitlines()[0].split(",")
    assert {"goal_x", "goal_y", "x", "y", "zeta", "clearance"} <= set(header)


def test_cli_teleop_options_and_errors(tmp_path: Path) -> None:
    keys = tmp_path / "k.keys"
    keys.write_text("0 left\n50 end\n")
    out = tmp_path / "o"
    args = _parser().parse_args(
        [
            "teleop",
            str(TELEOP_MAP),
            "--script",
            str(keys),
            "--duration",
            "4",
            "--seed",
            "3",
            "--law",
            "sensor_noise",
            "--out",
            str(out),
            "--no-figures",
        ]
    )
    assert run(args) == 0
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["runs"]["teleop"]["duration"] == pytest.approx(4.0)
    assert doc["settings"]["law"] == "sensor_noise" and doc["settings"]["seed"] == 3
    assert not list(out.glob("*.png"))
    keys.write_text("0 left\n1 jump\n2 end\n")
    with pytest.raises(KeyScriptError, match=r"k\.keys: line 2: unknown key 'jump'"):
        run(_parser().parse_args(["teleop", str(TELEOP_MAP), "--script", str(keys)]))
    with pytest.raises(SystemExit):
        _parser().parse_args(["teleop", str(TELEOP_MAP), "--duration", "-1"])


def test_cli_teleop_help_teaches_and_gives_examples() -> None:
    parser = _parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[
        "teleop"
    ]
    text = sub.format_help()
    for words in ("arrow key", "--script FILE", "examples:", "teleop_fig3_3.keys", "end"):
        assert words in text


_FAKE_GUI_BACKEND = '''
"""A matplotlib backend whose show() plays a user: keys, timer firings in real time, close."""
import time
from matplotlib._pylab_helpers import Gcf
from matplotlib.backend_bases import CloseEvent, FigureManagerBase, KeyEvent, TimerBase
from matplotlib.backends.backend_agg import FigureCanvasAgg

TIMERS = []

class Timer(TimerBase):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        TIMERS.append(self)

class FigureCanvas(FigureCanvasAgg):
    _timer_cls = Timer

FigureManager = FigureManagerBase

def show(*args, **kwargs):
    for manager in Gcf.get_all_fig_managers():
        canvas = manager.canvas
        for i in range(24):
            if i in (2, 12):
                key = "right" if i == 2 else "up"
                event = KeyEvent("key_press_event", canvas, key)
                canvas.callbacks.process("key_press_event", event)
            time.sleep(0.02)
            for timer in TIMERS:
                for callback, args, kwargs in timer.callbacks:
                    callback(*args, **kwargs)
        canvas.callbacks.process("close_event", CloseEvent("close_event", canvas))
'''


@pytest.mark.slow  # fires the window's timer in real time: run with -m slow
def test_live_session_through_pyplot_replays_from_its_session_keys(tmp_path: Path) -> None:
    """``navstack teleop MAP`` without --script, on a stand-in GUI backend that presses keys
    and fires the timer in real time: the run ends when the window closes, and the keys it
    writes replay headless to the same run."""
    (tmp_path / "fake_gui_backend.py").write_text(_FAKE_GUI_BACKEND)
    out = tmp_path / "out"
    code = (
        "import argparse, sys\n"
        "from navstack.teleop.command import add_parser, run\n"
        "p = argparse.ArgumentParser(prog='navstack')\n"
        "add_parser(p.add_subparsers(dest='verb', required=True))\n"
        "sys.exit(run(p.parse_args(sys.argv[1:])))\n"
    )
    env = {
        **os.environ,
        "MPLBACKEND": "module://fake_gui_backend",
        "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]),
    }
    argv = ["teleop", str(TELEOP_MAP), "--out", str(out), "--no-figures", "--seed", "4"]
    proc = subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, env=env, check=False
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "live window" in proc.stdout and "ended:" in proc.stdout
    script = load_key_script(out / "session.keys")
    assert [p.key for p in script.presses] == ["right", "up"]
    rows = (out / "ticks_teleop.csv").read_text().splitlines()
    names = rows[0].split(",")
    xy = np.array([[float(v) for v in row.split(",")[1:3]] for row in rows[1:]])
    assert names[1:3] == ["x", "y"] and xy[-1, 0] > 0.05  # it moved right
    replay = run_script(load_map(TELEOP_MAP), script, teleop_run_spec(seed=4))
    assert replay.ticks == len(xy)
    assert np.allclose(replay.state[:, :2], xy, atol=1e-9)


def test_driving_off_the_map_ends_the_run_out_of_bounds() -> None:
    """The map's bounds constrain execution: "up" (+y) for 66 s leaves the map."""
    res = run_script(_map(), KeyScript(presses=(KeyPress(0.0, "up"),), end=66.0))
    assert res.status is ExitStatus.OUT_OF_BOUNDS and res.status.exit_code == 9
    assert res.state[-1, 1] > 6.0 and res.t[-1] < 66.0  # "up" is +y; the map ends at y = 6
