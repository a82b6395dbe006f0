"""Which obstacle a recorded clearance was measured to (runs record the distance, not the
obstacle): the world's nearest-surface query at the recorded position and time."""

from __future__ import annotations

from collections.abc import Sequence

from navstack.world.fcl_world import World
from navstack.world.spec import MapSpec


def nearest_obstacle(spec: MapSpec, position: Sequence[float], t: float) -> str | None:
    """Id of the obstacle (static or unplanned, moving ones where they stood at ``t`` s)
    whose surface is nearest to ``position`` (m, shape (dim,)); ``None`` on an empty map."""
    world = World.from_map(spec, include_unplanned=True)
    world.set_time(t)
    found = world.clearance(position)
    return None if found is None else found.obstacle_id
