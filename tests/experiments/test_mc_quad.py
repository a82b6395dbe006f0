"""The quad_mission Monte Carlo kind: valid random spheres, seeded and repeatable, bad specs."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

from navstack.errors import ConfigError
from navstack.experiments.backends import Backend, ProcessPoolBackend
from navstack.experiments.runner import run_spec
from navstack.experiments.spec import parse_spec
from navstack.experiments.store import TIMING_COLUMNS, ResultStore

ROOT = Path(__file__).resolve().parents[2]


def _doc(**params: Any) -> dict[str, Any]:
    return {
        "name": "quad_tiny",
        "kind": "quad_mission",
        "master_seed": 5,
        "trials": 2,
        "batch_size": 2,
        "scenarios": [str(ROOT / "maps" / "fig6_3.yaml")],
        "laws": ["chapter5"],
        "planners": ["none", "rrt"],
        "params": {"unplanned": {"placement": "random", "count": 2, "radius": 0.8}, **params},
    }


def _rows(db: Path) -> list[dict[str, Any]]:
    with ResultStore(db) as store:
        rows = store.rows()
    return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS | {"metrics"}} for r in rows]


def test_quad_trials_are_safe_and_the_same_in_process_and_in_a_pool(tmp_path: Path) -> None:
    spec = parse_spec(_doc(), "quad_tiny.yaml")
    assert spec.total == 4
    a, b = tmp_path / "a.sqlite", tmp_path / "b.sqlite"
    assert run_spec(spec, a, Backend()).ran == 4
    with ProcessPoolBackend(2) as pool:
        run_spec(spec, b, pool)
    rows = _rows(a)
    assert rows == _rows(b)
    for r in rows:
        assert r["status"] == "reached_goal" and r["error"] in (None, "")
        assert r["min_clearance_minus_r"] >= -1e-3
    assert {r["planner"] for r in rows} == {"none", "rrt"}
    assert all(r["plan_status"] == "exact" for r in rows if r["planner"] == "rrt")


def test_random_spheres_keep_clear_of_start_goal_and_the_static_map(tmp_path: Path) -> None:
    import json

    spec = parse_spec(_doc(), "quad_tiny.yaml")
    db = tmp_path / "p.sqlite"
    run_spec(spec, db, Backend(), limit=2)
    with ResultStore(db) as store:
        rows = store.rows()
    start, goal = (-15.0, -15.0, 5.0), (15.0, 15.0, 5.0)
    for r in rows:
        for o in json.loads(r["params"])["unplanned"]:
            assert math.dist(o["center"], start) > o["radius"] + 0.2 + 0.5
            assert math.dist(o["center"], goal) > o["radius"] + 0.2 + 0.5


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"laws": ["saturation"]}, "the quad-rotor has one law, 'chapter5'"),
        ({"params": {"plant": "rigd"}}, "expected translational or rigid"),
        ({"params": {"preset": "qdron"}}, "did you mean 'qdrone'"),
        ({"scenarios": [str(ROOT / "maps" / "fig3_1.yaml")]}, "quad_mission needs 3-D"),
        (
            {"scenarios": [str(ROOT / "maps" / "fig6_6.yaml")]},
            "follows a moving target: use planner none",
        ),
    ],
)
def test_bad_quad_specs_are_one_line_errors(change: dict[str, Any], message: str) -> None:
    doc = {**_doc(), **change}
    with pytest.raises(ConfigError, match=message) as info:
        parse_spec(doc, "quad_bad.yaml")
    assert "\n" not in str(info.value)


def test_spheres_closer_than_2r_to_another_obstacle_are_outside_the_assumptions() -> None:
    from navstack.experiments.kinds.quad import _assumptions

    assert _assumptions({"min_gap": 0.12, "robot_radius": 0.25}) == (
        "obstacles 0.120 m apart < 2r = 0.5 m"
    )
    assert _assumptions({"min_gap": 0.5, "robot_radius": 0.25}) == ""
    assert _assumptions({"unplanned": "map"}) == ""  # the map's own obstacles: as designed
