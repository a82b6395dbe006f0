"""The avoidance layer as a Monte Carlo axis (``layers:``) and the comparison report."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import pytest
import yaml

from navstack.errors import ConfigError
from navstack.experiments.backends import Backend
from navstack.experiments.compare import compare, main, write_comparison
from navstack.experiments.report import load_rows, summarize
from navstack.experiments.runner import run_spec
from navstack.experiments.spec import load_spec, parse_spec
from navstack.experiments.store import ResultStore

ROOT = Path(__file__).resolve().parents[2]
MC = ROOT / "experiments" / "montecarlo"


def _doc(**top: Any) -> dict[str, Any]:
    doc: dict[str, Any] = {
        "name": "layers_tiny",
        "kind": "unicycle_mission",
        "master_seed": 11,
        "trials": 1,
        "batch_size": 3,
        "scenarios": [str(ROOT / "maps" / "fig3_1.yaml")],
        "laws": ["saturation"],
        "planners": ["none"],
        "layers": ["shared", "cbf", "apf"],
        "params": {"duration": 40.0, "dt": 0.02},
    }
    doc.update(top)
    return doc


def test_specs_without_layers_keep_their_hashes() -> None:
    """The hashes in the committed reports (reports/*/report.md) of specs written before the
    layer axis existed. Quad specs change hash with the avoidance command's settings, which
    change their results: the multi-obstacle command, then p_n's own hold
    (``QuadAvoidanceConfig.hold_pn``), with which their reports were re-run. The slide
    (``QuadAvoidanceConfig.slide``, issue 14, on by default) stays out of the hash when off.
    Committed specs that pin ``follow: waypoints``, ``replan: false`` and (quad-rotor)
    ``slide: false`` keep their hashes. The planning effort budget changed every planning
    preset's stop rule (``PlannerConfig.effort``, the wall clock a fail-safe), so the specs
    that plan have new hashes; their committed reports keep the ones they were run with
    (bug_trap_1000 8967987d9e7c46b9, bug_trap_laws 82f283b89e48018d, quad_field_1000
    7c21c98b8fa13b84, compare_forest efe2b876fcccda89): the same plans where every solve ended
    by the planner's own stop, as theirs did."""
    # bug_trap_1000 was re-run with path following and replanning
    assert load_spec(MC / "bug_trap_1000.yaml").spec_hash == "b12633e6b848dfd4"
    assert load_spec(MC / "bug_trap_laws.yaml").spec_hash == "6fe1434e798677ef"
    assert load_spec(MC / "quad_field_1000.yaml").spec_hash == "b354a85c356e7cc5"
    # fields added later with a default (a map's motion, a run's faults) leave hashes alone
    assert load_spec(MC / "faults_unicycle.yaml").spec_hash == "6407aaa4978060b5"
    assert load_spec(MC / "compare_forest.yaml").spec_hash == "c09bde95e65465e0"
    assert load_spec(MC / "compare_quad_field.yaml").spec_hash == "ea33e86a05b26ccc"
    assert load_spec(MC / "faults_quad.yaml").spec_hash == "a197ea0b7390adef"
    spec = load_spec(MC / "bug_trap_1000.yaml")
    assert {c.layer for c in spec.cells} == {"shared"}
    assert all("layer" not in c.params for c in spec.cells)
    laws = load_spec(MC / "bug_trap_laws.yaml")  # 4 combinations, one layer: seeded as before
    assert all(laws.cell_of(i).seed_index(i) == i for i in range(40))


def test_the_layers_of_a_combination_share_seeds() -> None:
    doc = _doc(scenarios=[str(ROOT / "maps" / f) for f in ("fig3_1.yaml", "obstacle_field.yaml")])
    spec = parse_spec(doc, "tiny.yaml")  # 2 scenarios x 3 layers
    base = parse_spec(_doc(scenarios=doc["scenarios"], layers=["shared"]), "base.yaml")
    for i in range(30):
        cell = spec.cell_of(i)
        k = i // len(spec.cells)
        twin = k * len(base.cells) + cell.seed_cell  # the same trial without the layer axis
        assert cell.seed_index(i) == twin
        assert base.cell_of(twin).scenario == cell.scenario


def test_layers_multiply_the_cells_and_change_the_hash() -> None:
    spec = parse_spec(_doc(), "tiny.yaml")
    assert [c.layer for c in spec.cells] == ["shared", "cbf", "apf"]
    assert "layer" not in spec.cells[0].params and spec.cells[1].params["layer"] == "cbf"
    alone = parse_spec(_doc(layers=["shared"]), "tiny.yaml")
    assert alone.spec_hash != spec.spec_hash
    no_key = _doc()
    del no_key["layers"]
    assert parse_spec(no_key, "tiny.yaml").spec_hash == alone.spec_hash  # default [shared]


def test_unknown_layers_are_one_line_errors_with_did_you_mean() -> None:
    with pytest.raises(ConfigError, match=r"layers: unknown avoidance layer 'cbff'.*'cbf'"):
        parse_spec(_doc(layers=["cbff"]), "tiny.yaml")
    quad = _doc(
        kind="quad_mission",
        scenarios=[str(ROOT / "maps" / "fig6_7.yaml")],
        laws=["chapter5"],
        layers=["dwa"],
        params={},
    )
    with pytest.raises(ConfigError, match="layers: unknown quad avoidance layer 'dwa'"):
        parse_spec(quad, "quad.yaml")
    with pytest.raises(ConfigError, match="names must not repeat"):
        parse_spec(_doc(layers=["cbf", "cbf"]), "tiny.yaml")


def test_each_layer_runs_its_trial_and_the_report_keeps_them_apart(tmp_path: Path) -> None:
    spec = parse_spec(_doc(), "tiny.yaml")
    db = tmp_path / "l.sqlite"
    assert run_spec(spec, db, Backend()).ran == 3
    with ResultStore(db) as store:
        rows, specs = load_rows(store)
    by_layer = {r["param_layer"]: r for r in rows}
    assert set(by_layer) == {"shared", "cbf", "apf"}
    for r in rows:
        assert r["status"] == "reached_goal" and r["layer"] == r["param_layer"]
        assert r["min_clearance_minus_r"] > 0.0
    # same seeds, different layers: different runs
    assert by_layer["cbf"]["seed_sim"] == by_layer["shared"]["seed_sim"]
    assert by_layer["cbf"]["time_to_goal"] != by_layer["shared"]["time_to_goal"]
    # the general report labels the law with the layer
    assert {g.law for g in summarize(rows)} == {
        "saturation",
        "saturation [cbf]",
        "saturation [apf]",
    }
    groups = compare(rows, specs)
    assert [g.layer for g in groups] == ["shared", "cbf", "apf"]
    for g in groups:
        assert g.n == 1 and g.planned == 1 and g.successes == 1
        ratio = float(g.samples["path_ratio"][0])  # against the straight line (no plan)
        assert 1.0 <= ratio < 1.3
        assert 0.0 < float(g.samples["intervened"][0]) < 1.0
    files = write_comparison(db, tmp_path / "rep", figures=True)
    assert {f.name for f in files} == {"report.md", "table.csv", "success.png", "clearance.png"}
    with (tmp_path / "rep" / "table.csv").open(encoding="utf-8") as fh:
        table = list(csv.DictReader(fh))
    assert [t["layer"] for t in table] == ["shared", "cbf", "apf"]
    assert table[0]["trials"] == "1 / 1" and table[0]["success (Wilson 95 %)"].startswith("100.0 %")
    assert "| fig3_1 | cbf | none | 1 / 1 |" in (tmp_path / "rep" / "report.md").read_text()


def test_quad_layer_in_a_spec(tmp_path: Path) -> None:
    doc = _doc(
        name="quad_layers_tiny",
        kind="quad_mission",
        scenarios=[str(ROOT / "maps" / "fig6_7.yaml")],
        laws=["chapter5"],
        layers=["cbf"],
        params={"plant": "translational", "duration": 25.0},
    )
    spec = parse_spec(doc, "quad.yaml")
    assert spec.cells[0].context.run.layer == "cbf"
    db = tmp_path / "q.sqlite"
    assert run_spec(spec, db, Backend()).ran == 1
    with ResultStore(db) as store:
        (row,) = store.rows()
    # the CBF filter passes Fig 6.7's wall_b on the far side, a few mm beyond the map's bounds
    assert row["param_layer"] == "cbf" and row["status"] == "out_of_bounds"
    assert row["min_clearance_minus_r"] > 0.0


def test_compare_command_errors_are_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([str(tmp_path / "missing.sqlite"), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("compare: ") and err.count("\n") == 1


def test_one_command_runs_the_specs_and_writes_the_report(tmp_path: Path) -> None:
    import yaml

    spec = tmp_path / "tiny.yaml"
    spec.write_text(yaml.safe_dump(_doc(layers=["shared", "cbf"])), encoding="utf-8")
    db, out = tmp_path / "c.sqlite", tmp_path / "rep"
    args = [str(db), "--out", str(out), "--no-figures", "--workers", "0", "--run", str(spec)]
    assert main(args) == 0
    assert "| fig3_1 | cbf | none | 1 / 1 |" in (out / "report.md").read_text()
    assert main(args) == 0  # resumes: nothing left to run, the same report
    with ResultStore(db) as store:
        assert len(store.rows()) == 2


def test_a_quad_spec_without_the_slide_pin_flies_the_slide_and_changes_hash() -> None:
    """``slide: false`` (pinned in the committed quad studies) is the thesis's avoidance and
    leaves the hash alone; without the pin the default (the slide, with the bounds) runs,
    under another hash."""
    doc = yaml.safe_load((MC / "quad_field_1000.yaml").read_text())
    doc["scenarios"] = [str(ROOT / "maps" / "fig6_7.yaml")]
    pinned = parse_spec(doc, "pinned.yaml")
    assert all(c.context.run.avoidance.slide is False for c in pinned.cells)
    del doc["params"]["slide"]
    default = parse_spec(doc, "default.yaml")
    assert all(c.context.run.avoidance.slide is True for c in default.cells)
    assert default.spec_hash != pinned.spec_hash
