"""Sequencing: how a plan becomes the controller's goal, tick by tick.

Contract: a goal source (:class:`~navstack.sim.loop.GoalSource`) is called every tick with the
time and the robot's position and returns the goal to track; ``final_goal`` is where the run
ends. The :class:`PathFollower` (default) moves a virtual target along the plan's polyline; the
:class:`WaypointSequencer` (the thesis's) hands out one vertex at a time, moving on within the
acceptance radius. Both report the index they are on (``progress``), which the loop records.
"""

from navstack.sequencing.follower import FollowerConfig, PathFollower
from navstack.sequencing.waypoints import (
    SequencerConfig,
    WaypointSequencer,
    goal_source,
    next_index,
)

__all__ = [
    "FollowerConfig",
    "PathFollower",
    "SequencerConfig",
    "WaypointSequencer",
    "goal_source",
    "next_index",
]
