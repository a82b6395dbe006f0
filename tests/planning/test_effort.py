"""The effort budget: a solve stopped by counted validity checks is a function of the seed, not
of the machine's speed; the result says what stopped it."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.mission import plan_map
from navstack.planning import PlannerConfig, PlanResult, PlanStatus, plan
from navstack.planning.config import DEFAULT_EFFORT
from navstack.planning.margins import plan_with_margins
from navstack.planning.presets import parse_preset
from navstack.planning.turning import plan_turning
from navstack.planning.types import StopReason
from navstack.world.fcl_world import World
from navstack.world.mapfile import load_map
from navstack.world.shapes import Box

MAPS = Path(__file__).resolve().parents[2] / "maps"
START, GOAL, R = (2.0, 2.0), (15.0, 15.0), 0.3
SLEEP = 3e-4
"""Seconds added to each validity check by the slowed worlds (a check itself takes ~30-70 us)."""


def _walls() -> list[Box]:
    """Four walls closed round (15, 15): the goal cannot be reached."""
    return [
        Box(id="s", center=(15.0, 12.5), size=(6.0, 1.0)),
        Box(id="n", center=(15.0, 17.5), size=(6.0, 1.0)),
        Box(id="w", center=(12.5, 15.0), size=(1.0, 6.0)),
        Box(id="e", center=(17.5, 15.0), size=(1.0, 6.0)),
    ]


class _SlowWorld(World):
    """The same FCL world with every state and segment check made slower by :data:`SLEEP`."""

    def is_valid(self, p: Sequence[float], radius: float = 0.0) -> bool:
        time.sleep(SLEEP)
        return super().is_valid(p, radius)

    def segment_valid(self, a: Sequence[float], b: Sequence[float], radius: float = 0.0) -> bool:
        time.sleep(SLEEP)
        return super().segment_valid(a, b, radius)


def _world(slow: bool = False) -> World:
    cls = _SlowWorld if slow else World
    return cls(_walls(), dim=2, bounds_low=(0.0, 0.0), bounds_high=(20.0, 20.0))


def _same_plan(a: PlanResult, b: PlanResult) -> bool:
    return (
        np.array_equal(a.path, b.path)
        and np.array_equal(a.raw_path, b.raw_path)
        and np.array_equal(a.tree.vertices, b.tree.vertices)
        and a.checks == b.checks
        and a.stop is b.stop
    )


def test_a_slowed_solve_gives_the_same_plan_under_an_effort_budget_but_not_a_time_budget() -> None:
    effort = PlannerConfig(range=5.0, effort=1500, time_budget=60.0)
    fast = plan(_world(), START, GOAL, radius=R, config=effort, seed=7)
    slow = plan(_world(slow=True), START, GOAL, radius=R, config=effort, seed=7)
    assert fast.stop is StopReason.EFFORT and fast.status is PlanStatus.APPROXIMATE
    assert _same_plan(fast, slow) and fast.vertex_count == slow.vertex_count
    assert slow.planning_time > 1500 * SLEEP > 3 * fast.planning_time  # it was slowed down
    # the control: the same two worlds under a time budget do different amounts of work, so
    # the comparison above would fail if the wall clock leaked into the effort-budget solve
    timed = PlannerConfig(range=5.0, effort=None, time_budget=0.2)
    fast_t = plan(_world(), START, GOAL, radius=R, config=timed, seed=7)
    slow_t = plan(_world(slow=True), START, GOAL, radius=R, config=timed, seed=7)
    assert fast_t.stop is StopReason.TIME and slow_t.stop is StopReason.TIME
    assert slow_t.checks < fast_t.checks / 2 and slow_t.vertex_count < fast_t.vertex_count


def test_an_unsolvable_rrt_query_stops_at_exactly_the_effort_budget() -> None:
    for effort in (1, 2, 500, 4321):
        cfg = PlannerConfig(range=5.0, effort=effort, time_budget=60.0)
        res = plan(_world(), START, GOAL, radius=R, config=cfg, seed=1)
        # RRT asks one check of the start, then one motion check per iteration, and the stop
        # condition is tested before every iteration: the solve stops at the budget exactly
        assert res.checks == effort and res.stop is StopReason.EFFORT
        assert res.status is not PlanStatus.EXACT and res.vertex_count <= effort
        assert res.planning_time < 30.0


def test_a_tiny_time_budget_is_not_reached_when_the_effort_budget_stops_first() -> None:
    cfg = PlannerConfig(range=5.0, effort=40, time_budget=5.0)
    first = plan(_world(slow=True), START, GOAL, radius=R, config=cfg, seed=2)
    again = plan(_world(slow=True), START, GOAL, radius=R, config=cfg, seed=2)
    assert first.stop is StopReason.EFFORT and first.planning_time < 1.0
    assert _same_plan(first, again) and first.checks == 40


def test_planners_with_several_checks_per_iteration_stop_just_past_the_budget() -> None:
    for algorithm, extra in (("rrtstar", {"stop_at_first": False}), ("rrtconnect", {})):
        cfg = PlannerConfig(algorithm=algorithm, range=5.0, effort=2000, time_budget=60.0, **extra)
        a = plan(_world(), START, GOAL, radius=R, config=cfg, seed=4)
        b = plan(_world(slow=True), START, GOAL, radius=R, config=cfg, seed=4)
        assert a.stop is StopReason.EFFORT and 2000 <= a.checks < 2100, algorithm
        assert _same_plan(a, b), algorithm


def test_a_threaded_planner_is_stopped_by_the_effort_budget_too() -> None:
    cfg = PlannerConfig(algorithm="prmstar", effort=2000, time_budget=30.0)
    res = plan(_world(), START, GOAL, radius=R, config=cfg, seed=0)
    assert res.stop is StopReason.EFFORT and res.checks >= 2000
    assert res.planning_time < 15.0  # stopped through terminate(), not by the fail-safe


def test_a_dubins_solve_counts_its_state_checks_and_stops_repeatably() -> None:
    cfg = PlannerConfig(state_space="dubins", turning_radius=0.5, effort=3000, time_budget=60.0)

    def run(slow: bool) -> PlanResult:
        world = _world(slow=slow)
        return plan_turning(
            world, START, GOAL, start_heading=0.0, radius=R, config=cfg, seed=5
        )  # fmt: skip

    fast, slow = run(False), run(True)
    assert fast.stop is StopReason.EFFORT and 3000 <= fast.checks < 3300
    assert _same_plan(fast, slow)


def test_the_stop_reason_says_what_ended_the_solve() -> None:
    spec = load_map(MAPS / "bug_trap.yaml")
    solved = plan_map(spec, PlannerConfig(range=5.0), seed=3)
    assert solved.status is PlanStatus.EXACT and solved.stop is StopReason.SOLVED
    assert 0 < solved.checks < DEFAULT_EFFORT and not solved.time_limited
    iters = PlannerConfig(algorithm="rrtstar", range=5.0, stop_at_first=False, iterations=60)
    assert plan_map(spec, iters, seed=3).stop is StopReason.ITERATIONS
    timed = PlannerConfig(range=5.0, effort=None, time_budget=0.05)
    res = plan(_world(), START, GOAL, radius=R, config=timed, seed=0)
    assert res.stop is StopReason.TIME and res.time_limited
    one_batch = PlannerConfig(
        algorithm="fmt", params=(("num_samples", 100), ("extended_f_m_t", False))
    )
    res = plan(_world(), START, GOAL, radius=R, config=one_batch, seed=0)
    assert res.stop is StopReason.FINISHED and res.status is not PlanStatus.EXACT
    d = res.to_dict()
    assert d["plan_stop"] == "finished" and d["plan_checks"] == res.checks > 0
    assert d["plan_time_limited"] is False


def test_the_default_effort_leaves_plans_that_stop_by_themselves_unchanged() -> None:
    spec = load_map(MAPS / "obstacle_field.yaml")
    for seed in range(3):
        bounded = plan_map(spec, PlannerConfig(range=5.0), seed=seed)
        unbounded = plan_map(spec, PlannerConfig(range=5.0, effort=None), seed=seed)
        assert bounded.stop is StopReason.SOLVED and _same_plan(bounded, unbounded)


def test_the_margin_ladder_reports_each_refused_margins_stop() -> None:
    cfg = PlannerConfig(range=5.0, effort=300, time_budget=60.0)
    res = plan_with_margins(_world(), START, GOAL, radius=R, config=cfg, seed=1)
    assert res.margin == 0.0 and res.stop is StopReason.EFFORT and res.checks == 300
    assert res.refused_stops == (StopReason.EFFORT,) * 3 and not res.time_limited
    assert "effort budget, 300 validity checks" in res.margin_notes[0]
    timed = dataclasses.replace(cfg, effort=None, time_budget=0.05)
    res = plan_with_margins(_world(), START, GOAL, radius=R, config=timed, seed=1)
    assert res.refused_stops == (StopReason.TIME,) * 3 and res.time_limited
    assert res.to_dict()["plan_time_limited"] is True


@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "many", float("inf")])
def test_a_bad_effort_is_a_one_line_error(bad: object) -> None:
    with pytest.raises(ConfigError, match="planner effort must be a whole number") as info:
        PlannerConfig(effort=bad)  # type: ignore[arg-type]
    assert "\n" not in str(info.value)


def test_presets_take_an_effort_or_null() -> None:
    assert parse_preset({"effort": 1234}).effort == 1234
    assert parse_preset({"effort": None}).effort is None
    assert parse_preset({}).effort == DEFAULT_EFFORT
    with pytest.raises(ConfigError, match=r"planners/x\.yaml: effort: expected a whole number"):
        parse_preset({"effort": 2.5}, "planners/x.yaml")
    with pytest.raises(ConfigError, match=r"planners/x\.yaml: planner effort must be"):
        parse_preset({"effort": 0}, "planners/x.yaml")
