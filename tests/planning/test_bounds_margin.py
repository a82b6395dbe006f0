"""Plans keep the planning margin from the map's bounds when the first plan runs closer."""

from __future__ import annotations

import numpy as np

from navstack.planning import PlannerConfig
from navstack.planning.margins import plan_with_margins
from navstack.planning.ompl_planner import hugs_bounds, planning_box
from navstack.world import Box
from navstack.world.fcl_world import World


def _world() -> World:
    # a wall across the middle with a gap at its top: the way through runs along the top edge
    wall = Box(id="wall", center=(5.0, -0.4), size=(0.4, 7.2))
    return World([wall], 2, (0.0, -4.0), (10.0, 4.0))


def test_the_planning_box_moves_in_except_where_the_ends_are_closer() -> None:
    low, high = planning_box(_world(), (0.1, 0.0), (9.0, 0.0), 0.25)
    assert low == [0.1, -3.75] and high == [9.75, 3.75]  # the start is 0.1 m from x = 0
    path = np.array([[0.1, 0.0], [5.0, 3.9], [9.0, 0.0]])
    assert hugs_bounds(_world(), path, (0.1, 0.0), (9.0, 0.0), 0.25)
    assert not hugs_bounds(_world(), path[[0, 2]], (0.1, 0.0), (9.0, 0.0), 0.25)


def test_a_plan_through_a_gap_at_the_edge_keeps_the_margin_from_the_bounds() -> None:
    start, goal = (1.0, 0.0), (9.0, 0.0)
    res = plan_with_margins(
        _world(), start, goal, radius=0.2, config=PlannerConfig(range=2.0), seed=3
    )
    assert res.status.value == "exact" and res.margin == 0.25
    # the gap is 0.8 m (y in [3.2, 4]): the path keeps y <= 4 - 0.25 and says why it was replanned
    assert float(res.path[:, 1].max()) <= 3.75 + 1e-9
    assert any("from the bounds" in n for n in res.margin_notes)
