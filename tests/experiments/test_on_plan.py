"""Unplanned obstacles placed on a trial's own plan (the stress studies), and the encounters."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.experiments.kinds import get_kind
from navstack.experiments.kinds.base import check_unplanned, place_on_plan
from navstack.experiments.params import Where
from navstack.experiments.report import build_report, summarize
from navstack.experiments.seeding import trial_seeds
from navstack.experiments.spec import load_spec
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT / "experiments" / "montecarlo" / "bug_trap_stress.yaml"


def _cfg(**over: object) -> object:
    base = {"placement": "on_plan", "count": 3, "radius": 0.6, "offset": {"uniform": [-0.4, 0.4]}}
    return check_unplanned({**base, **over}, Where("s.yaml", "params.unplanned"))


def test_on_plan_circles_sit_on_the_line_and_keep_their_gaps() -> None:
    spec = load_map(ROOT / "maps" / "fig3_1.yaml")
    static = World.from_map(spec, include_unplanned=False)
    path = np.array([spec.start, [spec.start[0] + 8.0, spec.start[1]], list(spec.goal)])
    cfg = _cfg(gap=0.8)
    placed = place_on_plan(cfg, spec, static, path, np.random.default_rng(3))  # type: ignore[arg-type]
    assert [p["id"] for p in placed] == ["on-plan-0", "on-plan-1", "on-plan-2"]
    seg = [(path[i], path[i + 1]) for i in range(2)]
    for p in placed:
        c = np.asarray(p["center"])
        # distance to the polyline: at most the offset's bound (so the line crosses r + radius)
        d = min(_to_segment(c, a, b) for a, b in seg)
        assert d <= 0.4 + 1e-9 and d < p["radius"] + spec.robot_radius
        assert math.dist(c, spec.start) > p["radius"] + spec.robot_radius + 0.5
        assert static.is_valid(tuple(c), p["radius"] + 0.8)
    for i, a in enumerate(placed):
        for b in placed[i + 1 :]:
            assert math.dist(a["center"], b["center"]) > a["radius"] + b["radius"] + 0.8
    # the same generator draws the same circles
    again = place_on_plan(cfg, spec, static, path, np.random.default_rng(3))  # type: ignore[arg-type]
    assert again == placed


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def test_on_plan_errors_name_the_field() -> None:
    with pytest.raises(
        ConfigError,
        match=r"params.unplanned.speed: unknown key 'speed'; allowed: attempts, count, gap",
    ):
        _cfg(speed=1.0)
    with pytest.raises(ConfigError, match="expected random or on_plan, got 'scatter'"):
        check_unplanned({"placement": "scatter"}, Where("s.yaml", "params.unplanned"))
    spec = load_map(ROOT / "maps" / "fig3_1.yaml")
    static = World.from_map(spec, include_unplanned=False)
    crowded = _cfg(count=40, radius=2.0, attempts=5)
    with pytest.raises(ValueError, match="could not place obstacle"):
        place_on_plan(
            crowded, spec, static, np.array([spec.start, spec.goal]), np.random.default_rng(0)
        )  # type: ignore[arg-type]


def test_a_stress_trial_flies_the_plan_its_circles_sit_on() -> None:
    spec = load_spec(SPEC)
    cell = spec.cells[0]
    kind = get_kind("unicycle_mission")
    seeds = trial_seeds(spec.master_seed, 0)
    realised = kind.sample(cell.params, cell.context, seeds.sample_rng())
    assert len(realised["unplanned"]) == 4 and isinstance(realised["plan_seed"], int)
    metrics = kind.run(realised, cell.context, seeds)
    # every circle is met: the plan it sits on is the one flown
    assert metrics["unplanned_count"] == 4 and metrics["unplanned_met"] == 4
    assert metrics["switches"] >= 4 and metrics["min_clearance_minus_r"] >= -0.001


def test_the_report_tabulates_the_encounters_per_trial() -> None:
    rows = [
        {
            "spec_name": "s",
            "kind": "unicycle_mission",
            "scenario": "bug_trap",
            "law": "saturation",
            "planner": "rrt",
            "trial_index": i,
            "status": "reached_goal",
            "min_clearance_minus_r": 0.05,
            "within_assumptions": 1,
            "assumptions": "",
            "switches": 3,
            "unplanned_met": met,
        }
        for i, met in enumerate([0, 2, 2, 3, 5])
    ]
    md = build_report(summarize(rows), [], db_name="x", figures=False).markdown()
    assert "## Unplanned obstacles met per trial" in md
    assert "| bug_trap / saturation / rrt | 5 | 0 | 2 [2, 3] | 5 | 1 / 0 / 2 / 2 |" in md
    without = [{k: v for k, v in r.items() if k != "unplanned_met"} for r in rows]
    assert (
        "Unplanned obstacles met"
        not in build_report(summarize(without), [], db_name="x", figures=False).markdown()
    )


def test_on_plan_spheres_sit_on_a_3d_plan_off_its_line_in_every_direction() -> None:
    spec = load_map(ROOT / "maps" / "fig6_3.yaml")
    static = World.from_map(spec, include_unplanned=False)
    path = np.array([spec.start, [0.0, -10.0, 8.0], list(spec.goal)])
    cfg = _cfg(count=6, radius=0.4, offset={"uniform": [-0.5, 0.5]}, gap=0.6)
    placed = place_on_plan(cfg, spec, static, path, np.random.default_rng(5))  # type: ignore[arg-type]
    assert len(placed) == 6 and all(len(p["center"]) == 3 for p in placed)
    seg = [(path[i], path[i + 1]) for i in range(2)]
    offsets = []
    for p in placed:
        c = np.asarray(p["center"])
        d = min(_to_segment(c, a, b) for a, b in seg)
        assert d <= 0.5 + 1e-9 and d < p["radius"] + spec.robot_radius
        assert static.is_valid(tuple(c), p["radius"] + 0.6)
        a, b = min(seg, key=lambda ab: _to_segment(c, *ab))
        u = (b - a) / np.linalg.norm(b - a)
        off = (c - a) - np.dot(c - a, u) * u  # the offset is normal to the segment
        offsets.append(off / max(np.linalg.norm(off), 1e-12))
    # directions about the line are drawn, not all in one plane (z components of both signs)
    zs = np.array(offsets)[:, 2]
    assert zs.min() < -0.1 and zs.max() > 0.1
    again = place_on_plan(cfg, spec, static, path, np.random.default_rng(5))  # type: ignore[arg-type]
    assert again == placed


def test_a_quad_stress_trial_flies_the_plan_its_spheres_sit_on() -> None:
    spec = load_spec(ROOT / "experiments" / "montecarlo" / "quad_field_stress.yaml")
    cell = spec.cells[0]
    kind = get_kind("quad_mission")
    seeds = trial_seeds(spec.master_seed, 1)
    realised = kind.sample(cell.params, cell.context, seeds.sample_rng())
    assert len(realised["unplanned"]) == 3 and isinstance(realised["plan_seed"], int)
    assert kind.assumptions(realised) == ""  # 2r apart, alpha-bounded: within the claim
    metrics = kind.run(realised, cell.context, seeds)
    assert metrics["unplanned_count"] == 3 and metrics["unplanned_met"] >= 2
    assert metrics["switches"] >= 2 and metrics["min_clearance_minus_r"] >= -0.001
