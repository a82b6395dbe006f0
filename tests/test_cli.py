"""The navstack command: run, check, errors and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from navstack.cli import main

MAPS = Path(__file__).resolve().parents[1] / "maps"


def test_run_writes_metrics_ticks_and_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    rc = main(
        [
            "run",
            str(MAPS / "fig3_1.yaml"),
            "--no-plan",
            "--law",
            "saturation,sensor_noise",
            "--seed",
            "2",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "saturation: reached_goal" in text and "sensor_noise: reached_goal" in text
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["runs"]) == {"saturation", "sensor_noise"}
    for run in doc["runs"].values():
        assert run["status"] == "reached_goal"
        assert run["min_clearance_minus_r"] >= -1e-3
    for name in (
        "metrics.csv",
        "ticks_saturation.csv",
        "path.png",
        "comparison.png",
        "velocities.png",
        "lyapunov.png",
        "clearance.png",
    ):
        assert (out / name).stat().st_size > 0
    header = (out / "ticks_saturation.csv").read_text().splitlines()[0].split(",")
    assert {"t", "x", "y", "theta", "v", "omega", "zeta", "V", "clearance"} <= set(header)


def test_run_keeps_other_files_in_the_output_folder(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["run", str(MAPS / "fig3_1.yaml"), "--out", str(out), "--no-figures"]) == 0
    assert (out / "notes.txt").read_text() == "mine"


def test_timeout_gives_a_nonzero_exit_code(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["run", str(MAPS / "fig3_1.yaml"), "--duration", "2"])
    assert rc == 3
    assert "timeout" in capsys.readouterr().out


def test_bad_map_one_line_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text((MAPS / "fig3_1.yaml").read_text().replace("radius: 1.0", "radius: -1.0"))
    for verb in ("run", "check"):
        assert main([verb, str(bad)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1
        assert err.startswith("navstack: error: ") and "bad.yaml" in err and "radius" in err


def test_missing_map_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "no/such/map.yaml"]) == 2
    assert "no/such/map.yaml" in capsys.readouterr().err


def test_unknown_law_did_you_mean(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["run", str(MAPS / "fig3_1.yaml"), "--law", "saturaton"])
    assert exc.value.code == 2
    assert "did you mean 'saturation'" in capsys.readouterr().err


def test_check_prints_the_map(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(MAPS / "obstacle_field.yaml")]) == 0
    out = capsys.readouterr().out
    assert (
        "obstacle_field" in out and "robot radius r = 0.35 m" in out and out.strip().endswith("ok")
    )


def test_console_entry_point_no_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "broken.yaml"
    bad.write_text("dimension: 2\nbounds: [oops\n")
    proc = subprocess.run(
        [sys.executable, "-m", "navstack", "check", str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    help_text = subprocess.run(
        [sys.executable, "-m", "navstack", "run", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "examples:" in help_text and "--law" in help_text


def test_run_plans_and_executes_the_bug_trap(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "bt"
    rc = main(["run", str(MAPS / "bug_trap.yaml"), "--seed", "1", "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "rrt: exact" in text and "saturation: reached_goal" in text
    assert "min clearance - r = +" in text and "planned in" in text
    doc = json.loads((out / "metrics.json").read_text())
    m = doc["metrics"]
    assert m["status"] == "reached_goal" and m["plan_status"] == "exact"
    assert m["min_clearance_minus_r"] >= -1e-3 and m["planner_seed"] == 1
    for name in ("path.png", "components.png", "velocities.png", "plan_path.csv", "ticks.csv"):
        assert (out / name).stat().st_size > 0
    header = (out / "ticks.csv").read_text().splitlines()[0].split(",")
    assert {"goal_index", "waypoint_distance", "goal_x", "goal_y"} <= set(header)


def test_run_without_a_plan_on_the_bug_trap_stalls(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["run", str(MAPS / "bug_trap.yaml"), "--no-plan"])
    assert rc == 4 and "stalled" in capsys.readouterr().out


def test_plan_verb_writes_the_plan_and_lists_presets(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "plan"
    assert main(["plan", str(MAPS / "bug_trap.yaml"), "--out", str(out)]) == 0
    assert "rrt: exact" in capsys.readouterr().out
    doc = json.loads((out / "plan.json").read_text())
    assert doc["plan"]["plan_status"] == "exact" and doc["plan"]["vertex_count"] > 2
    assert (out / "plan.png").stat().st_size > 0
    rows = (out / "plan_path.csv").read_text().splitlines()
    assert rows[0] == "index,x,y" and rows[1].startswith("0,60.0,50.0")
    assert main(["plan", "--list-planners"]) == 0
    listing = capsys.readouterr().out
    assert "rrtstar" in listing and "goal bias" in listing


WALLED_GOAL = (
    "dimension: 2\nbounds: {low: [0, 0], high: [20, 20]}\nrobot_radius: 0.3\n"
    "start: {position: [2, 2]}\ngoal: [15, 15]\nobstacles:\n"
    "  - {type: box, center: [15, 12.5], size: [6, 1]}\n"
    "  - {type: box, center: [15, 17.5], size: [6, 1]}\n"
    "  - {type: box, center: [12.5, 15], size: [1, 6]}\n"
    "  - {type: box, center: [17.5, 15], size: [1, 6]}\n"
)
"""A map whose goal is walled in on all four sides: no plan reaches it."""


def test_unknown_planner_and_unreachable_goal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["plan", str(MAPS / "bug_trap.yaml"), "--planner", "rrtstr"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "did you mean 'rrtstar'" in err and "known: aorrtc" in err
    walled = tmp_path / "walled.yaml"
    walled.write_text(WALLED_GOAL)
    assert main(["plan", str(walled), "--time-budget", "0.3"]) == 6
    assert "approximate" in capsys.readouterr().out
    out = tmp_path / "walled-run"
    assert main(["run", str(walled), "--out", str(out), "--time-budget", "0.3"]) == 6
    assert "planner_failed: nothing executed" in capsys.readouterr().out
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["metrics"]["status"] == "planner_failed"


def test_plan_takes_an_effort_budget_and_says_what_stopped_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    walled = tmp_path / "walled.yaml"
    walled.write_text(WALLED_GOAL)
    assert main(["plan", str(walled), "--effort", "400"]) == 6
    out = capsys.readouterr().out
    assert "stopped: effort, 400 checks" in out  # RRT stops at the budget exactly
    assert "margin 0.25 m: no exact path (stopped at the effort budget, 400 validity" in out
    assert "depends on the machine" not in out


def test_run_takes_an_avoidance_layer_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(MAPS / "fig3_1.yaml"), "--layer", "cbf", "--duration", "60"]) == 0
    assert "cbf/saturation: reached_goal" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["run", str(MAPS / "fig3_1.yaml"), "--layer", "cbff"])
    assert "invalid choice: 'cbff'" in capsys.readouterr().err


def test_run_names_the_assumptions_it_falls_outside_and_strict_refuses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A valid map with r = 3 m and the default 3 m sensor range: the run is outside the
    unicycle's assumptions (the sensor does not see one tick of motion beyond the region).
    ``navstack run`` says so before running; ``--strict`` refuses it with exit 2."""
    text = (MAPS / "fig3_1.yaml").read_text().replace("robot_radius: 0.5 ", "robot_radius: 3.0 ")
    bad = tmp_path / "big_r.yaml"
    bad.write_text(text)
    assert main(["run", str(bad), "--strict", "--no-plan"]) == 2
    err = capsys.readouterr().err
    assert "outside the unicycle's stated assumptions: sensor range" in err and err.count("\n") == 1
    main(["run", str(bad), "--no-plan", "--duration", "1"])
    out = capsys.readouterr().out.splitlines()
    assert out[1].startswith("  outside the assumptions: sensor range")


def test_version_prints_the_installed_version(capsys: pytest.CaptureFixture[str]) -> None:
    from importlib import metadata

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"navstack {metadata.version('navstack')}"


@pytest.mark.parametrize(
    ("argv", "hint"),
    [
        (["run", "maps/fig3_1.yaml", "--planer", "rrt"], "--planer: did you mean --planner?"),
        (["plan", "maps/fig3_1.yaml", "--seeed", "3"], "--seeed: did you mean --seed?"),
        (["run", "maps/fig3_1.yaml", "--no-plann"], "--no-plann: did you mean --no-plan?"),
        (["check", "maps/fig3_1.yaml", "--goall=1,2"], "--goall: did you mean --goal?"),
    ],
)
def test_a_mistyped_flag_gets_the_verbs_closest_option(
    argv: list[str], hint: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert hint in err
    assert f"navstack {argv[0]}: error: unrecognized arguments" in err


def test_an_unknown_flag_with_nothing_close_gets_no_hint(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        main(["run", "maps/fig3_1.yaml", "--zzzzzz"])
    err = capsys.readouterr().err
    assert "unrecognized arguments: --zzzzzz" in err
    assert "did you mean" not in err


def test_a_run_without_out_says_that_nothing_was_written(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from navstack.cli import NO_FILES_HINT

    assert main(["run", "maps/fig3_1.yaml", "--no-plan", "--duration", "2"]) in (0, 3)
    assert capsys.readouterr().out.strip().splitlines()[-1] == NO_FILES_HINT
    assert main(["plan", "maps/fig3_1.yaml"]) == 0
    assert capsys.readouterr().out.strip().splitlines()[-1] == NO_FILES_HINT
