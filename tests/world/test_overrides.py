"""--start, --goal and --radius: replace the map's, validated like it, errors name the option."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from navstack.cli import main
from navstack.errors import MapError
from navstack.world.mapfile import load_map
from navstack.world.overrides import with_overrides

ROOT = Path(__file__).resolve().parents[2]
FIG3_1 = ROOT / "maps" / "fig3_1.yaml"
FIG6_3 = ROOT / "maps" / "fig6_3.yaml"


def test_overrides_replace_start_heading_goal_and_radius() -> None:
    spec = load_map(FIG3_1)
    out = with_overrides(spec, start="0.5,0.5,45", goal="9,8.5", radius=0.3)
    assert out.start == (0.5, 0.5)
    assert math.isclose(out.start_heading, math.radians(45))
    assert out.goal == (9.0, 8.5)
    assert out.robot_radius == 0.3
    assert out.obstacles == spec.obstacles
    kept = with_overrides(spec, start="1,1")
    assert kept.start_heading == spec.start_heading  # no heading given: the map's
    assert with_overrides(spec) is spec


def test_3d_overrides_take_three_coordinates() -> None:
    spec = load_map(FIG6_3)
    out = with_overrides(spec, goal=",".join(str(float(x)) for x in spec.goal))
    assert out.goal == tuple(float(x) for x in spec.goal)
    with pytest.raises(MapError, match=r"^--goal 1,1: a 3-D map takes x,y,z$"):
        with_overrides(spec, goal="1,1")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"start": "1,2,3,4"}, r"^--start 1,2,3,4: a 2-D map takes x,y or x,y,heading_deg$"),
        ({"start": "1,x"}, r"^--start 1,x: 'x' is not a number$"),
        ({"goal": "inf,1"}, r"^--goal inf,1: 'inf' is not a finite number$"),
        ({"goal": "30,30"}, r"^--goal 30,30: \(30.0, 30.0\) is outside the bounds"),
        ({"start": "5,5"}, r"^--start 5,5: \(5.0, 5.0\) is inside obstacle 'rock'$"),
        ({"radius": 50.0}, r"^--radius 50.0: the robot \(2 r = 100 m\) does not fit"),
        ({"radius": 6.5}, r"inside the avoidance radius.*\(with --radius 6.5\)$"),
    ],
)
def test_bad_overrides_fail_with_one_line_naming_the_option(
    kwargs: dict[str, object], message: str
) -> None:
    spec = load_map(FIG3_1)
    with pytest.raises(MapError, match=message) as err:
        with_overrides(spec, **kwargs)  # type: ignore[arg-type]
    assert "\n" not in str(err.value)


def test_cli_runs_from_the_given_start_to_the_given_goal(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code = main(
        [
            "run",
            str(FIG3_1),
            "--start",
            "9,1,90",
            "--goal",
            "1,9",
            "--out",
            str(tmp_path / "out"),
            "--no-figures",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0, out
    assert "reached_goal" in out
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    text = json.dumps(metrics)
    assert "reached_goal" in text


def test_cli_rejects_a_start_inside_an_obstacle_before_any_work(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code = main(["run", str(FIG3_1), "--start", "5,5", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip() == "navstack: error: --start 5,5: (5.0, 5.0) is inside obstacle 'rock'"
    assert not (tmp_path / "o").exists()
