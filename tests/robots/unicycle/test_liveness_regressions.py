"""Liveness regressions (issue 14): maps on which a mission once did not reach the goal
although a path with clearance >= r exists (found by the Monte Carlo liveness suite or the
random-map search of ``experiments/montecarlo/liveness_stuck.yaml``).

Each is ``tests/regressions/liveness/<name>.yaml`` (the trial's whole map: its random field
as static obstacles, its start and goal) plus an entry in
``tests/regressions/liveness/runs.yaml`` (law, planner or ``none``, the simulation's and the
planner's seeds, the disturbance bound, why it failed). Replayed as the trial ran it, each
must now reach the goal without entering the avoidance region.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from navstack.mission import run_mission
from navstack.planning import load_preset
from navstack.robots.unicycle.result import SimResult
from navstack.robots.unicycle.scenario import RunSpec
from navstack.sequencing import SequencerConfig
from navstack.sequencing.navigator import ReplanConfig
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.mapdump import map_document
from navstack.world.mapfile import load_map
from navstack.world.spec import MapSpec

LIVENESS = Path(__file__).resolve().parents[2] / "regressions" / "liveness"
TOLERANCE = 1e-3


def save_liveness_regression(name: str, spec: MapSpec, entry: dict[str, Any]) -> None:
    """Write ``spec`` as ``<name>.yaml`` and ``entry`` (law, planner, seed, planner_seed,
    disturbance_bound, duration, why) under ``name`` in ``runs.yaml``."""
    LIVENESS.mkdir(parents=True, exist_ok=True)
    doc = map_document(spec)
    doc["name"] = name
    (LIVENESS / f"{name}.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    index = LIVENESS / "runs.yaml"
    runs = yaml.safe_load(index.read_text()) if index.exists() else {}
    runs[name] = entry
    index.write_text(yaml.safe_dump(runs, sort_keys=True))


def _entries() -> list[tuple[str, dict[str, Any]]]:
    index = LIVENESS / "runs.yaml"
    if not index.exists():
        return []
    return sorted(yaml.safe_load(index.read_text()).items())


def replay(name: str, entry: dict[str, Any]) -> SimResult:
    """Run the regression ``name`` as its trial ran (path following and replanning)."""
    spec = load_map(LIVENESS / f"{name}.yaml")
    planner = None if entry["planner"] == "none" else load_preset(entry["planner"])
    run = RunSpec(
        law=entry["law"],
        seed=int(entry["seed"]),
        disturbance_bound=float(entry["disturbance_bound"]),
        sim=SimConfig(duration=float(entry["duration"])),
    )
    mission = run_mission(
        spec,
        run,
        planner,
        use_planner=planner is not None,
        planner_seed=int(entry["planner_seed"]),
        sequencer=SequencerConfig(follow="path"),
        replan=ReplanConfig(enabled=True),
        extend_duration=True,
    )
    assert isinstance(mission.sim, SimResult), mission.metrics()
    return mission.sim


_ENTRIES = _entries()


@pytest.mark.parametrize(("name", "entry"), _ENTRIES, ids=[n for n, _ in _ENTRIES])
def test_liveness_regression_reaches_the_goal_safely(name: str, entry: dict[str, Any]) -> None:
    res = replay(name, entry)
    m = res.metrics()
    assert res.status is ExitStatus.REACHED_GOAL, (name, entry["why"], res.status, m)
    assert m.min_clearance_minus_r >= -TOLERANCE, m
