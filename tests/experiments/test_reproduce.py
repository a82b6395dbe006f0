"""``navstack experiment``: spec validation, claims as numbers, report folders, exit codes."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from navstack.cli import main
from navstack.errors import ConfigError
from navstack.reproduce import check_claim, load_experiment, parse_experiment, run_experiment
from navstack.reproduce.command import EXPERIMENT_DIR, spec_names
from navstack.reproduce.runner import RunOutcome, SweepResult, check_condition
from navstack.reproduce.spec import Claim, SweepDef

ROOT = Path(__file__).resolve().parents[2]


def test_every_bundled_spec_loads_and_names_a_thesis_figure() -> None:
    names = spec_names()
    assert {"fig3_1", "fig3_2", "fig3_3", "fig3_5"} <= set(names)
    for name in names:
        spec = load_experiment(EXPERIMENT_DIR / f"{name}.yaml")
        assert spec.figure and spec.claims and spec.runs
        assert any(c.metric == "min_clearance_minus_r" for c in spec.claims)


def _spec(**overrides: object) -> dict[str, object]:
    doc: dict[str, object] = {
        "figure": "x",
        "kind": "unicycle",
        "map": "../maps/fig3_1.yaml",
        "runs": [{"label": "a", "planner": "none", "duration": 30}],
        "claims": [{"run": "a", "metric": "status", "op": "==", "value": "reached_goal"}],
    }
    doc.update(overrides)
    return doc


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"kind": "unicyle"}, "kind: unknown kind 'unicyle' .did you mean 'unicycle'"),
        ({"runz": []}, "unknown key 'runz' .did you mean 'runs'"),
        ({"map": "../maps/nope.yaml"}, "map: no such file"),
        ({"runs": []}, "runs: expected a list of at least one run"),
        (
            {"runs": [{"label": "a", "lawz": "x"}]},
            r"runs\[0\]: unknown key 'lawz' .did you mean 'law'",
        ),
        ({"runs": [{"label": "a"}, {"label": "a"}]}, "label 'a' is used twice"),
        (
            {"claims": [{"run": "b", "metric": "status", "op": "==", "value": "x"}]},
            r"claims\[0\].run: no run labelled 'b'",
        ),
        (
            {"claims": [{"run": "a", "metric": "status", "op": "=>", "value": 1}]},
            r"claims\[0\].op: expected one of",
        ),
        (
            {"claims": [{"run": "a", "metric": "status", "op": ">=", "value": "x"}]},
            "a name can only be compared with == or !=",
        ),
        (
            {"thesis": [{"run": "a", "metric": "m", "op": ">=", "value": 1}]},
            r"thesis\[0\]: missing key 'quote'",
        ),
        (
            {"thesis": [{"run": "a", "metric": "m", "op": "<", "than": "b", "quote": "q"}]},
            r"thesis\[0\].than: no run labelled 'b'",
        ),
        (
            {
                "thesis": [
                    {"run": "a", "metric": "m", "op": "<", "than": "a", "value": 1, "quote": "q"}
                ]
            },
            "give 'value' or 'than', not both",
        ),
        (
            {
                "thesis": [
                    {
                        "run": "a",
                        "metric": "m",
                        "op": "<",
                        "value": 1,
                        "quote": "q",
                        "condition": "target_speed",
                    }
                ]
            },
            r"thesis\[0\].condition: no sweep of 'target_speed'; sweeps: none",
        ),
        (
            {
                "thesis": [
                    {
                        "run": "a",
                        "metric": "m",
                        "op": "<",
                        "value": 1,
                        "quote": "q",
                        "condition": True,
                    }
                ]
            },
            r"thesis\[0\].condition: expected a swept setting's name, got True",
        ),
        (
            {"sweeps": [{"setting": "speed", "from": 0, "to": 1, "step": 0.5, "runs": ["a"]}]},
            r"sweeps\[0\].setting: unicycle runs have no setting 'speed'",
        ),
        (
            {
                "sweeps": [
                    {"setting": "target_speed", "from": 1, "to": 0, "step": 0.5, "runs": ["a"]}
                ]
            },
            "expected from <= to and step > 0",
        ),
        (
            {
                "sweeps": [
                    {"setting": "target_speed", "from": 0, "to": 1, "step": 0.5, "runs": ["z"]}
                ]
            },
            r"sweeps\[0\].runs: no run labelled 'z'",
        ),
        (
            {"sweeps": [{"setting": "seed", "from": 0, "to": 1, "step": 1, "runs": ["a"]}] * 2},
            r"sweeps\[1\].setting: 'seed' is swept twice",
        ),
        (
            {
                "thesis": [
                    {"run": "a", "metric": "m", "op": "<", "value": 1, "quote": "q", "rel_tol": 0.1}
                ]
            },
            r"thesis\[0\].rel_tol: needs 'than' and op '=='",
        ),
    ],
)
def test_bad_specs_give_one_line_errors(overrides: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        parse_experiment(_spec(**overrides), EXPERIMENT_DIR / "bad.yaml")
    assert "\n" not in str(info.value) and "bad.yaml" in str(info.value)


def test_claims_hold_or_fail_on_the_numbers() -> None:
    runs = {
        "a": RunOutcome(label="a", metrics={"m": 0.5, "status": "ok"}, result=None, settings={}),
        "b": RunOutcome(label="b", metrics={"m": -0.2, "status": "ok"}, result=None, settings={}),
    }
    assert check_claim(Claim(run="a", metric="m", op=">=", value=0.0), runs).holds
    every = check_claim(Claim(run="all", metric="m", op=">=", value=0.0), runs)
    assert not every.holds and every.values == {"a": 0.5, "b": -0.2}
    assert "FAILS" in every.text() and "-0.2" in every.text()
    assert check_claim(Claim(run="all", metric="status", op="==", value="ok"), runs).holds
    # a missing metric never holds
    assert not check_claim(Claim(run="a", metric="nope", op="<", value=1.0), runs).holds


def _outcome(label: str, **metrics: object) -> RunOutcome:
    return RunOutcome(label=label, metrics=dict(metrics), result=None, settings={})


def test_thesis_results_compare_runs_and_never_fail_the_run() -> None:
    runs = {"fast": _outcome("fast", t=10.0), "slow": _outcome("slow", t=20.0)}
    faster = Claim(run="fast", metric="t", op="<", than="slow", kind="thesis", quote="q")
    assert check_claim(faster, runs).holds
    wrong = check_claim(replace(faster, run="slow", than="fast"), runs)
    assert not wrong.holds and wrong.verdict == "not reproduced"
    assert wrong.text() == "t = +20 (slow) < +10 (fast): not reproduced"
    guarantee = check_claim(Claim(run="fast", metric="t", op=">", value=15.0), runs)
    assert guarantee.verdict == "FAILS"
    # a missing metric on either side never holds
    assert not check_claim(replace(faster, metric="nope"), runs).holds
    # equal within a relative tolerance
    near = Claim(run="fast", metric="t", op="==", than="slow", rel_tol=0.5, kind="thesis")
    assert check_claim(near, runs).holds and "within 50 %: holds" in check_claim(near, runs).text()
    assert not check_claim(replace(near, rel_tol=0.4), runs).holds


def test_a_condition_is_where_the_comparison_holds_from_with_its_crossing() -> None:
    sweep = SweepDef(setting="s", values=(0.0, 0.1, 0.2, 0.3), runs=("a", "b"))
    a = [{"t": v} for v in (30.0, 25.0, 15.0, 10.0)]
    b = [{"t": 20.0} for _ in range(4)]
    result = SweepResult(sweep=sweep, metrics={"a": a, "b": b})
    claim = Claim(run="a", metric="t", op="<", than="b", kind="thesis", quote="q", condition="s")
    cond = check_condition(claim, result)
    assert cond.holds_at == (False, False, True, True) and cond.threshold == 0.2
    assert cond.crossing == pytest.approx(0.15)  # 25 -> 15 crosses 20 half way
    assert "holds for s >= 0.2 (crossing at 0.15" in cond.text()
    never = check_condition(claim, replace(result, metrics={"a": a[:2] * 2, "b": b}))
    assert never.threshold is None and "does not hold at any s" in never.text()
    # holding only in the middle of the range is no condition "from a value on"
    mid = replace(
        result, metrics={"a": [{"t": 30.0}, {"t": 10.0}, {"t": 30.0}, {"t": 30.0}], "b": b}
    )
    assert check_condition(claim, mid).threshold is None


def test_fig3_1_runs_and_writes_its_report(tmp_path: Path) -> None:
    spec = load_experiment(EXPERIMENT_DIR / "fig3_1.yaml")
    result = run_experiment(spec)
    assert result.all_hold
    assert set(result.runs) == {"sensor_noise", "saturation"}
    from navstack.reproduce import write_experiment

    files = write_experiment(tmp_path / "fig3_1", result, figures=False)
    names = {f.relative_to(tmp_path / "fig3_1").as_posix() for f in files}
    assert {"report.md", "claims.json", "metrics.csv", "saturation/metrics.json"} <= names
    doc = json.loads((tmp_path / "fig3_1" / "claims.json").read_text())
    assert doc["all_hold"] and all(c["holds"] for c in doc["claims"])
    report = (tmp_path / "fig3_1" / "report.md").read_text()
    assert "min_clearance_minus_r = +0.0" in report and "holds" in report  # a few cm clear
    # the thesis's "saturation is faster" is not reproduced at nu_d = 0, without failing
    faster = next(c for c in result.thesis if c.claim.metric == "time_to_goal")
    assert not faster.holds and faster.values["saturation"] > faster.values["sensor_noise"]
    assert "not reproduced" in report and "why not: with a static goal" in report
    cond = next(c for c in result.conditions if c.claim.metric == "time_to_goal")
    assert cond.threshold is not None and 0.2 < cond.threshold < 0.5
    assert cond.crossing is not None and cond.threshold - 0.02 <= cond.crossing <= cond.threshold
    assert "guarantees hold; thesis results:" in report
    thesis = next(t for t in doc["thesis"] if t["metric"] == "time_to_goal")
    assert thesis["outcome"] == "not reproduced" and thesis["condition"]["threshold"] > 0
    rows = (tmp_path / "fig3_1" / "sweep_target_speed.csv").read_text().splitlines()
    (speed,) = [sw for sw in spec.sweeps if sw.setting == "target_speed"]
    assert len(rows) == 1 + 2 * len(speed.values)
    # the README quotes the thresholds the sweeps find
    readme = " ".join((ROOT / "experiments" / "README.md").read_text().split())
    assert f"holds only from ν_d = {cond.threshold:.2f} m/s on" in readme
    noise = next(
        c
        for c in result.conditions
        if c.setting == "sensor_noise" and c.claim.metric == "omega_reversals_per_s"
    )
    assert noise.threshold is not None and f"from {noise.threshold:g} m on" in readme


def test_cli_exit_codes_for_a_failed_claim_and_an_unknown_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import yaml

    doc = _spec(
        map=str(ROOT / "maps" / "fig3_1.yaml"),
        claims=[{"run": "a", "metric": "switches", "op": "==", "value": 0, "why": "wrong"}],
    )
    path = tmp_path / "wrong.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    assert main(["experiment", str(path), "--out", str(out), "--no-figures"]) == 8
    text = capsys.readouterr()
    assert "FAIL switches" in text.out and "claims failed in: wrong" in text.err
    assert "0/1 guarantees hold in 1 experiment(s)" in text.out
    assert (out / "wrong" / "report.md").read_text().count("❌") == 1
    index = (out / "index.md").read_text()
    assert "0/1 guarantees hold in 1 experiments." in index
    assert "| [wrong](wrong/report.md) |" in index and "0/1 (FAILED)" in index
    assert '<a href="wrong/report.md">wrong</a>' in (out / "index.html").read_text()
    assert main(["experiment", "fig3_6"]) == 2
    err = capsys.readouterr().err
    assert "did you mean" in err and "'fig3_5'" in err
