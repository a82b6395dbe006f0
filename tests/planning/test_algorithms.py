"""OMPL's geometric planners by name: every bundled preset plans an exact, valid path; any
ompl.geometric class works by its name; parameters go through OMPL's setters; the roadmap
planners, which solve in threads of their own, never deadlock on a progress callback."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from navstack.errors import ConfigError
from navstack.mission import plan_map
from navstack.planning import PlannerConfig, PlanStatus, load_preset, preset_names
from navstack.planning.algorithms import ALGORITHMS, resolve, setter_name, setters
from navstack.planning.ompl_planner import path_is_valid
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map

ROOT = Path(__file__).resolve().parents[2]
FIELD = load_map(ROOT / "maps" / "obstacle_field.yaml")


@pytest.mark.parametrize("name", preset_names())
def test_every_bundled_preset_plans_an_exact_path_that_keeps_r_plus_margin(name: str) -> None:
    # 2 s at most: the batch planners (FMT's batch of 2,000 samples, checked in Python) took
    # more than 0.5 s of wall time on a loaded 2-core machine; the rest stop at their first path
    cfg = replace(load_preset(name), time_budget=min(load_preset(name).time_budget, 2.0))
    res = plan_map(FIELD, cfg, seed=1, turning_radius=1.5 / math.pi)  # Dubins, Reeds-Shepp
    assert res.status is PlanStatus.EXACT, name
    world = World.from_map(FIELD)
    assert path_is_valid(world, res.path, FIELD.robot_radius + res.margin)
    assert res.planner == cfg.algorithm


def test_any_ompl_geometric_planner_works_by_its_class_name() -> None:
    cfg = PlannerConfig(algorithm="LBKPIECE1", range=3.0, time_budget=2.0)
    assert resolve("LBKPIECE1") == ALGORITHMS["lbkpiece1"]
    res = plan_map(FIELD, cfg, seed=0)
    assert res.status is PlanStatus.EXACT
    bfmt = resolve("BFMT")
    assert bfmt.optimizing


def test_parameters_are_set_through_the_planners_setters() -> None:
    assert setter_name("samples_per_batch") == "setSamplesPerBatch"
    assert "samples_per_batch" in setters(ALGORITHMS["bitstar"])
    assert "goal_bias" in setters(ALGORITHMS["rrt"])
    cfg = PlannerConfig(algorithm="fmt", params=(("num_samples", 300),), time_budget=2.0)
    res = plan_map(FIELD, cfg, seed=0)
    assert res.status is PlanStatus.EXACT
    assert res.vertex_count <= 302  # the batch it was given (start and goal added)
    with pytest.raises(ConfigError, match=r"'num_sample': FMT has no setNumSample .did you mean"):
        PlannerConfig(algorithm="fmt", params=(("num_sample", 300),))
    with pytest.raises(ConfigError, match=r"expected a number or true/false"):
        PlannerConfig(algorithm="fmt", params=(("num_samples", "many"),))  # type: ignore[arg-type]


def test_unknown_planners_get_a_suggestion() -> None:
    with pytest.raises(ConfigError, match=r"'rrtconect' .*did you mean 'rrtconnect'"):
        PlannerConfig(algorithm="rrtconect")
    with pytest.raises(ConfigError, match=r"not an OMPL geometric planner"):
        PlannerConfig(algorithm="PathSimplifier")


def test_a_roadmap_planner_with_a_progress_callback_does_not_deadlock() -> None:
    """PRM* grows its roadmap in a thread of its own; a Python termination condition called
    from there while the caller holds the interpreter hung for good (seen on the Bug Trap)."""
    code = (
        "from dataclasses import replace\n"
        "from navstack.mission import plan_map\n"
        "from navstack.planning import load_preset\n"
        "from navstack.world.mapfile import load_map\n"
        "spec = load_map('maps/bug_trap.yaml')\n"
        "cfg = replace(load_preset('prmstar'), time_budget=1.0)\n"
        "res = plan_map(spec, cfg, seed=0, progress=lambda t, c: None)\n"
        "print(res.status.value)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] in ("exact", "approximate")
