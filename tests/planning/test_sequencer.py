"""The waypoint sequencer: advancing, the last waypoint, progress recorded in the result."""

from __future__ import annotations

import numpy as np
import pytest

from navstack.errors import ConfigError
from navstack.robots.unicycle.scenario import RunSpec, run_unicycle
from navstack.sequencing import SequencerConfig, WaypointSequencer, next_index
from navstack.sim.loop import SimConfig
from navstack.sim.status import ExitStatus
from navstack.world.spec import MapSpec

PATH = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [8.0, 4.0]])


def test_next_index_moves_on_only_within_the_acceptance_radius() -> None:
    assert next_index(PATH, 1, (2.0, 0.0), 1.0) == 1
    assert next_index(PATH, 1, (3.2, 0.0), 1.0) == 2
    assert next_index(PATH, 2, (0.0, 0.0), 1.0) == 2  # never backwards
    # several waypoints inside the radius are passed in one call, never the last one
    assert next_index(PATH, 1, (4.0, 2.0), 2.5) == 3
    assert next_index(PATH, 3, (8.0, 4.0), 1.0) == 3


def test_sequencer_starts_at_the_first_waypoint_after_the_start() -> None:
    seq = WaypointSequencer(PATH)
    assert seq.progress == 1 and seq.final_goal == (8.0, 4.0)
    assert seq(0.0, (0.0, 0.0)) == (4.0, 0.0)
    assert seq(0.1, (3.5, 0.1)) == (4.0, 4.0) and seq.progress == 2
    single = WaypointSequencer([[1.0, 2.0]])
    assert single(0.0, (0.0, 0.0)) == (1.0, 2.0) and single.progress == 0


@pytest.mark.parametrize(
    "bad", [np.zeros((0, 2)), np.array([1.0, 2.0]), np.array([[0.0, np.nan], [1.0, 1.0]])]
)
def test_bad_paths_and_radii_are_rejected(bad: np.ndarray) -> None:
    with pytest.raises(ConfigError, match="a sequencer needs a path"):
        WaypointSequencer(bad)
    with pytest.raises(ConfigError, match="acceptance_radius"):
        SequencerConfig(acceptance_radius=0.0)


def test_progress_is_recorded_and_the_run_ends_at_the_last_waypoint() -> None:
    spec = MapSpec(
        name="open",
        dim=2,
        bounds_low=(-2.0, -2.0),
        bounds_high=(12.0, 8.0),
        robot_radius=0.3,
        start=(0.0, 0.0),
        start_heading=0.0,
        goal=(8.0, 4.0),
        obstacles=(),
    )
    seq = WaypointSequencer(PATH, SequencerConfig(acceptance_radius=0.8))
    res = run_unicycle(spec, RunSpec(seed=1, sim=SimConfig(duration=80.0)), goal=seq)
    assert res.status is ExitStatus.REACHED_GOAL
    idx = res.goal_index
    assert idx[0] == 1 and idx[-1] == 3 and np.all(np.diff(idx) >= 0)
    assert set(np.unique(idx)) == {1, 2, 3}
    # the recorded goal is the waypoint of the recorded index, and its distance is recorded
    assert np.allclose(res.goal, PATH[idx])
    assert np.allclose(res.waypoint_distance, np.linalg.norm(res.state[:, :2] - res.goal, axis=1))
    # it moved on only inside the acceptance radius (measured at the tick it moved on)
    moved = np.flatnonzero(np.diff(idx)) + 1
    for k in moved:
        assert np.linalg.norm(res.state[k, :2] - PATH[idx[k - 1]]) <= 0.8
    # the end is the goal tolerance of the simulation, not the acceptance radius
    assert res.goal_distance[-1] <= SimConfig().goal_tolerance
