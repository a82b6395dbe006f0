"""Monte Carlo reports: Wilson interval, grouping, violations, Markdown/HTML/figures, CSV, and
the OMPL benchmark log converted by OMPL's own tool."""

from __future__ import annotations

import argparse
import csv
import math
import sqlite3
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from navstack.experiments import command
from navstack.experiments.backends import Backend
from navstack.experiments.report import build_report, summarize
from navstack.experiments.runner import run_spec
from navstack.experiments.spec import parse_spec
from navstack.experiments.stats import Z95, wilson_interval
from navstack.experiments.store import ResultStore
from navstack.viz.montecarlo import box_figure, clearance_histogram, success_figure

ROOT = Path(__file__).resolve().parents[2]


def _brute_wilson(k: int, n: int) -> tuple[float, float]:
    """The Wilson interval by definition: every p with |k/n - p| <= z sqrt(p (1 - p) / n)."""
    p = np.linspace(0.0, 1.0, 200_001)
    ok = np.abs(k / n - p) <= Z95 * np.sqrt(p * (1 - p) / n)
    return float(p[ok].min()), float(p[ok].max())


@pytest.mark.parametrize(("k", "n"), [(0, 10), (10, 10), (5, 10), (973, 1000), (1, 3)])
def test_wilson_interval_matches_its_definition(k: int, n: int) -> None:
    lo, hi = wilson_interval(k, n)
    blo, bhi = _brute_wilson(k, n)
    assert lo == pytest.approx(blo, abs=2e-5) and hi == pytest.approx(bhi, abs=2e-5)
    assert lo <= k / n <= hi


def test_wilson_interval_hand_values() -> None:
    z2 = Z95**2
    assert wilson_interval(0, 10) == pytest.approx((0.0, z2 / (10 + z2)))
    assert wilson_interval(10, 10) == pytest.approx((10 / (10 + z2), 1.0))
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def _row(
    i: int, status: str, mcr: float | None, *, within: bool = True, **kw: Any
) -> dict[str, Any]:
    row: dict[str, Any] = {
        "spec_name": "s",
        "kind": "unicycle_mission",
        "scenario": "bug_trap",
        "law": "saturation",
        "planner": "rrt",
        "trial_index": i,
        "status": status,
        "min_clearance_minus_r": mcr,
        "within_assumptions": int(within),
        "assumptions": "" if within else "disturbance bound 0.05 > δ̄ = 0.03",
        "seed_sample": 100 + i,
        "seed_sim": 200 + i,
        "seed_planner": 300 + i,
        "time_to_goal": 50.0 + i if status == "reached_goal" else None,
        "path_length": 60.0 if status == "reached_goal" else 10.0,
        "switches": i,
        "planning_time": 0.01,
        "compute_time_per_tick": 5e-5,
    }
    row.update(kw)
    return row


def test_summary_counts_violations_and_keeps_outside_trials_apart() -> None:
    rows = [
        _row(0, "reached_goal", 0.05),
        _row(1, "reached_goal", 0.02),
        _row(2, "stalled", 0.1),
        _row(3, "error", None, within_assumptions=None, assumptions=None),
        _row(4, "avoidance_violation", -0.01, within=False),
        _row(5, "reached_goal", -0.002, within=False),  # below -1e-3: a violation too
        _row(6, "collision", -0.35, within=False),
        _row(7, "reached_goal", 0.2, within=False),
    ]
    inside, outside = summarize(rows)
    assert inside.within and not outside.within
    assert (inside.n, inside.errors, inside.ran, inside.successes) == (4, 1, 3, 2)
    assert inside.success_rate == pytest.approx(2 / 3)
    assert (inside.success_low, inside.success_high) == pytest.approx(wilson_interval(2, 3))
    assert inside.violations == 0 and inside.worst_clearance_minus_r == pytest.approx(0.02)
    assert inside.worst_trial == 1
    assert inside.statuses == {"error": 1, "reached_goal": 2, "stalled": 1}
    assert (outside.violations, outside.collisions) == (3, 1)
    assert outside.worst_clearance_minus_r == pytest.approx(-0.35) and outside.worst_trial == 6
    assert [v["trial_index"] for v in outside.violating] == [4, 5, 6]
    assert outside.violating[0]["seed_sim"] == 204
    assert outside.reasons == ("disturbance bound 0.05 > δ̄ = 0.03",)
    np.testing.assert_allclose(inside.samples["time_to_goal"], [50.0, 51.0])
    rep = build_report([inside, outside], [], db_name="x.sqlite", figures=False)
    md = rep.markdown()
    assert (
        "0 violation(s) in 3 trial(s) (violation rate below 56.1 % (Wilson 95 % upper bound)), "
        "worst min clearance − r = 0.02000 m (trial 1): holds" in md
    )
    assert "⚠ OUTSIDE: disturbance bound 0.05 > δ̄ = 0.03" in md
    assert md.count("| s | unicycle_mission | bug_trap |") == 2
    assert "| bug_trap / saturation / rrt (outside) | 4 | avoidance_violation |" in md
    failing = build_report([summarize(rows[4:5])[0]], [], db_name="x", figures=False)
    assert "FAILS" not in failing.markdown()  # outside the assumptions: not part of the claim
    # no trial within the assumptions: the claim is untested, not "0 in 0: holds"
    assert "no trials within the assumptions, so the claim is not tested" in failing.markdown()
    assert "0 violation(s) in 0 trial(s)" not in failing.markdown()
    bad = summarize([_row(0, "avoidance_violation", -0.01)])
    assert "1 violation(s) in 1 trial(s)" in build_report(bad, [], db_name="x").markdown()
    assert "FAILS" in build_report(bad, [], db_name="x").markdown()


def test_outside_reasons_merge_into_ranges() -> None:
    from navstack.experiments.report import merge_reasons

    reasons = ["disturbance bound 0.05 > δ̄ = 0.03", "disturbance bound 0.0412 > δ̄ = 0.03"]
    assert merge_reasons(reasons) == "disturbance bound 0.0412–0.05 > δ̄ = 0.03"
    assert merge_reasons(reasons[:1]) == "disturbance bound 0.05 > δ̄ = 0.03"
    assert merge_reasons(["a 1", "b 2", "a 3"]) == "a 1–3 or b 2"
    assert merge_reasons(["a 1", "b 2", "c 3", "d 4"]) == "a 1 (+3 other reason(s))"


def test_two_versions_of_a_spec_are_not_mixed() -> None:
    rows = [
        _row(0, "reached_goal", 0.1, spec_hash="aaaaaaaa11"),
        _row(0, "stalled", 0.1, spec_hash="bbbbbbbb22"),
    ]
    assert [g.spec for g in summarize(rows)] == ["s@aaaaaaaa", "s@bbbbbbbb"]
    assert [g.spec for g in summarize(rows[:1])] == ["s"]


def test_figures_draw_every_group() -> None:
    rows = [_row(i, "reached_goal", 0.01 * i) for i in range(5)]
    rows += [_row(9, "stalled", -0.01, within=False)]
    groups = summarize(rows)
    fig = success_figure(groups)
    gids = {a.get_gid() for a in fig.axes[0].patches}
    assert {
        "success:bug_trap / saturation / rrt",
        "success:bug_trap / saturation / rrt (outside)",
    } <= gids
    hist = clearance_histogram(groups)
    assert any(line.get_gid() == "zero" for line in hist.axes[0].lines)
    assert {p.get_gid() for p in hist.axes[0].patches} == {
        g.label and f"hist:{g.label}" for g in groups
    }
    box = box_figure(groups, "time_to_goal", "s")
    labels = [t.get_text() for t in box.axes[0].get_yticklabels()]
    assert labels == [
        "bug_trap / saturation / rrt (n = 5)",
        "bug_trap / saturation / rrt (outside) (n = 0)",
    ]


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    db = tmp_path_factory.mktemp("mc") / "r.sqlite"
    doc = {
        "name": "report_test",
        "description": "two planners, two trials above alpha",
        "kind": "unicycle_mission",
        "master_seed": 4,
        "trials": 3,
        "batch_size": 3,
        "scenarios": [str(ROOT / "maps" / "bug_trap.yaml")],
        "laws": ["saturation"],
        "planners": ["rrt", "rrt_raw"],
        "params": {
            "duration": 3.0,
            "extend_duration": False,
            "unplanned": {"placement": "random", "count": 3, "radius": 0.6},
        },
        "overrides": {4: {"disturbance_bound": 0.05}, 5: {"disturbance_bound": 0.05}},
    }
    run_spec(parse_spec(doc, "report_test.yaml"), db, Backend())
    return db


def _cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="navstack")
    sub = parser.add_subparsers(dest="verb", required=True)
    command.add_parser(sub)
    return command.run(parser.parse_args(argv))


def test_report_cli_writes_markdown_html_figures_and_csv(results: Path, tmp_path: Path) -> None:
    out = tmp_path / "rep"
    csv_path = tmp_path / "rows.csv"
    assert _cli(["report", str(results), "--out", str(out), "--csv", str(csv_path)]) == 0
    md = (out / "report.md").read_text()
    assert "# Monte Carlo report: report_test" in md
    assert "violation(s) in 4 trial(s)" in md  # trials 4 and 5 are outside the assumptions
    assert "## ⚠ Outside the thesis's assumptions" in md
    assert md.count("⚠ OUTSIDE: disturbance bound 0.05 > δ̄ = 0.03") == 2
    for name in ("success.png", "min_clearance.png", "time_to_goal.png", "planning_time.png"):
        assert (out / name).stat().st_size > 1000 and f"({name})" in md
    # the trials' unplanned circles: how many each met, per group
    assert "## Unplanned obstacles met per trial" in md
    assert "| group | trials | min | median [IQR] | max | trials meeting 0 / 1 / 2 / ≥ 3 |" in md
    page = (out / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and page.count("<table>") == 4
    with open(csv_path, newline="") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == 6 and {"trial_index", "seed_sim", "min_clearance_minus_r"} <= set(table[0])


def test_parquet_export_holds_the_csv_rows(results: Path, tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    csv_path, pq_path = tmp_path / "rows.csv", tmp_path / "rows.parquet"
    argv = ["report", str(results), "--out", str(tmp_path / "rep")]
    assert _cli([*argv, "--csv", str(csv_path), "--parquet", str(pq_path)]) == 0
    table = pq.read_table(pq_path).to_pylist()
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(table) == len(rows) == 6
    assert [r["trial_index"] for r in table] == [int(r["trial_index"]) for r in rows]
    assert [r["min_clearance_minus_r"] for r in table] == [
        float(r["min_clearance_minus_r"]) for r in rows
    ]


def test_report_of_an_unknown_spec_is_a_one_line_error(results: Path, tmp_path: Path) -> None:
    with pytest.raises(Exception, match=r"no spec 'nope'; stored: report_test$"):
        _cli(["report", str(results), "--out", str(tmp_path), "--spec", "nope"])


def test_arena_log_converts_with_ompl_benchmark_statistics(results: Path, tmp_path: Path) -> None:
    log, arena = tmp_path / "runs.log", tmp_path / "arena.db"
    argv = ["report", str(results), "--out", str(tmp_path / "r"), "--no-figures"]
    assert _cli([*argv, "--arena", str(log)]) == 0
    proc = subprocess.run(
        [sys.executable, "-m", "ompl.ompl_benchmark_statistics", str(log), "-d", str(arena)],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    con = sqlite3.connect(arena)
    planners = dict(con.execute("SELECT id, name FROM plannerConfigs").fetchall())
    assert sorted(planners.values()) == ["geometric_rrt", "geometric_rrt_raw"]
    cols = {r[1] for r in con.execute("PRAGMA table_info(runs)")}
    assert {"time", "solved", "status", "solution_length", "simplified_solution_length"} <= cols
    runs = con.execute("SELECT plannerid, time, solved, status, seed FROM runs").fetchall()
    (exp,) = con.execute("SELECT name, seed FROM experiments").fetchall()
    con.close()
    assert exp == ("report_test_bug_trap", "4")
    with ResultStore(results) as store:
        rows = store.rows()
    assert len(runs) == len(rows) == 6
    expected = sorted((r["planner"], round(r["planning_time"], 6), r["seed_planner"]) for r in rows)
    got = sorted((planners[p][len("geometric_") :], round(t, 6), s) for p, t, _, _, s in runs)
    assert got == expected
    assert all(solved == 1 and status == 6 for _, _, solved, status, _ in runs)


def test_a_group_where_no_trial_ran_says_no_trials_in_every_cell(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Every trial of the group raised: its count cells, the batch's outcome line, the safety
    line and the fault table say "no trials", never a 0 count or "holds" over none."""
    from navstack.experiments.command import outcome_line
    from navstack.experiments.fault_report import fault_table, summarize_faults
    from navstack.experiments.report import claim_text, summary_row

    rows = [_row(i, "error", None, params={"faults": {"dropout": 5}}) for i in range(3)]
    (g,) = summarize(rows)
    assert (g.n, g.ran, g.errors) == (3, 0, 3)
    cells = dict(zip(("collisions", "violations"), summary_row(g)[10:12], strict=True))
    assert cells == {"collisions": "no trials", "violations": "no trials"}
    assert outcome_line(g).endswith("no trials ran (3 raised)")
    assert "violation(s)" not in outcome_line(g)
    text = claim_text([g])
    assert "no trials within the assumptions" in text and "holds" not in text
    (f,) = summarize_faults(rows)
    _, (cells_f,) = fault_table([f])
    assert cells_f[4] == "no trials" and cells_f[6] == "no trials" and cells_f[5] == "–"
    md = build_report([g], [], db_name="x", figures=False).markdown()
    assert "holds" not in md and "| no trials | no trials |" in md


def test_committed_reports_claim_nothing_over_zero_trials() -> None:
    """No committed Monte Carlo report states a result over 0 trials (the wording the report
    writer once printed, ``0 violation(s) in 0 trial(s) ...: holds``)."""
    reports = sorted((ROOT / "experiments" / "montecarlo" / "reports").glob("*/report.*"))
    assert len(reports) >= 20
    stale = [
        str(p.relative_to(ROOT))
        for p in reports
        if p.suffix in (".md", ".html") and "in 0 trial(s)" in p.read_text(encoding="utf-8")
    ]
    assert stale == []
