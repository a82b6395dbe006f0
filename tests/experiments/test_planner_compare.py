"""The planner comparison (navstack plan MAP --compare ...): seeded runs per preset, the
Planner Arena database written through OMPL's own converter, the table and the figure."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import numpy as np
import pytest

from navstack.cli import main
from navstack.errors import ConfigError
from navstack.experiments.planners import compare_planners, parse_presets, planner_stats
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[2]


def test_compare_writes_a_planner_arena_database_table_and_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["plan", str(ROOT / "maps" / "fig3_1.yaml"), "--compare", "rrt,rrtconnect,prmstar",
            "--runs", "4", "--seed", "5", "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "seeds 5..8" in out and "wrote 5 files" in out
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["arena.db", "arena.log", "comparison.png", "table.csv", "table.md"]
    con = sqlite3.connect(tmp_path / "arena.db")
    tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    assert {"experiments", "plannerConfigs", "runs", "progress", "enums"} <= tables
    planners = dict(con.execute("SELECT id, name FROM plannerConfigs").fetchall())
    assert sorted(planners.values()) == [
        "geometric_prmstar", "geometric_rrt", "geometric_rrtconnect"
    ]  # fmt: skip
    runs = con.execute(
        "SELECT plannerid, time, solved, status, simplified_solution_length, seed FROM runs"
    ).fetchall()
    (exp,) = con.execute("SELECT name, seed FROM experiments").fetchall()
    con.close()
    assert exp == ("fig3_1", "5")
    assert len(runs) == 12
    by = {name: sorted(r[5] for r in runs if planners[r[0]] == name) for name in planners.values()}
    assert all(seeds == [5, 6, 7, 8] for seeds in by.values())
    assert all(solved == 1 and status == 6 for _, _, solved, status, _, _ in runs)
    # the database holds what the planner returned: the same seeds plan the same RRT paths
    again = compare_planners(load_map("fig3_1"), ["rrt"], runs=4, seed=5)["rrt"]
    rrt = sorted((r[5], r[4]) for r in runs if planners[r[0]] == "geometric_rrt")
    assert [length for _, length in rrt] == pytest.approx([p.length for p in again])
    table = (tmp_path / "table.md").read_text()
    assert table.count("\n| rr") == 2 and "4/4 = 100 %" in table
    assert (tmp_path / "comparison.png").stat().st_size > 20_000


def test_stats_success_spread_and_lengths() -> None:
    spec = load_map("bug_trap")
    res = compare_planners(spec, ["rrt"], runs=5, seed=0, time_budget=2.0)
    (s,) = planner_stats(res)
    lengths = [r.length for r in res["rrt"]]
    assert s.runs == s.solved == 5 and s.success == 1.0
    assert s.success_low == pytest.approx(0.566, abs=1e-3) and s.success_high == 1.0
    assert s.length_median == pytest.approx(float(np.median(lengths)))
    assert s.length_q1 <= s.length_median <= s.length_q3
    assert s.length_min == pytest.approx(min(lengths))


def test_failed_runs_count_against_success() -> None:
    spec = load_map("bug_trap")
    res = compare_planners(spec, ["rrt"], runs=2, seed=0, time_budget=1e-6)
    (s,) = planner_stats(res)
    assert s.solved == 0 and s.success_low == 0.0 and np.isnan(s.length_median)


@pytest.mark.parametrize(
    ("text", "message"),
    [(" , ", "expected preset names"), ("rrt,rrt", "preset 'rrt' is given twice")],
)
def test_bad_preset_lists_are_one_line_errors(text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        parse_presets(text)


def test_unknown_preset_and_bad_run_count_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    fig = str(ROOT / "maps" / "fig3_1.yaml")
    assert main(["plan", fig, "--compare", "rrt,rrtconect"]) == 2
    assert "rrtconnect" in capsys.readouterr().err  # did you mean
    assert main(["plan", fig, "--compare", "rrt", "--runs", "0"]) == 2
    assert "--runs must be a whole number in 1..10000, got 0" in capsys.readouterr().err
